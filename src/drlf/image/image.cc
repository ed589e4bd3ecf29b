#include "drlf/image/image.h"

namespace drlf {

int BytesPerChannel(PixelFormat f) {
  switch (f) {
    case PixelFormat::kU8: return 1;
    case PixelFormat::kU16: return 2;
    case PixelFormat::kF32: return 4;
  }
  return 4;
}

std::string ToString(PixelFormat f) {
  switch (f) {
    case PixelFormat::kU8: return "u8";
    case PixelFormat::kU16: return "u16";
    case PixelFormat::kF32: return "f32";
  }
  return "?";
}

Image::Image(int width, int height, int channels, PixelFormat format, ColorEncoding encoding)
    : width_(width), height_(height), channels_(channels), format_(format), encoding_(encoding) {
  if (width <= 0 || height <= 0 || channels <= 0)
    ThrowInvalidArgument("image size must be positive, got {}x{}x{}", width, height, channels);
  bytes_.assign(num_values() * BytesPerChannel(format), 0);
  UpdateLut();
}

Image Image::View(int width, int height, int channels, PixelFormat format, ColorEncoding encoding,
                  std::shared_ptr<void> owner, void* data) {
  if (width <= 0 || height <= 0 || channels <= 0)
    ThrowInvalidArgument("image view of {}x{}x{}: sizes must be positive", width, height, channels);
  if (!data) ThrowInvalidArgument("image view without pixels");
  Image im;
  im.width_ = width;
  im.height_ = height;
  im.channels_ = channels;
  im.format_ = format;
  im.encoding_ = encoding;
  im.owner_ = std::move(owner);
  im.external_ = static_cast<uint8_t*>(data);
  im.external_size_ = im.num_values() * BytesPerChannel(format);
  im.UpdateLut();
  return im;
}

Image::Image(const Image& other)
    : width_(other.width_),
      height_(other.height_),
      channels_(other.channels_),
      format_(other.format_),
      encoding_(other.encoding_),
      lut_(other.lut_) {
  const auto* p = static_cast<const uint8_t*>(other.raw());
  bytes_.assign(p, p + other.size_bytes());
}

Image& Image::operator=(const Image& other) {
  if (this != &other) *this = Image(other);
  return *this;
}

void Image::UpdateLut() {
  lut_ = nullptr;
  const bool srgb = encoding_ == ColorEncoding::kSRGB;
  if (format_ == PixelFormat::kU8) lut_ = srgb ? SrgbU8ToLinearTable() : LinearU8ToLinearTable();
  if (format_ == PixelFormat::kU16 && srgb) lut_ = SrgbU16ToLinearTable();
}

PixelRegion ClipRegion(const PixelRegion& r, int width, int height) {
  const int x0 = std::clamp(r.x, 0, width), y0 = std::clamp(r.y, 0, height);
  const int x1 = std::clamp(r.x + r.width, 0, width), y1 = std::clamp(r.y + r.height, 0, height);
  return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

Image Image::ToLinearFloat() const {
  Image out(width_, height_, channels_, PixelFormat::kF32, ColorEncoding::kLinear);
  float* o = out.data<float>();
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x)
      for (int c = 0; c < channels_; ++c)
        o[(static_cast<size_t>(y) * width_ + x) * channels_ + c] = LinearAt(x, y, c);
  return out;
}

}  // namespace drlf
