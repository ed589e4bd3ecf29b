#include "drlf/analysis/scores.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edge_filter.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "drlf/analysis/sampling.h"
#include "drlf/image/color.h"
#include "drlf/math/homography.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"
#include "drlf/util/progress.h"

namespace drlf {

double PlaneStack::depth(size_t k) const {
  const double q = inverse_depths.at(k);
  return q == 0 ? std::numeric_limits<double>::infinity() : 1.0 / q;
}

PlaneStack PlanesByInverseDepth(const LightField& lf, const std::vector<double>& inverse_depths) {
  PlaneStack s;
  const DisparityModel& dm = lf.disparity_model();
  for (double q : inverse_depths) {
    if (!std::isfinite(q)) ThrowInvalidArgument("plane stack: inverse depth {} is not finite", q);
    const double d = dm.DisparityFromInverseDistance(q);
    s.planes.push_back(FocalPlane::AtDisparity(lf, d));
    s.disparities.push_back(d);
    s.inverse_depths.push_back(q);
  }
  return s;
}

PlaneStack PlanesByDisparity(const LightField& lf, double d_near, double d_far, int count) {
  if (count < 1) ThrowInvalidArgument("plane stack: count must be >= 1, got {}", count);
  if (!std::isfinite(d_near) || !std::isfinite(d_far))
    ThrowInvalidArgument("plane stack: disparities must be finite");
  const DisparityModel& dm = lf.disparity_model();
  std::vector<double> q(count);
  for (int k = 0; k < count; ++k) {
    const double d = count == 1 ? d_near : d_near + (d_far - d_near) * k / (count - 1.0);
    q[k] = dm.InverseDistanceFromDisparity(d);
  }
  return PlanesByInverseDepth(lf, q);
}

PlaneStack PlanesByDepth(const LightField& lf, double z_near, double z_far, int count) {
  if (count < 1) ThrowInvalidArgument("plane stack: count must be >= 1, got {}", count);
  if (!(z_near > 0) || !(z_far > 0))
    ThrowInvalidArgument("plane stack: depths must be positive, got {} and {}", z_near, z_far);
  const double q0 = 1.0 / z_near, q1 = std::isinf(z_far) ? 0.0 : 1.0 / z_far;
  std::vector<double> q(count);
  for (int k = 0; k < count; ++k) q[k] = count == 1 ? q0 : q0 + (q1 - q0) * k / (count - 1.0);
  return PlanesByInverseDepth(lf, q);
}

std::string ToString(ColorCost c) {
  switch (c) {
    case ColorCost::kVariance: return "variance";
    case ColorCost::kTrimmedVariance: return "trimmed";
    case ColorCost::kMedianAbsoluteDeviation: return "mad";
  }
  return "?";
}

ColorCost ColorCostFromString(const std::string& s) {
  if (s == "variance") return ColorCost::kVariance;
  if (s == "trimmed") return ColorCost::kTrimmedVariance;
  if (s == "mad") return ColorCost::kMedianAbsoluteDeviation;
  ThrowInputError("colour cost '{}': expected variance, trimmed or mad", s);
}

std::string ToString(SquashLambda l) {
  switch (l) {
    case SquashLambda::kMax: return "max";
    case SquashLambda::kMean: return "mean";
    case SquashLambda::kSum: return "sum";
  }
  return "?";
}

SquashLambda SquashLambdaFromString(const std::string& s) {
  if (s == "max") return SquashLambda::kMax;
  if (s == "mean") return SquashLambda::kMean;
  if (s == "sum") return SquashLambda::kSum;
  ThrowInputError("squash function '{}': expected max, mean or sum", s);
}

namespace {

// Median of channel c of the samples (the upper median for an even count).
float ChannelMedian(const std::vector<Vec3f>& samples, int c, std::vector<float>* scratch) {
  scratch->resize(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) (*scratch)[i] = samples[i][c];
  auto mid = scratch->begin() + scratch->size() / 2;
  std::nth_element(scratch->begin(), mid, scratch->end());
  return *mid;
}

}  // namespace

float ColorSampleCost(std::vector<Vec3f>& samples, ColorCost cost, double keep_fraction,
                      int min_count, std::vector<float>* scratch, const Vec3f* centre) {
  const size_t n = samples.size();
  if (n == 0 || static_cast<int>(n) < min_count) return std::numeric_limits<float>::quiet_NaN();
  if (cost == ColorCost::kVariance) {
    Vec3f mean = Vec3f::Zero();
    for (const Vec3f& s : samples) mean += s;
    mean /= static_cast<float>(n);
    float sum = 0;
    for (const Vec3f& s : samples) sum += (s - mean).squaredNorm();
    return sum / static_cast<float>(n);
  }
  const Vec3f median =
      centre ? *centre
             : Vec3f(ChannelMedian(samples, 0, scratch), ChannelMedian(samples, 1, scratch),
                     ChannelMedian(samples, 2, scratch));
  scratch->resize(n);
  if (cost == ColorCost::kMedianAbsoluteDeviation) {
    for (size_t i = 0; i < n; ++i) (*scratch)[i] = (samples[i] - median).cwiseAbs().sum();
    auto mid = scratch->begin() + n / 2;
    std::nth_element(scratch->begin(), mid, scratch->end());
    return *mid * *mid;
  }
  for (size_t i = 0; i < n; ++i) (*scratch)[i] = (samples[i] - median).squaredNorm();
  const size_t keep = std::clamp<size_t>(static_cast<size_t>(std::ceil(keep_fraction * n)), 1, n);
  std::nth_element(scratch->begin(), scratch->begin() + (keep - 1), scratch->end());
  float sum = 0;
  for (size_t i = 0; i < keep; ++i) sum += (*scratch)[i];
  return sum / static_cast<float>(keep);
}

ScoreVolume ComputeScores(const LightField& lf, const DesiredCamera& reference,
                          const PlaneStack& planes, const ScoreOptions& options) {
  if (planes.size() == 0) ThrowInvalidArgument("ComputeScores: the plane stack is empty");
  if (!(options.keep_fraction > 0 && options.keep_fraction <= 1))
    ThrowInvalidArgument("ComputeScores: keep_fraction must be in (0, 1], got {}",
                         options.keep_fraction);
  if (!options.excluded.empty() && options.excluded.size() != lf.size())
    ThrowInvalidArgument("ComputeScores: excluded mask has {} entries for {} cameras",
                         options.excluded.size(), lf.size());
  if (!(options.tolerance > 0)) ThrowInvalidArgument("ComputeScores: tolerance must be > 0");

  const std::vector<int> voters = VotingCameras(lf, reference, options.aperture, options.excluded);
  // Float RGB copies in the cost space, sampled by RgbView without decoding per sample.
  std::vector<RgbView> views;
  views.reserve(voters.size());
  for (int i : voters) views.emplace_back(lf.camera(i).image, options.space == CostSpace::kEncoded);
  if (options.centre_camera >= static_cast<int>(lf.size()))
    ThrowInvalidArgument("ComputeScores: no centre camera {}", options.centre_camera);
  std::optional<RgbView> centre_view;
  if (options.centre_camera >= 0) {
    const Image& img = lf.camera(options.centre_camera).image;
    if (img.width() != reference.width() || img.height() != reference.height())
      ThrowInvalidArgument("ComputeScores: the centre camera's size differs from the reference");
    centre_view.emplace(img, options.space == CostSpace::kEncoded);
  }

  ScoreVolume v;
  v.width = reference.width();
  v.height = reference.height();
  v.reference = reference.projection();
  v.planes = planes.planes;
  v.disparities = planes.disparities;
  v.inverse_depths = planes.inverse_depths;
  const int n = static_cast<int>(planes.size()), w = v.width, h = v.height;
  v.cost.assign(n, Image(w, h, 1));
  v.score.assign(n, Image(w, h, 1));

  // Per plane, the homography from reference pixels to each voting camera's pixels.
  std::vector<std::vector<Mat3>> homographies(n);
  for (int k = 0; k < n; ++k)
    for (int i : voters)
      homographies[k].push_back(PlaneInducedHomography(
          lf.camera(i).projection, reference.projection(), planes.planes[k].plane()));

  std::optional<Progress> progress;
  if (options.show_progress) progress.emplace("scores", static_cast<int64_t>(n) * h);
  ParallelFor(0, static_cast<int64_t>(n) * h,
              [&](int64_t index) {
                const int k = static_cast<int>(index / h), y = static_cast<int>(index % h);
                std::vector<Vec3f> samples;
                samples.reserve(voters.size());
                std::vector<float> scratch;
                float* cost_row = &v.cost[k].at(0, y, 0);
                float* score_row = &v.score[k].at(0, y, 0);
                for (int x = 0; x < w; ++x) {
                  samples.clear();
                  for (size_t j = 0; j < voters.size(); ++j) {
                    const Mat3& H = homographies[k][j];
                    const double hz = H(2, 0) * x + H(2, 1) * y + H(2, 2);
                    if (hz == 0) continue;
                    const double u = (H(0, 0) * x + H(0, 1) * y + H(0, 2)) / hz;
                    const double vv = (H(1, 0) * x + H(1, 1) * y + H(1, 2)) / hz;
                    Vec3f c;
                    if (views[j].Bilerp(u, vv, &c)) samples.push_back(c);
                  }
                  Vec3f centre;
                  if (centre_view) centre = centre_view->At(x, y);
                  const float cost = ColorSampleCost(samples, options.cost, options.keep_fraction,
                                                     options.min_cameras, &scratch,
                                                     centre_view ? &centre : nullptr);
                  cost_row[x] = cost;
                  score_row[x] = ScoreFromCost(cost, options.tolerance);
                }
                if (progress) progress->Advance();
              },
              {.grain = 4});
  if (progress) progress->Finish();
  return v;
}

void AggregateCosts(ScoreVolume* volume, const Image& guide, const CostAggregation& aggregation,
                    double tolerance) {
  using Kind = CostAggregation::Kind;
  if (aggregation.kind == Kind::kNone || aggregation.radius <= 0) return;
  cv::Ptr<cv::ximgproc::GuidedFilter> filter;
  if (aggregation.kind == Kind::kGuided) {
    if (guide.width() != volume->width || guide.height() != volume->height)
      ThrowInvalidArgument("AggregateCosts: guide is {}x{}, volume {}x{}", guide.width(),
                           guide.height(), volume->width, volume->height);
    filter =
        cv::ximgproc::createGuidedFilter(EncodedRgbMat(guide), aggregation.radius, aggregation.eps);
  }
  const int box = 2 * aggregation.radius + 1;
  for (size_t k = 0; k < volume->size(); ++k) {
    Image& cost = volume->cost[k];
    cv::Mat slice(cost.height(), cost.width(), CV_32F, cost.data<float>());
    float* values = cost.data<float>();
    const size_t count = cost.num_values();
    float worst = 0;
    for (size_t i = 0; i < count; ++i)
      if (std::isfinite(values[i])) worst = std::max(worst, values[i]);
    for (size_t i = 0; i < count; ++i)
      if (!std::isfinite(values[i])) values[i] = worst;
    cv::Mat filtered;
    if (filter)
      filter->filter(slice, filtered, CV_32F);
    else
      cv::boxFilter(slice, filtered, CV_32F, cv::Size(box, box), cv::Point(-1, -1), true,
                    cv::BORDER_REFLECT);
    filtered.copyTo(slice);
    float* score = volume->score[k].data<float>();
    for (size_t i = 0; i < count; ++i)
      score[i] = ScoreFromCost(std::max(0.0f, values[i]), tolerance);
  }
}

ScoreVolume SquashScores(const LightField& lf, const ScoreVolume& volume, int k,
                         SquashLambda lambda, SquashPlacement placement) {
  const int n = static_cast<int>(volume.size());
  if (k < 1 || k > n) ThrowInvalidArgument("SquashScores: cannot squash {} planes to {}", n, k);
  ScoreVolume out;
  out.width = volume.width;
  out.height = volume.height;
  out.reference = volume.reference;
  const bool parallel = volume.inverse_depths.size() == volume.size();
  const size_t pixels = static_cast<size_t>(volume.width) * volume.height;
  std::vector<double> total(n, 0.0);
  for (int j = 0; j < n; ++j)
    for (size_t i = 0; i < pixels; ++i) total[j] += volume.score[j].data<float>()[i];
  for (int g = 0; g < k; ++g) {
    const int j0 = g * n / k, j1 = (g + 1) * n / k;  // Fig. 4-13: consecutive groups
    if (placement == SquashPlacement::kMostLikely) {
      const int j = static_cast<int>(std::max_element(total.begin() + j0, total.begin() + j1) -
                                     total.begin());
      out.planes.push_back(volume.planes[j]);
      if (parallel) {
        out.disparities.push_back(volume.disparities[j]);
        out.inverse_depths.push_back(volume.inverse_depths[j]);
      }
    } else if (parallel) {
      double q = 0;
      for (int j = j0; j < j1; ++j) q += volume.inverse_depths[j];
      q /= (j1 - j0);
      const double d = lf.disparity_model().DisparityFromInverseDistance(q);
      out.planes.push_back(FocalPlane::AtDisparity(lf, d));
      out.disparities.push_back(d);
      out.inverse_depths.push_back(q);
    } else {
      out.planes.push_back(volume.planes[(j0 + j1 - 1) / 2]);
    }
    Image score(volume.width, volume.height, 1), cost(volume.width, volume.height, 1);
    float* s = score.data<float>();
    float* c = cost.data<float>();
    for (size_t i = 0; i < pixels; ++i) {
      float best = 0, sum = 0;
      float min_cost = std::numeric_limits<float>::quiet_NaN();
      for (int j = j0; j < j1; ++j) {
        const float sj = volume.score[j].data<float>()[i];
        const float cj = volume.cost[j].data<float>()[i];
        best = std::max(best, sj);
        sum += sj;
        if (std::isfinite(cj) && !(cj >= min_cost)) min_cost = cj;
      }
      // Section 4.3: lambda(sigma_i, ..., sigma_i+m); the thesis uses max.
      switch (lambda) {
        case SquashLambda::kMax: s[i] = best; break;
        case SquashLambda::kMean: s[i] = sum / (j1 - j0); break;
        case SquashLambda::kSum: s[i] = std::min(1.0f, sum); break;
      }
      c[i] = min_cost;
    }
    out.score.push_back(std::move(score));
    out.cost.push_back(std::move(cost));
  }
  return out;
}

std::vector<int> BestPlanePerPixel(const ScoreVolume& volume) {
  const size_t pixels = static_cast<size_t>(volume.width) * volume.height;
  std::vector<int> best(pixels, -1);
  for (size_t i = 0; i < pixels; ++i) {
    float b = 0;
    for (size_t k = 0; k < volume.size(); ++k) {
      const float s = volume.score[k].data<float>()[i];
      if (s > b) {
        b = s;
        best[i] = static_cast<int>(k);
      }
    }
  }
  return best;
}

}  // namespace drlf
