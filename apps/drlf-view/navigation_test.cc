#include "navigation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "drlf/synth/synthetic.h"
#include "viewer_testing.h"

namespace drlf::viewer {
namespace {

const LightField& Sample() { return TestSample(); }

TEST(NavCamera, ReproducesTheCameraItWasMadeFrom) {
  const DesiredCamera c = DesiredCamera::Default(Sample());
  const DesiredCamera again = NavCamera(c).At(c.width(), c.height());
  EXPECT_LT((again.projection().pixel_from_world() - c.projection().pixel_from_world()).norm(),
            1e-9 * c.projection().pixel_from_world().norm());
}

TEST(NavCamera, KeepsTheFieldOfViewAtAnotherFrameSize) {
  const DesiredCamera c = DesiredCamera::Default(Sample());
  const NavCamera nav(c);
  const DesiredCamera big = nav.At(2 * c.width(), 2 * c.height());
  // The pixel centre (x, y) of the small frame is (2x + 0.5, 2y + 0.5) of the big one.
  const Vec3 p(0.3, -0.2, 10);
  const Vec2 a = *c.projection().Project(p), b = *big.projection().Project(p);
  EXPECT_NEAR(b.x(), 2 * a.x() + 0.5, 1e-9);
  EXPECT_NEAR(b.y(), 2 * a.y() + 0.5, 1e-9);
}

TEST(NavCamera, DragsMoveByTheDocumentedAmounts) {
  const LightField& lf = Sample();
  NavCamera nav(DesiredCamera::Default(lf));
  const double spacing = CameraSpacing(lf);
  EXPECT_NEAR(spacing, 1.0, 1e-9);
  const Vec3 start = PositionStz(lf, nav.centre());
  nav.Pan(50, -20, spacing);  // right 50, up 20: the camera moves left 1, down 0.4 (y down)
  Vec3 d = PositionStz(lf, nav.centre()) - start;
  EXPECT_NEAR(d.x(), -50 * kPanSpacingsPerPixel, 1e-12);
  EXPECT_NEAR(d.y(), 20 * kPanSpacingsPerPixel, 1e-12);
  EXPECT_NEAR(d.z(), 0, 1e-12);
  nav.Dolly(-40, 0.05, spacing);  // drag up 40 px at 0.05 spacings/px: 2 into the scene
  d = PositionStz(lf, nav.centre()) - start;
  EXPECT_NEAR(d.z(), 2, 1e-12);
}

TEST(NavCamera, IntoTheSceneMovesAFractionOfTheFocusDistanceWithinTheGridsSize) {
  // A drag over the window's height: half the way to the focus, whatever its distance...
  EXPECT_NEAR(DollySpacingsPerPixel(40, 8, 400) * 400, 20, 1e-12);
  EXPECT_NEAR(DollySpacingsPerPixel(1000, 16, 400) * 400, 500, 1e-12);
  // ...signed distances count by their size (a plane beyond the model's infinity)...
  EXPECT_NEAR(DollySpacingsPerPixel(-1000, 16, 400), DollySpacingsPerPixel(1000, 16, 400), 1e-12);
  // ...but never less than the grid nor more than 100 grids; at infinity, 10 grids.
  EXPECT_NEAR(DollySpacingsPerPixel(0.5, 8, 400) * 400, 4, 1e-12);
  EXPECT_NEAR(DollySpacingsPerPixel(1e9, 8, 400) * 400, 400, 1e-9);
  EXPECT_NEAR(DollySpacingsPerPixel(INFINITY, 8, 400) * 400, 40, 1e-12);
}

TEST(NavCamera, AKeyPressIntoTheSceneIsATwentiethOfADragOverTheWindow) {
  // W on the knights, focused some 400 spacings away: 10 spacings a press (20 presses: half way).
  EXPECT_NEAR(KeyDollySpacings(400, 16), 10, 1e-12);
  EXPECT_NEAR(KeyDollySpacings(-400, 16), 10, 1e-12);
  // At infinity 10 grids' worth (4 a press on a grid of 16), never less than 0.25 spacings.
  EXPECT_NEAR(KeyDollySpacings(INFINITY, 16), 4, 1e-12);
  EXPECT_NEAR(KeyDollySpacings(2, 3), kKeyStepSpacings, 1e-12);
}

TEST(NavCamera, ADragAcrossTheWindowSwingsTheCameraAcrossTheGrid) {
  const LightField& lf = Sample();  // 4x4: an extent of 3 spacings
  ASSERT_NEAR(GridExtent(lf), 3, 1e-9);
  for (const double distance : {5.0, 40.0, 700.0, -700.0}) {
    NavCamera nav(DesiredCamera::Default(lf));
    const Vec3 pivot = nav.centre() + std::abs(distance) * Vec3::UnitZ();
    const Vec3 c0 = nav.centre();
    const int width = 640;
    const double rate = OrbitDegreesPerPixel(distance, GridExtent(lf), width);
    for (int k = 0; k < 64; ++k) nav.RotateAboutByDrag(pivot, -width / 64.0, 0, rate);
    // The chord the camera travelled is the grid's extent, not hundreds of spacings.
    EXPECT_NEAR((nav.centre() - c0).norm(), GridExtent(lf), 1e-6) << distance;
  }
}

TEST(NavCamera, RightDragTurnsAboutTheEye) {
  const LightField& lf = Sample();
  NavCamera nav(DesiredCamera::Default(lf));
  const Vec3 c0 = nav.centre();
  nav.RotateByDrag(25, 0);  // drag right: the view turns left by 5 degrees
  EXPECT_LT((nav.centre() - c0).norm(), 1e-12);
  const Vec3 forward = nav.rotation().row(2).transpose();
  EXPECT_NEAR(std::atan2(forward.x(), forward.z()) * 180 / M_PI, -25 * kRotateDegreesPerPixel,
              1e-9);
  NavCamera up(DesiredCamera::Default(lf));
  up.RotateByDrag(0, 10);  // drag down: the view turns up (-y) by 2 degrees
  const Vec3 f2 = up.rotation().row(2).transpose();
  EXPECT_NEAR(std::atan2(-f2.y(), f2.z()) * 180 / M_PI, 10 * kRotateDegreesPerPixel, 1e-9);
  // Still a rotation of the same handedness.
  EXPECT_NEAR(up.rotation().determinant(), 1.0, 1e-12);
}

TEST(NavCamera, RotatingAboutAPointKeepsItAtItsPixelAndDistance) {
  const LightField& lf = Sample();
  NavCamera nav(DesiredCamera::Default(lf));
  const Vec3 pivot(0.7, -0.4, 40);
  const DesiredCamera before = nav.At(64, 48);
  const Vec2 px = *before.projection().Project(pivot);
  const double dist = (nav.centre() - pivot).norm();
  nav.RotateAboutByDrag(pivot, 60, -25, 0.2);  // 12 degrees of yaw, 5 of pitch
  const DesiredCamera after = nav.At(64, 48);
  const Vec2 px2 = *after.projection().Project(pivot);
  EXPECT_NEAR((px2 - px).norm(), 0, 1e-9);
  EXPECT_NEAR((nav.centre() - pivot).norm(), dist, 1e-9);
  // The camera really moved: 12 degrees about a point 40 units away is about 8 units.
  EXPECT_GT((nav.centre() - before.projection().centre()).norm(), 7.0);
}

TEST(NavCamera, PoseFieldsRoundTripAndYawPitchAreTheTurnsOfTheKeys) {
  const LightField& lf = Sample();
  const NavCamera home(DesiredCamera::Default(lf));
  NavCamera nav = home;
  nav.Rotate(12, 0);
  nav.Rotate(0, -7);  // yaw then pitch, as a right-drag turns
  const Vec3 ypr = nav.YawPitchRoll(home.rotation());
  EXPECT_NEAR(ypr.x(), 12, 1e-9);
  EXPECT_NEAR(ypr.y(), -7, 1e-9);
  EXPECT_NEAR(ypr.z(), 0, 1e-9);
  NavCamera set = home;
  set.SetYawPitchRoll(home.rotation(), Vec3(-30, 20, 15));
  EXPECT_NEAR((set.YawPitchRoll(home.rotation()) - Vec3(-30, 20, 15)).norm(), 0, 1e-9);
  EXPECT_NEAR(set.rotation().determinant(), home.rotation().determinant(), 1e-12);
  // Roll turns the camera's x axis (right) towards its y axis (down): clockwise on screen.
  NavCamera rolled = home;
  rolled.SetYawPitchRoll(home.rotation(), Vec3(0, 0, 90));
  const Vec3 right = rolled.rotation().row(0).transpose();
  const Vec3 down0 = home.rotation().row(1).transpose();
  EXPECT_NEAR((right - down0).norm(), 0, 1e-9);
  // s, t, z back and forth.
  const Vec3 stz(1.25, -0.5, 3);
  EXPECT_NEAR((PositionStz(lf, WorldFromStz(lf, stz)) - stz).norm(), 0, 1e-9);
}

TEST(NearestDataCamera, FindsTheClosestOnTheSurface) {
  const LightField& lf = Sample();
  const int i = NearestDataCamera(lf, Vec2(1.4, -1.6));
  EXPECT_NEAR(lf.camera(i).st.x(), 1.5, 1e-9);
  EXPECT_NEAR(lf.camera(i).st.y(), -1.5, 1e-9);
}

}  // namespace
}  // namespace drlf::viewer
