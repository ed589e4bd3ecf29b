// Two-axis rectification (Section 9.2) against ground truth: views of the built-in sample, each
// rotated by its own known rotation of up to 3 degrees, must be rectified back. The residual
// vertical disparity is measured with the exact depth maps, independently of the feature matches.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "drlf/capture/rectify.h"
#include "drlf/image/metrics.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/math/rotation.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct RotatedGrid {
  GridShape grid{4, 5};
  SyntheticOptions options;
  std::vector<Image> views, depths;
  std::vector<Projection> truth;  // the cameras that took the views
  std::vector<Mat3> camera_from_world;
};

// A grid of the built-in sample whose camera (row, col) sits at its grid position but is turned
// by a random rotation of angle up to max_deg (uniform axis).
RotatedGrid MakeRotatedGrid(double max_deg, uint32_t seed) {
  RotatedGrid g;
  g.options.width = 320;
  g.options.height = 240;
  g.options.supersample = 2;
  const Mat3 K = SyntheticIntrinsics(g.options);
  const SyntheticScene scene = SyntheticScene::Default();
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int r = 0; r < g.grid.rows; ++r)
    for (int c = 0; c < g.grid.cols; ++c) {
      const Vec3 axis = Vec3(n(rng), n(rng), n(rng)).normalized();
      const double angle = max_deg * kDeg * std::sqrt(u(rng));
      const Mat3 R = RotationFromVector(angle * axis);
      const Vec3 centre(c - 0.5 * (g.grid.cols - 1), r - 0.5 * (g.grid.rows - 1), 0);
      const Projection P = Projection::FromKRt(K, R, -R * centre);
      Image depth;
      g.views.push_back(
          scene.RenderView(P, g.options.width, g.options.height, g.options.supersample, &depth));
      g.depths.push_back(std::move(depth));
      g.truth.push_back(P);
      g.camera_from_world.push_back(R);
    }
  return g;
}

// Vertical disparity, after mapping both views by their rectifying homographies, of the exact
// correspondences between horizontal neighbours (from view a's depth map): RMS in pixels.
double TrueResidualVerticalDisparity(const RotatedGrid& g, const Rectification& rect,
                                     bool rectified) {
  double sq = 0;
  int count = 0;
  for (int r = 0; r < g.grid.rows; ++r)
    for (int c = 0; c + 1 < g.grid.cols; ++c) {
      const int a = r * g.grid.cols + c, b = a + 1;
      const Mat3 Ha = rectified ? rect.rectified_from_pixel(a) : Mat3::Identity();
      const Mat3 Hb = rectified ? rect.rectified_from_pixel(b) : Mat3::Identity();
      for (int y = 2; y < g.options.height; y += 6)
        for (int x = 2; x < g.options.width; x += 6) {
          const double z = g.depths[a].at(x, y, 0);
          if (!std::isfinite(z)) continue;
          const Vec3 X = g.truth[a].Unproject(x, y, z);
          const auto q = g.truth[b].Project(X);
          if (!q || !g.views[b].Contains(q->x(), q->y())) continue;
          const Vec2 ya = (Ha * Vec3(x, y, 1)).hnormalized();
          const Vec2 yb = (Hb * q->homogeneous()).hnormalized();
          sq += std::pow(yb.y() - ya.y(), 2);
          ++count;
        }
    }
  return std::sqrt(sq / std::max(count, 1));
}

// Error rotations E_i = rect_from_camera_i * camera_from_world_i (the identity when recovered):
// the largest angle, the angle of their mean (the common part) and the largest angle left after
// the common part is removed (the views relative to each other).
struct RotationErrors {
  double worst = 0, common = 0, relative = 0;
};
RotationErrors RotationErrorsDeg(const RotatedGrid& g, const Rectification& rect) {
  RotationErrors e;
  Vec3 mean = Vec3::Zero();
  std::vector<Mat3> E;
  for (size_t i = 0; i < g.views.size(); ++i) {
    E.push_back(rect.rect_from_camera[i] * g.camera_from_world[i]);
    e.worst = std::max(e.worst, RotationVector(E.back()).norm() / kDeg);
    mean += RotationVector(E.back()) / static_cast<double>(g.views.size());
  }
  e.common = mean.norm() / kDeg;
  const Mat3 common_inv = RotationFromVector(-mean);
  for (const Mat3& Ei : E)
    e.relative = std::max(e.relative, RotationVector(common_inv * Ei).norm() / kDeg);
  return e;
}
double WorstRotationErrorDeg(const RotatedGrid& g, const Rectification& rect) {
  return RotationErrorsDeg(g, rect).worst;
}

class RectifyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    grid_ = new RotatedGrid(MakeRotatedGrid(3.0, 5));
    MatchOptions mo;
    mo.show_progress = false;
    matches_ = new std::vector<NeighbourMatches>(MatchNeighbours(grid_->views, grid_->grid, mo));
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete matches_;
  }
  static RotatedGrid* grid_;
  static std::vector<NeighbourMatches>* matches_;
};
RotatedGrid* RectifyTest::grid_ = nullptr;
std::vector<NeighbourMatches>* RectifyTest::matches_ = nullptr;

TEST_F(RectifyTest, KnownFocalLengthRecoversEveryRotation) {
  // The ground truth is rotated enough to matter, and every pair has matches.
  double largest = 0;
  for (const Mat3& R : grid_->camera_from_world)
    largest = std::max(largest, RotationVector(R).norm() / kDeg);
  EXPECT_GT(largest, 2.0);
  EXPECT_LE(largest, 3.0 + 1e-9);
  for (const auto& m : *matches_) EXPECT_GE(m.pa.size(), 50u) << m.a << "-" << m.b;

  RectifyOptions o;
  o.show_progress = false;
  o.focal_px = SyntheticIntrinsics(grid_->options)(0, 0);
  const Rectification rect =
      EstimateRectification(*matches_, grid_->grid, grid_->options.width, grid_->options.height, o);
  const RotationErrors err = RotationErrorsDeg(*grid_, rect);
  const double worst = err.worst;
  std::printf("known f: rotation error worst %.4f, common %.4f, relative %.4f deg\n", err.worst,
              err.common, err.relative);
  const double before = TrueResidualVerticalDisparity(*grid_, rect, false);
  const double after = TrueResidualVerticalDisparity(*grid_, rect, true);
  std::printf(
      "known f: worst rotation error %.4f deg; true vertical disparity RMS %.3f -> %.4f px;"
      " feature pairs %.3f -> %.4f px\n",
      worst, before, after, rect.horizontal_before.mean_pair_abs_px,
      rect.horizontal_after.mean_pair_abs_px);
  // Stated tolerance: the views' rotations relative to each other within 0.1 degree of the
  // truth; their common part (a rotation of the whole rig, seen only through parallax, second
  // order in the field angle) within 0.5 degree.
  EXPECT_LT(err.relative, 0.1);
  EXPECT_LT(err.common, 0.5);
  EXPECT_LT(worst, 0.6);
  EXPECT_GT(before, 3.0);
  EXPECT_LT(after, 0.1);
  EXPECT_LT(rect.horizontal_after.mean_pair_abs_px, 0.1);
  EXPECT_LT(rect.vertical_after.mean_pair_abs_px, 0.1);
  EXPECT_EQ(rect.col_sign, 1);
  EXPECT_EQ(rect.row_sign, 1);

  // The thesis' single-rotation model fits a rig whose views share one orientation; with each
  // view tilted on its own it leaves disparity the per-view refinement removes.
  RectifyOptions common;
  common.show_progress = false;
  common.per_view = false;
  common.focal_px = SyntheticIntrinsics(grid_->options)(0, 0);
  const Rectification one = EstimateRectification(*matches_, grid_->grid, grid_->options.width,
                                                  grid_->options.height, common);
  EXPECT_GT(TrueResidualVerticalDisparity(*grid_, one, true), 1.0);

  // The written cameras sit on the unit grid and carry the recovered rotations.
  const LightField lf = RectifiedLightField(grid_->views, rect);
  for (size_t i = 0; i < lf.size(); ++i) {
    const Vec3 grid_pos(static_cast<double>(i % 5) - 2.0, static_cast<double>(i / 5) - 1.5, 0.0);
    EXPECT_LT((lf.camera(i).centre() - grid_pos).norm(), 1e-9);
    Mat3 K, R;
    Vec3 t;
    lf.camera(i).projection.Decompose(&K, &R, &t);
    EXPECT_LT((R - rect.rect_from_camera[i].transpose()).norm(), 1e-9);
    EXPECT_NEAR(K(0, 2), 0.5 * (grid_->options.width - 1), 1e-9);
  }
}

TEST_F(RectifyTest, EstimatedFocalLengthStillRectifies) {
  RectifyOptions o;
  o.show_progress = false;
  const Rectification rect =
      EstimateRectification(*matches_, grid_->grid, grid_->options.width, grid_->options.height, o);
  const double f_true = SyntheticIntrinsics(grid_->options)(0, 0);
  const double after = TrueResidualVerticalDisparity(*grid_, rect, true);
  const RotationErrors err = RotationErrorsDeg(*grid_, rect);
  std::printf(
      "estimated f %.1f px (true %.1f, %s); rotation error relative %.4f, common %.4f "
      "deg; vertical disparity RMS %.4f px\n",
      rect.focal_px, f_true, rect.focal_source.c_str(), err.relative, err.common, after);
  EXPECT_NEAR(rect.focal_px, f_true, 0.02 * f_true);
  EXPECT_LT(err.relative, 0.1);
  EXPECT_LT(err.common, 0.5);
  EXPECT_LT(after, 0.1);
}

TEST(Rectify, CommonRotationIsFoundFromTheEpipoles) {
  // All views share one rotation (a camera on an X-Y platform): the epipole method alone works.
  RotatedGrid g;
  g.grid = {3, 3};
  g.options.width = 320;
  g.options.height = 240;
  g.options.supersample = 2;
  const Mat3 K = SyntheticIntrinsics(g.options);
  const Mat3 R = RotationFromVector(Vec3(1.5, -2.0, 1.0) * kDeg);
  const SyntheticScene scene = SyntheticScene::Default();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const Vec3 centre(c - 1.0, r - 1.0, 0);
      const Projection P = Projection::FromKRt(K, R, -R * centre);
      g.views.push_back(scene.RenderView(P, 320, 240, 2));
      g.camera_from_world.push_back(R);
    }
  RectifyOptions o;
  o.show_progress = false;
  o.per_view = false;
  o.focal_px = K(0, 0);
  MatchOptions mo;
  mo.show_progress = false;
  const Rectification rect = RectifyGrid(g.views, g.grid, o, mo);
  const double err = WorstRotationErrorDeg(g, rect);
  std::printf("common rotation from 3x3 views: error %.4f deg\n", err);
  EXPECT_LT(err, 0.5);
  // The epipole of the horizontal motion is K R x: far to the side, near the row of the centre.
  const Vec3 e = K * R * Vec3::UnitX();
  EXPECT_GT(std::abs(rect.epipole_h.normalized().dot(e.normalized())), 0.999);
}

// The real capture: a 4x6 corner of toys-16x16 (a camera on an X-Y platform, no calibration).
TEST(Rectify, ToysCaptureLosesItsVerticalDisparity) {
  DRLF_REQUIRE_SHARED_DATA(toys, "toys-16x16");
  LoadOptions lo;
  lo.grid = GridShape{16, 16};
  lo.show_progress = false;
  const LightField full = LoadLightField(toys, lo);
  const GridShape grid{4, 6};
  std::vector<Image> views;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) views.push_back(full.camera(full.CameraAt(r, c)).image);
  RectifyOptions o;
  o.show_progress = false;
  MatchOptions mo;
  mo.show_progress = false;
  const Rectification rect = RectifyGrid(views, grid, o, mo);
  const ResidualStats& b = rect.horizontal_before;
  const ResidualStats& a = rect.horizontal_after;
  std::printf(
      "toys 4x6: vertical disparity of horizontal neighbours per pair %.4f -> %.4f px, "
      "median %.4f -> %.4f px; f %.1f (%s)\n",
      b.mean_pair_abs_px, a.mean_pair_abs_px, b.median_abs_px, a.median_abs_px, rect.focal_px,
      rect.focal_source.c_str());
  EXPECT_EQ(a.pairs, grid.rows * (grid.cols - 1));
  EXPECT_GT(b.mean_pair_abs_px, 0.15);
  EXPECT_LT(a.mean_pair_abs_px, 0.03);
  EXPECT_LT(rect.vertical_after.mean_pair_abs_px, 0.03);

  // A wide-aperture refocus of the rectified cameras is sharper than one of the grid as drlf
  // loads it without calibration (shift-only, columns along +x, rows along +y).
  Rectification as_loaded = rect;
  as_loaded.rect_from_camera.assign(views.size(), Mat3::Identity());
  as_loaded.focal_px = std::max(full.width(), full.height());
  as_loaded.col_sign = as_loaded.row_sign = 1;
  const double dmax = 1.25 * rect.max_disparity_px;
  const FocusSweep plain =
      SweepRefocus(RectifiedLightField(views, as_loaded), dmax, 3.0, 11, false);
  const FocusSweep rectified = SweepRefocus(RectifiedLightField(views, rect), dmax, 3.0, 11, false);
  std::printf("toys 4x6 refocus (disc 3): gradient energy %.6f -> %.6f\n", plain.best_energy,
              rectified.best_energy);
  EXPECT_GT(rectified.best_energy, 1.25 * plain.best_energy);  // measured x1.38
}

// The refocus sweep's sharpness as it was written in rectify.cc before it moved to
// image/metrics.h: central differences of the encoded luminance over the inner 80% of the image.
double FormerRefocusEnergy(const Image& image) {
  const int w = image.width(), h = image.height();
  std::vector<float> lum(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3f c = image.LinearRgbAt(x, y);
      lum[static_cast<size_t>(y) * w + x] =
          LinearToSrgb(std::clamp(0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z(), 0.0f, 1.0f));
    }
  const int x0 = std::max(1, w / 10), x1 = std::min(w - 2, w - 1 - w / 10);
  const int y0 = std::max(1, h / 10), y1 = std::min(h - 2, h - 1 - h / 10);
  double sum = 0;
  int64_t n = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double gx = 0.5 * (lum[y * w + x + 1] - lum[y * w + x - 1]);
      const double gy = 0.5 * (lum[(y + 1) * w + x] - lum[(y - 1) * w + x]);
      sum += gx * gx + gy * gy;
      ++n;
    }
  return sum / std::max<int64_t>(n, 1);
}

// SweepRefocus measures every refocus with the numbers it gave before the measure moved.
TEST(Rectify, SweepEnergiesAreTheFormerMeasureBitForBit) {
  SyntheticOptions so;
  so.rows = so.cols = 3;
  so.width = 97;  // odd sizes: the inner 80% is not symmetric
  so.height = 61;
  so.show_progress = false;
  const SyntheticLightField s = MakeSyntheticLightField(so);
  const FocusSweep sweep = SweepRefocus(s.lf, 3.0, 2.0, 5, false);
  ASSERT_EQ(sweep.energies.size(), 15u);
  EXPECT_GT(sweep.best_energy, 0.0);
  EXPECT_EQ(sweep.best_energy, FormerRefocusEnergy(sweep.best));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.1f, 1.1f);
  for (int trial = 0; trial < 50; ++trial) {
    const int w = 3 + static_cast<int>(rng() % 40), h = 3 + static_cast<int>(rng() % 40);
    Image im(w, h, 3);
    for (size_t i = 0; i < im.num_values(); ++i) im.data<float>()[i] = u(rng);
    const int x0 = std::max(1, w / 10), x1 = std::min(w - 2, w - 1 - w / 10);
    const int y0 = std::max(1, h / 10), y1 = std::min(h - 2, h - 1 - h / 10);
    EXPECT_EQ(GradientEnergy(im, PixelRegion{x0 - 1, y0 - 1, x1 - x0 + 3, y1 - y0 + 3}, nullptr,
                             GradientStencil::kCentralDifference),
              FormerRefocusEnergy(im))
        << w << "x" << h;
  }
}

TEST(Rectify, TooFewMatchesIsAnInputError) {
  std::vector<NeighbourMatches> none = {{0, 1, true, {}, {}}, {0, 2, false, {}, {}}};
  EXPECT_THROW(EstimateRectification(none, {2, 2}, 100, 100), InputError);
  EXPECT_THROW(MatchNeighbours(std::vector<Image>(3), {2, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace drlf
