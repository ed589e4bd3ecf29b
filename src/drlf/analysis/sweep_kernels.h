#pragma once
// SIMD inner loops of the rectified plane sweep (scores.cc): when every plane maps the reference
// view into each data view by a pure translation (the shift-only case: planes parallel to the
// camera surface, views rectified), a plane's samples from one view are that view shifted by a
// constant sub-pixel offset, so a row of them is one bilinear blend of two rows with constant
// weights: the shift-and-add of the coherent renderer (render/coherent_kernels.h), here followed
// by the colour cost over the voting views. Written once with Highway and dispatched at run time
// to the best target of the CPU. Internal to drlf::analysis.
//
// Sample buffers are planar: voter j's channel c of a row starts at S + (3 j + c) * stride. A
// sample that is off its view (no vote) is NaN in every channel. Kernels may read and write up to
// kPadFloats floats past the end of a span, so callers pad every buffer by that much.

#include <cstdint>

namespace drlf::sweep {

inline constexpr int kPadFloats = 64;

// out[i] = (1 - fy) ((1 - fx) a[i] + fx a[i + 1]) + fy ((1 - fx) b[i] + fx b[i + 1]) for
// i in [0, n), in the same operation order as RgbView::Bilerp (lerp along x, then along y).
void LerpRow(const float* a, const float* b, int64_t n, float fx, float fy, float* out);

// Catmull-Rom (Keys, a = -1/2) weights of the taps at -1, 0, 1, 2 for a fraction t in [0, 1].
inline void CubicWeights(float t, float w[4]) {
  const float t2 = t * t, t3 = t2 * t;
  w[0] = 0.5f * (-t3 + 2 * t2 - t);
  w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
  w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
  w[3] = 0.5f * (t3 - t2);
}

// out[i] = sum_m wx[m] sum_j wy[j] rows[j][i + m] for i in [0, n): the separable Catmull-Rom
// sample at a constant fraction, rows[j] pointing at the tap x0 - 1 of rows y0 - 1 + j. tmp holds
// n + 3 + kPadFloats floats.
void CubicRow(const float* const rows[4], int64_t n, const float wx[4], const float wy[4],
              float* tmp, float* out);

// LerpRow and CubicRow on rows of u8 code values (a view kept as its 8-bit codes: a quarter of the
// memory traffic of floats, and no conversion pass), the result times scale (1/255: the encoded
// cost space's code / 255). Buffers are padded by kPadFloats bytes.
void LerpRowU8(const uint8_t* a, const uint8_t* b, int64_t n, float fx, float fy, float scale,
               float* out);
void CubicRowU8(const uint8_t* const rows[4], int64_t n, const float wx[4], const float wy[4],
                float scale, float* tmp, float* out);

// src: n interleaved pixels of `channels` (1, 3 or 4) u8 values -> three planes (grey: the one
// value thrice; the fourth channel dropped).
void DeinterleaveU8(const uint8_t* src, int channels, int64_t n, uint8_t* r, uint8_t* g,
                    uint8_t* b);

// Incremental costs over the voters, one sample row (planar RGB, channel c at s + c * stride,
// NaN where the sample is off its view) at a time, into accumulator rows (row r at
// acc + r * acc_stride) that the Finish kernels turn into the cost (NaN where fewer than min_count
// samples, or none, are valid).
//
// Variance (ColorCost::kVariance): 5 rows (count, the sums of s - o per channel, the sum of
// |s - o|^2) about an offset o (planar RGB rows, e.g. the centre view, so that consistent samples
// sum small numbers). Zero them first.
void VarianceAccumulate(const float* s, int64_t stride, const float* offset, int64_t offset_stride,
                        int64_t n, float* acc, int64_t acc_stride);
// LerpRowU8 of the three channel planes (channel c at row + c * channel_stride, the next row at
// row_stride) followed by VarianceAccumulate, fused: every one of the n samples is valid, and no
// lane past n is touched (a span of a row, not the whole row).
void LerpVarianceAccumulateU8(const uint8_t* row, int64_t channel_stride, int64_t row_stride,
                              int64_t n, float fx, float fy, float scale, const float* offset,
                              int64_t offset_stride, float* acc, int64_t acc_stride);
void VarianceFinish(const float* acc, int64_t acc_stride, int64_t n, int min_count, float* cost);

// Trimmed variance about a centre (ColorCost::kTrimmedVariance with a centre camera): kmax + 1
// rows, the kmax smallest squared deviations so far, sorted, then the count. Fill the ranks with
// +inf and the count with 0 first. Finish averages the keep[m] smallest of the m valid (keep has
// voters + 1 entries in [1, kmax]).
inline constexpr int kMaxKeep = 40;
void TrimmedInsert(const float* s, int64_t stride, const float* centre, int64_t centre_stride,
                   int64_t n, int kmax, float* acc, int64_t acc_stride);
void TrimmedFinish(const float* acc, int64_t acc_stride, int64_t n, const int* keep, int kmax,
                   int voters, int min_count, float* cost);

// The same trimmed cost from all the voters' squared deviations at once (row j at
// e + j * e_stride, NaN where voter j has no sample), the ranks held in registers: per pixel the
// mean of the keep[m] smallest of its m valid deviations, NaN where m is 0 or below min_count.
// Equal to TrimmedInsert over the voters then TrimmedFinish. kmax <= kMaxKeep.
void SquaredDeviationRow(const float* s, int64_t stride, const float* centre, int64_t centre_stride,
                         int64_t n, float* e);
void TrimmedCostRows(const float* e, int64_t e_stride, int voters, int64_t n, const int* keep,
                     int kmax, int min_count, float* cost);

// One voter's squared deviations at a reference row, smoothed where the texture is weak
// (ScoreOptions::deviation_window): own is the row's per-pixel deviations (NaN: no vote), rows
// the nrows (<= 2 radius + 1) deviation rows of the window that lie in the image, own among them.
// out[i] = own[i] + alpha[i] (mean of the window's valid values - own[i]), the window
// (2 radius + 1) columns wide and cut at the row's ends; NaN where own[i] is NaN. tmp holds
// 2 (n + 2 radius + kPadFloats) floats.
void WindowedDeviationRow(const float* const* rows, int nrows, int64_t n, int radius,
                          const float* alpha, const float* own, float* tmp, float* out);

// Robust mean about a centre (ColorCost::kRobust): 2 rows (count, sum of tau e / (e + tau)).
void RobustAccumulate(const float* s, int64_t stride, const float* centre, int64_t centre_stride,
                      int64_t n, float tau, float* acc, int64_t acc_stride);
void RobustFinish(const float* acc, int64_t acc_stride, int64_t n, int min_count, float* cost);

// score[i] = exp(cost[i] * neg_inv_two_tol2), 0 where cost is NaN (ScoreFromCost).
void ScoreRow(const float* cost, int64_t n, float neg_inv_two_tol2, float* score);

}  // namespace drlf::sweep
