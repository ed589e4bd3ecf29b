#include "drlf/analysis/depth_from_focus.h"

#include <opencv2/core.hpp>
#include <opencv2/ximgproc/weighted_median_filter.hpp>

#include <cmath>
#include <limits>

#include "drlf/analysis/sampling.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::pair<double, double> DefaultDisparityRange(const LightField& lf) {
  if (!lf.depth_range)
    ThrowInputError(
        "the light field does not know its depth range: give the disparity range to sweep");
  const DisparityModel& dm = lf.disparity_model();
  const double a = dm.DisparityFromDepth(lf.depth_range->first),
               b = dm.DisparityFromDepth(lf.depth_range->second);
  const double margin = 0.1 * std::abs(a - b);
  return a > b ? std::pair(a + margin, b - margin) : std::pair(a - margin, b + margin);
}

}  // namespace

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
  cv::ximgproc::weightedMedianFilter(guide8, src, filtered, radius, sigma);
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
  const auto range = options.disparity_range ? *options.disparity_range : DefaultDisparityRange(lf);
  if (!(range.first != range.second)) ThrowInvalidArgument("DepthFromFocus: empty disparity range");

  DepthMap out;
  out.planes = PlanesByDisparity(lf, range.first, range.second, options.planes);
  const DesiredCamera reference = DesiredCamera::OfDataCamera(lf, view);
  ScoreOptions score_options = options.scores;
  if (options.centre_on_view && score_options.centre_camera < 0) score_options.centre_camera = view;
  ScoreVolume volume = ComputeScores(lf, reference, out.planes, score_options);
  AggregateCosts(&volume, lf.camera(view).image, options.aggregation, options.scores.tolerance);
  Image disparity = DisparityFromCosts(volume, options.refine, &out.confidence);

  if (options.median_radius > 0)
    WeightedMedianFilter(&disparity, lf.camera(view).image, options.median_radius,
                         options.median_sigma,
                         static_cast<float>(0.5 * (range.first + range.second)));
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
