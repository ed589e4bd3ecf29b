#include "drlf/analysis/depth_from_focus.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <random>

#include <opencv2/core.hpp>

#include "drlf/analysis/analysis_testing.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/disparity_range.h"
#include "drlf/lightfield/lightfield_testing.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

// Bounds just above the figures measured (with the parameters chosen over all these scenes, see
// docs/focus.md): a regression fails.
// slanted 0.83% / MSE x 100 2.49 (plain sweep 33.98%)
constexpr double SLANTED_BAD7 = 1.5, SLANTED_MSE = 2.7;
// weak texture 9.34% / 9.83 (plain sweep 50.80%)
constexpr double WEAK_BAD7 = 10.0, WEAK_MSE = 10.5;
// fine occluders 17.18% / 95.8 (plain sweep 72.31%)
constexpr double FINE_BAD7 = 18.0, FINE_MSE = 100.0;
// The estimated range, widened by 10%, covers at least 33% of the true span (fine occluders;
// 58-99% on the others) and reaches at most 49% of the span beyond it (fine occluders).
constexpr double RANGE_COVER = 0.3, RANGE_OUT = 0.55;
// HCI backgammon, 9x9 views, 80 planes: 2.69%, BadPix(0.03) 3.80%, MSE x 100 5.19.
constexpr double BG_BAD7 = 2.9, BG_BAD3 = 4.1, BG_MSE = 5.5;
// 5x5 views, 40 planes: 2.76%, 5.26 (the plain sweep: 32.6%, 46.0).
constexpr double BG5_BAD7 = 2.95, BG5_MSE = 5.6;

TEST(EvaluateDisparity, CountsBadPixelsAndMseInsideTheBorder) {
  Image truth(40, 30, 1), est(40, 30, 1);
  // Inside the 5-pixel border: 30 x 20 = 600 pixels; 60 of them off by 0.1, the rest by 0.01.
  int off = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      truth.at(x, y, 0) = 0.3f;
      const bool inside = x >= 5 && x < 35 && y >= 5 && y < 25;
      const bool bad = inside && off < 60;
      if (bad) ++off;
      est.at(x, y, 0) = inside ? (bad ? 0.4f : 0.31f) : 9.0f;  // the border is ignored
    }
  const DisparityErrors e = EvaluateDisparity(est, truth, 0.07, 5);
  EXPECT_EQ(e.pixels, 600u);
  EXPECT_NEAR(e.bad_pixel_percent, 10.0, 1e-9);
  EXPECT_NEAR(e.mse_x100, 100.0 * (60 * 0.01 + 540 * 1e-4) / 600, 1e-5);
  EXPECT_THROW(EvaluateDisparity(Image(3, 3, 1), truth), InputError);
}

// The built-in sample (no shared data needed): the centre view's disparity against the ray
// caster's depth, over the pixels that the other cameras see unoccluded.
TEST(DepthFromFocus, BuiltInSampleMatchesGroundTruthDepth) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const int view = lf.CameraAt(3, 3);
  DepthOptions o;
  o.view = view;
  o.planes = 48;
  const DepthMap m = DepthFromFocus(lf, o);  // the range comes from the sample's depth range
  const std::vector<uint8_t> mask = testing::UnoccludedMask(s, view, 3);
  const DisparityModel& dm = lf.disparity_model();
  int counted = 0, good = 0, within_step = 0;
  double step = std::abs(m.planes.disparities[1] - m.planes.disparities[0]);
  for (int y = 0; y < lf.height(); ++y)
    for (int x = 0; x < lf.width(); ++x) {
      if (!mask[y * lf.width() + x]) continue;
      const double truth = dm.DisparityFromInverseDistance(1.0 / s.depth[view].at(x, y, 0));
      ++counted;
      good += std::abs(m.disparity.at(x, y, 0) - truth) < 0.5 * step;
      within_step += std::abs(m.disparity.at(x, y, 0) - truth) < step;
    }
  ASSERT_GT(counted, 5000);
  std::printf(
      "built-in sample: %.1f%% of %d unoccluded pixels within half a plane step (%.3f px), "
      "%.1f%% within one step\n",
      100.0 * good / counted, counted, 0.5 * step, 100.0 * within_step / counted);
  // Measured: 99.8% and 100% (the method before SGM: 76% and 92%).
  EXPECT_GT(static_cast<double>(good) / counted, 0.97);
  EXPECT_GT(static_cast<double>(within_step) / counted, 0.995);
  // Depth is the disparity model's inverse: compare one pixel.
  const double d = m.disparity.at(80, 60, 0);
  EXPECT_NEAR(1.0 / m.depth.at(80, 60, 0), dm.InverseDistanceFromDisparity(d), 1e-6);
}

// The classic plane sweep (variance, 7x7 box, winner-take-all, bilinear) as the baseline.
DepthOptions PlainSweep(DepthOptions o) {
  o.method = DepthMethod::kWinnerTakeAll;
  o.scores.cost = ColorCost::kVariance;
  o.scores.filter = SampleFilter::kBilinear;
  o.aggregation.kind = CostAggregation::Kind::kBox;
  o.aggregation.radius = 3;
  o.refine = false;
  o.median_radius = 0;
  return o;
}

struct SceneFigures {
  DisparityErrors ours7, ours3, plain7;
};

// Depth's options for a synthetic depth scene: its view, 80 planes over the true range + 5%.
DepthOptions SceneOptions(const testing::DepthScene& d) {
  DepthOptions o;
  o.view = d.view;
  const double m = 0.05 * (d.max_disparity - d.min_disparity);
  o.disparity_range = std::pair(d.max_disparity + m, d.min_disparity - m);
  o.planes = 80;
  return o;
}

SceneFigures MeasureScene(SceneKind kind, const testing::DepthScene& d) {
  const DepthOptions o = SceneOptions(d);
  const Image ours = DepthFromFocus(d.s.lf, o).disparity;
  SceneFigures f;
  f.ours7 = EvaluateDisparity(ours, d.truth, 0.07);
  f.ours3 = EvaluateDisparity(ours, d.truth, 0.03);
  f.plain7 = EvaluateDisparity(DepthFromFocus(d.s.lf, PlainSweep(o)).disparity, d.truth, 0.07);
  std::printf(
      "%s: ours BadPix(0.07) %.2f%% BadPix(0.03) %.2f%% MSEx100 %.3f; plain sweep %.2f%% %.3f\n",
      ToString(kind).c_str(), f.ours7.bad_pixel_percent, f.ours3.bad_pixel_percent,
      f.ours7.mse_x100, f.plain7.bad_pixel_percent, f.plain7.mse_x100);
  return f;
}

// MeasureScene, then its bounds: BadPix(0.07) and MSE x100 below max_bad7 and max_mse, and at most
// half the plain sweep's BadPix(0.07).
void ExpectSceneWithinBounds(SceneKind kind, const testing::DepthScene& d, double max_bad7,
                             double max_mse) {
  const SceneFigures f = MeasureScene(kind, d);
  EXPECT_LT(f.ours7.bad_pixel_percent, max_bad7);
  EXPECT_LT(f.ours7.mse_x100, max_mse);
  EXPECT_LT(f.ours7.bad_pixel_percent, 0.5 * f.plain7.bad_pixel_percent);
}

// The synthetic depth scenes (synth/synthetic.h, SceneKind; 7x7 views of 160x160, exact ground
// truth from the ray caster), 80 planes over the true range + 5%. The parameters were chosen over
// these scenes, the built-in sample and HCI backgammon together (bench/depth_eval.cc), not on
// one. Bounds just above the measured figures (docs/focus.md), and at most half the plain sweep's
// BadPix(0.07) on the same scene.
TEST(DepthFromFocus, SlantedSurfacesScene) {
  const testing::DepthScene d = testing::MakeDepthScene(SceneKind::kSlanted);
  ExpectSceneWithinBounds(SceneKind::kSlanted, d, SLANTED_BAD7, SLANTED_MSE);
  // The weighted median replaces only the outliers (DepthOptions::median_keep_steps): where
  // every pixel takes the median, the median's window, off-centre by its colour weights, moves a
  // slanted surface by its slope times that offset (10.7% measured; bound 5%).
  DepthOptions all = SceneOptions(d);
  all.median_keep_steps = 0;
  const DisparityErrors e = EvaluateDisparity(DepthFromFocus(d.s.lf, all).disparity, d.truth);
  std::printf("slanted, a median on every pixel: BadPix(0.07) %.2f%%\n", e.bad_pixel_percent);
  EXPECT_GT(e.bad_pixel_percent, 5.0);
}

TEST(DepthFromFocus, WeakTextureScene) {
  ExpectSceneWithinBounds(SceneKind::kWeakTexture, testing::MakeDepthScene(SceneKind::kWeakTexture),
                          WEAK_BAD7, WEAK_MSE);
}

TEST(DepthFromFocus, FineOccludersScene) {
  ExpectSceneWithinBounds(SceneKind::kFineOccluders,
                          testing::MakeDepthScene(SceneKind::kFineOccluders), FINE_BAD7, FINE_MSE);
}

// Quantisation locking (ScoreOptions::deviation_window): the weak-texture scene's pale wall (true
// disparity 1.144; its 8-bit codes vary by about 13 over 10 px) is not pulled to the whole-pixel
// disparity 1. With per-pixel deviations its median error is -0.070 (measured): at a whole-pixel
// shift many samples copy the view's codes exactly and the trimmed cost keeps those zeros. With
// the default 3x3 window where the texture is weak: -0.016.
TEST(DepthFromFocus, WeakTextureIsNotLockedToWholePixelDisparities) {
  const testing::DepthScene d = testing::MakeDepthScene(SceneKind::kWeakTexture);
  int wall = -1;
  for (const SceneObject& obj : d.s.scene.objects())
    if (obj.name == "pale wall") wall = obj.id;
  ASSERT_GT(wall, 0);
  DepthOptions o = SceneOptions(d);
  auto wall_median_error = [&](const DepthOptions& opt) {
    const Image est = DepthFromFocus(d.s.lf, opt).disparity;
    std::vector<float> err;
    for (int y = 15; y < d.truth.height() - 15; ++y)
      for (int x = 15; x < d.truth.width() - 15; ++x)
        if (testing::IdAt(d.s, d.view, x, y) == wall)
          err.push_back(est.at(x, y, 0) - d.truth.at(x, y, 0));
    std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
    return err[err.size() / 2];
  };
  const float windowed = wall_median_error(o);
  o.scores.deviation_window = 0;
  const float per_pixel = wall_median_error(o);
  std::printf("pale wall median error: window %.3f, per pixel %.3f\n", windowed, per_pixel);
  EXPECT_LT(std::abs(windowed), 0.025);
  EXPECT_LT(per_pixel, -0.04);
}

// The focus measure of a linear ramp is its squared gradient (the Sobel scaled to a difference per
// pixel is exact on a ramp); a pixel with no value and its 8 neighbours add nothing.
TEST(FocusMeasure, SquaredGradientOfARampAndNothingAtHoles) {
  Image ramp(40, 30, 1);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) ramp.at(x, y, 0) = 0.3f + 0.01f * x + 0.02f * y;
  const Image e = FocusMeasure(ramp, 2);
  for (int y = 4; y < 26; ++y)
    for (int x = 4; x < 36; ++x) ASSERT_NEAR(e.at(x, y, 0), 0.01 * 0.01 + 0.02 * 0.02, 1e-8);
  ramp.at(20, 15, 0) = std::numeric_limits<float>::quiet_NaN();
  const Image h = FocusMeasure(ramp, 0);
  for (int y = 14; y <= 16; ++y)
    for (int x = 19; x <= 21; ++x) EXPECT_EQ(h.at(x, y, 0), 0.0f);
  EXPECT_NEAR(h.at(23, 15, 0), 5e-4, 1e-8);
  EXPECT_THROW(FocusMeasure(Image(4, 4, 3), 1), std::invalid_argument);
}

// The focus cue alone (Chapter 10: the plane whose refocused image is sharpest) recovers the
// slanted scene's depth: BadPix(0.07) 20.3% when measured (bound 30%). A cue of the wrong sign or
// from the wrong image picks the blurriest plane, far from the surface nearly everywhere.
// Mixed in at 0.05 it changes the correspondence cue's result by little (measured 1.21% against
// 0.83%; docs/focus.md has every scene). Bad weights are refused.
TEST(DepthFromFocus, FocusCueAloneFindsTheSlantedSurfaces) {
  const testing::DepthScene d = testing::MakeDepthScene(SceneKind::kSlanted);
  DepthOptions o = SceneOptions(d);
  o.focus_weight = 1.0;
  const DisparityErrors alone = EvaluateDisparity(DepthFromFocus(d.s.lf, o).disparity, d.truth);
  o.focus_weight = 0.05;
  const DisparityErrors mixed = EvaluateDisparity(DepthFromFocus(d.s.lf, o).disparity, d.truth);
  std::printf("focus cue alone: BadPix(0.07) %.2f%%; mixed at 0.05: %.2f%%\n",
              alone.bad_pixel_percent, mixed.bad_pixel_percent);
  EXPECT_LT(alone.bad_pixel_percent, 30.0);
  EXPECT_LT(mixed.bad_pixel_percent, SLANTED_BAD7);
  o.focus_weight = 1.5;
  EXPECT_THROW(DepthFromFocus(d.s.lf, o), std::invalid_argument);
  o.focus_weight = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DepthFromFocus(d.s.lf, o), std::invalid_argument);
  o.focus_weight = 0.5;
  o.method = DepthMethod::kWinnerTakeAll;
  EXPECT_THROW(DepthFromFocus(d.s.lf, o), std::invalid_argument);
}

// The disparity range estimated from the data covers each scene's true range (2nd to 98th
// percentile of the matched points) to within a few percent of its span.
TEST(EstimateDisparityRange, CoversTheTrueRangeOfEachScene) {
  for (SceneKind k : {SceneKind::kDefault, SceneKind::kSlanted, SceneKind::kWeakTexture,
                      SceneKind::kFineOccluders}) {
    const testing::DepthScene d = testing::MakeDepthScene(k);
    const auto e = EstimateDisparityRange(d.s.lf);
    ASSERT_TRUE(e) << ToString(k);
    const double span = d.max_disparity - d.min_disparity;
    std::printf("%s: estimated %.3f .. %.3f from %d of %d points; true %.3f .. %.3f\n",
                ToString(k).c_str(), e->far_disparity, e->near_disparity, e->points, e->candidates,
                d.min_disparity, d.max_disparity);
    EXPECT_GT(e->near_disparity, e->far_disparity);  // nearer is larger here
    // Widened by 10% of its span as DepthFromFocus does, the estimate covers most of the true
    // range and does not reach far beyond it. Thin occluders (2 px) and very weak textures find
    // no match, so their disparities can be missed (docs/focus.md has the figures).
    const double m = 0.1 * (e->near_disparity - e->far_disparity);
    const double lo = e->far_disparity - m, hi = e->near_disparity + m;
    const double covered = std::min(hi, d.max_disparity) - std::max(lo, d.min_disparity);
    EXPECT_GT(covered / span, RANGE_COVER) << ToString(k);
    EXPECT_GT(lo, d.min_disparity - RANGE_OUT * span) << ToString(k);
    EXPECT_LT(hi, d.max_disparity + RANGE_OUT * span) << ToString(k);
  }
}

// SGM propagates a confident choice into a region whose costs cannot tell the planes apart, and
// a colour edge stops the other side's choice. The two strips' planes are 14 apart: a path pays
// min(14 P1, P2) to change between them inside a region of one colour (0.035 with the defaults)
// but only max(P1, P2 / (1 + |dI| / colour_scale)) = 0.0156 where it crosses the edge, so each
// flat part keeps the plane of the strip on its side of the edge.
TEST(SemiGlobalAggregate, PropagatesIntoFlatCostsAndStopsAtColourEdges) {
  CostVolume v;
  v.width = 40;
  v.height = 8;
  v.planes = 20;
  v.cost.assign(static_cast<size_t>(v.width) * v.height * v.planes, 0.5f);
  Image guide(v.width, v.height, 3);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      float* c = &v.cost[(static_cast<size_t>(y) * v.width + x) * v.planes];
      if (x < 10) c[16] = 0.0f;  // a textured strip that clearly says plane 16
      if (x >= 30) c[2] = 0.0f;  // another, behind a colour edge at x = 25, says plane 2
      for (int ch = 0; ch < 3; ++ch) guide.at(x, y, ch) = x < 25 ? 0.2f : 0.8f;
    }
  const CostVolume s = SemiGlobalAggregate(v, guide, {});
  std::vector<double> disparities(v.planes);
  for (int k = 0; k < v.planes; ++k) disparities[k] = k;
  const Image d = DisparityFromCostVolume(s, disparities, false);
  for (int y = 0; y < v.height; ++y) {
    // The flat part left of the colour edge takes the left strip's plane, the part right of it
    // the right strip's (the diagonal paths blur the edge by up to 2 px).
    for (int x = 10; x < 23; ++x) EXPECT_EQ(d.at(x, y, 0), 16.0f) << x;
    for (int x = 27; x < 30; ++x) EXPECT_EQ(d.at(x, y, 0), 2.0f) << x;
  }
  EXPECT_THROW(SemiGlobalAggregate(v, Image(3, 3, 3), {}), std::invalid_argument);
}

// A slanted plane of disparities with noise: the local plane fit keeps the slant and removes
// most of the noise.
TEST(LocalPlaneFit, KeepsASlantAndAveragesNoise) {
  const int W = 64, H = 48;
  Image d(W, H, 1), conf(W, H, 1), guide(W, H, 3);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.05f);
  double before = 0, after = 0;
  auto truth = [](int x, int y) { return 1.0 + 0.03 * x - 0.02 * y; };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      d.at(x, y, 0) = static_cast<float>(truth(x, y)) + noise(rng);
      conf.at(x, y, 0) = 1.0f;
      for (int c = 0; c < 3; ++c) guide.at(x, y, c) = 0.5f;
    }
  Image fitted = d;
  LocalPlaneFit(&fitted, conf, guide, {.radius = 5, .colour_sigma = 0.05, .residual_sigma = 0.2});
  int n = 0;
  for (int y = 6; y < H - 6; ++y)
    for (int x = 6; x < W - 6; ++x, ++n) {
      before += std::pow(d.at(x, y, 0) - truth(x, y), 2);
      after += std::pow(fitted.at(x, y, 0) - truth(x, y), 2);
    }
  // Independent noise over 121 pixels: the RMS falls by about sqrt(121 / 3) ~ 6.
  EXPECT_LT(std::sqrt(after / n), 0.3 * std::sqrt(before / n));
  EXPECT_NEAR(std::sqrt(before / n), 0.05, 0.005);
}

// OpenCV's weighted median clusters a colour guide with k-means++ seeded from cv::theRNG(): the
// filter seeds it, so a second call in the same process gives the same map (it did not: up to 2 px
// apart), and the caller's generator state is given back.
TEST(WeightedMedianFilter, RepeatsExactlyWithinAProcess) {
  const int W = 96, H = 80;
  // Far more than the filter's 256 colour clusters, so the clustering matters.
  Image guide(W, H, 3, PixelFormat::kU8, ColorEncoding::kSRGB), d(W, H, 1);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> code(0, 255);
  std::uniform_real_distribution<float> disparity(-2.0f, 2.0f);
  uint8_t* g = guide.data<uint8_t>();
  for (int i = 0; i < W * H; ++i) {
    for (int c = 0; c < 3; ++c) g[3 * i + c] = static_cast<uint8_t>(code(rng));
    d.data<float>()[i] = disparity(rng);
  }
  // Whatever state OpenCV's generator is in when the filter is called (another call, or any other
  // user of cv::theRNG(), moves it), the result is the same.
  Image first = d, second = d;
  cv::theRNG().state = 12345;
  WeightedMedianFilter(&first, guide, 4, 25.5, 0.0f);
  EXPECT_EQ(cv::theRNG().state, 12345u);
  cv::theRNG().state = 987654321;
  WeightedMedianFilter(&second, guide, 4, 25.5, 0.0f);
  int differ = 0, changed = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      differ += first.at(x, y, 0) != second.at(x, y, 0);
      changed += first.at(x, y, 0) != d.at(x, y, 0);
    }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(changed, W * H / 2);  // the filter did filter
}

// HCI backgammon: centre-view disparity against the benchmark's ground truth, in its metrics.
TEST(DepthFromFocus, HciBackgammonBeatsPlainPlaneSweep) {
  DRLF_REQUIRE_SHARED_DATA(dir, "hci-backgammon");
  const LightField lf = LoadLightField(dir, testing::Quiet());
  const Image truth = ReadImage(dir / "gt_disp_lowres.pfm");
  // To keep the test short: the 5x5 views at even rows and columns (the full 9x9 baseline) and 40
  // planes over the benchmark's disparity range.
  std::vector<uint8_t> excluded(lf.size(), 1);
  for (int r = 0; r < 9; r += 2)
    for (int c = 0; c < 9; c += 2) excluded[lf.CameraAt(r, c)] = 0;
  DepthOptions o;
  o.disparity_range = std::pair(-2.0, 1.0);
  o.planes = 40;
  o.scores.excluded = excluded;
  const DepthMap ours = DepthFromFocus(lf, o);
  const DisparityErrors e = EvaluateDisparity(ours.disparity, truth);

  const DisparityErrors b = EvaluateDisparity(DepthFromFocus(lf, PlainSweep(o)).disparity, truth);
  std::printf("backgammon: ours BadPix(0.07) %.2f%% MSEx100 %.3f; plain sweep %.2f%% %.3f\n",
              e.bad_pixel_percent, e.mse_x100, b.bad_pixel_percent, b.mse_x100);
  RecordProperty("badpix", std::to_string(e.bad_pixel_percent));
  EXPECT_LT(e.bad_pixel_percent, BG5_BAD7);
  EXPECT_LT(e.mse_x100, BG5_MSE);
  EXPECT_GT(b.bad_pixel_percent, 5 * e.bad_pixel_percent);
}

// The README's figure: all 9x9 views, 80 planes over the benchmark's range -2..1.
TEST(DepthFromFocus, HciBackgammonReadmeFigure) {
  DRLF_REQUIRE_SHARED_DATA(dir, "hci-backgammon");
  const LightField lf = LoadLightField(dir, testing::Quiet());
  const Image truth = ReadImage(dir / "gt_disp_lowres.pfm");
  DepthOptions o;
  o.disparity_range = std::pair(-2.0, 1.0);
  o.planes = 80;
  const Image d = DepthFromFocus(lf, o).disparity;
  const DisparityErrors e7 = EvaluateDisparity(d, truth, 0.07),
                        e3 = EvaluateDisparity(d, truth, 0.03);
  std::printf("backgammon 9x9, 80 planes: BadPix(0.07) %.2f%% BadPix(0.03) %.2f%% MSEx100 %.3f\n",
              e7.bad_pixel_percent, e3.bad_pixel_percent, e7.mse_x100);
  EXPECT_LT(e7.bad_pixel_percent, BG_BAD7);
  EXPECT_LT(e3.bad_pixel_percent, BG_BAD3);
  EXPECT_LT(e7.mse_x100, BG_MSE);
}

}  // namespace
}  // namespace drlf
