#include "drlf/analysis/scores.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edge_filter.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "drlf/analysis/sampling.h"
#include "drlf/analysis/sweep_kernels.h"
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
    case ColorCost::kRobust: return "robust";
  }
  return "?";
}

ColorCost ColorCostFromString(const std::string& s) {
  if (s == "variance") return ColorCost::kVariance;
  if (s == "trimmed") return ColorCost::kTrimmedVariance;
  if (s == "mad") return ColorCost::kMedianAbsoluteDeviation;
  if (s == "robust") return ColorCost::kRobust;
  ThrowInputError("colour cost '{}': expected variance, trimmed, mad or robust", s);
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

// A view as three float planes (R, G, B) in the cost space (the values of RgbView), padded for
// the SIMD kernels.
struct PlanarView {
  int width = 0, height = 0;
  size_t plane = 0;  // floats per channel plane
  std::unique_ptr<float[]> data;
  PlanarView(const Image& image, bool encoded) : width(image.width()), height(image.height()) {
    plane = static_cast<size_t>(width) * height;
    data.reset(new float[3 * plane + sweep::kPadFloats]);  // no zero fill: every value is set
    std::fill_n(data.get() + 3 * plane, sweep::kPadFloats, 0.0f);
    const int ch = image.channels();
    if (image.format() == PixelFormat::kU8 && image.encoding() == ColorEncoding::kSRGB) {
      // Codes through a table: code / 255 (encoded) or the decoded value (linear).
      float lut[256];
      for (int k = 0; k < 256; ++k)
        lut[k] = encoded ? k * (1.0f / 255) : SrgbToLinear(k * (1.0f / 255));
      const uint8_t* src = image.data<uint8_t>();
      for (size_t i = 0; i < plane; ++i)
        for (int c = 0; c < 3; ++c) data[c * plane + i] = lut[src[i * ch + (ch < 3 ? 0 : c)]];
      return;
    }
    const RgbView v(image, encoded);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const Vec3f c = v.At(x, y);
        const size_t i = static_cast<size_t>(y) * width + x;
        for (int k = 0; k < 3; ++k) data[k * plane + i] = c[k];
      }
  }
  const float* channel(int c) const { return data.get() + c * plane; }
  // RgbView::Bicubic on the planes.
  bool Sample(double x, double y, bool cubic, float rgb[3]) const {
    if (!cubic) return Bilerp(x, y, rgb);
    if (!(x >= -0.5 && y >= -0.5 && x <= width - 0.5 && y <= height - 0.5)) return false;
    const float cx = std::clamp(static_cast<float>(x), 0.0f, static_cast<float>(width - 1));
    const float cy = std::clamp(static_cast<float>(y), 0.0f, static_cast<float>(height - 1));
    const int x0 = static_cast<int>(cx), y0 = static_cast<int>(cy);
    if (x0 < 1 || y0 < 1 || x0 + 2 > width - 1 || y0 + 2 > height - 1) return Bilerp(x, y, rgb);
    float wx[4], wy[4];
    sweep::CubicWeights(cx - x0, wx);
    sweep::CubicWeights(cy - y0, wy);
    for (int c = 0; c < 3; ++c) {
      const float* a = channel(c) + static_cast<size_t>(y0 - 1) * width + (x0 - 1);
      float sum = 0;
      for (int j = 0; j < 4; ++j) {
        float row = 0;
        for (int i = 0; i < 4; ++i) row += wx[i] * a[j * width + i];
        sum += wy[j] * row;
      }
      rgb[c] = sum;
    }
    return true;
  }
  // RgbView::Bilerp on the planes (same clamping and order of operations).
  bool Bilerp(double x, double y, float rgb[3]) const {
    if (!(x >= -0.5 && y >= -0.5 && x <= width - 0.5 && y <= height - 0.5)) return false;
    const float cx = std::clamp(static_cast<float>(x), 0.0f, static_cast<float>(width - 1));
    const float cy = std::clamp(static_cast<float>(y), 0.0f, static_cast<float>(height - 1));
    const int x0 = std::min(static_cast<int>(cx), width - 2);
    const int y0 = std::min(static_cast<int>(cy), height - 2);
    const float fx = cx - x0, fy = cy - y0;
    for (int c = 0; c < 3; ++c) {
      const float* a = channel(c) + static_cast<size_t>(y0) * width + x0;
      const float top = a[0] + fx * (a[1] - a[0]);
      const float bottom = a[width] + fx * (a[width + 1] - a[width]);
      rgb[c] = top + fy * (bottom - top);
    }
    return true;
  }
};

// (tx, ty) when H maps every pixel (x, y) of a width x height reference to (x + tx, y + ty) to
// within 1e-4 px (checked at the corners: a plane parallel to C between rectified views).
std::optional<Vec2> PureShift(const Mat3& H, int width, int height) {
  if (H(2, 2) == 0) return std::nullopt;
  const double tx = H(0, 2) / H(2, 2), ty = H(1, 2) / H(2, 2);
  for (int cy = 0; cy < 2; ++cy)
    for (int cx = 0; cx < 2; ++cx) {
      const double x = cx * (width - 1.0), y = cy * (height - 1.0);
      const double hz = H(2, 0) * x + H(2, 1) * y + H(2, 2);
      if (hz == 0) return std::nullopt;
      const double u = (H(0, 0) * x + H(0, 1) * y + H(0, 2)) / hz;
      const double v = (H(1, 0) * x + H(1, 1) * y + H(1, 2)) / hz;
      if (!(std::abs(u - x - tx) < 1e-4 && std::abs(v - y - ty) < 1e-4)) return std::nullopt;
    }
  return Vec2(tx, ty);
}

// One row of samples of a view under a pure shift (tx, ty), at reference row y: out[c] (c = 0..2,
// w + kPadFloats floats each) gets the view's samples (NaN where off the view). The interior is
// one SIMD blend of rows with constant weights; the edges are sampled one by one.
void SampleShiftedRow(const PlanarView& view, double tx, double ty, int y, bool cubic,
                      float* const out[3], float* tmp) {
  const int w = view.width, h = view.height;
  constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
  const double vy = y + ty;
  int valid_lo = 0, valid_hi = -1;  // valid x, inclusive
  if (vy >= -0.5 && vy <= h - 0.5) {
    valid_lo = std::max(0, static_cast<int>(std::ceil(-0.5 - tx)));
    valid_hi = std::min(w - 1, static_cast<int>(std::floor(w - 0.5 - tx)));
  }
  int lo = valid_lo, hi = valid_lo - 1;  // interior x, inclusive
  if (valid_hi >= valid_lo) {
    const float cy = std::clamp(static_cast<float>(vy), 0.0f, static_cast<float>(h - 1));
    const int y0 = std::min(static_cast<int>(cy), h - 2);
    const float fy = cy - y0;
    const double fl = std::floor(tx);
    const float fx = static_cast<float>(tx - fl);
    const bool cubic_row = cubic && y0 >= 1 && y0 + 2 <= h - 1;
    lo = std::max(valid_lo, static_cast<int>(std::ceil(-tx)));
    hi = std::min(valid_hi, static_cast<int>(w - 2 - fl));
    if (cubic_row) {
      lo = std::max(lo, static_cast<int>(1 - fl));
      hi = std::min(hi, static_cast<int>(w - 3 - fl));
    }
    if (hi >= lo) {
      const int64_t x0 = lo + static_cast<int64_t>(fl);
      if (cubic_row) {
        float wx[4], wy[4];
        sweep::CubicWeights(fx, wx);
        sweep::CubicWeights(fy, wy);
        for (int c = 0; c < 3; ++c) {
          const float* base = view.channel(c) + static_cast<size_t>(y0 - 1) * w + x0 - 1;
          const float* rows[4] = {base, base + w, base + 2 * w, base + 3 * w};
          sweep::CubicRow(rows, hi - lo + 1, wx, wy, tmp, out[c] + lo);
        }
      } else {
        for (int c = 0; c < 3; ++c) {
          const float* row = view.channel(c) + static_cast<size_t>(y0) * w;
          sweep::LerpRow(row + x0, row + w + x0, hi - lo + 1, fx, fy, out[c] + lo);
        }
      }
    }
  }
  const int skip_lo = hi >= lo ? lo : w, skip_hi = hi >= lo ? hi : w;
  for (int x = 0; x < w; ++x) {
    if (x == skip_lo) {
      x = skip_hi;
      continue;
    }
    float rgb[3];
    if (x >= valid_lo && x <= valid_hi && view.Sample(x + tx, vy, cubic, rgb)) {
      for (int c = 0; c < 3; ++c) out[c][x] = rgb[c];
    } else {
      for (int c = 0; c < 3; ++c) out[c][x] = kNaNf;
    }
  }
  // The SIMD blends may have written past the row: those lanes are padding.
}

// The rectified plane sweep: every (plane, voter) homography is a pure shift, so each row of
// samples is one blend of rows of the view with constant weights (sweep::LerpRow, CubicRow). For
// the variance, the trimmed variance about a centre camera and the robust cost, the cost is
// accumulated voter by voter (sweep::*Accumulate, TrimmedInsert) for a block of planes of one
// row: the few view rows that a block's planes read stay in cache, and nothing per voter is
// stored. Other costs keep every sample of a (plane, row) and take ColorSampleCost per pixel.
// Same samples, validity and costs as the general path to float rounding (Catmull-Rom when
// cubic).
void ComputeScoresShiftOnly(const std::vector<PlanarView>& views,
                            const std::optional<PlanarView>& centre,
                            const std::vector<std::vector<Vec2>>& shifts,
                            const ScoreOptions& options, ScoreVolume* v, Progress* progress) {
  const int n = static_cast<int>(v->size()), w = v->width, h = v->height;
  const int voters = static_cast<int>(views.size());
  const int64_t stride = w + sweep::kPadFloats;
  const bool cubic = options.filter == SampleFilter::kCubic;
  // keep[m]: how many of m valid samples the trimmed variance averages.
  std::vector<int> keep(voters + 1, 1);
  for (int m = 1; m <= voters; ++m)
    keep[m] = std::clamp<int>(static_cast<int>(std::ceil(options.keep_fraction * m)), 1, m);
  enum class Mode { kVariance, kTrimmed, kRobust, kSamples };
  Mode mode = Mode::kSamples;
  if (options.cost == ColorCost::kVariance) mode = Mode::kVariance;
  if (options.cost == ColorCost::kTrimmedVariance && centre && keep[voters] <= sweep::kMaxKeep)
    mode = Mode::kTrimmed;
  if (options.cost == ColorCost::kRobust && centre) mode = Mode::kRobust;
  const int kmax = keep[voters];
  const int acc_rows = mode == Mode::kVariance  ? 5
                       : mode == Mode::kTrimmed ? kmax + 1
                       : mode == Mode::kRobust  ? 2
                                                : 0;
  const float neg_inv = static_cast<float>(-1.0 / (2.0 * options.tolerance * options.tolerance));
  const float tau = static_cast<float>(3.0 * options.tolerance * options.tolerance);
  // The variance's offset: the centre view, or mid grey.
  std::vector<float> grey(3 * static_cast<size_t>(stride), 0.5f);
  const int block = mode == Mode::kSamples ? 1 : 8;  // planes per task
  const int blocks = (n + block - 1) / block;
  ParallelFor(
      0, static_cast<int64_t>(blocks) * h,
      [&](int64_t index) {
        const int kb = static_cast<int>(index / h), y = static_cast<int>(index % h);
        const int k0 = kb * block, k1 = std::min(n, k0 + block);
        thread_local std::vector<float> S, acc, cost_row, score_row, tmp;
        S.resize(static_cast<size_t>(3 * (mode == Mode::kSamples ? voters : 1)) * stride);
        acc.resize(static_cast<size_t>(block) * acc_rows * stride);
        tmp.resize(stride + 4);
        cost_row.resize(stride);
        score_row.resize(stride);
        const float* crow = centre ? centre->channel(0) + static_cast<size_t>(y) * w : nullptr;
        const int64_t cstride = centre ? static_cast<int64_t>(centre->plane) : 0;
        const size_t acc_plane = static_cast<size_t>(acc_rows) * stride;
        if (mode == Mode::kTrimmed) {
          for (int k = k0; k < k1; ++k) {
            float* a = &acc[(k - k0) * acc_plane];
            std::fill_n(a, static_cast<size_t>(kmax) * stride,
                        std::numeric_limits<float>::infinity());
            std::fill_n(a + static_cast<size_t>(kmax) * stride, stride, 0.0f);
          }
        } else if (mode != Mode::kSamples) {
          std::fill_n(acc.begin(), (k1 - k0) * acc_plane, 0.0f);
        }
        for (int j = 0; j < voters; ++j)
          for (int k = k0; k < k1; ++k) {
            float* base = mode == Mode::kSamples ? &S[(3 * j) * stride] : S.data();
            float* out[3] = {base, base + stride, base + 2 * stride};
            SampleShiftedRow(views[j], shifts[k][j].x(), shifts[k][j].y(), y, cubic, out,
                             tmp.data());
            float* a = mode == Mode::kSamples ? nullptr : &acc[(k - k0) * acc_plane];
            switch (mode) {
              case Mode::kVariance:
                if (crow)
                  sweep::VarianceAccumulate(base, stride, crow, cstride, w, a, stride);
                else
                  sweep::VarianceAccumulate(base, stride, grey.data(), stride, w, a, stride);
                break;
              case Mode::kTrimmed:
                sweep::TrimmedInsert(base, stride, crow, cstride, w, kmax, a, stride);
                break;
              case Mode::kRobust:
                sweep::RobustAccumulate(base, stride, crow, cstride, w, tau, a, stride);
                break;
              case Mode::kSamples: break;
            }
          }
        for (int k = k0; k < k1; ++k) {
          const float* a = mode == Mode::kSamples ? nullptr : &acc[(k - k0) * acc_plane];
          switch (mode) {
            case Mode::kVariance:
              sweep::VarianceFinish(a, stride, w, options.min_cameras, cost_row.data());
              break;
            case Mode::kTrimmed:
              sweep::TrimmedFinish(a, stride, w, keep.data(), kmax, voters, options.min_cameras,
                                   cost_row.data());
              break;
            case Mode::kRobust:
              sweep::RobustFinish(a, stride, w, options.min_cameras, cost_row.data());
              break;
            case Mode::kSamples: {
              thread_local std::vector<Vec3f> samples;
              thread_local std::vector<float> scratch;
              for (int x = 0; x < w; ++x) {
                samples.clear();
                for (int j = 0; j < voters; ++j) {
                  const float r = S[3 * j * stride + x];
                  if (r == r)
                    samples.emplace_back(r, S[(3 * j + 1) * stride + x],
                                         S[(3 * j + 2) * stride + x]);
                }
                Vec3f c;
                if (centre) {
                  const size_t i = static_cast<size_t>(y) * w + x;
                  c = Vec3f(centre->channel(0)[i], centre->channel(1)[i], centre->channel(2)[i]);
                }
                cost_row[x] = ColorSampleCost(samples, options.cost, options.keep_fraction,
                                              options.min_cameras, &scratch, centre ? &c : nullptr,
                                              options.tolerance);
              }
              break;
            }
          }
          sweep::ScoreRow(cost_row.data(), w, neg_inv, score_row.data());
          std::copy_n(cost_row.data(), w, &v->cost[k].at(0, y, 0));
          std::copy_n(score_row.data(), w, &v->score[k].at(0, y, 0));
          if (progress) progress->Advance();
        }
      },
      {.grain = 1});
}

}  // namespace

float ColorSampleCost(std::vector<Vec3f>& samples, ColorCost cost, double keep_fraction,
                      int min_count, std::vector<float>* scratch, const Vec3f* centre,
                      double tolerance) {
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
  if (cost == ColorCost::kRobust) {
    const float tau = static_cast<float>(3.0 * tolerance * tolerance);
    float sum = 0;
    for (size_t i = 0; i < n; ++i) {
      const float e = (samples[i] - median).squaredNorm();
      sum += tau * e / (e + tau);
    }
    return sum / static_cast<float>(n);
  }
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
  if (options.centre_camera >= static_cast<int>(lf.size()))
    ThrowInvalidArgument("ComputeScores: no centre camera {}", options.centre_camera);
  if (options.centre_camera >= 0) {
    const Image& img = lf.camera(options.centre_camera).image;
    if (img.width() != reference.width() || img.height() != reference.height())
      ThrowInvalidArgument("ComputeScores: the centre camera's size differs from the reference");
  }
  const bool encoded = options.space == CostSpace::kEncoded;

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

  // The rectified case: every homography a pure shift (and views of at least 2x2 pixels).
  bool shift_only = w >= 2 && h >= 2;
  std::vector<std::vector<Vec2>> shifts(n);
  for (int k = 0; k < n && shift_only; ++k)
    for (size_t j = 0; j < voters.size() && shift_only; ++j) {
      const Image& img = lf.camera(voters[j]).image;
      const auto s = PureShift(homographies[k][j], w, h);
      if (!s || img.width() < 2 || img.height() < 2 || img.width() != w || img.height() != h)
        shift_only = false;
      else
        shifts[k].push_back(*s);
    }
  if (shift_only) {
    std::vector<std::optional<PlanarView>> slots(voters.size());
    ParallelFor(0, static_cast<int64_t>(voters.size()),
                [&](int64_t j) { slots[j].emplace(lf.camera(voters[j]).image, encoded); });
    std::vector<PlanarView> planar;
    planar.reserve(voters.size());
    for (auto& p : slots) planar.push_back(std::move(*p));
    std::optional<PlanarView> planar_centre;
    if (options.centre_camera >= 0)
      planar_centre.emplace(lf.camera(options.centre_camera).image, encoded);
    ComputeScoresShiftOnly(planar, planar_centre, shifts, options, &v,
                           progress ? &*progress : nullptr);
    if (progress) progress->Finish();
    return v;
  }

  // Float RGB copies in the cost space, sampled by RgbView without decoding per sample.
  std::vector<RgbView> views;
  views.reserve(voters.size());
  for (int i : voters) views.emplace_back(lf.camera(i).image, encoded);
  std::optional<RgbView> centre_view;
  if (options.centre_camera >= 0)
    centre_view.emplace(lf.camera(options.centre_camera).image, encoded);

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
                    const bool ok = options.filter == SampleFilter::kCubic
                                        ? views[j].Bicubic(u, vv, &c)
                                        : views[j].Bilerp(u, vv, &c);
                    if (ok) samples.push_back(c);
                  }
                  Vec3f centre;
                  if (centre_view) centre = centre_view->At(x, y);
                  const float cost = ColorSampleCost(
                      samples, options.cost, options.keep_fraction, options.min_cameras, &scratch,
                      centre_view ? &centre : nullptr, options.tolerance);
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
