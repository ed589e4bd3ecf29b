#pragma once
// Test support for the integral tests: the built-in sample at 8 x 8 views of 160 x 120
// (f = 171.6 px), made once per test binary: cameras at x, y in [-3.5, 3.5], z = 0; the occluder
// post at z = 15 (x -1.5 to -0.6), the middle panel at z = 40, the back wall at z = 110.

#include "drlf/render/render_testing.h"

namespace drlf::testing {

inline const SyntheticLightField& IntegralSample() {
  static const SyntheticLightField s = MakeRenderSample(8, 8, 160, 120);
  return s;
}

}  // namespace drlf::testing
