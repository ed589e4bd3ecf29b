#pragma once
// Test-only helpers for comparing a fast renderer with the reference ray tracer (Section 7.1):
// the scene and frames the equivalence tests share, and a tolerance-aware difference.

#include <algorithm>
#include <cmath>
#include <vector>

#include "drlf/image/metrics.h"
#include "drlf/render/render.h"
#include "drlf/synth/synthetic.h"

namespace drlf::testing {

// The built-in sample at rows x cols views of width x height, one ray per pixel.
inline SyntheticLightField MakeRenderSample(int rows, int cols, int width, int height) {
  SyntheticOptions o;
  o.rows = rows;
  o.cols = cols;
  o.width = width;
  o.height = height;
  o.supersample = 1;
  o.show_progress = false;
  return MakeSyntheticLightField(o);
}

// How far a render is from the reference.
struct RenderDiff {
  double psnr = 0;               // dB over the pixels within max_abs, sRGB-encoded
  double outliers = 0;           // fraction of pixels off by more than max_abs (colour or weight)
  double coverage_mismatch = 0;  // fraction with a sample in one and not the other
  double max_abs = 0;            // largest difference, any channel or the weight
};

inline RenderDiff CompareRenders(const RenderOutput& a, const RenderOutput& b, double max_abs) {
  RenderDiff d;
  const int w = a.color.width(), h = a.color.height();
  size_t bad = 0, mismatch = 0;
  std::vector<uint8_t> good(static_cast<size_t>(w) * h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      mismatch += (a.weight.at(x, y, 0) > 0) != (b.weight.at(x, y, 0) > 0);
      double m = std::abs(a.weight.at(x, y, 0) - b.weight.at(x, y, 0));
      for (int c = 0; c < 3; ++c)
        m = std::max<double>(m, std::abs(a.color.at(x, y, c) - b.color.at(x, y, c)));
      d.max_abs = std::max(d.max_abs, m);
      bad += m > max_abs;
      good[static_cast<size_t>(y) * w + x] = m <= max_abs;
    }
  d.outliers = static_cast<double>(bad) / (static_cast<double>(w) * h);
  d.coverage_mismatch = static_cast<double>(mismatch) / (static_cast<double>(w) * h);
  d.psnr = Psnr(a.color, b.color, &good);
  return d;
}

// Focal plane at a disparity and an analytic aperture.
inline RenderSettings PlaneSettings(const LightField& lf, double disparity, ApertureShape shape,
                                    double size) {
  RenderSettings s;
  s.focal = FocalPlane::AtDisparity(lf, disparity);
  s.aperture = Aperture(shape, size);
  return s;
}

// The general case of issue 5: the desired camera 6 spacings behind C, off centre and rotated.
inline DesiredCamera GeneralTestCamera(const LightField& lf) {
  DesiredCameraEdit e;
  e.position_stz = Vec3(0.4, -0.3, -6);
  e.rotate_deg = Vec3(3, -2, 1.5);
  return MakeDesiredCamera(lf, DesiredCamera::Default(lf), e);
}

// A focal plane through the point at depth along C's normal, tilted about 19 degrees towards s.
inline FocalPlane TiltedTestPlane(const LightField& lf, double depth) {
  const CameraSurface& c = lf.surface();
  const Vec3 point = c.origin() + depth * c.normal();
  const Vec3 normal = (c.normal() + 0.35 * c.s_axis().normalized()).normalized();
  return FocalPlane::ThroughPoint(point, normal);
}

}  // namespace drlf::testing
