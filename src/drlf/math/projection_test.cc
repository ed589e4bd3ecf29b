#include "drlf/math/projection.h"

#include <gtest/gtest.h>

namespace drlf {
namespace {

Mat3 K(double f, double cx, double cy) {
  Mat3 k;
  k << f, 0, cx, 0, f, cy, 0, 0, 1;
  return k;
}

TEST(Projection, ProjectsAnalytically) {
  // Camera at (1, 2, 0) looking down +z, f = 100, principal point (50, 40).
  const Projection p = Projection::FromKRt(K(100, 50, 40), Mat3::Identity(), Vec3(-1, -2, 0));
  EXPECT_NEAR((p.centre() - Vec3(1, 2, 0)).norm(), 0, 1e-12);
  const auto px = p.Project(Vec3(2, 2.5, 10));
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 50 + 100 * 1.0 / 10, 1e-12);
  EXPECT_NEAR(px->y(), 40 + 100 * 0.5 / 10, 1e-12);
  EXPECT_NEAR(p.Depth(Vec3(2, 2.5, 10)), 10, 1e-12);
  EXPECT_LT(p.Depth(Vec3(0, 0, -3)), 0);
}

TEST(Projection, DepthIsPositiveInFrontForEitherHandednessAndScale) {
  // Same camera, P scaled by 3: depth is normalised by |m3|.
  const Projection a = Projection::FromKRt(K(100, 50, 40), Mat3::Identity(), Vec3::Zero());
  const Projection b(3.0 * a.pixel_from_world());
  EXPECT_NEAR(b.Depth(Vec3(0, 0, 7)), 7, 1e-12);
  // A left-handed source (x right, y up, z forward, as POV-Ray): det M < 0, still depth = z.
  Mat34 P;
  P << 216, 0, 95.5, 162, 0, -216, 71.5, 162, 0, 0, 1, 0;
  const Projection c(P);
  EXPECT_NEAR(c.Depth(Vec3(0, 0, 2)), 2, 1e-12);
  EXPECT_NEAR((c.centre() - Vec3(-0.75, 0.75, 0)).norm(), 0, 1e-12);
  EXPECT_GT(c.forward().z(), 0.999);
}

TEST(Projection, RayThroughPixelReprojectsAndParameterIsDepth) {
  Mat3 R = Eigen::AngleAxisd(0.3, Vec3(0.2, 1, 0.1).normalized()).toRotationMatrix();
  const Projection p = Projection::FromKRt(K(300, 160, 120), R, Vec3(0.5, -0.2, 1.0));
  for (double x : {0.0, 13.5, 319.0})
    for (double y : {0.0, 77.25, 239.0}) {
      const Ray r = p.RayThrough(x, y);
      const Vec3 q = r.At(4.5);
      EXPECT_NEAR(p.Depth(q), 4.5, 1e-9);
      const auto back = p.Project(q);
      ASSERT_TRUE(back);
      EXPECT_NEAR(back->x(), x, 1e-9);
      EXPECT_NEAR(back->y(), y, 1e-9);
    }
}

TEST(Projection, WorldDirectionFromPixelIsTheRayDirectionForEitherSign) {
  Mat3 R = Eigen::AngleAxisd(-0.4, Vec3(1, 0.3, -0.2).normalized()).toRotationMatrix();
  const Projection p = Projection::FromKRt(K(700, 300, 200), R, Vec3(0.1, 0.4, 2.0));
  const Projection n(-2.5 * p.pixel_from_world());  // the same pinhole facing the other way
  for (double x : {-40.0, 0.0, 511.5})
    for (double y : {0.0, 333.25}) {
      const Vec3 h(x, y, 1);
      const Vec3 d = p.world_direction_from_pixel() * h;
      EXPECT_NEAR(p.Depth(p.centre() + d), 1.0, 1e-12);
      EXPECT_NEAR(n.Depth(n.centre() + n.world_direction_from_pixel() * h), 1.0, 1e-12);
      EXPECT_NEAR((n.world_direction_from_pixel() * h + d).norm(), 0, 1e-12 * d.norm());
      // A point at infinity: the vanishing point of the direction is the pixel.
      const auto back = p.Project(Direction4(d));
      ASSERT_TRUE(back);
      EXPECT_NEAR(back->x(), x, 1e-9);
      EXPECT_NEAR(back->y(), y, 1e-9);
    }
}

TEST(Projection, DecomposeRecoversKRt) {
  const Mat3 R = Eigen::AngleAxisd(0.2, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Mat3 k = K(420, 200, 150);
  const Vec3 t(0.1, 0.2, 3);
  const Projection p(2.0 * Projection::FromKRt(k, R, t).pixel_from_world());
  Mat3 K2, R2;
  Vec3 t2;
  p.Decompose(&K2, &R2, &t2);
  EXPECT_NEAR((K2 - k).norm(), 0, 1e-9);
  EXPECT_NEAR((R2 - R).norm(), 0, 1e-9);
  EXPECT_NEAR((t2 - t).norm(), 0, 1e-9);
}

TEST(Projection, SingularMatrixThrows) {
  Mat34 P = Mat34::Zero();
  EXPECT_THROW(Projection{P}, std::invalid_argument);
}

TEST(HPlane, IntersectsIncludingPlaneAtInfinity) {
  const Ray r{Vec3(1, 0, 0), Vec3(0, 0.5, 1)};
  const HPlane z5 = HPlane::FromPointNormal(Vec3(0, 0, 5), Vec3(0, 0, 1));
  const Vec4 x = z5.Intersect(r);
  EXPECT_NEAR((x.head<3>() / x.w() - Vec3(1, 2.5, 5)).norm(), 0, 1e-12);
  EXPECT_NEAR(z5.Lambda(r), 5, 1e-12);
  // At infinity: the direction of the ray, projecting to the vanishing point.
  const Vec4 inf = HPlane::AtInfinity().Intersect(r);
  EXPECT_EQ(inf.w(), 0);
  EXPECT_NEAR(inf.head<3>().normalized().cross(r.d.normalized()).norm(), 0, 1e-12);
}

TEST(LookAt, ImageYPointsOppositeToUp) {
  const Mat3 R = CameraRotationLookAt(Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0));
  EXPECT_NEAR(R.determinant(), 1, 1e-12);
  EXPECT_NEAR((R.row(1).transpose() - Vec3(0, -1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((R.row(2).transpose() - Vec3(0, 0, 1)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace drlf
