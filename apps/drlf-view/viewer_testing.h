#pragma once
// Shared by drlf-view's unit tests (no window).

#include "drlf/lightfield/lightfield.h"
#include "drlf/synth/synthetic.h"

namespace drlf::viewer {

// A 4x4 synthetic set of 64x48 views: cameras at (col - 1.5, row - 1.5, 0), looking down +z,
// one world unit per camera spacing. Built once per process.
inline const LightField& TestSample() {
  static const LightField lf = [] {
    SyntheticOptions o;
    o.rows = o.cols = 4;
    o.width = 64;
    o.height = 48;
    o.supersample = 1;
    o.show_progress = false;
    return MakeSyntheticLightField(o).lf;
  }();
  return lf;
}

}  // namespace drlf::viewer
