#pragma once
// Test-only: a frame whose weight image is a renderer's aperture weights, pixel by pixel, so that
// the fast renderers' own evaluations of w(x, y) (the coherent renderer's SIMD kernels, the OpenGL
// renderer's aperture.glsl) can be checked against Aperture::Weight for every shape.
//
// One data camera without a grid (so the normaliser is the kernel's integral), seen from behind
// the camera surface C through the plane at infinity: every desired pixel's ray has its own
// aperture centre st0, spread over 1.5 half-widths either side of the camera, and its sample on
// the view. With raw vignetting the weight image is w(st_camera - st0) / Integral.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "drlf/math/homography.h"
#include "drlf/render/coherent.h"
#include "drlf/render/render.h"
#include "drlf/synth/synthetic.h"

namespace drlf::testing {

struct ApertureFrame {
  explicit ApertureFrame(const Aperture& a)
      : lf(OneCamera()), camera(Behind(lf, a.half_width())), settings(Settings(a)) {}

  LightField lf;
  DesiredCamera camera;
  RenderSettings settings;

 private:
  // The centre camera of a 3x3 grid of noise views, on its own.
  static LightField OneCamera() {
    const LightField grid = MakeNoiseLightField(3, 3, 64, 48, 5);
    std::vector<DataCamera> one = {grid.camera(grid.CameraAt(1, 1))};
    one[0].grid.reset();
    return LightField(std::move(one), std::nullopt, grid.surface());
  }
  // 20 degrees of view from 1.5 h / tan(10 degrees) behind the camera: aperture centres within
  // 1.5 h of it (the data camera sees 53 degrees).
  static DesiredCamera Behind(const LightField& lf, double h) {
    DesiredCameraEdit e;
    e.size = std::pair(64, 48);
    e.fov_deg = 20.0;
    const Vec2 st = lf.camera(0).st;
    e.position_stz = Vec3(st.x(), st.y(), -1.5 * h / std::tan(kPi / 18));
    return MakeDesiredCamera(lf, DesiredCamera::Default(lf), e);
  }
  static RenderSettings Settings(const Aperture& a) {
    RenderSettings s;
    s.focal = FocalPlane(HPlane::AtInfinity());
    s.aperture = a;
    s.vignetting = Vignetting::kRaw;
    return s;
  }
};

// Expects out's weight image, times the aperture's integral, within tolerance of Aperture::Weight
// at every pixel's offset from the camera (computed in double), except within 1e-4 spacings of a
// discontinuity (the support's edge, the disc's rim), where float aperture centres may round to
// the other side. Also that most pixels are compared and both sides of the support are seen.
inline void ExpectFrameWeights(const ApertureFrame& f, const RenderOutput& out, double tolerance,
                               const std::string& what) {
  const Aperture& a = f.settings.aperture;
  const DataCamera& cam = f.lf.camera(0);
  const Mat3 S = StFromDesiredPixel(f.camera, f.lf.surface());
  const Mat3 H = PlaneInducedHomography(cam.projection, f.camera.projection(),
                                        std::get<FocalPlane>(f.settings.focal).plane());
  const double h = a.half_width(), clear = 1e-4 * std::max(1.0, h);
  int inside = 0, compared = 0;
  for (int y = 0; y < f.camera.height(); ++y)
    for (int x = 0; x < f.camera.width(); ++x) {
      const Vec3 u = H * Vec3(x, y, 1.0);
      ASSERT_TRUE(cam.image.Contains(u.x() / u.z(), u.y() / u.z())) << what;
      const Vec3 g = S * Vec3(x, y, 1.0);
      const Vec2 d = cam.st - Vec2(g.x() / g.z(), g.y() / g.z());
      if (std::abs(std::abs(d.x()) - h) < clear || std::abs(std::abs(d.y()) - h) < clear ||
          (a.shape() == ApertureShape::kDisc && !a.degenerate() && std::abs(d.norm() - h) < clear))
        continue;
      const double w = a.Weight(d.x(), d.y());
      inside += w > 0;
      ++compared;
      EXPECT_NEAR(out.weight.at(x, y, 0) * a.Integral(), w, tolerance)
          << what << ", pixel " << x << "," << y << ", offset " << d.transpose();
    }
  EXPECT_GT(compared, f.camera.width() * f.camera.height() * 9 / 10) << what;
  EXPECT_GT(inside, compared / 4) << what;
  EXPECT_LT(inside, compared) << what;
}

}  // namespace drlf::testing
