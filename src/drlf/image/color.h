#pragma once
// sRGB <-> linear light (IEC 61966-2-1). Blending happens in linear light: a real aperture sums
// light, so views are decoded on load and results encoded on output.

#include <cstdint>

namespace drlf {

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

}  // namespace drlf
