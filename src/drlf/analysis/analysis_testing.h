#pragma once
// Test-only helpers of the analysis tests: a small built-in sample and ground-truth lookups.

#include <algorithm>
#include <cmath>
#include <vector>

#include "drlf/synth/synth_testing.h"
#include "drlf/synth/synthetic.h"

namespace drlf::testing {

// The built-in sample at 7x7 views of 160x120 (shared by a test binary's tests).
inline const SyntheticLightField& SmallSample() {
  static const SyntheticLightField s = MakeSample(7, 7, 160, 120, 2);
  return s;
}

// FullSizeSample() (synth_testing.h): the sample at 7x7 views of 320x240, for tests that compare
// renders with exact views.

// A depth test scene (synth/synthetic.h, SceneKind) at 7x7 views of 160x160, with the centre
// view's exact disparity (HCI sign) from the ray caster's depth.
struct DepthScene {
  SyntheticLightField s;
  int view = 0;
  Image truth;  // float, one channel: disparity of view
  double min_disparity = 0, max_disparity = 0;
};
inline DepthScene MakeDepthScene(SceneKind kind, int views = 7, int size = 160) {
  DepthScene d;
  SyntheticOptions o = SampleOptions(views, views, size, size, 3);
  o.scene = kind;
  d.s = MakeSyntheticLightField(o);
  d.view = d.s.lf.CentreCamera();
  const Image& z = d.s.depth[d.view];
  d.truth = Image(size, size, 1);
  d.min_disparity = 1e300;
  d.max_disparity = -1e300;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double q = 1.0 / z.at(x, y, 0);
      const double disp = d.s.lf.disparity_model().DisparityFromInverseDistance(q);
      d.truth.at(x, y, 0) = static_cast<float>(disp);
      d.min_disparity = std::min(d.min_disparity, disp);
      d.max_disparity = std::max(d.max_disparity, disp);
    }
  return d;
}

// Index of the plane of the stack nearest inverse depth q.
inline int NearestPlane(const std::vector<double>& inverse_depths, double q) {
  int best = 0;
  for (size_t k = 1; k < inverse_depths.size(); ++k)
    if (std::abs(inverse_depths[k] - q) < std::abs(inverse_depths[best] - q))
      best = static_cast<int>(k);
  return best;
}

// Object id seen at pixel (x, y) of view `cam` (clamped to the image).
inline int IdAt(const SyntheticLightField& s, int cam, int x, int y) {
  return IdAt(s.ids[cam], x, y);
}

// True when every pixel within `radius` of (x, y) in view `cam` sees the same object: away from
// silhouettes, where occlusion decides.
inline bool InsideObject(const SyntheticLightField& s, int cam, int x, int y, int radius) {
  return Interior(s.ids[cam], x, y, IdAt(s, cam, x, y), radius);
}

// Pixels of view `view` whose surface point every camera within `radius` grid steps sees
// unoccluded (its depth there agrees with the ground-truth depth map to 1%) and that lie 2 pixels
// or more inside their object: where a reconstruction is judged on resampling and focus, not on
// occlusion.
inline std::vector<uint8_t> UnoccludedMask(const SyntheticLightField& s, int view, int radius) {
  const LightField& lf = s.lf;
  const int w = lf.width(), h = lf.height();
  const GridIndex g = *lf.camera(view).grid;
  std::vector<uint8_t> mask(static_cast<size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!InsideObject(s, view, x, y, 2)) continue;
      const Vec3 p = lf.camera(view).projection.Unproject(x, y, s.depth[view].at(x, y, 0));
      bool seen = std::isfinite(p.z());
      for (int r = g.row - radius; r <= g.row + radius && seen; ++r)
        for (int c = g.col - radius; c <= g.col + radius && seen; ++c) {
          const int cam = lf.CameraAt(r, c);
          if (cam < 0) continue;
          const Projection& P = lf.camera(cam).projection;
          const auto uv = P.Project(p);
          if (!uv || !lf.camera(cam).image.Contains(uv->x(), uv->y())) {
            seen = false;
            break;
          }
          const int u = std::clamp(static_cast<int>(std::lround(uv->x())), 0, w - 1);
          const int v = std::clamp(static_cast<int>(std::lround(uv->y())), 0, h - 1);
          seen = std::abs(s.depth[cam].at(u, v, 0) - P.Depth(p)) < 0.01 * P.Depth(p);
        }
      mask[static_cast<size_t>(y) * w + x] = seen;
    }
  return mask;
}

}  // namespace drlf::testing
