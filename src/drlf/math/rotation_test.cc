#include "drlf/math/rotation.h"

#include <gtest/gtest.h>

#include <random>

namespace drlf {
namespace {

Vec3 RandomVector(std::mt19937& rng, double max_angle) {
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(0, max_angle);
  return u(rng) * Vec3(n(rng), n(rng), n(rng)).normalized();
}

TEST(Rotation, VectorRoundTrips) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Vec3 w = RandomVector(rng, 3.1);
    const Mat3 R = RotationFromVector(w);
    EXPECT_NEAR((R * R.transpose() - Mat3::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1, 1e-12);
    EXPECT_NEAR((RotationVector(R) - w).norm(), 0, 1e-9) << w.transpose();
  }
}

TEST(Rotation, QuarterTurnAboutZ) {
  const Mat3 R = RotationFromVector(Vec3(0, 0, kPi / 2));
  EXPECT_NEAR((R * Vec3::UnitX() - Vec3::UnitY()).norm(), 0, 1e-15);
  EXPECT_NEAR((RotationVector(R) - Vec3(0, 0, kPi / 2)).norm(), 0, 1e-15);
}

TEST(Rotation, ZeroVectorIsTheIdentity) {
  EXPECT_EQ(RotationFromVector(Vec3::Zero()), Mat3::Identity());
  EXPECT_EQ(RotationFromVector(Vec3(1e-16, 0, 0)), Mat3::Identity());
  EXPECT_NEAR(RotationVector(Mat3::Identity()).norm(), 0, 1e-15);
}

// The slerp of the viewer's camera paths (apps/drlf-view/navigation.cc, NavCamera::Interpolate),
// written out as it is there: SlerpRotation gives the same matrices, exactly.
Mat3 ViewerSlerp(const Mat3& a, const Mat3& b, double f) {
  Mat3 flip = Mat3::Identity();
  if (a.determinant() < 0) flip(2, 2) = -1;
  const Eigen::Quaterniond qa(Mat3(flip * a)), qb(Mat3(flip * b));
  return flip * qa.slerp(f, qb).toRotationMatrix();
}

TEST(Rotation, SlerpFollowsTheShorterArc) {
  std::mt19937 rng(11);
  Mat3 mirror = Mat3::Identity();
  mirror(1, 1) = -1;
  for (int i = 0; i < 100; ++i) {
    Mat3 a = RotationFromVector(RandomVector(rng, 3.0));
    const Vec3 step = RandomVector(rng, 2.5);
    Mat3 b = RotationFromVector(step) * a;
    if (i % 4 == 3) {  // reflections of the same handedness
      a = mirror * a;
      b = mirror * b;
    }
    for (double f : {0.0, 0.25, 0.5, 1.0}) {
      const Mat3 r = SlerpRotation(a, b, f);
      EXPECT_EQ(r, ViewerSlerp(a, b, f));
      EXPECT_NEAR(r.determinant(), a.determinant(), 1e-12);
      // A fraction f of the relative rotation b a^-1.
      const Mat3 ab = b * a.transpose();
      EXPECT_NEAR(RotationVector(r * a.transpose()).norm(), f * RotationVector(ab).norm(), 1e-9);
    }
    EXPECT_NEAR((SlerpRotation(a, b, 0) - a).norm(), 0, 1e-12);
    EXPECT_NEAR((SlerpRotation(a, b, 1) - b).norm(), 0, 1e-12);
  }
}

}  // namespace
}  // namespace drlf
