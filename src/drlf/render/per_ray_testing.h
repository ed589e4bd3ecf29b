#pragma once
// Test-only helpers for the renderers' per-ray frames (Sections 4.2, 4.3): the depth maps, scored
// plane sets, per-region apertures and desired cameras the per-ray equivalence tests share (the
// coherent renderer's per-ray path, the OpenGL renderer's per-ray pass), and a per-pixel count
// of differences for their surface_index and aperture_size outputs.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "drlf/render/render_testing.h"

namespace drlf::testing {

// The built-in sample's stand-in for real texture: noise views of a 7x7 grid of 64x48.
inline const LightField& PerRayNoise() {
  static const LightField lf = MakeNoiseLightField(7, 7, 64, 48, 11);
  return lf;
}

// The desired cameras the tests render from: a data camera's own view (a depth map's lookup), on C
// between cameras near the grid's edge, and behind C, off centre and rotated (per-pixel aperture
// centres).
inline std::vector<std::pair<std::string, DesiredCamera>> PerRayCameras(const LightField& lf) {
  return {{"data camera", DesiredCamera::OfDataCamera(lf, lf.CentreCamera())},
          {"off centre on C", OffCentreTestCamera(lf)},
          {"behind C", GeneralTestCamera(lf)}};
}

// Fraction of pixels where two one-channel images differ.
inline double DifferentFraction(const Image& a, const Image& b) {
  size_t n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) n += a.at(x, y, 0) != b.at(x, y, 0);
  return static_cast<double>(n) / (static_cast<double>(a.width()) * a.height());
}

// A disparity map over the reference camera's pixels: a slanted, wavy surface between
// disparities lo and hi (HCI sign), so that neighbouring rays meet different depths.
inline Image WavyDisparity(int w, int h, double lo, double hi) {
  Image d(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = (x + 0.5 * std::sin(0.21 * y)) / w;
      d.at(x, y, 0) = static_cast<float>(lo + (hi - lo) * std::clamp(u, 0.0, 1.0));
    }
  return d;
}

// WavyDisparity seen by the centre camera, as a focal surface.
inline std::shared_ptr<const DepthMapSurface> WavyDisparityMap(const LightField& lf, double lo,
                                                               double hi) {
  const Projection& ref = lf.camera(lf.CentreCamera()).projection;
  return std::make_shared<const DepthMapSurface>(
      DepthMapSurface::FromDisparity(lf, ref, WavyDisparity(lf.width(), lf.height(), lo, hi)));
}

// Planes at the disparities (not at half pixels, which put samples exactly on a view's border,
// where float and double disagree by design) with score textures over the centre camera that rank
// them differently across the image (smooth waves of different directions).
inline std::shared_ptr<const FocalSurfaceSet> WavyPlaneSet(const LightField& lf,
                                                           const std::vector<double>& disparities) {
  std::vector<FocalPlane> planes;
  std::vector<Image> scores;
  for (size_t k = 0; k < disparities.size(); ++k) {
    planes.push_back(FocalPlane::AtDisparity(lf, disparities[k]));
    Image sc(lf.width(), lf.height(), 1);
    for (int y = 0; y < sc.height(); ++y)
      for (int x = 0; x < sc.width(); ++x)
        sc.at(x, y, 0) =
            static_cast<float>(0.5 + 0.5 * std::sin(0.09 * (k + 1) * x + 0.13 * (4 - k) * y + k));
    scores.push_back(std::move(sc));
  }
  return std::make_shared<const FocalSurfaceSet>(
      std::move(planes), lf.camera(lf.CentreCamera()).projection, std::move(scores));
}

// Per-region apertures over the camera's pixels (a piecewise-constant aperture_scale): 0.2 (a
// degenerate, bilinear aperture for the usual sizes) on the left third, 0.7 above and 1.3 below.
inline Image RegionApertureScale(const DesiredCamera& cam) {
  Image scale(cam.width(), cam.height(), 1);
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width(); ++x)
      scale.at(x, y, 0) = x < cam.width() / 3 ? 0.2f : (y < cam.height() / 2 ? 0.7f : 1.3f);
  return scale;
}

}  // namespace drlf::testing
