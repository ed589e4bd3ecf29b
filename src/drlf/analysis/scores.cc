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
#include "drlf/util/buffer_allocator.h"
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

std::string ToString(ColorCost c) { return std::string(kColorCostNames.Name(c)); }

ColorCost ColorCostFromString(const std::string& s) { return kColorCostNames.Parse(s, "cost"); }

std::string ToString(SquashLambda l) { return std::string(kSquashLambdaNames.Name(l)); }

SquashLambda SquashLambdaFromString(const std::string& s) {
  return kSquashLambdaNames.Parse(s, "squash_function");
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

// A view as three planes (R, G, B) in the cost space (the values of RgbView), padded for the SIMD
// kernels. An 8-bit sRGB view sampled in the encoded space keeps its codes (value = code / 255):
// a quarter of the memory of floats and a deinterleave instead of a conversion; every other view
// is converted to floats.
struct PlanarView {
  static constexpr float kCodeScale = 1.0f / 255;
  int width = 0, height = 0;
  size_t plane = 0;       // values per channel plane
  Buffer<float> data;     // float planes, when not codes
  Buffer<uint8_t> codes;  // u8 planes of code values, when codes
  // allow_codes = false: float planes always (the centre view, read as rows of floats).
  PlanarView(const Image& image, bool encoded, bool allow_codes = true)
      : width(image.width()), height(image.height()) {
    plane = static_cast<size_t>(width) * height;
    const int ch = image.channels();
    const bool u8 = image.format() == PixelFormat::kU8 && image.encoding() == ColorEncoding::kSRGB;
    if (u8 && encoded && allow_codes) {
      codes = AllocateBuffer<uint8_t>(3 * plane + sweep::kPadFloats);
      std::fill_n(codes.get() + 3 * plane, sweep::kPadFloats, uint8_t{0});
      sweep::DeinterleaveU8(image.data<uint8_t>(), ch, static_cast<int64_t>(plane), codes.get(),
                            codes.get() + plane, codes.get() + 2 * plane);
      return;
    }
    data = AllocateBuffer<float>(3 * plane + sweep::kPadFloats);  // every value is set below
    std::fill_n(data.get() + 3 * plane, sweep::kPadFloats, 0.0f);
    if (u8) {
      // Codes through a table: code / 255 (encoded) or the decoded value (linear).
      float lut[256];
      for (int k = 0; k < 256; ++k)
        lut[k] = encoded ? k * kCodeScale : SrgbToLinear(k * kCodeScale);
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
  bool is_codes() const { return codes != nullptr; }
  const float* channel(int c) const { return data.get() + c * plane; }
  const uint8_t* code_channel(int c) const { return codes.get() + c * plane; }
  float value(int c, size_t i) const {
    return codes ? codes[c * plane + i] * kCodeScale : data[c * plane + i];
  }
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
      const size_t a = static_cast<size_t>(y0 - 1) * width + (x0 - 1);
      float sum = 0;
      for (int j = 0; j < 4; ++j) {
        float row = 0;
        for (int i = 0; i < 4; ++i) row += wx[i] * value(c, a + j * width + i);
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
      const size_t a = static_cast<size_t>(y0) * width + x0;
      const float a0 = value(c, a), a1 = value(c, a + 1);
      const float b0 = value(c, a + width), b1 = value(c, a + width + 1);
      const float top = a0 + fx * (a1 - a0);
      const float bottom = b0 + fx * (b1 - b0);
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

// Where the samples of one reference row fall in a view under a pure shift (tx, ty): the valid
// columns (on the view), and within them the interior, where one blend of rows with constant
// weights gives every sample (the SIMD span); the columns in between are sampled one by one.
struct ShiftedRow {
  int valid_lo = 0, valid_hi = -1;  // valid x, inclusive (empty when the row is off the view)
  int lo = 0, hi = -1;              // interior x, inclusive (may be empty)
  int y0 = 0;                       // the first view row blended (the top tap of a bilinear)
  int64_t x0 = 0;                   // the view column of the interior's first sample's left tap
  float fx = 0, fy = 0;             // the constant fractions
  bool cubic_row = false;           // Catmull-Rom taps (else bilinear)
  double vy = 0;                    // y + ty
};

ShiftedRow LocateShiftedRow(const PlanarView& view, double tx, double ty, int y, bool cubic) {
  const int w = view.width, h = view.height;
  ShiftedRow r;
  r.vy = y + ty;
  if (r.vy >= -0.5 && r.vy <= h - 0.5) {
    r.valid_lo = std::max(0, static_cast<int>(std::ceil(-0.5 - tx)));
    r.valid_hi = std::min(w - 1, static_cast<int>(std::floor(w - 0.5 - tx)));
  }
  r.lo = r.valid_lo;
  r.hi = r.valid_lo - 1;
  if (r.valid_hi < r.valid_lo) return r;
  const float cy = std::clamp(static_cast<float>(r.vy), 0.0f, static_cast<float>(h - 1));
  r.y0 = std::min(static_cast<int>(cy), h - 2);
  r.fy = cy - r.y0;
  const double fl = std::floor(tx);
  r.fx = static_cast<float>(tx - fl);
  r.cubic_row = cubic && r.y0 >= 1 && r.y0 + 2 <= h - 1;
  r.lo = std::max(r.valid_lo, static_cast<int>(std::ceil(-tx)));
  r.hi = std::min(r.valid_hi, static_cast<int>(w - 2 - fl));
  if (r.cubic_row) {
    r.lo = std::max(r.lo, static_cast<int>(1 - fl));
    r.hi = std::min(r.hi, static_cast<int>(w - 3 - fl));
  }
  r.x0 = r.lo + static_cast<int64_t>(fl);
  return r;
}

// One row of samples of a view under a pure shift (tx, ty), at reference row y: out[c] (c = 0..2,
// w + kPadFloats floats each) gets the view's samples (NaN where off the view). The interior is
// one SIMD blend of rows with constant weights; the edges are sampled one by one.
void SampleShiftedRow(const PlanarView& view, const ShiftedRow& r, double tx, bool cubic,
                      float* const out[3], float* tmp) {
  const int w = view.width;
  constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
  const int lo = r.lo, hi = r.hi;
  if (hi >= lo) {
    if (r.cubic_row) {
      float wx[4], wy[4];
      sweep::CubicWeights(r.fx, wx);
      sweep::CubicWeights(r.fy, wy);
      const size_t first = static_cast<size_t>(r.y0 - 1) * w + r.x0 - 1;
      for (int c = 0; c < 3; ++c) {
        if (view.is_codes()) {
          const uint8_t* base = view.code_channel(c) + first;
          const uint8_t* rows[4] = {base, base + w, base + 2 * w, base + 3 * w};
          sweep::CubicRowU8(rows, hi - lo + 1, wx, wy, PlanarView::kCodeScale, tmp, out[c] + lo);
        } else {
          const float* base = view.channel(c) + first;
          const float* rows[4] = {base, base + w, base + 2 * w, base + 3 * w};
          sweep::CubicRow(rows, hi - lo + 1, wx, wy, tmp, out[c] + lo);
        }
      }
    } else {
      const size_t first = static_cast<size_t>(r.y0) * w + r.x0;
      for (int c = 0; c < 3; ++c) {
        if (view.is_codes()) {
          const uint8_t* row = view.code_channel(c) + first;
          sweep::LerpRowU8(row, row + w, hi - lo + 1, r.fx, r.fy, PlanarView::kCodeScale,
                           out[c] + lo);
        } else {
          const float* row = view.channel(c) + first;
          sweep::LerpRow(row, row + w, hi - lo + 1, r.fx, r.fy, out[c] + lo);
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
    if (x >= r.valid_lo && x <= r.valid_hi && view.Sample(x + tx, r.vy, cubic, rgb)) {
      for (int c = 0; c < 3; ++c) out[c][x] = rgb[c];
    } else {
      for (int c = 0; c < 3; ++c) out[c][x] = kNaNf;
    }
  }
  // The SIMD blends may have written past the row: those lanes are padding.
}

// Rec. 709 luminance of a colour in the cost space.
inline float Luminance(float r, float g, float b) {
  return 0.2126f * r + 0.7152f * g + 0.0722f * b;
}

// The luminance of the mean colour of a row's samples from the variance's accumulator rows
// (count, the sums of s - o per channel at a + c * stride) about the offset rows o; NaN where
// nothing voted.
void MeanLuminanceRow(const float* a, int64_t stride, const float* o, int64_t ostride, int w,
                      float* out) {
  for (int x = 0; x < w; ++x) {
    const float count = a[x];
    if (!(count >= 1)) {
      out[x] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    float m[3];
    for (int c = 0; c < 3; ++c) m[c] = o[c * ostride + x] + a[(c + 1) * stride + x] / count;
    out[x] = Luminance(m[0], m[1], m[2]);
  }
}

// How many of m valid samples the trimmed variance averages: ceil(fraction m), at least 1.
size_t KeptOf(size_t m, double fraction) {
  return std::clamp<size_t>(static_cast<size_t>(std::ceil(fraction * m)), 1,
                            std::max<size_t>(m, 1));
}

// KeptOf for every m in [0, voters] (keep[0] = 1).
std::vector<int> KeepCounts(int voters, double fraction) {
  std::vector<int> keep(voters + 1, 1);
  for (int m = 1; m <= voters; ++m) keep[m] = static_cast<int>(KeptOf(m, fraction));
  return keep;
}

// The mean of the keep smallest values (reorders values; 1 <= keep <= values.size()).
float MeanOfSmallest(std::vector<float>& values, size_t keep) {
  std::nth_element(values.begin(), values.begin() + (keep - 1), values.end());
  float sum = 0;
  for (size_t i = 0; i < keep; ++i) sum += values[i];
  return sum / static_cast<float>(keep);
}

// ScoreOptions::deviation_window's share of the window at each reference pixel (row-major, padded
// for the SIMD loads): 1 where the centre view's largest central difference, in 8-bit codes per
// pixel of the cost space, is at most window_gradient[0], 0 from window_gradient[1] on.
std::vector<float> WindowShares(const PlanarView& centre, const ScoreOptions& options) {
  const int w = centre.width, h = centre.height;
  std::vector<float> share(static_cast<size_t>(w) * h + sweep::kPadFloats, 0.0f);
  const float lo = static_cast<float>(options.window_gradient[0]);
  const float hi = static_cast<float>(options.window_gradient[1]);
  ParallelFor(0, h, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    const size_t up = static_cast<size_t>(std::max(0, y - 1)) * w;
    const size_t down = static_cast<size_t>(std::min(h - 1, y + 1)) * w;
    const size_t row = static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const int left = std::max(0, x - 1), right = std::min(w - 1, x + 1);
      float g = 0;
      for (int c = 0; c < 3; ++c) {
        const float* ch = centre.channel(c);
        g = std::max(
            {g, std::abs(ch[row + right] - ch[row + left]), std::abs(ch[down + x] - ch[up + x])});
      }
      g *= 0.5f / PlanarView::kCodeScale;  // a central difference, in codes per pixel
      share[row + x] = hi > lo   ? std::clamp((hi - g) / (hi - lo), 0.0f, 1.0f)
                       : g <= lo ? 1.0f
                                 : 0.0f;
    }
  });
  return share;
}

// The trimmed variance about a centre camera with ScoreOptions::deviation_window, for any
// sampling (sample(j, k, y, out, tmp) fills voter j's planar samples of plane k at reference row
// y, NaN where off its view, and returns false when the whole row is off it). Per task a plane and
// a band of rows, walked row by row: each voter keeps its last 2R + 1 rows of squared deviations
// in a ring; the row R below enters it, the row itself is smoothed where the texture is weak
// (sweep::WindowedDeviationRow), and the voters' rows are ranked (TrimmedCostRows). The ring and
// one row of every voter stay in cache; a band re-samples only its 2R halo rows.
template <class SampleRow>
void TrimmedWindowedSweep(int voters, int n, int w, int h, const PlanarView& centre,
                          const ScoreOptions& options, const SampleRow& sample,
                          const ScoreRowSink& sink, Progress* progress) {
  const int R = options.deviation_window, ring = 2 * R + 1;
  const int64_t stride = w + sweep::kPadFloats;
  constexpr int kBand = 32;
  const int bands = (h + kBand - 1) / kBand;
  const std::vector<int> keep = KeepCounts(voters, options.keep_fraction);
  const int kmax = keep[voters];
  const std::vector<float> share = WindowShares(centre, options);
  const float neg_inv = static_cast<float>(-1.0 / (2.0 * options.tolerance * options.tolerance));
  const std::vector<float> grey(3 * static_cast<size_t>(stride), 0.5f);
  const bool want_mean = options.mean_luminance;
  constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
  ParallelFor(
      0, static_cast<int64_t>(n) * bands,
      [&](int64_t index) {
        const int k = static_cast<int>(index / bands), b = static_cast<int>(index % bands);
        const int y0 = b * kBand, y1 = std::min(h, y0 + kBand);  // the band's rows
        thread_local std::vector<float> S, D, E, macc, tmp, wtmp, cost_row, score_row, mean_row,
            scratch;
        S.resize(3 * static_cast<size_t>(stride));
        D.resize(static_cast<size_t>(voters) * ring * stride);
        E.resize(static_cast<size_t>(voters) * stride);
        tmp.resize(stride + 4);
        wtmp.resize(2 * (static_cast<size_t>(w) + 2 * R + sweep::kPadFloats));
        cost_row.resize(stride);
        score_row.resize(stride);
        if (want_mean) {
          mean_row.resize(stride);
          macc.assign(static_cast<size_t>(y1 - y0) * 5 * stride, 0.0f);
        }
        float* const out[3] = {S.data(), S.data() + stride, S.data() + 2 * stride};
        auto slot = [&](int j, int y) {
          return &D[(static_cast<size_t>(j) * ring + y % ring) * stride];
        };
        // Voter j's squared deviations of row y into its ring.
        auto enter = [&](int j, int y) {
          float* drow = slot(j, y);
          if (!sample(j, k, y, out, tmp.data())) {
            std::fill_n(drow, w, kNaNf);
            return;
          }
          sweep::SquaredDeviationRow(S.data(), stride,
                                     centre.channel(0) + static_cast<size_t>(y) * w,
                                     static_cast<int64_t>(centre.plane), w, drow);
          if (want_mean && y >= y0 && y < y1)
            sweep::VarianceAccumulate(S.data(), stride, grey.data(), stride, w,
                                      &macc[static_cast<size_t>(y - y0) * 5 * stride], stride);
        };
        for (int j = 0; j < voters; ++j)
          for (int y = std::max(0, y0 - R); y < std::min(h, y0 + R); ++y) enter(j, y);
        for (int y = y0; y < y1; ++y) {
          const int first = std::max(0, y - R), last = std::min(h - 1, y + R);
          for (int j = 0; j < voters; ++j) {
            if (y + R < h) enter(j, y + R);
            std::array<const float*, 2 * kMaxDeviationWindow + 1> window;
            int count = 0;
            for (int yy = first; yy <= last; ++yy) window[count++] = slot(j, yy);
            sweep::WindowedDeviationRow(window.data(), count, w, R,
                                        share.data() + static_cast<size_t>(y) * w, slot(j, y),
                                        wtmp.data(), &E[static_cast<size_t>(j) * stride]);
          }
          if (kmax <= sweep::kMaxKeep) {
            sweep::TrimmedCostRows(E.data(), stride, voters, w, keep.data(), kmax,
                                   options.min_cameras, cost_row.data());
          } else {
            for (int x = 0; x < w; ++x) {
              scratch.clear();
              for (int j = 0; j < voters; ++j)
                if (const float v = E[j * stride + x]; v == v) scratch.push_back(v);
              const int m = static_cast<int>(scratch.size());
              if (m == 0 || m < options.min_cameras) {
                cost_row[x] = kNaNf;
                continue;
              }
              cost_row[x] = MeanOfSmallest(scratch, keep[m]);
            }
          }
          sweep::ScoreRow(cost_row.data(), w, neg_inv, score_row.data());
          if (want_mean)
            MeanLuminanceRow(&macc[static_cast<size_t>(y - y0) * 5 * stride], stride, grey.data(),
                             stride, w, mean_row.data());
          sink(k, y, cost_row.data(), score_row.data(), want_mean ? mean_row.data() : nullptr);
          if (progress) progress->Advance();
        }
      },
      {.grain = 1});
}

// The variance accumulators of a code (8-bit) view's shifted row: the interior sampled and
// accumulated in one pass (no row of samples is stored), the edges one by one.
void VarianceAccumulateCodes(const PlanarView& view, const ShiftedRow& r, double tx, bool cubic,
                             int w, const float* off, int64_t ostride, float* a, int64_t stride) {
  sweep::LerpVarianceAccumulateU8(view.code_channel(0) + static_cast<size_t>(r.y0) * w + r.x0,
                                  static_cast<int64_t>(view.plane), w, r.hi - r.lo + 1, r.fx, r.fy,
                                  PlanarView::kCodeScale, off + r.lo, ostride, a + r.lo, stride);
  for (int x = r.valid_lo; x <= r.valid_hi; ++x) {
    if (x == r.lo) {
      x = r.hi;
      continue;
    }
    float rgb[3];
    if (!view.Sample(x + tx, r.vy, cubic, rgb)) continue;
    float e = 0;
    a[x] += 1.0f;
    for (int c = 0; c < 3; ++c) {
      const float dev = rgb[c] - off[c * ostride + x];
      a[(c + 1) * stride + x] += dev;
      e += dev * dev;
    }
    a[4 * stride + x] += e;
  }
}

// The cost of each pixel of row y from every voter's samples S (3 rows a voter, NaN: no vote),
// by ColorSampleCost.
void SampleCostRow(const float* S, int64_t stride, int voters, int w, int y,
                   const std::optional<PlanarView>& centre, const ScoreOptions& options,
                   float* cost_row) {
  thread_local std::vector<Vec3f> samples;
  thread_local std::vector<float> scratch;
  for (int x = 0; x < w; ++x) {
    samples.clear();
    for (int j = 0; j < voters; ++j) {
      const float r = S[3 * j * stride + x];
      if (r == r) samples.emplace_back(r, S[(3 * j + 1) * stride + x], S[(3 * j + 2) * stride + x]);
    }
    Vec3f c;
    if (centre) {
      const size_t i = static_cast<size_t>(y) * w + x;
      c = Vec3f(centre->channel(0)[i], centre->channel(1)[i], centre->channel(2)[i]);
    }
    cost_row[x] = ColorSampleCost(samples, options.cost, options.keep_fraction, options.min_cameras,
                                  &scratch, centre ? &c : nullptr, options.tolerance);
  }
}

// The luminance of the voters' mean colour per pixel (NaN where none voted).
void SampleMeanLuminanceRow(const float* S, int64_t stride, int voters, int w, float* mean_row) {
  for (int x = 0; x < w; ++x) {
    float sum[3] = {0, 0, 0};
    int count = 0;
    for (int j = 0; j < voters; ++j) {
      if (!(S[3 * j * stride + x] == S[3 * j * stride + x])) continue;
      for (int c = 0; c < 3; ++c) sum[c] += S[(3 * j + c) * stride + x];
      ++count;
    }
    mean_row[x] = count > 0 ? Luminance(sum[0] / count, sum[1] / count, sum[2] / count)
                            : std::numeric_limits<float>::quiet_NaN();
  }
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
                            const ScoreOptions& options, int w, int h, const ScoreRowSink& sink,
                            Progress* progress) {
  const int n = static_cast<int>(shifts.size());
  const int voters = static_cast<int>(views.size());
  const int64_t stride = w + sweep::kPadFloats;
  const bool cubic = options.filter == SampleFilter::kCubic;
  // keep[m]: how many of m valid samples the trimmed variance averages.
  const std::vector<int> keep = KeepCounts(voters, options.keep_fraction);
  enum class Mode { kVariance, kTrimmed, kRobust, kSamples };
  Mode mode = Mode::kSamples;
  if (options.cost == ColorCost::kVariance) mode = Mode::kVariance;
  if (options.cost == ColorCost::kTrimmedVariance && centre && keep[voters] <= sweep::kMaxKeep)
    mode = Mode::kTrimmed;
  if (options.cost == ColorCost::kRobust && centre) mode = Mode::kRobust;
  const int kmax = keep[voters];
  if (options.cost == ColorCost::kTrimmedVariance && centre && options.deviation_window > 0) {
    TrimmedWindowedSweep(
        voters, n, w, h, *centre, options,
        [&](int j, int k, int y, float* const out[3], float* tmp) {
          const ShiftedRow r =
              LocateShiftedRow(views[j], shifts[k][j].x(), shifts[k][j].y(), y, cubic);
          if (r.valid_hi < r.valid_lo) return false;
          SampleShiftedRow(views[j], r, shifts[k][j].x(), cubic, out, tmp);
          return true;
        },
        sink, progress);
    return;
  }
  // Accumulator rows per plane (the trimmed cost keeps every voter's deviations instead).
  const int acc_rows = mode == Mode::kVariance ? 5 : mode == Mode::kRobust ? 2 : 0;
  const float neg_inv = static_cast<float>(-1.0 / (2.0 * options.tolerance * options.tolerance));
  const float tau = static_cast<float>(3.0 * options.tolerance * options.tolerance);
  // The variance's offset: the centre view, or mid grey.
  std::vector<float> grey(3 * static_cast<size_t>(stride), 0.5f);
  // Planes per task: the accumulated costs take a block of planes per pass over the voters (the
  // view rows that nearby planes read stay in cache); the others keep every voter's row.
  const int block = mode == Mode::kVariance || mode == Mode::kRobust ? 8 : 1;
  const int blocks = (n + block - 1) / block;
  // The voters' mean colour (ScoreOptions::mean_luminance): the variance's accumulators hold it
  // already; the trimmed and robust costs sum the samples in 5 more rows per plane (about grey).
  const bool want_mean = options.mean_luminance;
  const int mean_rows = want_mean && (mode == Mode::kTrimmed || mode == Mode::kRobust) ? 5 : 0;
  ParallelFor(
      0, static_cast<int64_t>(blocks) * h,
      [&](int64_t index) {
        const int kb = static_cast<int>(index / h), y = static_cast<int>(index % h);
        const int k0 = kb * block, k1 = std::min(n, k0 + block);
        thread_local std::vector<float> S, acc, macc, E, cost_row, score_row, mean_row, tmp;
        S.resize(static_cast<size_t>(3 * (mode == Mode::kSamples ? voters : 1)) * stride);
        if (mode == Mode::kTrimmed) E.resize(static_cast<size_t>(voters) * stride);
        acc.resize(static_cast<size_t>(block) * acc_rows * stride);
        tmp.resize(stride + 4);
        cost_row.resize(stride);
        score_row.resize(stride);
        if (want_mean) mean_row.resize(stride);
        const size_t mean_plane = static_cast<size_t>(mean_rows) * stride;
        if (mean_rows > 0) macc.assign(static_cast<size_t>(k1 - k0) * mean_plane, 0.0f);
        const float* crow = centre ? centre->channel(0) + static_cast<size_t>(y) * w : nullptr;
        const int64_t cstride = centre ? static_cast<int64_t>(centre->plane) : 0;
        const size_t acc_plane = static_cast<size_t>(acc_rows) * stride;
        if (acc_rows > 0) {
          std::fill_n(acc.begin(), (k1 - k0) * acc_plane, 0.0f);
        }
        const float* off = crow ? crow : grey.data();  // the variance's offset
        const int64_t ostride = crow ? cstride : stride;
        // Voter j's samples of plane k, into the plane's accumulators or deviations.
        auto one = [&](int j, int k, const ShiftedRow& r) {
          float* base = mode == Mode::kSamples ? &S[(3 * j) * stride] : S.data();
          float* out[3] = {base, base + stride, base + 2 * stride};
          const double tx = shifts[k][j].x();
          float* a = acc_rows > 0 ? &acc[(k - k0) * acc_plane] : nullptr;
          if (r.valid_hi < r.valid_lo) {
            // The row is off the view: no votes. The accumulated costs add nothing; the trimmed
            // cost's deviations are NaN (no vote).
            if (mode == Mode::kTrimmed)
              std::fill_n(&E[j * stride], w, std::numeric_limits<float>::quiet_NaN());
            if (mode != Mode::kSamples) return;
          }
          if (mode == Mode::kVariance && views[j].is_codes() && !r.cubic_row && r.hi >= r.lo) {
            VarianceAccumulateCodes(views[j], r, tx, cubic, w, off, ostride, a, stride);
            return;
          }
          SampleShiftedRow(views[j], r, tx, cubic, out, tmp.data());
          if (mean_rows > 0)
            sweep::VarianceAccumulate(base, stride, grey.data(), stride, w,
                                      &macc[(k - k0) * mean_plane], stride);
          switch (mode) {
            case Mode::kVariance:
              sweep::VarianceAccumulate(base, stride, off, ostride, w, a, stride);
              break;
            case Mode::kTrimmed:
              sweep::SquaredDeviationRow(base, stride, crow, cstride, w, &E[j * stride]);
              break;
            case Mode::kRobust:
              sweep::RobustAccumulate(base, stride, crow, cstride, w, tau, a, stride);
              break;
            case Mode::kSamples: break;
          }
        };
        auto locate = [&](int j, int k) {
          return LocateShiftedRow(views[j], shifts[k][j].x(), shifts[k][j].y(), y, cubic);
        };
        for (int j = 0; j < voters; ++j)
          for (int k = k0; k < k1; ++k) one(j, k, locate(j, k));
        for (int k = k0; k < k1; ++k) {
          const float* a = acc_rows > 0 ? &acc[(k - k0) * acc_plane] : nullptr;
          switch (mode) {
            case Mode::kVariance:
              sweep::VarianceFinish(a, stride, w, options.min_cameras, cost_row.data());
              break;
            case Mode::kTrimmed:
              sweep::TrimmedCostRows(E.data(), stride, voters, w, keep.data(), kmax,
                                     options.min_cameras, cost_row.data());
              break;
            case Mode::kRobust:
              sweep::RobustFinish(a, stride, w, options.min_cameras, cost_row.data());
              break;
            case Mode::kSamples:
              SampleCostRow(S.data(), stride, voters, w, y, centre, options, cost_row.data());
              break;
          }
          sweep::ScoreRow(cost_row.data(), w, neg_inv, score_row.data());
          if (want_mean) {
            if (mode == Mode::kVariance) {
              MeanLuminanceRow(a, stride, off, ostride, w, mean_row.data());
            } else if (mode == Mode::kSamples) {
              SampleMeanLuminanceRow(S.data(), stride, voters, w, mean_row.data());
            } else {
              MeanLuminanceRow(&macc[(k - k0) * mean_plane], stride, grey.data(), stride, w,
                               mean_row.data());
            }
          }
          sink(k, y, cost_row.data(), score_row.data(), want_mean ? mean_row.data() : nullptr);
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
  return MeanOfSmallest(*scratch, KeptOf(n, keep_fraction));
}

void ComputeScoreRows(const LightField& lf, const DesiredCamera& reference,
                      const PlaneStack& planes, const ScoreOptions& options,
                      const ScoreRowSink& sink) {
  if (planes.size() == 0) ThrowInvalidArgument("ComputeScores: the plane stack is empty");
  if (!(options.keep_fraction > 0 && options.keep_fraction <= 1))
    ThrowInvalidArgument("ComputeScores: keep_fraction must be in (0, 1], got {}",
                         options.keep_fraction);
  if (!options.excluded.empty() && options.excluded.size() != lf.size())
    ThrowInvalidArgument("ComputeScores: excluded mask has {} entries for {} cameras",
                         options.excluded.size(), lf.size());
  if (!(options.tolerance > 0)) ThrowInvalidArgument("ComputeScores: tolerance must be > 0");
  if (options.deviation_window < 0 || options.deviation_window > kMaxDeviationWindow)
    ThrowInvalidArgument("ComputeScores: deviation_window must be in [0, {}], got {}",
                         kMaxDeviationWindow, options.deviation_window);
  if (!(options.window_gradient[0] >= 0 &&
        options.window_gradient[1] >= options.window_gradient[0] &&
        std::isfinite(options.window_gradient[1])))
    ThrowInvalidArgument("ComputeScores: window_gradient must be 0 <= lo <= hi, got {} and {}",
                         options.window_gradient[0], options.window_gradient[1]);

  const std::vector<int> voters = VotingCameras(lf, reference, options.aperture, options.excluded);
  if (options.centre_camera >= static_cast<int>(lf.size()))
    ThrowInvalidArgument("ComputeScores: no centre camera {}", options.centre_camera);
  if (options.centre_camera >= 0) {
    const Image& img = lf.camera(options.centre_camera).image;
    if (img.width() != reference.width() || img.height() != reference.height())
      ThrowInvalidArgument("ComputeScores: the centre camera's size differs from the reference");
  }
  const bool encoded = options.space == CostSpace::kEncoded;

  const int n = static_cast<int>(planes.size()), w = reference.width(), h = reference.height();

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
      planar_centre.emplace(lf.camera(options.centre_camera).image, encoded,
                            /*allow_codes=*/false);
    ComputeScoresShiftOnly(planar, planar_centre, shifts, options, w, h, sink,
                           progress ? &*progress : nullptr);
    if (progress) progress->Finish();
    return;
  }

  // Float RGB copies in the cost space, sampled by RgbView without decoding per sample.
  std::vector<RgbView> views;
  views.reserve(voters.size());
  for (int i : voters) views.emplace_back(lf.camera(i).image, encoded);
  std::optional<RgbView> centre_view;
  if (options.centre_camera >= 0)
    centre_view.emplace(lf.camera(options.centre_camera).image, encoded);

  if (options.cost == ColorCost::kTrimmedVariance && centre_view && options.deviation_window > 0) {
    const PlanarView planar_centre(lf.camera(options.centre_camera).image, encoded,
                                   /*allow_codes=*/false);
    const bool cubic = options.filter == SampleFilter::kCubic;
    TrimmedWindowedSweep(
        static_cast<int>(voters.size()), n, w, h, planar_centre, options,
        [&](int j, int k, int y, float* const out[3], float*) {
          const Mat3& H = homographies[k][j];
          for (int x = 0; x < w; ++x) {
            const double hz = H(2, 0) * x + H(2, 1) * y + H(2, 2);
            Vec3f c;
            bool ok = hz != 0;
            if (ok) {
              const double u = (H(0, 0) * x + H(0, 1) * y + H(0, 2)) / hz;
              const double vv = (H(1, 0) * x + H(1, 1) * y + H(1, 2)) / hz;
              ok = cubic ? views[j].Bicubic(u, vv, &c) : views[j].Bilerp(u, vv, &c);
            }
            for (int ch = 0; ch < 3; ++ch)
              out[ch][x] = ok ? c[ch] : std::numeric_limits<float>::quiet_NaN();
          }
          return true;
        },
        sink, progress ? &*progress : nullptr);
    if (progress) progress->Finish();
    return;
  }

  ParallelFor(0, static_cast<int64_t>(n) * h,
              [&](int64_t index) {
                const int k = static_cast<int>(index / h), y = static_cast<int>(index % h);
                std::vector<Vec3f> samples;
                samples.reserve(voters.size());
                std::vector<float> scratch;
                thread_local std::vector<float> cost_row, score_row, mean_row;
                cost_row.resize(w);
                score_row.resize(w);
                mean_row.resize(w);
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
                  if (options.mean_luminance) {
                    Vec3f sum = Vec3f::Zero();
                    for (const Vec3f& c : samples) sum += c;
                    const float m = static_cast<float>(samples.size());
                    mean_row[x] = samples.empty() ? std::numeric_limits<float>::quiet_NaN()
                                                  : Luminance(sum[0] / m, sum[1] / m, sum[2] / m);
                  }
                }
                sink(k, y, cost_row.data(), score_row.data(),
                     options.mean_luminance ? mean_row.data() : nullptr);
                if (progress) progress->Advance();
              },
              {.grain = 4});
  if (progress) progress->Finish();
}

ScoreVolume ComputeScores(const LightField& lf, const DesiredCamera& reference,
                          const PlaneStack& planes, const ScoreOptions& options) {
  ScoreVolume v;
  v.width = reference.width();
  v.height = reference.height();
  v.reference = reference.projection();
  v.planes = planes.planes;
  v.disparities = planes.disparities;
  v.inverse_depths = planes.inverse_depths;
  const int n = static_cast<int>(planes.size()), w = v.width, h = v.height;
  // The slices are allocated (and their pages first touched) in parallel.
  v.cost.resize(n);
  v.score.resize(n);
  ParallelFor(0, 2 * static_cast<int64_t>(n),
              [&](int64_t i) { (i < n ? v.cost[i] : v.score[i - n]) = Image(w, h, 1); });
  ComputeScoreRows(lf, reference, planes, options,
                   [&](int k, int y, const float* cost, const float* score, const float*) {
                     std::copy_n(cost, w, &v.cost[k].at(0, y, 0));
                     std::copy_n(score, w, &v.score[k].at(0, y, 0));
                   });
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
  std::vector<double> total(n, 0.0);  // each plane's sum in pixel order (repeatable)
  ParallelFor(0, n, [&](int64_t j) {
    const float* sj = volume.score[j].data<float>();
    double t = 0;
    for (size_t i = 0; i < pixels; ++i) t += sj[i];
    total[j] = t;
  });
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
    const size_t w = static_cast<size_t>(volume.width);
    ParallelFor(0, volume.height, [&](int64_t y) {
      for (size_t i = static_cast<size_t>(y) * w; i < static_cast<size_t>(y + 1) * w; ++i) {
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
    });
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
