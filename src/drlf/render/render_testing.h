#pragma once
// Test-only helpers for comparing a fast renderer with the reference ray tracer (Section 7.1):
// the scene and frames the equivalence tests share, and a tolerance-aware difference.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "drlf/image/metrics.h"
#include "drlf/render/render.h"
#include "drlf/synth/synth_testing.h"
#include "drlf/synth/synthetic.h"

namespace drlf::testing {

// The built-in sample at rows x cols views of width x height, one ray per pixel.
inline SyntheticLightField MakeRenderSample(int rows, int cols, int width, int height) {
  return MakeSample(rows, cols, width, height, 1);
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

// The fast renderers' tolerance against RenderRayTraced (float against double): where a sample
// sits within rounding of a view's border (u = -0.5 or W - 0.5) or of an aperture's edge, the two
// may disagree about using it, which moves that pixel by one sample's share. So at most
// kFastOutlierFraction of the pixels may differ by more than kFastMaxAbs (linear, any channel or
// the weight), and over the others the PSNR must reach the caller's bound.
inline constexpr double kFastMaxAbs = 1e-4;
inline constexpr double kFastOutlierFraction = 1e-3;

// Fails unless the reference has a sample on at least half of its pixels, so that comparing
// with it means something (call through ASSERT_NO_FATAL_FAILURE).
inline void ExpectMostlyCovered(const RenderOutput& ref) {
  const int w = ref.weight.width(), h = ref.weight.height();
  double covered = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) covered += ref.weight.at(x, y, 0) > 0;
  ASSERT_GT(covered, 0.5 * w * h);
}

// Expects fast within the tolerance of ref, with a PSNR of at least min_psnr dB; prints the
// figures when DRLF_PRINT_DIFF is set (for the docs).
inline void ExpectWithinTolerance(const RenderOutput& fast, const RenderOutput& ref,
                                  double min_psnr, const std::string& what) {
  ASSERT_EQ(fast.color.width(), ref.color.width()) << what;
  ASSERT_EQ(fast.color.height(), ref.color.height()) << what;
  const RenderDiff d = CompareRenders(fast, ref, kFastMaxAbs);
  if (std::getenv("DRLF_PRINT_DIFF"))
    std::printf("%s: psnr %.1f dB, outliers %.5f, coverage mismatch %.5f, max %.2e\n", what.c_str(),
                d.psnr, d.outliers, d.coverage_mismatch, d.max_abs);
  EXPECT_GE(d.psnr, min_psnr) << what;
  EXPECT_LE(d.outliers, kFastOutlierFraction) << what;
  EXPECT_LE(d.coverage_mismatch, kFastOutlierFraction) << what;
}

// Focal plane at a disparity and an analytic aperture.
inline RenderSettings PlaneSettings(const LightField& lf, double disparity, ApertureShape shape,
                                    double size) {
  RenderSettings s;
  s.focal = FocalPlane::AtDisparity(lf, disparity);
  s.aperture = Aperture(shape, size);
  return s;
}

// On C between cameras near the grid's edge (2.5, -1.25), with the rest of e.
inline DesiredCamera OffCentreTestCamera(const LightField& lf, DesiredCameraEdit e = {}) {
  e.position_stz = Vec3(2.5, -1.25, 0);
  return MakeDesiredCamera(lf, DesiredCamera::Default(lf), e);
}

// PlaneSettings with raw vignetting and camera (3, 6) left out.
inline RenderSettings RawSettingsWithoutOneCamera(const LightField& lf, double disparity,
                                                  ApertureShape shape, double size) {
  RenderSettings s = PlaneSettings(lf, disparity, shape, size);
  s.vignetting = Vignetting::kRaw;
  s.excluded.assign(lf.size(), 0);
  s.excluded[lf.CameraAt(3, 6)] = 1;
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
