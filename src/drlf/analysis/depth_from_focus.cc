#include "drlf/analysis/depth_from_focus.h"

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/weighted_median_filter.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>

#include "drlf/analysis/depth_kernels.h"
#include "drlf/analysis/sampling.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/lightfield/disparity_range.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/util/buffer_allocator.h"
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

std::pair<double, double> SuggestedDepthSweep(const LightField& lf) {
  const FocusRange r = SuggestFocusRange(lf);
  const double m = 0.1 * std::abs(r.near_disparity - r.far_disparity);
  const bool up = r.near_disparity > r.far_disparity;
  return std::pair(r.near_disparity + (up ? m : -m), r.far_disparity - (up ? m : -m));
}

void ValidateDepthOptions(const DepthOptions& o) {
  kDepthPlanesSpec.Check(o.planes);
  if (o.disparity_range) {
    const auto [a, b] = *o.disparity_range;
    if (!(kDepthDisparitySpec.Accepts(a) && kDepthDisparitySpec.Accepts(b) && a != b))
      ThrowParameterError("disparity_range", "{} (two different ones), got {} .. {}",
                          kDepthDisparitySpec.Expected(), a, b);
  }
  kKeepFractionSpec.Check(o.scores.keep_fraction, "scores.keep_fraction");
  kToleranceSpec.Check(o.scores.tolerance, "scores.tolerance");
  kDeviationWindowSpec.Check(o.scores.deviation_window);
  kAggregationRadiusSpec.Check(o.aggregation.radius);
  if (o.median_radius != -1) kMedianRadiusSpec.Check(o.median_radius);
  kMedianKeepSpec.Check(o.median_keep_steps);
  kSgmPenaltySpec.Check(o.sgm.p1, "sgm.p1");
  kSgmPenaltySpec.Check(o.sgm.p2, "sgm.p2");
  kFocusWeightSpec.Check(o.focus_weight);
  if (o.focus_weight > 0 && o.method != DepthMethod::kSemiGlobal)
    ThrowParameterError("focus_weight", "the focus cue needs the sgm method");
  kFocusRadiusSpec.Check(o.focus_radius);
}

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
  const float inv_r = static_cast<float>(1.0 / (2.0 * o.residual_sigma * o.residual_sigma));
  const int R = o.radius;
  ParallelFor(0, H, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    const int side = 2 * R + 1;
    // Per tap of the window (only the taps inside the image with a finite disparity): its colour
    // distance, confidence, colour-and-confidence weight, disparity and offsets. Padded for the
    // SIMD sums (depth_kernels.h), the weights with zeros.
    const size_t cap = static_cast<size_t>(side) * side + depth::kPadFloats;
    std::vector<float> e2(cap, 0.0f), ct(cap, 0.0f), wc(cap, 0.0f), dt(cap, 0.0f), ut(cap, 0.0f),
        vt(cap, 0.0f);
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
          e2[taps] = er * er + eg * eg + eb * eb;
          ct[taps] = conf[i];
          dt[taps] = d;
          ut[taps] = static_cast<float>(u);
          vt[taps] = static_cast<float>(v);
          ++taps;
        }
      }
      depth::WeightedNegExp(ct.data(), e2.data(), taps, inv_c, wc.data());
      std::fill_n(wc.begin() + taps, depth::kPadFloats, 0.0f);
      // Colour and confidence weights, then a weighted least-squares plane d = a + b u + c v
      // (u, v offsets from the pixel), refit once with residual weights (robust to the other side
      // of a depth edge). The normal equations' six sums and three right-hand sides.
      double a = d0, b = 0, c = 0;
      for (int iter = 0; iter < 2; ++iter) {
        double m[9];
        depth::PlaneFitSums(wc.data(), dt.data(), ut.data(), vt.data(), taps, static_cast<float>(a),
                            static_cast<float>(b), static_cast<float>(c), inv_r, m);
        const double s1 = m[0], su = m[1], sv = m[2], suu = m[3], suv = m[4], svv = m[5], sd = m[6],
                     sdu = m[7], sdv = m[8];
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

std::string ToString(DepthMethod m) { return std::string(kDepthMethodNames.Name(m)); }

DepthMethod DepthMethodFromString(const std::string& s) {
  return kDepthMethodNames.Parse(s, "method");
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

Image FocusMeasure(const Image& refocused, int radius) {
  if (refocused.channels() != 1 || refocused.format() != PixelFormat::kF32)
    ThrowInvalidArgument("FocusMeasure: expected a one-channel float image");
  const int W = refocused.width(), H = refocused.height();
  Image out(W, H, 1);
  if (W == 0 || H == 0) return out;
  cv::Mat lum(H, W, CV_32F, const_cast<float*>(refocused.data<float>()));
  // Pixels with no votes (NaN) and their neighbours carry no gradient.
  cv::Mat invalid(H, W, CV_8U), l(H, W, CV_32F);
  bool holes = false;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float v = lum.at<float>(y, x);
      const bool hole = !std::isfinite(v);
      invalid.at<uint8_t>(y, x) = hole ? 255 : 0;
      l.at<float>(y, x) = hole ? 0.0f : v;
      holes = holes || hole;
    }
  cv::Mat gx, gy;
  cv::Sobel(l, gx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::Sobel(l, gy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::Mat energy = gx.mul(gx) + gy.mul(gy);
  if (holes) {
    cv::dilate(invalid, invalid, cv::Mat());
    energy.setTo(0.0f, invalid);
  }
  cv::Mat dst(H, W, CV_32F, out.data<float>());
  if (radius > 0)
    cv::boxFilter(energy, dst, CV_32F, cv::Size(2 * radius + 1, 2 * radius + 1), cv::Point(-1, -1),
                  true, cv::BORDER_REFLECT);
  else
    energy.copyTo(dst);
  return out;
}

void AddFocusCue(CostVolume* volume, const float* refocused, double weight, int radius) {
  const int W = volume->width, H = volume->height, D = volume->planes;
  const size_t plane_values = static_cast<size_t>(W) * H;
  // Each plane's focus measure, then per pixel its share of the pixel's sharpest plane.
  Buffer<float> energy = AllocateBuffer<float>(plane_values * D);
  ParallelFor(0, D, [&](int64_t k) {
    Image lum(W, H, 1);
    std::copy_n(refocused + k * plane_values, plane_values, lum.data<float>());
    const Image e = FocusMeasure(lum, radius);
    std::copy_n(e.data<float>(), plane_values, energy.get() + k * plane_values);
  });
  const float a = static_cast<float>(weight);
  ParallelFor(0, H, [&](int64_t yy) {
    for (int x = 0; x < W; ++x) {
      const size_t i = static_cast<size_t>(yy) * W + x;
      float best = 0;
      for (int k = 0; k < D; ++k) best = std::max(best, energy[k * plane_values + i]);
      float* c = &volume->cost[i * D];
      // No texture anywhere: the cue says nothing (the same cost on every plane).
      const float inv = best > 1e-12f ? 1.0f / best : 0.0f;
      for (int k = 0; k < D; ++k) {
        const float focus_cost = best > 1e-12f ? 1.0f - energy[k * plane_values + i] * inv : 1.0f;
        c[k] = (1.0f - a) * c[k] + a * focus_cost;
      }
    }
  });
}

DepthMap DepthFromFocus(const LightField& lf, const DepthOptions& options) {
  if (options.planes < 3) ThrowInvalidArgument("DepthFromFocus: need >= 3 planes");
  if (!(options.focus_weight >= 0 && options.focus_weight <= 1))
    ThrowInvalidArgument("DepthFromFocus: focus_weight must be in [0, 1], got {}",
                         options.focus_weight);
  if (!(options.median_keep_steps >= 0 && std::isfinite(options.median_keep_steps)))
    ThrowInvalidArgument("DepthFromFocus: median_keep_steps must be >= 0, got {}",
                         options.median_keep_steps);
  if (options.focus_radius < 0 || options.focus_radius > 64)
    ThrowInvalidArgument("DepthFromFocus: focus_radius must be in [0, 64], got {}",
                         options.focus_radius);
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
  const Image& guide = lf.camera(view).image;
  const bool aggregate =
      options.aggregation.kind != CostAggregation::Kind::kNone && options.aggregation.radius > 0;
  Image disparity;
  if (options.method == DepthMethod::kSemiGlobal) {
    // Matching cost 1 - sigma in [0, 1] (1 where nothing votes), pixel-major for the paths.
    CostVolume cv;
    cv.width = reference.width();
    cv.height = reference.height();
    cv.planes = static_cast<int>(out.planes.size());
    cv.cost.resize(static_cast<size_t>(cv.width) * cv.height * cv.planes);
    auto store = [&](int k, int y, const float* score) {
      float* c = &cv.cost[static_cast<size_t>(y) * cv.width * cv.planes + k];
      for (int x = 0; x < cv.width; ++x) c[static_cast<size_t>(x) * cv.planes] = 1.0f - score[x];
    };
    // The focus cue (Chapter 10): each plane's refocused luminance, plane-major.
    const bool focus = options.focus_weight > 0;
    const size_t plane_values = static_cast<size_t>(cv.width) * cv.height;
    Buffer<float> refocused;
    if (focus) {
      refocused = AllocateBuffer<float>(plane_values * cv.planes);
      score_options.mean_luminance = true;
    }
    auto keep_mean = [&](int k, int y, const float* mean) {
      if (focus) std::copy_n(mean, cv.width, &refocused[k * plane_values + y * cv.width]);
    };
    if (aggregate) {
      // The slices, for the window aggregation.
      ScoreVolume volume;
      volume.width = cv.width;
      volume.height = cv.height;
      volume.planes = out.planes.planes;
      volume.cost.resize(cv.planes);
      volume.score.resize(cv.planes);
      ParallelFor(0, 2 * static_cast<int64_t>(cv.planes), [&](int64_t i) {
        (i < cv.planes ? volume.cost[i] : volume.score[i - cv.planes]) =
            Image(cv.width, cv.height, 1);
      });
      ComputeScoreRows(lf, reference, out.planes, score_options,
                       [&](int k, int y, const float* cost, const float* score, const float* mean) {
                         std::copy_n(cost, cv.width, &volume.cost[k].at(0, y, 0));
                         std::copy_n(score, cv.width, &volume.score[k].at(0, y, 0));
                         keep_mean(k, y, mean);
                       });
      AggregateCosts(&volume, guide, options.aggregation, options.scores.tolerance);
      ParallelFor(0, cv.height, [&](int64_t y) {
        for (int k = 0; k < cv.planes; ++k)
          store(k, static_cast<int>(y), &volume.score[k].at(0, static_cast<int>(y), 0));
      });
    } else {
      // Straight from the sweep's rows: no per-plane slices.
      ComputeScoreRows(lf, reference, out.planes, score_options,
                       [&](int k, int y, const float*, const float* score, const float* mean) {
                         store(k, y, score);
                         keep_mean(k, y, mean);
                       });
    }
    if (focus) AddFocusCue(&cv, refocused.get(), options.focus_weight, options.focus_radius);
    const CostVolume aggregated = SemiGlobalAggregate(cv, guide, options.sgm);
    cv = CostVolume();  // free the matching costs
    disparity = DisparityFromCostVolume(aggregated, out.planes.disparities, options.refine,
                                        &out.confidence);
  } else {
    if (options.focus_weight > 0)
      ThrowInvalidArgument("DepthFromFocus: the focus cue needs the semi-global method");
    ScoreVolume volume = ComputeScores(lf, reference, out.planes, score_options);
    AggregateCosts(&volume, guide, options.aggregation, options.scores.tolerance);
    disparity = DisparityFromCosts(volume, options.refine, &out.confidence);
  }
  const int median_radius = options.median_radius >= 0                   ? options.median_radius
                            : options.method == DepthMethod::kSemiGlobal ? 4
                                                                         : 12;
  const double plane_step = std::abs(range.first - range.second) / (options.planes - 1);
  if (median_radius > 0) {
    const bool keep_inliers =
        options.method == DepthMethod::kSemiGlobal && options.median_keep_steps > 0;
    Image own;
    if (keep_inliers) own = disparity;
    WeightedMedianFilter(&disparity, guide, median_radius, options.median_sigma,
                         static_cast<float>(0.5 * (range.first + range.second)));
    if (keep_inliers) {
      const float keep = static_cast<float>(options.median_keep_steps * plane_step);
      ParallelFor(0, own.height(), [&](int64_t y) {
        for (int x = 0; x < own.width(); ++x) {
          const float d = own.at(x, static_cast<int>(y), 0);
          float& m = disparity.at(x, static_cast<int>(y), 0);
          if (std::isfinite(d) && std::abs(d - m) <= keep) m = d;
        }
      });
    }
  }
  if (options.method == DepthMethod::kSemiGlobal && options.plane_fit.radius > 0) {
    PlaneFitOptions pf = options.plane_fit;
    pf.residual_sigma *= plane_step;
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

CameraDepthMaps CameraDepthsFromFocus(const LightField& lf) {
  DepthOptions options;
  options.view = lf.CentreCamera();
  options.disparity_range = SuggestedDepthSweep(lf);
  const DepthMap map = DepthFromFocus(lf, options);
  const DataCamera& ref = lf.camera(options.view);
  // Along the reference camera's principal axis: camera-space z (NaN at or beyond infinity).
  const Image z = DepthMapSurface::FromDisparity(lf, ref.projection, map.disparity).depth();
  return CameraDepthsFromOneMap(lf, options.view, z,
                                fmt::format("depth from focus of camera {}", ref.name));
}

}  // namespace drlf
