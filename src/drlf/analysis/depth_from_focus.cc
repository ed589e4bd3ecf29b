#include "drlf/analysis/depth_from_focus.h"

#include <opencv2/core.hpp>
#include <opencv2/ximgproc/weighted_median_filter.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>

#include "drlf/analysis/sampling.h"
#include "drlf/lightfield/disparity_range.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::pair<double, double> DefaultDisparityRange(const LightField& lf, int view) {
  if (!lf.depth_range) {
    // No stated range: the one estimated from the data, widened by 10% of its span.
    const auto e = EstimateDisparityRange(lf, view);
    if (!e)
      ThrowInputError(
          "the light field states no depth range and too few points match between its outermost "
          "views to estimate one: give the disparity range to sweep");
    const double a = e->near_disparity, b = e->far_disparity;
    const double margin = std::max(0.1 * std::abs(a - b), 1e-3);
    return a > b ? std::pair(a + margin, b - margin) : std::pair(a - margin, b + margin);
  }
  const DisparityModel& dm = lf.disparity_model();
  const double a = dm.DisparityFromDepth(lf.depth_range->first),
               b = dm.DisparityFromDepth(lf.depth_range->second);
  const double margin = 0.1 * std::abs(a - b);
  return a > b ? std::pair(a + margin, b - margin) : std::pair(a - margin, b + margin);
}

}  // namespace

void LocalPlaneFit(Image* disparity, const Image& confidence, const Image& guide,
                   const PlaneFitOptions& o) {
  const int W = disparity->width(), H = disparity->height();
  if (guide.width() != W || guide.height() != H || confidence.width() != W ||
      confidence.height() != H)
    ThrowInvalidArgument("LocalPlaneFit: disparity, confidence and guide sizes differ");
  if (o.radius <= 0) return;
  // Planar copies: the guide's encoded colours, the disparity and the confidence.
  const RgbView rgb(guide, /*encoded=*/true);
  const size_t N = static_cast<size_t>(W) * H;
  std::vector<float> gr(N), gg(N), gb(N), din(N), conf(N);
  ParallelFor(0, H, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    for (int x = 0; x < W; ++x) {
      const size_t i = static_cast<size_t>(y) * W + x;
      const Vec3f c = rgb.At(x, y);
      gr[i] = c[0];
      gg[i] = c[1];
      gb[i] = c[2];
      din[i] = disparity->at(x, y, 0);
      conf[i] = confidence.at(x, y, 0);
    }
  });
  const float inv_c = static_cast<float>(1.0 / (2.0 * o.colour_sigma * o.colour_sigma));
  const double inv_r = 1.0 / (2.0 * o.residual_sigma * o.residual_sigma);
  const int R = o.radius;
  ParallelFor(0, H, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    const int side = 2 * R + 1;
    // Per tap of the window: its colour-and-confidence weight, disparity and offsets (only the
    // taps inside the image with a finite disparity).
    std::vector<double> wc(side * side), dt(side * side);
    std::vector<int> ut(side * side), vt(side * side);
    for (int x = 0; x < W; ++x) {
      const size_t i0 = static_cast<size_t>(y) * W + x;
      const float d0 = din[i0];
      if (!std::isfinite(d0)) continue;
      int taps = 0;
      for (int v = -R; v <= R; ++v) {
        const int yv = y + v;
        if (yv < 0 || yv >= H) continue;
        for (int u = -R; u <= R; ++u) {
          const int xx = x + u;
          if (xx < 0 || xx >= W) continue;
          const size_t i = static_cast<size_t>(yv) * W + xx;
          const float d = din[i];
          if (!std::isfinite(d)) continue;
          const float er = gr[i] - gr[i0], eg = gg[i] - gg[i0], eb = gb[i] - gb[i0];
          wc[taps] = conf[i] * std::exp(-(er * er + eg * eg + eb * eb) * inv_c);
          dt[taps] = d;
          ut[taps] = u;
          vt[taps] = v;
          ++taps;
        }
      }
      // Colour and confidence weights, then a weighted least-squares plane d = a + b u + c v
      // (u, v offsets from the pixel), refit once with residual weights (robust to the other side
      // of a depth edge). The normal equations' six sums and three right-hand sides.
      double a = d0, b = 0, c = 0;
      for (int iter = 0; iter < 2; ++iter) {
        double s1 = 0, su = 0, sv = 0, suu = 0, suv = 0, svv = 0, sd = 0, sdu = 0, sdv = 0;
        for (int t = 0; t < taps; ++t) {
          const double u = ut[t], v = vt[t], d = dt[t];
          const double r = d - (a + b * u + c * v);
          const double w = wc[t] * std::exp(-r * r * inv_r);
          if (!(w > 1e-12)) continue;
          const double wu = w * u, wv = w * v, wd = w * d;
          s1 += w;
          su += wu;
          sv += wv;
          suu += wu * u;
          suv += wu * v;
          svv += wv * v;
          sd += wd;
          sdu += wd * u;
          sdv += wd * v;
        }
        Eigen::Matrix3d A;
        A << s1, su, sv, su, suu, suv, sv, suv, svv;
        if (std::abs(A.determinant()) < 1e-9 * std::pow(A(0, 0), 3) || !(A(0, 0) > 0)) break;
        const Eigen::Vector3d sol = A.ldlt().solve(Eigen::Vector3d(sd, sdu, sdv));
        if (!sol.allFinite()) break;
        a = sol[0];
        b = sol[1];
        c = sol[2];
      }
      disparity->at(x, y, 0) = static_cast<float>(a);
    }
  });
}

std::string ToString(DepthMethod m) {
  switch (m) {
    case DepthMethod::kSemiGlobal: return "sgm";
    case DepthMethod::kWinnerTakeAll: return "wta";
  }
  return "?";
}

DepthMethod DepthMethodFromString(const std::string& s) {
  if (s == "sgm") return DepthMethod::kSemiGlobal;
  if (s == "wta") return DepthMethod::kWinnerTakeAll;
  ThrowInputError("depth method '{}': expected sgm or wta", s);
}

Image DisparityFromCostVolume(const CostVolume& volume, const std::vector<double>& disparities,
                              bool refine, Image* confidence) {
  const int n = volume.planes;
  if (static_cast<int>(disparities.size()) != n || n < 1)
    ThrowInvalidArgument("DisparityFromCostVolume: {} disparities for {} planes",
                         disparities.size(), n);
  const double step = n > 1 ? disparities[1] - disparities[0] : 0.0;
  Image disparity(volume.width, volume.height, 1);
  if (confidence) *confidence = Image(volume.width, volume.height, 1);
  ParallelFor(0, volume.height, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    for (int x = 0; x < volume.width; ++x) {
      const float* c = &volume.cost[(static_cast<size_t>(y) * volume.width + x) * n];
      int best = 0;
      for (int k = 1; k < n; ++k)
        if (c[k] < c[best]) best = k;
      double d = disparities[best];
      if (refine && best > 0 && best < n - 1) {
        const double cm = c[best - 1], c0 = c[best], cp = c[best + 1];
        const double curvature = cm - 2.0 * c0 + cp;
        if (curvature > 0) d += step * std::clamp(0.5 * (cm - cp) / curvature, -0.5, 0.5);
      }
      disparity.at(x, y, 0) = static_cast<float>(d);
      if (confidence) {
        float second = std::numeric_limits<float>::infinity();
        for (int k = 0; k < n; ++k)
          if (std::abs(k - best) > 1) second = std::min(second, c[k]);
        confidence->at(x, y, 0) = std::isfinite(second) && second > 0
                                      ? std::clamp(1.0f - c[best] / second, 0.0f, 1.0f)
                                      : 0.0f;
      }
    }
  });
  return disparity;
}

Image DisparityFromCosts(const ScoreVolume& volume, bool refine, Image* confidence) {
  const int n = static_cast<int>(volume.size());
  if (volume.disparities.size() != volume.size() || n < 1)
    ThrowInvalidArgument("DisparityFromCosts: the volume's planes carry no disparities");
  const double step = n > 1 ? volume.disparities[1] - volume.disparities[0] : 0.0;
  Image disparity(volume.width, volume.height, 1);
  if (confidence) *confidence = Image(volume.width, volume.height, 1);
  ParallelFor(0, volume.height, [&](int64_t y) {
    for (int x = 0; x < volume.width; ++x) {
      int best = -1;
      float best_cost = std::numeric_limits<float>::infinity();
      for (int k = 0; k < n; ++k) {
        const float c = volume.cost[k].at(x, static_cast<int>(y), 0);
        if (c < best_cost) {  // NaN never wins
          best_cost = c;
          best = k;
        }
      }
      if (best < 0) {
        disparity.at(x, y, 0) = kNaN;
        if (confidence) confidence->at(x, y, 0) = 0;
        continue;
      }
      double d = volume.disparities[best];
      if (refine && best > 0 && best < n - 1) {
        // Vertex of the parabola through (k-1, k, k+1): the sub-plane minimum of the cost.
        const double cm = volume.cost[best - 1].at(x, y, 0), cp = volume.cost[best + 1].at(x, y, 0);
        const double curvature = cm - 2.0 * best_cost + cp;
        if (std::isfinite(cm) && std::isfinite(cp) && curvature > 0)
          d += step * std::clamp(0.5 * (cm - cp) / curvature, -0.5, 0.5);
      }
      disparity.at(x, y, 0) = static_cast<float>(d);
      if (confidence) confidence->at(x, y, 0) = volume.score[best].at(x, y, 0);
    }
  });
  return disparity;
}

void WeightedMedianFilter(Image* disparity, const Image& guide, int radius, double sigma,
                          float fallback) {
  if (guide.width() != disparity->width() || guide.height() != disparity->height())
    ThrowInvalidArgument("WeightedMedianFilter: guide and disparity sizes differ");
  // Edge-aware weighted median (Chapter 10 leaves the regulariser open; this one keeps depth
  // discontinuities on colour edges and removes the isolated wrong winners of WTA).
  cv::Mat guide8;
  EncodedRgbMat(guide).convertTo(guide8, CV_8UC3, 255.0);
  cv::Mat src(disparity->height(), disparity->width(), CV_32F, disparity->data<float>());
  for (int i = 0; i < src.rows * src.cols; ++i)
    if (!std::isfinite(src.ptr<float>()[i])) src.ptr<float>()[i] = fallback;
  cv::Mat filtered;
  // OpenCV clusters a colour guide's values with k-means++ seeded from the calling thread's
  // cv::theRNG(), whose state every call advances: without a fixed seed the second filter of a
  // process differs from the first (by up to 2 px of disparity). Seed it, and give the caller's
  // generator back afterwards.
  const cv::RNG saved = cv::theRNG();
  cv::theRNG() = cv::RNG(0x5eed);
  try {
    cv::ximgproc::weightedMedianFilter(guide8, src, filtered, radius, sigma);
  } catch (...) {
    cv::theRNG() = saved;
    throw;
  }
  cv::theRNG() = saved;
  filtered.copyTo(src);
}

Image DepthFromDisparity(const LightField& lf, const Image& disparity) {
  Image depth(disparity.width(), disparity.height(), 1);
  const DisparityModel& dm = lf.disparity_model();
  for (int y = 0; y < disparity.height(); ++y)
    for (int x = 0; x < disparity.width(); ++x) {
      const double d = disparity.at(x, y, 0);
      const double q = dm.InverseDistanceFromDisparity(d);
      float z = kNaN;
      if (std::isfinite(d) && q > 0) z = static_cast<float>(1.0 / q);
      if (std::isfinite(d) && q == 0) z = std::numeric_limits<float>::infinity();
      depth.at(x, y, 0) = z;
    }
  return depth;
}

DepthMap DepthFromFocus(const LightField& lf, const DepthOptions& options) {
  if (options.planes < 3) ThrowInvalidArgument("DepthFromFocus: need >= 3 planes");
  const int view = options.view < 0 ? lf.CentreCamera() : options.view;
  if (view >= static_cast<int>(lf.size()))
    ThrowInvalidArgument("DepthFromFocus: no camera {}", view);
  const auto range =
      options.disparity_range ? *options.disparity_range : DefaultDisparityRange(lf, view);
  if (!(range.first != range.second)) ThrowInvalidArgument("DepthFromFocus: empty disparity range");

  DepthMap out;
  out.planes = PlanesByDisparity(lf, range.first, range.second, options.planes);
  const DesiredCamera reference = DesiredCamera::OfDataCamera(lf, view);
  ScoreOptions score_options = options.scores;
  if (options.centre_on_view && score_options.centre_camera < 0) score_options.centre_camera = view;
  ScoreVolume volume = ComputeScores(lf, reference, out.planes, score_options);
  const Image& guide = lf.camera(view).image;
  AggregateCosts(&volume, guide, options.aggregation, options.scores.tolerance);
  Image disparity;
  if (options.method == DepthMethod::kSemiGlobal) {
    // Matching cost 1 - sigma in [0, 1] (1 where nothing votes), pixel-major for the paths.
    CostVolume cv;
    cv.width = volume.width;
    cv.height = volume.height;
    cv.planes = static_cast<int>(volume.size());
    cv.cost.resize(static_cast<size_t>(cv.width) * cv.height * cv.planes);
    ParallelFor(0, cv.height, [&](int64_t y) {
      for (int k = 0; k < cv.planes; ++k) {
        const float* s = &volume.score[k].at(0, static_cast<int>(y), 0);
        float* c = &cv.cost[static_cast<size_t>(y) * cv.width * cv.planes + k];
        for (int x = 0; x < cv.width; ++x) c[static_cast<size_t>(x) * cv.planes] = 1.0f - s[x];
      }
    });
    volume = ScoreVolume();  // free the slices
    const CostVolume aggregated = SemiGlobalAggregate(cv, guide, options.sgm);
    disparity = DisparityFromCostVolume(aggregated, out.planes.disparities, options.refine,
                                        &out.confidence);
  } else {
    disparity = DisparityFromCosts(volume, options.refine, &out.confidence);
  }
  const int median_radius = options.median_radius >= 0                   ? options.median_radius
                            : options.method == DepthMethod::kSemiGlobal ? 4
                                                                         : 12;
  if (median_radius > 0)
    WeightedMedianFilter(&disparity, guide, median_radius, options.median_sigma,
                         static_cast<float>(0.5 * (range.first + range.second)));
  if (options.method == DepthMethod::kSemiGlobal && options.plane_fit.radius > 0) {
    PlaneFitOptions pf = options.plane_fit;
    pf.residual_sigma *= std::abs(range.first - range.second) / (options.planes - 1);
    LocalPlaneFit(&disparity, out.confidence, guide, pf);
  }
  out.depth = DepthFromDisparity(lf, disparity);
  out.disparity = std::move(disparity);
  return out;
}

DisparityErrors EvaluateDisparity(const Image& estimate, const Image& truth, double threshold,
                                  int border) {
  if (estimate.width() != truth.width() || estimate.height() != truth.height())
    ThrowInputError("disparity map is {}x{} but the ground truth is {}x{}", estimate.width(),
                    estimate.height(), truth.width(), truth.height());
  DisparityErrors e;
  size_t bad = 0, finite = 0;
  double sq = 0;
  for (int y = border; y < truth.height() - border; ++y)
    for (int x = border; x < truth.width() - border; ++x) {
      const double t = truth.LinearAt(x, y, 0), d = estimate.LinearAt(x, y, 0);
      ++e.pixels;
      if (!std::isfinite(t) || !std::isfinite(d)) {
        ++bad;
        continue;
      }
      const double err = d - t;
      bad += std::abs(err) > threshold;
      sq += err * err;
      ++finite;
    }
  if (e.pixels == 0) ThrowInputError("disparity map is smaller than its {}-pixel border", border);
  e.bad_pixel_percent = 100.0 * bad / e.pixels;
  e.mse_x100 = finite ? 100.0 * sq / finite : std::numeric_limits<double>::infinity();
  return e;
}

}  // namespace drlf
