#include "drlf/analysis/scores.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "drlf/analysis/analysis_testing.h"
#include "drlf/analysis/sampling.h"
#include "drlf/math/homography.h"
#include "drlf/render/render.h"

namespace drlf {
namespace {

TEST(ColorSampleCost, VarianceTrimmedAndMadOnKnownSamples) {
  std::vector<float> scratch;
  // Seven cameras agree on a grey, three (an occluder) see red.
  std::vector<Vec3f> s(7, Vec3f(0.5f, 0.5f, 0.5f));
  for (int i = 0; i < 3; ++i) s.push_back(Vec3f(1, 0, 0));
  // Variance: mean (0.65, 0.35, 0.35); per sample squared deviations summed over channels.
  const double var = (7 * (0.15 * 0.15 * 3) + 3 * (0.35 * 0.35 * 3)) / 10.0;
  EXPECT_NEAR(ColorSampleCost(s, ColorCost::kVariance, 0.5, 2, &scratch), var, 1e-6);
  // The occluded minority is trimmed away: the surface is perfectly consistent.
  EXPECT_NEAR(ColorSampleCost(s, ColorCost::kTrimmedVariance, 0.5, 2, &scratch), 0.0, 1e-9);
  EXPECT_NEAR(ColorSampleCost(s, ColorCost::kMedianAbsoluteDeviation, 0.5, 2, &scratch), 0.0, 1e-9);
  // Keeping every camera makes the trimmed cost a variance about the median (grey).
  EXPECT_NEAR(ColorSampleCost(s, ColorCost::kTrimmedVariance, 1.0, 2, &scratch),
              3 * (0.25 + 0.25 + 0.25) / 10.0, 1e-6);
  // A given centre replaces the median: deviations from red.
  const Vec3f red(1, 0, 0);
  EXPECT_NEAR(ColorSampleCost(s, ColorCost::kTrimmedVariance, 0.3, 2, &scratch, &red), 0.0, 1e-9);
  std::vector<Vec3f> one = {Vec3f(0.2f, 0.2f, 0.2f)};
  EXPECT_TRUE(std::isnan(ColorSampleCost(one, ColorCost::kVariance, 0.5, 2, &scratch)));
  EXPECT_EQ(ScoreFromCost(std::nanf(""), 0.03), 0.0f);
  EXPECT_FLOAT_EQ(ScoreFromCost(0.0f, 0.03), 1.0f);
}

TEST(PlaneInducedHomography, MapsThroughThePlane) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const DesiredCamera ref = DesiredCamera::OfDataCamera(lf, lf.CameraAt(3, 3));
  const DataCamera& other = lf.camera(lf.CameraAt(1, 5));
  const FocalPlane plane =
      FocalPlane::ThroughPoint(Vec3(1, 2, 30), Vec3(0.3, 0.1, -1).normalized());
  const Mat3 H = PlaneInducedHomography(other.projection, ref.projection(), plane.plane());
  for (const Vec2& px : {Vec2(10, 20), Vec2(80, 60), Vec2(150, 5)}) {
    const Vec4 X = *plane.Intersect(ref.projection().RayThrough(px.x(), px.y()));
    const Vec2 expected = *other.projection.Project(X);
    const Vec3 h = H * Vec3(px.x(), px.y(), 1);
    EXPECT_NEAR(h.x() / h.z(), expected.x(), 1e-6);
    EXPECT_NEAR(h.y() / h.z(), expected.y(), 1e-6);
  }
}

// The score of each plane peaks at the plane nearest the true surface for most textured pixels.
TEST(ComputeScores, BestPlaneIsNearestTheTrueSurface) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const int ref_cam = lf.CameraAt(3, 3);
  const DesiredCamera ref = DesiredCamera::OfDataCamera(lf, ref_cam);
  const PlaneStack stack = PlanesByDepth(lf, 14.0, 120.0, 16);
  ScoreOptions o;
  const ScoreVolume v = ComputeScores(lf, ref, stack, o);
  ASSERT_EQ(v.size(), 16u);
  const std::vector<int> best = BestPlanePerPixel(v);
  const Image& view = lf.camera(ref_cam).image;
  int counted = 0, right = 0, within_one = 0;
  for (int y = 3; y < lf.height() - 3; ++y)
    for (int x = 3; x < lf.width() - 3; ++x) {
      if (!testing::InsideObject(s, ref_cam, x, y, 2)) continue;
      // Textured: the ground-truth view varies around the pixel.
      const double g = (view.LinearRgbAt(x + 1, y) - view.LinearRgbAt(x - 1, y)).norm() +
                       (view.LinearRgbAt(x, y + 1) - view.LinearRgbAt(x, y - 1)).norm();
      if (g < 0.02) continue;
      const double q = 1.0 / s.depth[ref_cam].at(x, y, 0);
      const int nearest = testing::NearestPlane(stack.inverse_depths, q);
      ++counted;
      right += best[y * lf.width() + x] == nearest;
      within_one += std::abs(best[y * lf.width() + x] - nearest) <= 1;
    }
  ASSERT_GT(counted, 3000);
  const double frac = static_cast<double>(right) / counted;
  std::printf("best plane = nearest plane at %.1f%% of %d textured pixels (within one: %.1f%%)\n",
              100 * frac, counted, 100.0 * within_one / counted);
  EXPECT_GT(frac, 0.8);
  EXPECT_GT(static_cast<double>(within_one) / counted, 0.95);
}

TEST(SquashScores, MaxOfConsecutiveGroupsAtTheirMeanInverseDepth) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const DesiredCamera ref = DesiredCamera::OfDataCamera(lf, lf.CameraAt(3, 3));
  const PlaneStack stack = PlanesByDepth(lf, 14.0, 120.0, 8);
  const ScoreVolume v = ComputeScores(lf, ref, stack, {});
  const ScoreVolume sq = SquashScores(lf, v, 2, SquashLambda::kMax, SquashPlacement::kGroupMean);
  const ScoreVolume mean = SquashScores(lf, v, 2, SquashLambda::kMean);
  ASSERT_EQ(sq.size(), 2u);
  for (int g = 0; g < 2; ++g) {
    double q = 0;
    for (int j = 4 * g; j < 4 * g + 4; ++j) q += stack.inverse_depths[j];
    EXPECT_NEAR(sq.inverse_depths[g], q / 4, 1e-12);
    for (const auto& [x, y] : {std::pair(10, 10), std::pair(80, 60), std::pair(150, 100)}) {
      float mx = 0, sum = 0;
      for (int j = 4 * g; j < 4 * g + 4; ++j) {
        mx = std::max(mx, v.score[j].at(x, y, 0));
        sum += v.score[j].at(x, y, 0);
      }
      EXPECT_FLOAT_EQ(sq.score[g].at(x, y, 0), mx);
      EXPECT_NEAR(mean.score[g].at(x, y, 0), sum / 4, 1e-6);
    }
  }
  // The most likely placement picks the group's plane of largest total score.
  const ScoreVolume likely = SquashScores(lf, v, 2, SquashLambda::kMax);
  for (int g = 0; g < 2; ++g) {
    int best = 4 * g;
    double best_total = -1;
    for (int j = 4 * g; j < 4 * g + 4; ++j) {
      double t = 0;
      for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) t += v.score[j].at(x, y, 0);
      if (t > best_total) {
        best_total = t;
        best = j;
      }
    }
    EXPECT_DOUBLE_EQ(likely.inverse_depths[g], stack.inverse_depths[best]);
  }
  EXPECT_THROW(SquashScores(lf, v, 9, SquashLambda::kMax), std::invalid_argument);
  EXPECT_THROW(SquashScores(lf, v, 0, SquashLambda::kMax), std::invalid_argument);
  EXPECT_THROW(ColorCostFromString("median"), InputError);
}

// The rectified sweep's SIMD path (every homography a pure shift) against an independent per-pixel
// computation: RgbView samples of every voter at the shifted position and ColorSampleCost, for
// each cost and both filters, at pixels of the interior and of the edges.
TEST(ComputeScores, ShiftOnlyPathMatchesPerPixelSamples) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const int ref = lf.CentreCamera();
  const DesiredCamera reference = DesiredCamera::OfDataCamera(lf, ref);
  const PlaneStack stack = PlanesByDisparity(lf, 14.0, 2.0, 5);
  // 8-bit views in the encoded space are sampled from their codes, in linear light from floats.
  std::vector<RgbView> encoded_views, linear_views;
  for (size_t i = 0; i < lf.size(); ++i) {
    encoded_views.emplace_back(lf.camera(i).image, true);
    linear_views.emplace_back(lf.camera(i).image, false);
  }
  struct Case {
    ColorCost cost;
    double keep;
    CostSpace space = CostSpace::kEncoded;
  };
  // The trimmed cost about the centre keeps its ranks in 8, 14, 20, 27 or 40 registers by how
  // many of the 49 views it keeps (5, 10, 15, 25, 40): every size is checked.
  const Case cases[] = {{ColorCost::kVariance, 0.3},
                        {ColorCost::kTrimmedVariance, 0.1},
                        {ColorCost::kTrimmedVariance, 0.2},
                        {ColorCost::kTrimmedVariance, 0.3},
                        {ColorCost::kTrimmedVariance, 0.5},
                        {ColorCost::kTrimmedVariance, 0.8},
                        {ColorCost::kRobust, 0.3},
                        {ColorCost::kMedianAbsoluteDeviation, 0.3},
                        {ColorCost::kVariance, 0.3, CostSpace::kLinear},
                        {ColorCost::kTrimmedVariance, 0.3, CostSpace::kLinear}};
  for (const Case& cs : cases)
    for (SampleFilter filter : {SampleFilter::kBilinear, SampleFilter::kCubic})
      for (int centre : {-1, ref}) {
        const ColorCost cost = cs.cost;
        ScoreOptions o;
        o.cost = cost;
        o.filter = filter;
        o.centre_camera = centre;
        o.keep_fraction = cs.keep;
        o.space = cs.space;
        const std::vector<RgbView>& views =
            cs.space == CostSpace::kEncoded ? encoded_views : linear_views;
        const ScoreVolume v = ComputeScores(lf, reference, stack, o);
        // The same sweep with the voters' mean luminance (ScoreOptions::mean_luminance).
        std::vector<Image> mean(stack.size(), Image(v.width, v.height, 1));
        ScoreOptions om = o;
        om.mean_luminance = true;
        ComputeScoreRows(lf, reference, stack, om,
                         [&](int k, int y, const float*, const float*, const float* m) {
                           std::copy_n(m, v.width, &mean[k].at(0, y, 0));
                         });
        std::vector<Vec3f> samples;
        std::vector<float> scratch;
        int checked = 0;
        for (size_t k = 0; k < stack.size(); ++k)
          for (int y : {0, 1, 2, 7, 60, 118, 119})
            for (int x : {0, 1, 3, 40, 80, 157, 159}) {
              samples.clear();
              for (size_t i = 0; i < lf.size(); ++i) {
                const Mat3 H = PlaneInducedHomography(
                    lf.camera(i).projection, reference.projection(), stack.planes[k].plane());
                const Eigen::Vector3d p = H * Eigen::Vector3d(x, y, 1);
                Vec3f c;
                const bool ok = filter == SampleFilter::kCubic
                                    ? views[i].Bicubic(p.x() / p.z(), p.y() / p.z(), &c)
                                    : views[i].Bilerp(p.x() / p.z(), p.y() / p.z(), &c);
                if (ok) samples.push_back(c);
              }
              const Vec3f cc = centre >= 0 ? views[centre].At(x, y) : Vec3f::Zero();
              const float expect =
                  ColorSampleCost(samples, cost, o.keep_fraction, o.min_cameras, &scratch,
                                  centre >= 0 ? &cc : nullptr, o.tolerance);
              if (samples.empty()) {
                EXPECT_TRUE(std::isnan(mean[k].at(x, y, 0)));
              } else {
                Vec3f m = Vec3f::Zero();
                for (const Vec3f& c : samples) m += c;
                m /= static_cast<float>(samples.size());
                EXPECT_NEAR(mean[k].at(x, y, 0), 0.2126f * m[0] + 0.7152f * m[1] + 0.0722f * m[2],
                            2e-5)
                    << "mean luminance: " << ToString(cost) << " plane " << k << " at " << x << ","
                    << y;
              }
              const float got = v.cost[k].at(x, y, 0);
              if (std::isnan(expect)) {
                EXPECT_TRUE(std::isnan(got));
              } else {
                EXPECT_NEAR(got, expect, 2e-5 + 1e-3 * expect)
                    << ToString(cost) << " keep " << cs.keep << " space "
                    << static_cast<int>(cs.space) << " filter " << static_cast<int>(filter)
                    << " centre " << centre << " plane " << k << " at " << x << "," << y;
                EXPECT_NEAR(v.score[k].at(x, y, 0), ScoreFromCost(expect, o.tolerance), 2e-3);
              }
              ++checked;
            }
        EXPECT_EQ(checked, 5 * 49);
      }
}

// The mean luminance of the sweep is the image refocused on the plane through every voting
// camera with equal weights: the ray tracer's frame for the same plane and a box aperture wide
// enough to weight all 49 cameras alike (linear light, bilinear, in the central region where
// every camera sees the plane). Checked on the shift-only path and the per-pixel path (a tilted
// plane), for the variance (its own accumulators) and the trimmed cost (the extra sums).
TEST(ComputeScoreRows, MeanLuminanceIsTheRefocusedImage) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const DesiredCamera reference = DesiredCamera::OfDataCamera(lf, lf.CentreCamera());
  PlaneStack stack = PlanesByDisparity(lf, 3.0, 6.0, 3);
  const int w = reference.width(), h = reference.height();
  // The middle plane tilted a little about its (f, g) origin: not a pure shift.
  auto point = [&](double f, double g) {
    const Vec4 x = stack.planes[1].world_from_fg(f, g);
    return Vec3(x.head<3>() / x[3]);
  };
  const Vec3 a = point(0, 0), b = point(10, 0), c = point(0, 10);
  const Vec3 n = (b - a).cross(c - a).normalized();
  stack.planes.push_back(FocalPlane::ThroughPoints(a, b + 1.5 * n, c - 1.0 * n));
  for (ColorCost cost : {ColorCost::kVariance, ColorCost::kTrimmedVariance}) {
    ScoreOptions o;
    o.cost = cost;
    o.space = CostSpace::kLinear;
    o.filter = SampleFilter::kBilinear;
    o.centre_camera = lf.CentreCamera();
    o.keep_fraction = 0.3;
    o.mean_luminance = true;
    for (int part = 0; part < 2; ++part) {
      // part 0: the parallel planes (shift-only path); part 1: the tilted plane alone.
      PlaneStack sub;
      const size_t k0 = part == 0 ? 0 : 3, k1 = part == 0 ? 3 : 4;
      for (size_t k = k0; k < k1; ++k) sub.planes.push_back(stack.planes[k]);
      if (part == 0)
        sub.disparities.assign(stack.disparities.begin(), stack.disparities.end()),
            sub.inverse_depths.assign(stack.inverse_depths.begin(), stack.inverse_depths.end());
      std::vector<Image> mean(sub.size(), Image(w, h, 1));
      ComputeScoreRows(lf, reference, sub, o,
                       [&](int k, int y, const float*, const float*, const float* m) {
                         ASSERT_NE(m, nullptr);
                         std::copy_n(m, w, &mean[k].at(0, y, 0));
                       });
      for (size_t k = 0; k < sub.size(); ++k) {
        RenderSettings rs;
        rs.focal = sub.planes[k];
        rs.aperture = Aperture(ApertureShape::kBox, 8.0);  // offsets -3..3 of 7 cameras: all
        const Image frame = RenderRayTraced(lf, reference, rs).color;
        double worst = 0;
        int checked = 0;
        for (int y = h / 4; y < 3 * h / 4; ++y)
          for (int x = w / 4; x < 3 * w / 4; ++x) {
            const double expected = 0.2126 * frame.at(x, y, 0) + 0.7152 * frame.at(x, y, 1) +
                                    0.0722 * frame.at(x, y, 2);
            worst = std::max(worst, std::abs(mean[k].at(x, y, 0) - expected));
            ++checked;
          }
        EXPECT_GT(checked, 4000);
        EXPECT_LT(worst, 2e-4) << ToString(cost) << " part " << part << " plane " << k;
      }
    }
  }
  // Not asked for: no mean.
  ScoreOptions plain;
  ComputeScoreRows(
      lf, reference, PlanesByDisparity(lf, 3.0, 6.0, 2), plain,
      [&](int, int, const float*, const float*, const float* m) { EXPECT_EQ(m, nullptr); });
}

// ScoreOptions::deviation_window against its definition, computed here per pixel from the views:
// each voter's squared deviation from the centre camera's colour, replaced where the centre's
// texture is weak by the mean over the voter's valid deviations in the (2R + 1)^2 window (cut at
// the image), blended by the share (1 at a largest central difference of 1 code per pixel or
// less, 0 from 3 on); then the mean of the 30% (or 90%) smallest. On the shift-only path (parallel
// planes) and the per-pixel path (a tilted plane), with and without the focus cue's mean, for R = 1
// and 2, at pixels on the border, in weak texture and on edges. Also: R = 0 is the per-pixel cost,
// and the window changes the cost where the texture is weak.
TEST(ComputeScores, DeviationWindowAveragesDeviationsWhereTheTextureIsWeak) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const int ref = lf.CentreCamera();
  const DesiredCamera reference = DesiredCamera::OfDataCamera(lf, ref);
  const int w = reference.width(), h = reference.height();
  PlaneStack stack = PlanesByDisparity(lf, 3.0, 6.0, 2);
  auto point = [&](double f, double g) {
    const Vec4 x = stack.planes[1].world_from_fg(f, g);
    return Vec3(x.head<3>() / x[3]);
  };
  const Vec3 a = point(0, 0), b = point(10, 0), c = point(0, 10);
  const Vec3 n = (b - a).cross(c - a).normalized();
  const FocalPlane tilted = FocalPlane::ThroughPoints(a, b + 1.5 * n, c - 1.0 * n);
  std::vector<RgbView> views;
  for (size_t i = 0; i < lf.size(); ++i) views.emplace_back(lf.camera(i).image, true);
  // The share of the window at (x, y), from the centre view's codes.
  auto share = [&](int x, int y, float lo, float hi) {
    float g = 0;
    auto at = [&](int xx, int yy) {
      return views[ref].At(std::clamp(xx, 0, w - 1), std::clamp(yy, 0, h - 1));
    };
    for (int ch = 0; ch < 3; ++ch) {
      g = std::max(g, std::abs(at(x + 1, y)[ch] - at(x - 1, y)[ch]));
      g = std::max(g, std::abs(at(x, y + 1)[ch] - at(x, y - 1)[ch]));
    }
    g *= 0.5f * 255.0f;
    return hi > lo ? std::clamp((hi - g) / (hi - lo), 0.0f, 1.0f) : g <= lo ? 1.0f : 0.0f;
  };
  int weak = 0, strong = 0, changed = 0;
  // keep 0.9: 45 of 49 cameras, more than the insertion network's 40 ranks (the scalar ranking).
  // Gradients {0, 0}: only flat pixels are weak (a share of 1 or 0, no ramp).
  struct Case {
    int R;
    double keep;
    float lo = 1, hi = 3;
  };
  for (const Case cs : {Case{1, 0.3}, Case{2, 0.3}, Case{1, 0.9}, Case{1, 0.3, 0, 0}})
    for (int part = 0; part < 2; ++part)
      for (bool mean : {false, true}) {
        const int R = cs.R;
        PlaneStack sub;
        if (part == 0) {
          sub = stack;
        } else {
          sub.planes = {tilted};
        }
        ScoreOptions o;
        o.centre_camera = ref;
        o.keep_fraction = cs.keep;
        o.filter = SampleFilter::kCubic;
        o.deviation_window = R;
        o.window_gradient = {cs.lo, cs.hi};
        o.mean_luminance = mean;
        const ScoreVolume v = ComputeScores(lf, reference, sub, o);
        ScoreOptions per_pixel = o;
        per_pixel.deviation_window = 0;
        const ScoreVolume p = ComputeScores(lf, reference, sub, per_pixel);
        for (size_t k = 0; k < sub.size(); ++k) {
          std::vector<Mat3> H;
          for (size_t i = 0; i < lf.size(); ++i)
            H.push_back(PlaneInducedHomography(lf.camera(i).projection, reference.projection(),
                                               sub.planes[k].plane()));
          // Voter i's squared deviation at (x, y); NaN off its view.
          auto dev = [&](size_t i, int x, int y) {
            const Eigen::Vector3d q = H[i] * Eigen::Vector3d(x, y, 1);
            Vec3f col;
            if (!views[i].Bicubic(q.x() / q.z(), q.y() / q.z(), &col))
              return std::numeric_limits<float>::quiet_NaN();
            return (col - views[ref].At(x, y)).squaredNorm();
          };
          for (int y : {0, 1, 30, 59, 60, 90, 119})
            for (int x : {0, 2, 20, 41, 80, 121, 159}) {
              const float sh = share(x, y, cs.lo, cs.hi);
              std::vector<float> e;
              for (size_t i = 0; i < lf.size(); ++i) {
                const float own = dev(i, x, y);
                if (std::isnan(own)) continue;
                double sum = 0;
                int count = 0;
                for (int yy = std::max(0, y - R); yy <= std::min(h - 1, y + R); ++yy)
                  for (int xx = std::max(0, x - R); xx <= std::min(w - 1, x + R); ++xx)
                    if (const float d = dev(i, xx, yy); !std::isnan(d)) {
                      sum += d;
                      ++count;
                    }
                e.push_back(own + sh * (static_cast<float>(sum / count) - own));
              }
              std::sort(e.begin(), e.end());
              const size_t keep = std::clamp<size_t>(
                  static_cast<size_t>(std::ceil(cs.keep * e.size())), 1, e.size());
              float expect = std::numeric_limits<float>::quiet_NaN();
              if (e.size() >= 2) {
                expect = 0;
                for (size_t i = 0; i < keep; ++i) expect += e[i];
                expect /= static_cast<float>(keep);
              }
              const float got = v.cost[k].at(x, y, 0);
              if (std::isnan(expect)) {
                EXPECT_TRUE(std::isnan(got));
                continue;
              }
              EXPECT_NEAR(got, expect, 2e-6 + 1e-3 * expect)
                  << "R " << R << " keep " << cs.keep << " part " << part << " plane " << k
                  << " at " << x << "," << y;
              (sh > 0 ? weak : strong) += 1;
              if (sh > 0 && std::abs(got - p.cost[k].at(x, y, 0)) > 1e-3 * expect + 1e-7) ++changed;
              if (sh == 0) EXPECT_NEAR(got, p.cost[k].at(x, y, 0), 1e-5 * expect) << x << "," << y;
            }
        }
      }
  // Both kinds of pixel were checked, and the window did change the weak ones.
  EXPECT_GT(weak, 20);
  EXPECT_GT(strong, 20);
  EXPECT_GT(changed, weak / 2);
  ScoreOptions bad;
  bad.centre_camera = ref;
  bad.deviation_window = kMaxDeviationWindow + 1;
  EXPECT_THROW(ComputeScores(lf, reference, stack, bad), std::invalid_argument);
  bad.deviation_window = 1;
  bad.window_gradient = {3.0, 1.0};
  EXPECT_THROW(ComputeScores(lf, reference, stack, bad), std::invalid_argument);
}

}  // namespace
}  // namespace drlf
