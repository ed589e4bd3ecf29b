#include "drlf/image/color.h"

#include "drlf/image/image.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

namespace drlf {

float SrgbToLinear(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float LinearToSrgb(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float RoundTo16SignificantBits(float v) {
  if (!std::isfinite(v)) return v;
  const uint32_t bits = std::bit_cast<uint32_t>(v);
  // Add half of the dropped part's range (less one when the kept part is even: ties to even);
  // a carry into the exponent is the correctly rounded power of two.
  const uint32_t rounded = (bits + 0x7Fu + ((bits >> 8) & 1u)) & ~0xFFu;
  return std::bit_cast<float>(rounded);
}

namespace {
std::vector<float> MakeTable(int n) {
  std::vector<float> t(n);
  for (int i = 0; i < n; ++i) t[i] = SrgbToLinear(static_cast<float>(i) / (n - 1));
  return t;
}

std::vector<float> MakeU8Table(bool srgb) {
  std::vector<float> t(256);
  for (int i = 0; i < 256; ++i) {
    const float v = static_cast<float>(i) / 255;
    t[i] = RoundTo16SignificantBits(srgb ? SrgbToLinear(v) : v);
  }
  return t;
}
}  // namespace

const float* SrgbU8ToLinearTable() {
  static const std::vector<float> table = MakeU8Table(true);
  return table.data();
}

const float* LinearU8ToLinearTable() {
  static const std::vector<float> table = MakeU8Table(false);
  return table.data();
}

const float* SrgbU16ToLinearTable() {
  static const std::vector<float> table = MakeTable(65536);
  return table.data();
}

uint32_t EncodeToCode(float linear, ColorEncoding encoding, uint32_t max_code) {
  if (!(linear == linear)) linear = 0.0f;  // NaN encodes as black
  const float v =
      encoding == ColorEncoding::kSRGB ? LinearToSrgb(linear) : std::clamp(linear, 0.0f, 1.0f);
  return static_cast<uint32_t>(std::lround(v * static_cast<float>(max_code)));
}

Image ToSrgb8(const Image& image) {
  if (image.format() == PixelFormat::kU8 && image.encoding() == ColorEncoding::kSRGB &&
      image.channels() == 3)
    return image;
  Image out(image.width(), image.height(), 3, PixelFormat::kU8, ColorEncoding::kSRGB);
  uint8_t* o = out.data<uint8_t>();
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const Vec3f c = image.LinearRgbAt(x, y);
      for (int k = 0; k < 3; ++k)
        o[(static_cast<size_t>(y) * image.width() + x) * 3 + k] =
            static_cast<uint8_t>(EncodeToCode(c[k], ColorEncoding::kSRGB, 255));
    }
  return out;
}

const uint8_t* LinearU16ToSrgbU8Table() {
  static const std::vector<uint8_t> table = [] {
    std::vector<uint8_t> t(65536);
    for (int i = 0; i < 65536; ++i)
      t[i] = static_cast<uint8_t>(EncodeToCode(i / 65535.0f, ColorEncoding::kSRGB, 255));
    return t;
  }();
  return table.data();
}

}  // namespace drlf
