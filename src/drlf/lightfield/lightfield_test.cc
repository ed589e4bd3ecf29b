#include "drlf/lightfield/lightfield.h"

#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "drlf/lightfield/focus_range.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

// A rows x cols grid of tiny shift-only views (the images only need a common size).
std::vector<DataCamera> ShiftOnlyGrid(int rows, int cols, int width, int height) {
  std::vector<DataCamera> cameras;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      DataCamera cam;
      cam.image = Image(width, height, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
      cam.grid = GridIndex{r, c};
      cam.projection = ShiftOnlyProjection(r, c, {rows, cols}, width, height);
      cam.name = "view_" + std::to_string(r) + "_" + std::to_string(c);
      cameras.push_back(std::move(cam));
    }
  return cameras;
}

TEST(CameraSurface, FitOnRegularGridGivesCentredUnitSt) {
  // A 3x4 grid with tilted, non-unit axes: st must still be (col - c0, row - r0).
  const Vec3 origin(0.3, -1.0, 2.0), s_axis(0.5, 0.1, 0.0), t_axis(-0.1, 0.4, 0.2);
  std::vector<Vec3> centres;
  std::vector<std::optional<GridIndex>> grid;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      centres.push_back(origin + c * s_axis + r * t_axis);
      grid.push_back(GridIndex{r, c});
    }
  const CameraSurface surface = CameraSurface::Fit(centres, grid);
  EXPECT_LT((surface.s_axis() - s_axis).norm(), 1e-12);
  EXPECT_LT((surface.t_axis() - t_axis).norm(), 1e-12);
  for (size_t i = 0; i < centres.size(); ++i) {
    const Vec2 st = surface.st_from_world(centres[i]);
    EXPECT_NEAR(st.x(), grid[i]->col - 1.5, 1e-12) << i;
    EXPECT_NEAR(st.y(), grid[i]->row - 1.0, 1e-12) << i;
    EXPECT_NEAR(surface.Distance(centres[i]), 0.0, 1e-12) << i;
  }
}

TEST(CameraSurface, IntersectMatchesAnalyticValues) {
  // Plane z = 1 with s along 2x and t along 3y, origin (0, 0, 1).
  const CameraSurface surface(Vec3(0, 0, 1), Vec3(2, 0, 0), Vec3(0, 3, 0));
  // o + lambda d with o = (1, 1, -1), d = (1, 2, 4): z = 1 at lambda = 0.5, point (1.5, 2, 1).
  double lambda = 0;
  const auto st = surface.Intersect({Vec3(1, 1, -1), Vec3(1, 2, 4)}, &lambda);
  ASSERT_TRUE(st.has_value());
  EXPECT_NEAR(lambda, 0.5, 1e-12);
  EXPECT_NEAR(st->x(), 0.75, 1e-12);
  EXPECT_NEAR(st->y(), 2.0 / 3.0, 1e-12);
  // A ray parallel to the plane has no intersection.
  EXPECT_FALSE(surface.Intersect({Vec3(0, 0, 0), Vec3(1, 1, 0)}).has_value());
}

TEST(CameraSurface, DegenerateAxesThrow) {
  EXPECT_THROW(CameraSurface(Vec3::Zero(), Vec3(1, 0, 0), Vec3(2, 0, 0)), std::invalid_argument);
  EXPECT_THROW(CameraSurface(Vec3::Zero(), Vec3::Zero(), Vec3(0, 1, 0)), std::invalid_argument);
}

TEST(LightField, ShiftOnlyGridHasStFromGridAndDisparityModel) {
  const int rows = 4, cols = 5, width = 12, height = 8;
  const LightField lf(ShiftOnlyGrid(rows, cols, width, height), GridShape{rows, cols});
  ASSERT_EQ(lf.size(), 20u);
  for (const auto& c : lf.cameras()) {
    EXPECT_NEAR(c.st.x(), c.grid->col - 2.0, 1e-9) << c.name;
    EXPECT_NEAR(c.st.y(), c.grid->row - 1.5, 1e-9) << c.name;
  }
  EXPECT_EQ(lf.CameraAt(2, 3), 2 * cols + 3);
  EXPECT_EQ(lf.CameraAt(4, 0), -1);
  // Normal towards the scene (+z, where the cameras look).
  EXPECT_GT(lf.surface().normal().z(), 0.999);

  // d = alpha q + beta with alpha = f_px = max(width, height), beta = 0.
  EXPECT_NEAR(lf.disparity_model().alpha, 12.0, 1e-9);
  EXPECT_NEAR(lf.disparity_model().beta, 0.0, 1e-9);

  // A point on PlaneAtDisparity(d) seen in the reference view moves by -d pixels per camera step
  // in x along a row and in y along a column.
  const int ref = lf.CentreCamera();
  const GridIndex g = *lf.camera(ref).grid;
  for (double d : {-1.5, 0.5, 2.0}) {
    const HPlane plane = lf.PlaneAtDisparity(d);
    const Ray ray = lf.camera(ref).projection.RayThrough(3.25, 5.5);
    const Vec4 x = plane.Intersect(ray);
    const auto right = lf.camera(lf.CameraAt(g.row, g.col + 1)).projection.Project(x);
    const auto down = lf.camera(lf.CameraAt(g.row + 1, g.col)).projection.Project(x);
    const auto left2 = lf.camera(lf.CameraAt(g.row, g.col - 2)).projection.Project(x);
    ASSERT_TRUE(right && down && left2);
    EXPECT_NEAR(right->x(), 3.25 - d, 1e-9) << d;
    EXPECT_NEAR(right->y(), 5.5, 1e-9) << d;
    EXPECT_NEAR(down->x(), 3.25, 1e-9) << d;
    EXPECT_NEAR(down->y(), 5.5 - d, 1e-9) << d;
    EXPECT_NEAR(left2->x(), 3.25 + 2 * d, 1e-9) << d;
  }
}

// P' = S P scales each pixel's offset from the principal point by s, and keeps the camera's centre,
// orientation and principal point.
TEST(LightField, ScaleFocalLengthScalesAboutThePrincipalPoint) {
  Mat3 K;
  K << 300, 2, 61.5, 0, 310, 40.25, 0, 0, 1;
  const Mat3 R = Eigen::AngleAxisd(0.2, Vec3(0.3, 1, -0.2).normalized()).toRotationMatrix();
  const Projection p = Projection::FromKRt(K, R, Vec3(0.5, -1, 2));
  const Projection q = ScaleFocalLength(p, 1.7);
  EXPECT_LT((q.centre() - p.centre()).norm(), 1e-9);
  EXPECT_LT((q.forward() - p.forward()).norm(), 1e-12);
  Mat3 K2, R2;
  Vec3 t2;
  q.Decompose(&K2, &R2, &t2);
  EXPECT_NEAR(K2(0, 0), 1.7 * 300, 1e-6);
  EXPECT_NEAR(K2(1, 1), 1.7 * 310, 1e-6);
  EXPECT_NEAR(K2(0, 1), 1.7 * 2, 1e-6);
  EXPECT_NEAR(K2(0, 2), 61.5, 1e-6);
  EXPECT_NEAR(K2(1, 2), 40.25, 1e-6);
  const Vec2 pp(61.5, 40.25);
  for (const Vec3& x : {Vec3(1, 2, 30), Vec3(-4, 0.5, 12), Vec3(0.1, -3, 80)}) {
    const Vec2 a = *p.Project(x), b = *q.Project(x);
    EXPECT_LT((b - pp - 1.7 * (a - pp)).norm(), 1e-9);
  }
}

// Scaling the data cameras' focal lengths scales every plane's disparity and keeps the cameras'
// positions on C; both overloads agree; the shared one keeps the pixels where they were.
TEST(LightField, ScaleDataFocalLengthsScalesDisparities) {
  const int rows = 3, cols = 4, width = 12, height = 8;
  LightField lf(ShiftOnlyGrid(rows, cols, width, height), GridShape{rows, cols});
  lf.depth_range = std::pair(5.0, 50.0);
  lf.default_aperture_diameter = 3.0;
  auto shared = std::make_shared<const LightField>(lf);
  const auto half = ScaleDataFocalLengths(shared, 0.5);
  const LightField moved = ScaleDataFocalLengths(LightField(lf), 0.5);
  EXPECT_NEAR(half->disparity_model().alpha, 6.0, 1e-9);
  EXPECT_NEAR(moved.disparity_model().alpha, 6.0, 1e-9);
  EXPECT_EQ(half->depth_range, lf.depth_range);
  EXPECT_EQ(half->default_aperture_diameter, 3.0);
  EXPECT_NE(half->provenance.intrinsics.detail.find("scaled by 0.5"), std::string::npos);
  for (size_t i = 0; i < lf.size(); ++i) {
    EXPECT_LT((half->camera(i).st - lf.camera(i).st).norm(), 1e-12);
    EXPECT_EQ(half->camera(i).image.raw(), shared->camera(i).image.raw());
    EXPECT_EQ(moved.camera(i).pixel_from_world(), half->camera(i).pixel_from_world());
  }
  EXPECT_EQ(ScaleDataFocalLengths(shared, 1.0).get(), shared.get());
  for (double bad : {0.0, 0.001, 1000.0, std::numeric_limits<double>::infinity()})
    EXPECT_THROW(ScaleDataFocalLengths(shared, bad), ParameterError) << bad;
}

TEST(LightField, RepeatedGridIndexIsInputError) {
  auto cameras = ShiftOnlyGrid(2, 2, 4, 4);
  cameras[3].grid = GridIndex{0, 1};
  try {
    LightField lf(std::move(cameras), GridShape{2, 2});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("repeats"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("view_1_1"), std::string::npos) << e.what();
  }
}

TEST(LightField, MismatchedViewSizesAreInputError) {
  auto cameras = ShiftOnlyGrid(2, 2, 4, 4);
  cameras[2].image = Image(5, 4, 3, PixelFormat::kU8);
  EXPECT_THROW(LightField(std::move(cameras), GridShape{2, 2}), InputError);
}

TEST(LightField, GridIndexOutsideGridIsInputError) {
  auto cameras = ShiftOnlyGrid(2, 2, 4, 4);
  cameras[0].grid = GridIndex{2, 0};
  EXPECT_THROW(LightField(std::move(cameras), GridShape{2, 2}), InputError);
}

// One rule for whether depths mean anything: a set that states no calibration (shift-only) has a
// disparity model whose depth_known() is false, kept through the focal-length rescale; its
// suggested focus range carries no depths even when a depth range is set, and messages name no
// depth beside a disparity. A calibrated set does.
TEST(DisparityModel, DepthIsKnownOnlyWhereTheSetStatesItsCalibration) {
  LightField guess(ShiftOnlyGrid(3, 3, 8, 6), GridShape{3, 3});
  guess.set_calibrated(false);
  EXPECT_FALSE(guess.calibrated());
  EXPECT_FALSE(guess.disparity_model().depth_known());
  EXPECT_FALSE(ScaleDataFocalLengths(guess, 1.5).disparity_model().depth_known());
  guess.depth_range = std::make_pair(10.0, 20.0);
  const FocusRange r = SuggestFocusRange(guess);
  EXPECT_FALSE(r.depths);
  EXPECT_NE(r.source, "data set");
  EXPECT_EQ(DepthNote(guess.disparity_model(), 0.5), "");
  LightField metric(ShiftOnlyGrid(3, 3, 8, 6), GridShape{3, 3});
  metric.set_calibrated(true);
  EXPECT_TRUE(metric.disparity_model().depth_known());
  metric.depth_range = std::make_pair(10.0, 20.0);
  EXPECT_TRUE(SuggestFocusRange(metric).depths);
  EXPECT_NE(DepthNote(metric.disparity_model(), 0.5).find("depth "), std::string::npos);
}

}  // namespace
}  // namespace drlf
