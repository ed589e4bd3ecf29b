#pragma once
// The benchmark light field: 17x17 shift-only views of 512x512 8-bit sRGB with random texture
// (incompressible, so no cache trick helps), built once per process.

#include "drlf/lightfield/lightfield.h"
#include "drlf/synth/synthetic.h"

namespace drlf::bench {

inline constexpr int kGrid = 17, kSize = 512;
// The focal plane's disparity in every benchmark: fractional shifts, so bilinear interpolation
// does real work.
inline constexpr double kFocusDisparity = 0.75;

inline const LightField& BenchLightField() {
  static const LightField lf = MakeNoiseLightField(kGrid, kGrid, kSize, kSize, 1);
  return lf;
}

}  // namespace drlf::bench
