#pragma once
// The standard renderer benchmark configurations, shared by `drlf bench` and bench/ so both time
// the same frames: the cases the fast renderers are judged on (docs/performance.md). Not a layer
// of the library: drlf::bench_suite sits on drlf::render and only the benchmarks link it.

#include <memory>
#include <string>
#include <vector>

#include "drlf/render/render.h"
#include "drlf/view/view.h"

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

// Issue 29's frames: a size and a disc aperture's diameter in camera spacings. 510x510 and
// 1024x768 with discs of 5.8 and 14.5 (the viewer's bench, `drlf bench --suite per-ray`).
struct BenchFrame {
  int w, h;
  double diameter;
};
const std::vector<BenchFrame>& ViewerBenchFrames();

// Focal surfaces and apertures chosen per ray (Sections 4.2, 4.3), each to be timed against the
// planar frame of the same size and aperture in the same run.
struct PerRayBenchView {
  std::string name;  // "planar", "disparity-map", "planes16to4-n1", "planes16to4-n2", "shrink-edge"
  View view;
};
// The variants of planar (a view focused on a plane): planar itself; focused on disparity_map,
// seen by the centre camera; the suggested focus range's 16 planes squashed to 4, with n_best 1
// and 2 (the viewer's multi-focal default); planar with the aperture shrinking at the edge.
std::vector<PerRayBenchView> PerRayBenchViews(const LightField& lf, const View& planar,
                                              std::shared_ptr<const Image> disparity_map);
// A disparity map of lf seen by its centre camera, for those views: per pixel the disparity of
// the best-scoring of 16 planes over the suggested focus range (Section 4.3's scores, winner take
// all).
std::shared_ptr<const Image> BenchDisparityMap(const LightField& lf);

}  // namespace drlf
