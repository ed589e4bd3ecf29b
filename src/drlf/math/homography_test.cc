#include "drlf/math/homography.h"

#include <gtest/gtest.h>

#include <random>

namespace drlf {
namespace {

// Random pinhole cameras and planes around the origin, seeded. Ground truth never goes through
// the homography's own construction: points are drawn on the plane (or at infinity) and projected
// into both cameras with Projection::Project.
class Scenes {
 public:
  explicit Scenes(uint32_t seed) : rng_(seed) {}

  double Uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  Vec3 InBox(double r) { return Vec3(Uniform(-r, r), Uniform(-r, r), Uniform(-r, r)); }
  Vec3 OnSphere() {
    std::normal_distribution<double> n;
    return Vec3(n(rng_), n(rng_), n(rng_)).normalized();
  }

  // A camera 4 to 10 units from the origin looking near it, with random intrinsics (skew
  // included), a random scale and sign of P, and, one time in four, a left-handed frame.
  Projection Camera() {
    const Vec3 eye = Uniform(4, 10) * OnSphere();
    Mat3 R = CameraRotationLookAt(eye, InBox(0.5), OnSphere());
    if (Uniform(0, 1) < 0.25) R.row(1) *= -1;
    Mat3 K;
    K << Uniform(200, 2000), Uniform(-5, 5), Uniform(-300, 300), 0, Uniform(200, 2000),
        Uniform(-300, 300), 0, 0, 1;
    const double scale = Uniform(0.1, 10) * (Uniform(0, 1) < 0.5 ? -1 : 1);
    return Projection(scale * Projection::FromKRt(K, R, -R * eye).pixel_from_world());
  }

  // A plane through a point near the origin with a random (tilted) normal, pi scaled at random.
  HPlane Plane() {
    HPlane h = HPlane::FromPointNormal(InBox(1), OnSphere());
    h.pi *= Uniform(0.2, 5) * (Uniform(0, 1) < 0.5 ? -1 : 1);
    return h;
  }

 private:
  std::mt19937 rng_;
};

Vec2 Dehomogenise(const Vec3& h) { return h.head<2>() / h.z(); }

// |a - b| within tol of b's size (at least one pixel's worth).
void ExpectClose(const Vec2& a, const Vec2& b, double tol) {
  EXPECT_LE((a - b).norm(), tol * std::max(1.0, b.norm()))
      << a.transpose() << " vs " << b.transpose();
}

TEST(PlaneInducedHomography, MapsPixelsWhereThePlanePointProjects) {
  Scenes scenes(13);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Projection from = scenes.Camera(), to = scenes.Camera();
    const HPlane plane = scenes.Plane();
    const Vec3 n = plane.pi.head<3>() / plane.pi.head<3>().norm();
    // Keep from's centre off the plane, where every pixel maps to the centre.
    if (std::abs(plane.pi.dot(Homogeneous(from.centre()))) < 0.5 * plane.pi.head<3>().norm())
      continue;
    const Mat3 H = PlaneInducedHomography(to, from, plane);
    const Vec3 p0 = -plane.pi.w() * plane.pi.head<3>() / plane.pi.head<3>().squaredNorm();
    const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
    for (int k = 0; k < 20; ++k) {
      const Vec3 x = p0 + scenes.Uniform(-2, 2) * u + scenes.Uniform(-2, 2) * v;
      ASSERT_NEAR(plane.pi.dot(Homogeneous(x)), 0, 1e-12 * plane.pi.norm());
      // Points away from both cameras' principal planes (on either side: P may be negated).
      if (std::abs(from.Depth(x)) < 0.5 || std::abs(to.Depth(x)) < 0.5) continue;
      const Vec2 p = *from.Project(x), q = *to.Project(x);
      ExpectClose(Dehomogenise(H * Vec3(p.x(), p.y(), 1)), q, 1e-9);
      // The back-projection itself lands on the plane point.
      const Vec4 X = from.world_from_pixel(plane) * Vec3(p.x(), p.y(), 1);
      EXPECT_LE((X.head<3>() / X.w() - x).norm(), 1e-9 * std::max(1.0, x.norm()));
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(PlaneInducedHomography, PlaneAtInfinityMapsVanishingPoints) {
  Scenes scenes(7);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Projection from = scenes.Camera(), to = scenes.Camera();
    HPlane inf = HPlane::AtInfinity();
    inf.pi *= scenes.Uniform(0.2, 5) * (scenes.Uniform(0, 1) < 0.5 ? -1 : 1);
    ASSERT_TRUE(inf.IsAtInfinity());
    const Mat3 H = PlaneInducedHomography(to, from, inf);
    for (int k = 0; k < 20; ++k) {
      // A direction well away from both cameras' principal planes.
      const Vec4 d = Direction4(scenes.OnSphere());
      if (std::abs(from.forward().dot(d.head<3>())) < 0.3 ||
          std::abs(to.forward().dot(d.head<3>())) < 0.3)
        continue;
      const Vec2 p = *from.Project(d), q = *to.Project(d);
      ExpectClose(Dehomogenise(H * Vec3(p.x(), p.y(), 1)), q, 1e-9);
      // The infinite homography depends on the rotations and intrinsics only: K' R' (K R)^-1.
      const Mat3 H_inf =
          to.pixel_from_world().leftCols<3>() * from.pixel_from_world().leftCols<3>().inverse();
      ExpectClose(Dehomogenise(H_inf * Vec3(p.x(), p.y(), 1)), q, 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(PlaneInducedHomography, IsTheIdentityForTheSameCamera) {
  Scenes scenes(99);
  for (int trial = 0; trial < 100; ++trial) {
    const Projection cam = scenes.Camera();
    const HPlane plane = trial % 4 == 0 ? HPlane::AtInfinity() : scenes.Plane();
    if (std::abs(plane.pi.dot(Homogeneous(cam.centre()))) < 0.5 * plane.pi.head<3>().norm())
      continue;
    const Mat3 H = PlaneInducedHomography(cam, cam, plane);
    ASSERT_NE(H(2, 2), 0.0);
    EXPECT_LE((H / H(2, 2) - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12) << H;
  }
}

TEST(PlaneInducedHomography, FrontoParallelPlaneBetweenShiftedCamerasIsAShift) {
  // Two cameras with the same K and R, the second one unit along x: a plane at depth z shifts
  // pixels by f / z (the disparity of thesis Ch. 3), and the plane at infinity not at all.
  Mat3 K;
  K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  const Projection a = Projection::FromKRt(K, Mat3::Identity(), Vec3::Zero());
  const Projection b = Projection::FromKRt(K, Mat3::Identity(), Vec3(-1, 0, 0));
  for (double z : {2.0, 10.0, -4.0}) {
    const Mat3 H =
        PlaneInducedHomography(b, a, HPlane::FromPointNormal(Vec3(0, 0, z), Vec3::UnitZ()));
    Mat3 shift = Mat3::Identity();
    shift(0, 2) = -500 / z;
    EXPECT_LE((H / H(2, 2) - shift).cwiseAbs().maxCoeff(), 1e-12) << "z = " << z;
  }
  const Mat3 H = PlaneInducedHomography(b, a, HPlane::AtInfinity());
  EXPECT_LE((H / H(2, 2) - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace drlf
