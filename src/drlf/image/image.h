#pragma once
// An image with an explicit pixel format (u8, u16, f32), a channel count and a colour encoding.
// Pixel (x, y) has its centre at integer coordinates; (0, 0) is the top-left pixel, rows are
// stored top to bottom, channels interleaved. Bilerp() returns linear light whatever the storage.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "drlf/image/color.h"
#include "drlf/math/math.h"
#include "drlf/util/buffer_allocator.h"
#include "drlf/util/error.h"

namespace drlf {

enum class PixelFormat { kU8, kU16, kF32 };

int BytesPerChannel(PixelFormat f);
std::string ToString(PixelFormat f);

class Image {
 public:
  Image() = default;
  // A zero-filled image. Throws std::invalid_argument for non-positive sizes or channels.
  Image(int width, int height, int channels, PixelFormat format = PixelFormat::kF32,
        ColorEncoding encoding = ColorEncoding::kLinear);
  // An image over pixels held elsewhere (e.g. a memory-mapped cache file): data must hold
  // width * height * channels values of format and stay valid while owner lives. Writes go to
  // data. Copies of such an image own a copy of the pixels; moves keep the view.
  static Image View(int width, int height, int channels, PixelFormat format, ColorEncoding encoding,
                    std::shared_ptr<void> owner, void* data);
  Image(const Image& other);
  Image& operator=(const Image& other);
  Image(Image&& other) noexcept = default;
  Image& operator=(Image&& other) noexcept = default;
  // Whether the pixels live outside the image (View).
  bool is_view() const { return external_ != nullptr; }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  PixelFormat format() const { return format_; }
  ColorEncoding encoding() const { return encoding_; }
  void set_encoding(ColorEncoding e) {
    encoding_ = e;
    UpdateLut();
  }
  bool empty() const { return width_ == 0; }
  size_t num_values() const { return static_cast<size_t>(width_) * height_ * channels_; }
  size_t size_bytes() const { return external_ ? external_size_ : bytes_.size(); }

  template <typename T>
  T* data() {
    return reinterpret_cast<T*>(raw());
  }
  template <typename T>
  const T* data() const {
    return reinterpret_cast<const T*>(raw());
  }
  void* raw() { return external_ ? external_ : bytes_.data(); }
  const void* raw() const { return external_ ? external_ : bytes_.data(); }

  // Float access for kF32 images (checked in debug builds).
  float& at(int x, int y, int c) {
    DRLF_DCHECK(format_ == PixelFormat::kF32);
    return data<float>()[(static_cast<size_t>(y) * width_ + x) * channels_ + c];
  }
  float at(int x, int y, int c) const {
    DRLF_DCHECK(format_ == PixelFormat::kF32);
    return data<float>()[(static_cast<size_t>(y) * width_ + x) * channels_ + c];
  }

  // Linear-light value of one stored channel, decoding sRGB and integer codes.
  float LinearAt(int x, int y, int c) const {
    const size_t i = (static_cast<size_t>(y) * width_ + x) * channels_ + c;
    switch (format_) {
      case PixelFormat::kU8: return lut_[data<uint8_t>()[i]];
      case PixelFormat::kU16:
        return lut_ ? lut_[data<uint16_t>()[i]] : data<uint16_t>()[i] * (1.0f / 65535);
      case PixelFormat::kF32: {
        const float v = data<float>()[i];
        return encoding_ == ColorEncoding::kSRGB ? SrgbToLinear(v) : v;
      }
    }
    return 0.0f;
  }

  // Linear RGB at pixel (x, y); one-channel images are grey, further channels are ignored.
  Vec3f LinearRgbAt(int x, int y) const {
    if (channels_ < 3) {
      const float v = LinearAt(x, y, 0);
      return Vec3f(v, v, v);
    }
    return Vec3f(LinearAt(x, y, 0), LinearAt(x, y, 1), LinearAt(x, y, 2));
  }

  // True when continuous pixel position (x, y) lies on the image, [-0.5, W-0.5] x [-0.5, H-0.5].
  bool Contains(double x, double y) const {
    return x >= -0.5 && y >= -0.5 && x <= width_ - 0.5 && y <= height_ - 0.5;
  }

  // Bilinear sample of linear RGB at continuous pixel position (x, y). Returns false (and leaves
  // *rgb alone) when (x, y) is off the image: such samples carry no weight. Within the outer half
  // pixel the edge pixels are repeated.
  bool Bilerp(double x, double y, Vec3f* rgb) const {
    if (!Contains(x, y)) return false;
    const double cx = std::clamp(x, 0.0, static_cast<double>(width_ - 1));
    const double cy = std::clamp(y, 0.0, static_cast<double>(height_ - 1));
    const int x0 = std::min(static_cast<int>(cx), width_ - 1);
    const int y0 = std::min(static_cast<int>(cy), height_ - 1);
    const int x1 = std::min(x0 + 1, width_ - 1);
    const int y1 = std::min(y0 + 1, height_ - 1);
    const float fx = static_cast<float>(cx - x0);
    const float fy = static_cast<float>(cy - y0);
    const Vec3f a = LinearRgbAt(x0, y0), b = LinearRgbAt(x1, y0);
    const Vec3f c = LinearRgbAt(x0, y1), d = LinearRgbAt(x1, y1);
    *rgb = (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * c + fx * d);
    return true;
  }

  // Converts to a linear-light float image with the same channel count.
  Image ToLinearFloat() const;

 private:
  void UpdateLut();

  int width_ = 0, height_ = 0, channels_ = 0;
  PixelFormat format_ = PixelFormat::kF32;
  ColorEncoding encoding_ = ColorEncoding::kLinear;
  std::vector<uint8_t, BufferAllocator<uint8_t>> bytes_;
  // View: pixels at external_ (size_bytes external_size_) kept alive by owner_.
  std::shared_ptr<void> owner_;
  uint8_t* external_ = nullptr;
  size_t external_size_ = 0;
  // Integer code -> linear: every 8-bit image, and 16-bit sRGB (color.h's tables).
  const float* lut_ = nullptr;
};

// A rectangle of pixels: columns [x, x + width), rows [y, y + height).
struct PixelRegion {
  int x = 0, y = 0, width = 0, height = 0;
};
// The region clipped to a width x height image (may become empty).
PixelRegion ClipRegion(const PixelRegion& region, int width, int height);

// A float RGB image in linear light: the renderers' output.
inline Image MakeRgbImage(int width, int height) { return Image(width, height, 3); }

}  // namespace drlf
