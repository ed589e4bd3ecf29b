#include "drlf/focal/focal_surface.h"

#include <gtest/gtest.h>

namespace drlf {
namespace {

// A 3x3 shift-only grid of 40x30 views (images unused here).
LightField ShiftOnlyGrid(int rows = 3, int cols = 3, int w = 40, int h = 30) {
  std::vector<DataCamera> cams;
  const GridShape g{rows, cols};
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      DataCamera cam;
      cam.image = Image(w, h, 3);
      cam.grid = GridIndex{r, c};
      cam.projection = ShiftOnlyProjection(r, c, g, w, h);
      cams.push_back(std::move(cam));
    }
  return LightField(std::move(cams), g);
}

TEST(FocalPlane, ParallelPlaneIntersectsAtItsDepth) {
  const LightField lf = ShiftOnlyGrid();
  const FocalPlane p = FocalPlane::ParallelToSurface(lf.surface(), 12.5);
  const Ray r{Vec3(0.3, -0.2, 0), Vec3(0.1, 0.05, 1)};
  const auto x = p.Intersect(r);
  ASSERT_TRUE(x);
  const Vec3 q = x->head<3>() / x->w();
  EXPECT_NEAR(q.z(), 12.5, 1e-12);
  EXPECT_NEAR(q.x(), 0.3 + 1.25, 1e-12);
  // T_F maps (f, g) along C's axes.
  const Vec4 t = p.world_from_fg(2, -1);
  EXPECT_NEAR((t.head<3>() / t.w() - Vec3(2, -1, 12.5)).norm(), 0, 1e-12);
}

TEST(FocalPlane, DisparityPlaneShiftsViewsByTheDisparity) {
  const LightField lf = ShiftOnlyGrid();
  for (double d : {-1.5, 0.0, 0.75, 4.0}) {
    const FocalPlane p = FocalPlane::AtDisparity(lf, d);
    // The ray through pixel (10, 12) of the reference view, onto the plane, into view (1, 2).
    const Ray r = lf.camera(lf.CentreCamera()).projection.RayThrough(10, 12);
    const auto x = p.Intersect(r);
    ASSERT_TRUE(x) << d;
    const auto uv = lf.camera(lf.CameraAt(1, 2)).projection.Project(*x);
    ASSERT_TRUE(uv);
    EXPECT_NEAR(uv->x(), 10 - d * 1, 1e-9) << "disparity " << d;
    EXPECT_NEAR(uv->y(), 12, 1e-9);
    const auto uv2 = lf.camera(lf.CameraAt(0, 1)).projection.Project(*x);
    EXPECT_NEAR(uv2->y(), 12 + d, 1e-9) << "rows move by -d (r - r0)";
  }
}

TEST(FocalPlane, TiltedAndThreePointPlanes) {
  const FocalPlane tilted = FocalPlane::ThroughPoint(Vec3(0, 0, 10), Vec3(1, 0, -1));
  const Ray r{Vec3(0, 0, 0), Vec3(0.5, 0, 1)};
  const auto x = tilted.Intersect(r);
  ASSERT_TRUE(x);
  // Plane x = z - 10 and ray x = z / 2: z = 20.
  EXPECT_NEAR(x->z() / x->w(), 20, 1e-9);
  const FocalPlane three =
      FocalPlane::ThroughPoints(Vec3(0, 0, 10), Vec3(1, 0, 11), Vec3(0, 1, 10));
  const auto y = three.Intersect(r);
  ASSERT_TRUE(y);
  EXPECT_NEAR(y->z() / y->w(), 20, 1e-9);
  EXPECT_THROW(FocalPlane::ThroughPoints(Vec3(0, 0, 1), Vec3(0, 0, 2), Vec3(0, 0, 3)),
               std::invalid_argument);
}

TEST(DepthMapSurface, LookupFromReferenceAndMarchFromElsewhere) {
  const LightField lf = ShiftOnlyGrid(3, 3, 64, 48);
  const Projection& ref = lf.camera(lf.CentreCamera()).projection;
  // A step: left half at depth 20, right half at depth 60.
  Image depth(64, 48, 1);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) depth.at(x, y, 0) = x < 32 ? 20.f : 60.f;
  const auto surface = std::make_shared<const DepthMapSurface>(ref, depth);
  // From the reference centre: a lookup.
  const auto a = Intersect(FocalSurface(surface), ref.RayThrough(10, 20));
  ASSERT_TRUE(a);
  // The map is kept as float inverse depth: to a float's precision.
  EXPECT_NEAR(ref.Depth(a->head<3>() / a->w()), 20, 20 * 1e-7);
  // From another camera: the march finds the surface point that the reference sees.
  const Projection& other = lf.camera(lf.CameraAt(1, 0)).projection;
  for (int x : {5, 20, 50, 60}) {
    const auto b = surface->Intersect(other.RayThrough(x, 24));
    ASSERT_TRUE(b);
    const Vec3 p = b->head<3>() / b->w();
    const auto px = ref.Project(p);
    ASSERT_TRUE(px);
    const double expected = px->x() < 31.5 ? 20 : 60;
    EXPECT_NEAR(ref.Depth(p), expected, 0.05) << "pixel " << x;
  }
  // Disparity form: d = f / z for a shift-only set.
  Image disp(64, 48, 1);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) disp.at(x, y, 0) = 64.f / 16.f;
  const DepthMapSurface from_disp = DepthMapSurface::FromDisparity(lf, ref, disp);
  EXPECT_NEAR(from_disp.max_inverse_depth(), 1.0 / 16, 1e-9);
  EXPECT_THROW(DepthMapSurface(ref, Image(4, 4, 1)), std::invalid_argument);  // all holes
}

}  // namespace
}  // namespace drlf
