#pragma once
// Test support for the integral tests: the built-in sample at 8 x 8 views of 160 x 120
// (f = 171.6 px), made once per test binary: cameras at x, y in [-3.5, 3.5], z = 0; the occluder
// post at z = 15 (x -1.5 to -0.6), the middle panel at z = 40, the back wall at z = 110.

#include "drlf/synth/synthetic.h"

namespace drlf::testing {

inline const SyntheticLightField& IntegralSample() {
  static const SyntheticLightField* s = [] {
    SyntheticOptions o;
    o.rows = o.cols = 8;
    o.width = 160;
    o.height = 120;
    o.supersample = 1;
    o.show_progress = false;
    return new SyntheticLightField(MakeSyntheticLightField(o));
  }();
  return *s;
}

}  // namespace drlf::testing
