#pragma once
// Test support for the tests that use the built-in sample (synthetic.h): the sample as they make
// it (no progress bar), its shared 7x7 set, and ground-truth masks from its id and depth maps.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "drlf/synth/synthetic.h"

namespace drlf::testing {

// The options of the built-in sample at rows x cols views of width x height, supersample rays a
// side, without a progress bar (SyntheticOptions' defaults for what is not given).
inline SyntheticOptions SampleOptions(int rows, int cols, int width = SyntheticOptions{}.width,
                                      int height = SyntheticOptions{}.height,
                                      int supersample = SyntheticOptions{}.supersample) {
  SyntheticOptions o;
  o.rows = rows;
  o.cols = cols;
  o.width = width;
  o.height = height;
  o.supersample = supersample;
  o.show_progress = false;
  return o;
}

// The built-in sample made with SampleOptions(rows, cols, width, height, supersample).
inline SyntheticLightField MakeSample(int rows, int cols, int width = SyntheticOptions{}.width,
                                      int height = SyntheticOptions{}.height,
                                      int supersample = SyntheticOptions{}.supersample) {
  return MakeSyntheticLightField(SampleOptions(rows, cols, width, height, supersample));
}

// The built-in sample at 7x7 views of 320x240 (its default view size), made once per test binary:
// the renderer's tests compare renders with its exact views; at this size bilinear resampling
// keeps its textures.
inline const SyntheticLightField& FullSizeSample() {
  static const SyntheticLightField s = MakeSample(7, 7);
  return s;
}

// Object id at pixel (x, y) of an id map (clamped to the image).
inline int IdAt(const Image& ids, int x, int y) {
  x = std::clamp(x, 0, ids.width() - 1);
  y = std::clamp(y, 0, ids.height() - 1);
  return static_cast<int>(std::lround(ids.at(x, y, 0)));
}

// True when the (2r+1)^2 neighbourhood of (x, y) in ids is all object id: away from silhouettes,
// where occlusion decides.
inline bool Interior(const Image& ids, int x, int y, int id, int r = 1) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (IdAt(ids, x + dx, y + dy) != id) return false;
  return true;
}

// Pixels of view `view` that see object `id`, away from its silhouette (3x3 neighbourhood the
// same object), and that every camera within `radius` grid steps also sees there, unoccluded, so
// a comparison measures reconstruction, not occlusion.
inline std::vector<uint8_t> VisibleMask(const SyntheticLightField& s, int view, int id,
                                        int radius) {
  const LightField& lf = s.lf;
  const int w = lf.width(), h = lf.height();
  const Projection& P = lf.camera(view).projection;
  const GridIndex g = *lf.camera(view).grid;
  std::vector<uint8_t> mask(static_cast<size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!Interior(s.ids[view], x, y, id)) continue;
      const Vec3 p = P.Unproject(x, y, s.depth[view].at(x, y, 0));
      bool ok = true;
      for (int r = g.row - radius; r <= g.row + radius && ok; ++r)
        for (int c = g.col - radius; c <= g.col + radius && ok; ++c) {
          const int cam = lf.CameraAt(r, c);
          if (cam < 0) continue;
          const auto uv = lf.camera(cam).projection.Project(p);
          ok = uv && Interior(s.ids[cam], static_cast<int>(std::lround(uv->x())),
                              static_cast<int>(std::lround(uv->y())), id);
        }
      mask[static_cast<size_t>(y) * w + x] = ok;
    }
  return mask;
}

// Data camera (row, col) of s, the scene object `name` and the pixels where the camera sees it as
// every camera within `radius` grid steps does (VisibleMask): what a test compares a
// reconstruction of that view on.
struct VisibleObject {
  int view = 0;
  SceneObject object;
  std::vector<uint8_t> mask;
};
inline VisibleObject SeeObject(const SyntheticLightField& s, int row, int col,
                               const std::string& name, int radius) {
  VisibleObject v{s.lf.CameraAt(row, col), s.scene.Object(name), {}};
  v.mask = VisibleMask(s, v.view, v.object.id, radius);
  return v;
}

// The pixels where view `view` sees object `front` and, traced on from half a unit past it, object
// `back`; and what the view would show there without `front` (black elsewhere): what a wide
// aperture should see through an occluder.
struct SeenBehind {
  std::vector<uint8_t> mask;
  Image colour;
};
inline SeenBehind LookBehind(const SyntheticLightField& s, int view, int front, int back) {
  const int w = s.lf.width(), h = s.lf.height();
  const Projection& P = s.lf.camera(view).projection;
  SeenBehind b{std::vector<uint8_t>(static_cast<size_t>(w) * h, 0), MakeRgbImage(w, h)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (IdAt(s.ids[view], x, y) != front) continue;
      const Ray r = P.RayThrough(x, y);
      Vec3f rgb;
      double lambda;
      int id;
      if (!s.scene.Trace({r.At(s.depth[view].at(x, y, 0) + 0.5), r.d}, &rgb, &lambda, &id) ||
          id != back)
        continue;
      b.mask[static_cast<size_t>(y) * w + x] = 1;
      for (int c = 0; c < 3; ++c) b.colour.at(x, y, c) = rgb[c];
    }
  return b;
}

}  // namespace drlf::testing
