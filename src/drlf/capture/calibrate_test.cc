// Calibration (Section 9.2) against known cameras: 3-D/2-D pairs on two perpendicular planes (the
// thesis' Faro Arm rig) and rendered checkerboards must give back the intrinsics and the pose.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "drlf/capture/calibrate.h"
#include "drlf/capture/rectify.h"
#include "drlf/math/rotation.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

constexpr double kDeg = M_PI / 180.0;

Mat3 TrueK() {
  Mat3 K;
  K << 420.0, 0.0, 161.3, 0.0, 415.0, 118.2, 0.0, 0.0, 1.0;
  return K;
}

double AngleDeg(const Mat3& a, const Mat3& b) {
  return RotationVector(a * b.transpose()).norm() / kDeg;
}

TEST(Calibrate, DotsOnTwoPerpendicularPlanes) {
  const Mat3 K = TrueK();
  const Mat3 R = RotationFromVector(Vec3(0.1, -0.25, 0.05));
  const Vec3 t(-0.5, 0.3, 12.0);
  const Projection P = Projection::FromKRt(K, R, t);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<Vec3> world;
  std::vector<Vec2> pixels;
  // A 7x7 grid of dots on the plane x = 0 and another on z = 0 (245 tuples in the thesis).
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) {
      for (const Vec3& X : {Vec3(0, i - 3.0, j * 0.8), Vec3(i * 0.8, j - 3.0, 0)}) {
        world.push_back(X);
        pixels.push_back(*P.Project(X) + Vec2(noise(rng), noise(rng)));
      }
    }
  const CameraCalibration c = CalibrateFromCorrespondences(world, pixels, 320, 240);
  EXPECT_NEAR(c.K(0, 0), 420.0, 2.0);
  EXPECT_NEAR(c.K(1, 1), 415.0, 2.0);
  EXPECT_NEAR(c.K(0, 2), 161.3, 2.0);
  EXPECT_NEAR(c.K(1, 2), 118.2, 2.0);
  EXPECT_LT(AngleDeg(c.R[0], R), 0.3);
  EXPECT_LT((c.t[0] - t).norm(), 0.1);
  // The residual is the noise put in (0.1 px per axis: 0.14 px RMS over both).
  EXPECT_LT(c.rms_px, 0.2);
  EXPECT_GT(c.rms_px, 0.05);
  // The DLT alone reproduces the exact projection from noise-free pairs.
  std::vector<Vec2> exact;
  for (const Vec3& X : world) exact.push_back(*P.Project(X));
  const Projection dlt(ProjectionFromCorrespondences(world, exact));
  for (const Vec3& X : world) EXPECT_LT((*dlt.Project(X) - *P.Project(X)).norm(), 1e-6);
}

TEST(Calibrate, BadCorrespondencesAreRefused) {
  std::vector<Vec3> w(5, Vec3::Zero());
  std::vector<Vec2> p(5, Vec2::Zero());
  EXPECT_THROW(CalibrateFromCorrespondences(w, p, 100, 100), std::invalid_argument);
  w.resize(8);
  EXPECT_THROW(ProjectionFromCorrespondences(w, p), std::invalid_argument);
  std::vector<Vec3> planar;
  std::vector<Vec2> pix;
  for (int i = 0; i < 9; ++i) {
    planar.emplace_back(i % 3, i / 3, 0.0);
    pix.emplace_back(i % 3 * 10.0, i / 3 * 10.0);
  }
  EXPECT_THROW(ProjectionFromCorrespondences(planar, pix), std::invalid_argument);
}

// A 10x7-square checkerboard (9x6 inner corners at integer board coordinates), supersampled.
Image RenderBoard(const Projection& P, int w, int h) {
  Image im = MakeRgbImage(w, h);
  constexpr int kSs = 4;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double sum = 0;
      for (int sy = 0; sy < kSs; ++sy)
        for (int sx = 0; sx < kSs; ++sx) {
          const Ray r = P.RayThrough(x + (sx + 0.5) / kSs - 0.5, y + (sy + 0.5) / kSs - 0.5);
          const double lambda = -r.o.z() / r.d.z();
          const Vec3 X = r.At(lambda);
          double v = 0.5;
          if (lambda > 0 && X.x() > -1.5 && X.x() < 9.5 && X.y() > -1.5 && X.y() < 6.5) {
            v = 1.0;  // white margin
            if (X.x() > -1 && X.x() < 9 && X.y() > -1 && X.y() < 6)
              v = ((static_cast<int>(std::floor(X.x())) + static_cast<int>(std::floor(X.y()))) & 1)
                      ? 0.9
                      : 0.05;
          }
          sum += v;
        }
      for (int k = 0; k < 3; ++k) im.at(x, y, k) = static_cast<float>(sum / (kSs * kSs));
    }
  return im;
}

TEST(Calibrate, CheckerboardsGiveBackIntrinsicsAndPoses) {
  const Mat3 K = TrueK();
  std::vector<Image> images;
  std::vector<Mat3> Rs;
  std::vector<Vec3> ts;
  const Vec3 tilts[] = {{0.3, 0.0, 0.0}, {0.0, 0.35, 0.1}, {-0.3, 0.2, -0.1}, {0.2, -0.3, 0.05}};
  for (const Vec3& tilt : tilts) {
    const Mat3 R = RotationFromVector(tilt);
    const Vec3 board_centre(4.0, 2.5, 0.0);
    const Vec3 t = Vec3(0, 0, 14.0) - R * board_centre;  // the board's centre 14 units ahead
    Rs.push_back(R);
    ts.push_back(t);
    images.push_back(RenderBoard(Projection::FromKRt(K, R, t), 320, 240));
  }
  images.push_back(MakeRgbImage(320, 240));  // a view without the board
  std::vector<uint8_t> found;
  const CameraCalibration c = CalibrateFromCheckerboards(images, 9, 6, 1.0, {}, &found);
  EXPECT_EQ(found, (std::vector<uint8_t>{1, 1, 1, 1, 0}));
  std::printf("checkerboard: f %.2f %.2f c %.2f %.2f rms %.3f px\n", c.K(0, 0), c.K(1, 1),
              c.K(0, 2), c.K(1, 2), c.rms_px);
  EXPECT_NEAR(c.K(0, 0), 420.0, 4.0);
  EXPECT_NEAR(c.K(1, 1), 415.0, 4.0);
  EXPECT_NEAR(c.K(0, 2), 161.3, 3.0);
  EXPECT_NEAR(c.K(1, 2), 118.2, 3.0);
  EXPECT_LT(c.rms_px, 0.2);  // subpixel corners on 8-bit grey
  ASSERT_EQ(c.R.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_LT(AngleDeg(c.R[i], Rs[i]), 0.3);
    EXPECT_LT((c.t[i] - ts[i]).norm(), 0.15);
  }
  EXPECT_THROW(CalibrateFromCheckerboards({MakeRgbImage(64, 48)}, 9, 6, 1.0), InputError);
}

}  // namespace
}  // namespace drlf
