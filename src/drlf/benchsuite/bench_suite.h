#pragma once
// The standard renderer benchmark configurations, shared by `drlf bench` and bench/ so both time
// the same frames: the cases the fast renderers are judged on (docs/performance.md). Not a layer
// of the library: drlf::bench_suite sits on drlf::render and only the benchmarks link it.

#include <string>
#include <vector>

#include "drlf/render/render.h"

namespace drlf {

struct BenchConfig {
  std::string name;  // e.g. "shift-full", "general-tent5"
  DesiredCamera camera;
  RenderSettings settings;
  int cameras_in_aperture = 0;  // at the centre of the frame (render.h: CamerasInAperture)
};

// focus_disparity: the focal plane's disparity (pixels per camera spacing) for every config.
//  - "shift-full": desired camera on C at the centre camera with the reference view's pose, focal
//  plane
//    parallel to C, box aperture over the whole grid (every camera, weight 1): shift-and-add.
//  - "shift-disc13": the same with a disc of diameter 4.2 (radius 2.1: 13 cameras).
//  - "general-tent5": desired camera 2 spacings behind C, yawed 4 and pitched 3 degrees, focal
//    plane tilted 25 degrees about C's t axis through the focus point, 5x5 tent, 512x512 output.
std::vector<BenchConfig> StandardBenchSuite(const LightField& lf, double focus_disparity);

// Box apertures of odd widths 1, 3, 5, ... up to the grid's size around the centre camera, on the
// shift-and-add path: frame time against the number of cameras in the aperture (Section 7.3).
std::vector<BenchConfig> ApertureScalingSuite(const LightField& lf, double focus_disparity);

}  // namespace drlf
