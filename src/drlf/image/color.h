#pragma once
// sRGB <-> linear light (IEC 61966-2-1). Blending happens in linear light: a real aperture sums
// light, so views are decoded on load and results encoded on output.

#include <algorithm>
#include <cstdint>

#include "drlf/math/math.h"

namespace drlf {

class Image;

enum class ColorEncoding { kLinear, kSRGB };

// Exact sRGB transfer functions on [0, 1] (values outside are clamped to it).
float SrgbToLinear(float v);
float LinearToSrgb(float v);

// Lookup tables for integer codes: index = code value, entry = linear value in [0, 1].
//
// The 8-bit tables hold the value rounded to 16 significant bits (RoundTo16SignificantBits):
// a relative error of at most 2^-16, 1/260 of the 0.4% that separates the two closest 8-bit
// codes. So the low byte of every entry is zero, and the SIMD renderers decode 64 codes with
// three byte-plane lookups instead of four (render/coherent_kernels.cc). Every renderer, the
// reference included, decodes through the same tables, so they agree exactly on the decode.
const float* SrgbU8ToLinearTable();    // 256 entries, sRGB codes
const float* LinearU8ToLinearTable();  // 256 entries, linear codes (code / 255)
const float* SrgbU16ToLinearTable();   // 65536 entries, exact float

// v rounded to the nearest float with 16 significant bits (ties to even): its low 8 bits are zero.
float RoundTo16SignificantBits(float v);

// Encodes a linear value to an integer code of the given maximum (255 or 65535), rounding.
uint32_t EncodeToCode(float linear, ColorEncoding encoding, uint32_t max_code);

// An 8-bit sRGB RGB copy of any image, for display: each pixel's LinearRgbAt (grey for one or two
// channels, further channels dropped) encoded with EncodeToCode(v, kSRGB, 255), so values are
// clamped to [0, 1] and NaN is black. An image that is already 8-bit sRGB RGB is returned as it is.
Image ToSrgb8(const Image& image);

// 8-bit sRGB codes of linear values through a table over 2^16 steps of [0, 1], for encoding whole
// frames at display rate: entry i is EncodeToCode(i / 65535, kSRGB, 255). The steepest part of the
// curve moves 12.92 * 255 codes per unit, so a step moves the code by under 0.05: the table's code
// is the exact one except within 0.05 codes of a rounding boundary, where it may be one off.
const uint8_t* LinearU16ToSrgbU8Table();
inline uint8_t LinearToSrgbU8ViaTable(float linear) {
  if (!(linear > 0.0f)) return 0;  // also NaN
  return LinearU16ToSrgbU8Table()[static_cast<int>(std::min(linear, 1.0f) * 65535.0f + 0.5f)];
}

// Rec. 709 luminance of linear RGB (sRGB's primaries), evaluated in float in this order.
inline float Luminance(const Vec3f& rgb) {
  return 0.2126f * rgb.x() + 0.7152f * rgb.y() + 0.0722f * rgb.z();
}
// The luminance clamped to [0, 1] and sRGB-encoded (a perceptually even grey in [0, 1]).
inline float EncodedLuminance(const Vec3f& rgb) {
  return LinearToSrgb(std::clamp(Luminance(rgb), 0.0f, 1.0f));
}

}  // namespace drlf
