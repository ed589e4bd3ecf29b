#include "drlf/analysis/autofocus.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <random>

#include "drlf/analysis/analysis_testing.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

TEST(GradientEnergy, UnitStepHasTheSobelEnergy) {
  // A 10x10 image, black left half, white right half: the 3x3 Sobel gives |gx| = 4 on the two
  // columns beside the edge, 0 elsewhere; over the 8x8 interior that is 2 * 8 * 16 / 64 = 4.
  Image img(10, 10, 3);
  for (int y = 0; y < 10; ++y)
    for (int x = 5; x < 10; ++x)
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = 1.0f;
  EXPECT_NEAR(GradientEnergy(img), 4.0, 1e-6);
  EXPECT_NEAR(GradientEnergy(img, PixelRegion{0, 0, 4, 10}), 0.0, 1e-12);
}

// Auto-focus' measure as it was written here before it moved to image/metrics.h: the 3x3 Sobel of
// the encoded luminance over the region, without its outer ring and the pixels of no weight.
double FormerGradientEnergy(const Image& image, const std::optional<PixelRegion>& region,
                            const Image* weight) {
  const PixelRegion r =
      ClipRegion(region.value_or(PixelRegion{0, 0, image.width(), image.height()}), image.width(),
                 image.height());
  if (r.width < 3 || r.height < 3) return 0.0;
  const cv::Mat luma = EncodedLumaMat(image);
  const cv::Mat roi = luma(cv::Rect(r.x, r.y, r.width, r.height));
  cv::Mat gx, gy;
  cv::Sobel(roi, gx, CV_32F, 1, 0, 3);
  cv::Sobel(roi, gy, CV_32F, 0, 1, 3);
  double sum = 0;
  size_t count = 0;
  for (int y = 1; y < r.height - 1; ++y)
    for (int x = 1; x < r.width - 1; ++x) {
      if (weight && !(weight->at(r.x + x, r.y + y, 0) > 0)) continue;
      const float a = gx.at<float>(y, x), b = gy.at<float>(y, x);
      sum += static_cast<double>(a) * a + static_cast<double>(b) * b;
      ++count;
    }
  return count ? sum / count : 0.0;
}

// The measure gives auto-focus the very numbers it gave before it moved: on random images of
// many widths (OpenCV's SIMD body and scalar tail), with regions and weights, and on renders.
TEST(GradientEnergy, IsAutoFocusMeasureBitForBit) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int w = 3 + static_cast<int>(rng() % 60), h = 3 + static_cast<int>(rng() % 20);
    Image im(w, h, 3), weight(w, h, 1);
    for (size_t i = 0; i < im.num_values(); ++i) im.data<float>()[i] = 1.2f * u(rng) - 0.1f;
    for (size_t i = 0; i < weight.num_values(); ++i) weight.data<float>()[i] = u(rng) - 0.2f;
    const PixelRegion region{static_cast<int>(rng() % 5) - 1, static_cast<int>(rng() % 5) - 1,
                             static_cast<int>(rng() % (w + 2)), static_cast<int>(rng() % (h + 2))};
    EXPECT_EQ(GradientEnergy(im), FormerGradientEnergy(im, std::nullopt, nullptr));
    EXPECT_EQ(GradientEnergy(im, region), FormerGradientEnergy(im, region, nullptr));
    EXPECT_EQ(GradientEnergy(im, region, &weight), FormerGradientEnergy(im, region, &weight));
  }
  const SyntheticLightField& s = testing::SmallSample();
  const DesiredCamera cam = DesiredCamera::OfDataCamera(s.lf, s.lf.CameraAt(3, 3));
  const PlaneStack stack = PlanesByDepth(s.lf, 14.0, 120.0, 4);
  RenderSettings settings;
  settings.aperture = Aperture(ApertureShape::kDisc, 6.0);
  for (size_t k = 0; k < stack.size(); ++k) {
    settings.focal = stack.planes[k];
    const RenderOutput r = RenderRayTraced(s.lf, cam, settings);
    EXPECT_EQ(GradientEnergy(r.color, std::nullopt, &r.weight),
              FormerGradientEnergy(r.color, std::nullopt, &r.weight));
    EXPECT_EQ(GradientEnergy(r.color, PixelRegion{37, 21, 61, 45}),
              FormerGradientEnergy(r.color, PixelRegion{37, 21, 61, 45}, nullptr));
  }
}

// Chapter 10: on a region, the plane with the most high-frequency energy is within one step of
// the depth of the object there (ground truth from the ray caster).
TEST(AutoFocus, RegionPicksThePlaneOfItsObject) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const int view = lf.CameraAt(3, 3);
  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, view);
  const PlaneStack stack = PlanesByDepth(lf, 14.0, 120.0, 16);
  int checked = 0;
  for (const char* name : {"middle panel", "back wall", "sphere 1", "box 2"}) {
    const int id = s.scene.Object(name).id;
    // The 12x12 region of the view that sees the object everywhere and is nearest the image
    // centre of its pixels.
    std::optional<PixelRegion> region;
    double depth_sum = 0;
    for (int y = 2; y + 12 < lf.height() - 2 && !region; y += 2)
      for (int x = 2; x + 12 < lf.width() - 2 && !region; x += 2) {
        bool all = true;
        for (int j = 0; j < 12 && all; ++j)
          for (int i = 0; i < 12 && all; ++i) all = testing::IdAt(s, view, x + i, y + j) == id;
        if (all) region = PixelRegion{x, y, 12, 12};
      }
    ASSERT_TRUE(region) << name;
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i) depth_sum += s.depth[view].at(region->x + i, region->y + j, 0);
    const double z = depth_sum / 144;
    AutoFocusOptions o;
    o.region = region;
    const AutoFocusResult r = AutoFocus(lf, cam, stack, o);
    const int truth = testing::NearestPlane(stack.inverse_depths, 1.0 / z);
    std::printf("%s (depth %.1f): auto-focus plane %d (depth %.1f), nearest plane %d\n", name, z,
                r.best, stack.depth(r.best), truth);
    EXPECT_LE(std::abs(r.best - truth), 1) << name;
    ASSERT_FALSE(r.n_best.empty());
    EXPECT_EQ(r.n_best[0], r.best);
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// Section 7.4: clicking a pixel gives the depth that brings it into focus and its 3-D point.
TEST(ClickToFocus, ReturnsTheSurfacePointUnderThePixel) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const int view = lf.CameraAt(2, 4);
  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, view);
  const PlaneStack stack = PlanesByDepth(lf, 14.0, 160.0, 24);
  int clicked = 0;
  for (const char* name : {"middle panel", "back wall", "sphere 1", "tilted panel"}) {
    const int id = s.scene.Object(name).id;
    // The first pixel (scanning from the centre row outwards) well inside the object.
    std::optional<std::pair<int, int>> px;
    for (int y = 10; y < lf.height() - 10 && !px; y += 3)
      for (int x = 10; x < lf.width() - 10 && !px; x += 3)
        if (testing::IdAt(s, view, x, y) == id && testing::InsideObject(s, view, x, y, 4))
          px = std::pair(x, y);
    ASSERT_TRUE(px) << name;
    const auto [x, y] = *px;
    const double z = s.depth[view].at(x, y, 0);
    const Vec3 truth = lf.camera(view).projection.Unproject(x, y, z);
    const ClickFocus f = ClickToFocus(lf, cam, x, y, stack);
    ASSERT_TRUE(f.found);
    const double step = std::abs(stack.inverse_depths[1] - stack.inverse_depths[0]);
    std::printf("%s at (%d, %d): depth %.2f (truth %.2f), point error %.3f\n", name, x, y, f.depth,
                z, (f.p_world - truth).norm());
    // Within half a plane step in inverse depth, and the point on the pixel's ray at that depth.
    EXPECT_LT(std::abs(f.inverse_depth - 1.0 / z), 0.5 * step) << name;
    EXPECT_LT((f.p_world - truth).norm(), 0.03 * z) << name;
    ++clicked;
  }
  EXPECT_EQ(clicked, 4);
  EXPECT_THROW(ClickToFocus(lf, cam, -5, 3, stack), std::invalid_argument);
}

// The subsampled sweep (the viewer's F) picks the exhaustive sweep's plane within one, on the
// sample, the knights and the Lytro set, over the whole view and over its suggested focus range;
// and it renders fewer planes (and a small part of each).
void ExpectSubsampleMatchesExhaustive(const LightField& lf, const DesiredCamera& cam,
                                      const char* name) {
  const FocusRange range = SuggestFocusRange(lf);
  const PlaneStack stack =
      PlanesByDisparity(lf, range.near_disparity, range.far_disparity, kAutoFocusPlanes);
  AutoFocusOptions o;
  const AutoFocusResult full = AutoFocus(lf, cam, stack, o);
  o.subsample = AutoFocusSubsample{};
  const AutoFocusResult fast = AutoFocus(lf, cam, stack, o);
  int scored = 0;
  for (const double e : fast.energy) scored += std::isfinite(e);
  std::printf(
      "%s: exhaustive plane %d (disparity %.3f), subsampled plane %d (disparity %.3f), "
      "%d of %d planes scored\n",
      name, full.best, stack.disparities[full.best], fast.best, stack.disparities[fast.best],
      scored, kAutoFocusPlanes);
  EXPECT_LE(std::abs(fast.best - full.best), 1) << name;
  EXPECT_LE(scored, 2 * kAutoFocusPlanes / 3) << name;
  ASSERT_FALSE(fast.n_best.empty());
  EXPECT_EQ(fast.n_best[0], fast.best);
}

TEST(AutoFocus, ASubsampleFindsTheExhaustivePlaneOnTheSample) {
  const SyntheticLightField& s = testing::SmallSample();
  ExpectSubsampleMatchesExhaustive(s.lf, DesiredCamera::OfDataCamera(s.lf, s.lf.CameraAt(3, 3)),
                                   "sample");
}

TEST(AutoFocus, ASubsampleFindsTheExhaustivePlaneOnTheKnights) {
  DRLF_REQUIRE_SHARED_DATA(dir, "stanford-lego-knights-17x17");
  LoadOptions lo;
  lo.show_progress = false;
  const LightField lf = LoadLightField(dir, lo);
  ExpectSubsampleMatchesExhaustive(lf, DesiredCamera::OfDataCamera(lf, lf.CentreCamera()),
                                   "knights");
}

// The Lytro set's whole-view energy climbs slowly to a flat top; the coarse lattice alone peaks
// planes before it, the refinement on the denser lattice climbs to it.
TEST(AutoFocus, ASubsampleFindsTheExhaustivePlaneOnTheLytroSet) {
  DRLF_REQUIRE_SHARED_DATA(dir, "lytro-illum-2067-9x9");
  LoadOptions lo;
  lo.show_progress = false;
  const LightField lf = LoadLightField(dir, lo);
  ExpectSubsampleMatchesExhaustive(lf, DesiredCamera::OfDataCamera(lf, lf.CentreCamera()), "lytro");
}

}  // namespace
}  // namespace drlf
