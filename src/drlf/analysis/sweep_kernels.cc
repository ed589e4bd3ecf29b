// Highway kernels of the rectified plane sweep; see sweep_kernels.h. Compiled once per SIMD
// target (foreach_target), dispatched at run time to the best target of the CPU.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "drlf/analysis/sweep_kernels.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <algorithm>
#include <cmath>
#include <limits>

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "drlf/analysis/sweep_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace drlf::sweep {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void LerpRow(const float* HWY_RESTRICT a, const float* HWY_RESTRICT b, int64_t n, float fx,
             float fy, float* HWY_RESTRICT out) {
  const hn::ScalableTag<float> d;
  const int64_t L = hn::Lanes(d);
  const auto vfx = hn::Set(d, fx), vfy = hn::Set(d, fy);
  for (int64_t i = 0; i < n; i += L) {
    const auto a0 = hn::LoadU(d, a + i), a1 = hn::LoadU(d, a + i + 1);
    const auto b0 = hn::LoadU(d, b + i), b1 = hn::LoadU(d, b + i + 1);
    const auto top = hn::MulAdd(vfx, hn::Sub(a1, a0), a0);
    const auto bottom = hn::MulAdd(vfx, hn::Sub(b1, b0), b0);
    hn::StoreU(hn::MulAdd(vfy, hn::Sub(bottom, top), top), d, out + i);
  }
}

// Catmull-Rom weights (0, 1, 0, 0): a whole-pixel shift, whose pass is a copy (the same values as
// the weighted sum).
inline bool UnitCubicWeights(const float w[4]) {
  return w[0] == 0.0f && w[1] == 1.0f && w[2] == 0.0f && w[3] == 0.0f;
}

// The horizontal pass of CubicRow and CubicRowU8: out[i] = sum_m wx[m] tmp[i + m].
template <class D>
HWY_INLINE void CubicHorizontal(D d, const float* HWY_RESTRICT tmp, int64_t n, const float wx[4],
                                float* HWY_RESTRICT out) {
  const int64_t L = hn::Lanes(d);
  if (UnitCubicWeights(wx)) {
    for (int64_t i = 0; i < n; i += L) hn::StoreU(hn::LoadU(d, tmp + i + 1), d, out + i);
    return;
  }
  const auto x0 = hn::Set(d, wx[0]), x1 = hn::Set(d, wx[1]), x2 = hn::Set(d, wx[2]),
             x3 = hn::Set(d, wx[3]);
  for (int64_t i = 0; i < n; i += L) {
    auto v = hn::Mul(x0, hn::LoadU(d, tmp + i));
    v = hn::MulAdd(x1, hn::LoadU(d, tmp + i + 1), v);
    v = hn::MulAdd(x2, hn::LoadU(d, tmp + i + 2), v);
    hn::StoreU(hn::MulAdd(x3, hn::LoadU(d, tmp + i + 3), v), d, out + i);
  }
}

void CubicRow(const float* const rows[4], int64_t n, const float wx[4], const float wy[4],
              float* HWY_RESTRICT tmp, float* HWY_RESTRICT out) {
  const hn::ScalableTag<float> d;
  const int64_t L = hn::Lanes(d);
  const auto y0 = hn::Set(d, wy[0]), y1 = hn::Set(d, wy[1]), y2 = hn::Set(d, wy[2]),
             y3 = hn::Set(d, wy[3]);
  for (int64_t i = 0; i < n + 3; i += L) {
    auto v = hn::Mul(y0, hn::LoadU(d, rows[0] + i));
    v = hn::MulAdd(y1, hn::LoadU(d, rows[1] + i), v);
    v = hn::MulAdd(y2, hn::LoadU(d, rows[2] + i), v);
    hn::StoreU(hn::MulAdd(y3, hn::LoadU(d, rows[3] + i), v), d, tmp + i);
  }
  CubicHorizontal(d, tmp, n, wx, out);
}

// u8 code values as floats (16 codes per AVX-512 vector of floats).
template <class DF>
HWY_INLINE hn::Vec<DF> LoadCodes(DF df, const uint8_t* HWY_RESTRICT p) {
  const hn::Rebind<uint8_t, DF> du8;
  const hn::Rebind<int32_t, DF> di32;
  return hn::ConvertTo(df, hn::PromoteTo(di32, hn::LoadU(du8, p)));
}

void LerpRowU8(const uint8_t* HWY_RESTRICT a, const uint8_t* HWY_RESTRICT b, int64_t n, float fx,
               float fy, float scale, float* HWY_RESTRICT out) {
  const hn::ScalableTag<float> d;
  const int64_t L = hn::Lanes(d);
  const auto vfx = hn::Set(d, fx), vfy = hn::Set(d, fy), vs = hn::Set(d, scale);
  for (int64_t i = 0; i < n; i += L) {
    const auto a0 = LoadCodes(d, a + i), a1 = LoadCodes(d, a + i + 1);
    const auto b0 = LoadCodes(d, b + i), b1 = LoadCodes(d, b + i + 1);
    const auto top = hn::MulAdd(vfx, hn::Sub(a1, a0), a0);
    const auto bottom = hn::MulAdd(vfx, hn::Sub(b1, b0), b0);
    hn::StoreU(hn::Mul(vs, hn::MulAdd(vfy, hn::Sub(bottom, top), top)), d, out + i);
  }
}

void CubicRowU8(const uint8_t* const rows[4], int64_t n, const float wx[4], const float wy[4],
                float scale, float* HWY_RESTRICT tmp, float* HWY_RESTRICT out) {
  const hn::ScalableTag<float> d;
  const int64_t L = hn::Lanes(d);
  // A view in the reference's row has no vertical shift, one in its column no horizontal one.
  if (UnitCubicWeights(wy)) {
    const auto vs = hn::Set(d, scale);
    for (int64_t i = 0; i < n + 3; i += L)
      hn::StoreU(hn::Mul(vs, LoadCodes(d, rows[1] + i)), d, tmp + i);
  } else {
    // The code scale folds into the vertical weights.
    const auto y0 = hn::Set(d, wy[0] * scale), y1 = hn::Set(d, wy[1] * scale),
               y2 = hn::Set(d, wy[2] * scale), y3 = hn::Set(d, wy[3] * scale);
    for (int64_t i = 0; i < n + 3; i += L) {
      auto v = hn::Mul(y0, LoadCodes(d, rows[0] + i));
      v = hn::MulAdd(y1, LoadCodes(d, rows[1] + i), v);
      v = hn::MulAdd(y2, LoadCodes(d, rows[2] + i), v);
      hn::StoreU(hn::MulAdd(y3, LoadCodes(d, rows[3] + i), v), d, tmp + i);
    }
  }
  CubicHorizontal(d, tmp, n, wx, out);
}

// The variance's accumulator rows at a (count, the three sums, the sum of squares) plus the
// deviations r, g, b in the lanes of valid.
template <class D, class M, class V>
HWY_INLINE void AddVarianceTerms(D d, M valid, V r, V g, V b, float* HWY_RESTRICT a,
                                 int64_t acc_stride) {
  hn::StoreU(hn::Add(hn::LoadU(d, a), hn::IfThenElseZero(valid, hn::Set(d, 1.0f))), d, a);
  hn::StoreU(hn::Add(hn::LoadU(d, a + acc_stride), hn::IfThenElseZero(valid, r)), d,
             a + acc_stride);
  hn::StoreU(hn::Add(hn::LoadU(d, a + 2 * acc_stride), hn::IfThenElseZero(valid, g)), d,
             a + 2 * acc_stride);
  hn::StoreU(hn::Add(hn::LoadU(d, a + 3 * acc_stride), hn::IfThenElseZero(valid, b)), d,
             a + 3 * acc_stride);
  const V e = hn::MulAdd(b, b, hn::MulAdd(g, g, hn::Mul(r, r)));
  hn::StoreU(hn::Add(hn::LoadU(d, a + 4 * acc_stride), hn::IfThenElseZero(valid, e)), d,
             a + 4 * acc_stride);
}

void LerpVarianceAccumulateU8(const uint8_t* HWY_RESTRICT row, int64_t channel_stride,
                              int64_t row_stride, int64_t n, float fx, float fy, float scale,
                              const float* HWY_RESTRICT offset, int64_t offset_stride,
                              float* HWY_RESTRICT acc, int64_t acc_stride) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int64_t L = hn::Lanes(d);
  // The four taps' bilinear weights times the scale: a multiply and three fused multiply-adds
  // per sample (LerpRowU8's value to float rounding).
  const V w00 = hn::Set(d, scale * (1 - fx) * (1 - fy)), w01 = hn::Set(d, scale * fx * (1 - fy));
  const V w10 = hn::Set(d, scale * (1 - fx) * fy), w11 = hn::Set(d, scale * fx * fy);
  const auto sample = [&](const uint8_t* p, int64_t i) {
    V v = hn::Mul(w00, LoadCodes(d, p + i));
    v = hn::MulAdd(w01, LoadCodes(d, p + i + 1), v);
    v = hn::MulAdd(w10, LoadCodes(d, p + row_stride + i), v);
    return hn::MulAdd(w11, LoadCodes(d, p + row_stride + i + 1), v);
  };
  for (int64_t i = 0; i < n; i += L) {
    // Every lane below n is a valid sample; the lanes past it belong to other pixels.
    const auto valid = hn::FirstN(d, static_cast<size_t>(n - i));
    const V r = hn::Sub(sample(row, i), hn::LoadU(d, offset + i));
    const V g = hn::Sub(sample(row + channel_stride, i), hn::LoadU(d, offset + offset_stride + i));
    const V b =
        hn::Sub(sample(row + 2 * channel_stride, i), hn::LoadU(d, offset + 2 * offset_stride + i));
    AddVarianceTerms(d, valid, r, g, b, acc + i, acc_stride);
  }
}

void DeinterleaveU8(const uint8_t* HWY_RESTRICT src, int channels, int64_t n,
                    uint8_t* HWY_RESTRICT r, uint8_t* HWY_RESTRICT g, uint8_t* HWY_RESTRICT b) {
  const hn::ScalableTag<uint8_t> d;
  const int64_t L = hn::Lanes(d);
  int64_t i = 0;
  if (channels == 3) {
    for (; i + L <= n; i += L) {
      hn::Vec<decltype(d)> v0, v1, v2;
      hn::LoadInterleaved3(d, src + 3 * i, v0, v1, v2);
      hn::StoreU(v0, d, r + i);
      hn::StoreU(v1, d, g + i);
      hn::StoreU(v2, d, b + i);
    }
  } else if (channels == 4) {
    for (; i + L <= n; i += L) {
      hn::Vec<decltype(d)> v0, v1, v2, v3;
      hn::LoadInterleaved4(d, src + 4 * i, v0, v1, v2, v3);
      hn::StoreU(v0, d, r + i);
      hn::StoreU(v1, d, g + i);
      hn::StoreU(v2, d, b + i);
    }
  }
  for (; i < n; ++i) {
    const uint8_t* p = src + i * channels;
    r[i] = p[0];
    g[i] = p[channels < 3 ? 0 : 1];
    b[i] = p[channels < 3 ? 0 : 2];
  }
}

template <class D, class V>
HWY_INLINE V SquaredDeviation(D d, const float* HWY_RESTRICT s, int64_t stride,
                              const float* HWY_RESTRICT o, int64_t o_stride, int64_t i) {
  const V r = hn::Sub(hn::LoadU(d, s + i), hn::LoadU(d, o + i));
  const V g = hn::Sub(hn::LoadU(d, s + stride + i), hn::LoadU(d, o + o_stride + i));
  const V b = hn::Sub(hn::LoadU(d, s + 2 * stride + i), hn::LoadU(d, o + 2 * o_stride + i));
  return hn::MulAdd(b, b, hn::MulAdd(g, g, hn::Mul(r, r)));
}

void VarianceAccumulate(const float* HWY_RESTRICT s, int64_t stride,
                        const float* HWY_RESTRICT offset, int64_t offset_stride, int64_t n,
                        float* HWY_RESTRICT acc, int64_t acc_stride) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int64_t L = hn::Lanes(d);
  for (int64_t i = 0; i < n; i += L) {
    const V r = hn::Sub(hn::LoadU(d, s + i), hn::LoadU(d, offset + i));
    const V g = hn::Sub(hn::LoadU(d, s + stride + i), hn::LoadU(d, offset + offset_stride + i));
    const V b =
        hn::Sub(hn::LoadU(d, s + 2 * stride + i), hn::LoadU(d, offset + 2 * offset_stride + i));
    const auto valid = hn::Eq(r, r);
    AddVarianceTerms(d, valid, r, g, b, acc + i, acc_stride);
  }
}

void VarianceFinish(const float* HWY_RESTRICT acc, int64_t acc_stride, int64_t n, int min_count,
                    float* HWY_RESTRICT cost) {
  const hn::ScalableTag<float> d;
  const int64_t L = hn::Lanes(d);
  const auto one = hn::Set(d, 1.0f), zero = hn::Zero(d);
  const auto nan = hn::Set(d, std::numeric_limits<float>::quiet_NaN());
  const auto min_n = hn::Set(d, static_cast<float>(std::max(min_count, 1)));
  for (int64_t i = 0; i < n; i += L) {
    const auto cnt = hn::LoadU(d, acc + i);
    const auto inv = hn::Div(one, hn::Max(cnt, one));
    const auto m0 = hn::Mul(hn::LoadU(d, acc + acc_stride + i), inv);
    const auto m1 = hn::Mul(hn::LoadU(d, acc + 2 * acc_stride + i), inv);
    const auto m2 = hn::Mul(hn::LoadU(d, acc + 3 * acc_stride + i), inv);
    const auto mean_sq = hn::MulAdd(m2, m2, hn::MulAdd(m1, m1, hn::Mul(m0, m0)));
    const auto var =
        hn::Max(zero, hn::Sub(hn::Mul(hn::LoadU(d, acc + 4 * acc_stride + i), inv), mean_sq));
    hn::StoreU(hn::IfThenElse(hn::Lt(cnt, min_n), nan, var), d, cost + i);
  }
}

void TrimmedInsert(const float* HWY_RESTRICT s, int64_t stride, const float* HWY_RESTRICT centre,
                   int64_t centre_stride, int64_t n, int kmax, float* HWY_RESTRICT acc,
                   int64_t acc_stride) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int64_t L = hn::Lanes(d);
  const V one = hn::Set(d, 1.0f);
  const V inf = hn::Set(d, std::numeric_limits<float>::infinity());
  float* count = acc + kmax * acc_stride;
  const float* last = acc + (kmax - 1) * acc_stride;
  for (int64_t i = 0; i < n; i += L) {
    const V e = SquaredDeviation<decltype(d), V>(d, s, stride, centre, centre_stride, i);
    const auto valid = hn::Eq(e, e);
    hn::StoreU(hn::Add(hn::LoadU(d, count + i), hn::IfThenElseZero(valid, one)), d, count + i);
    V v = hn::IfThenElse(valid, e, inf);
    // Bubble v into the sorted ranks (a sorting network's min/max pairs, exact); skipped when no
    // lane beats the kmax-th smallest.
    if (hn::AllTrue(d, hn::Ge(v, hn::LoadU(d, last + i)))) continue;
    float* q = acc + i;
    for (int k = 0; k < kmax; ++k, q += acc_stride) {
      const V old = hn::LoadU(d, q);
      hn::StoreU(hn::Min(old, v), d, q);
      v = hn::Max(old, v);
    }
  }
}

void SquaredDeviationRow(const float* HWY_RESTRICT s, int64_t stride,
                         const float* HWY_RESTRICT centre, int64_t centre_stride, int64_t n,
                         float* HWY_RESTRICT e) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int64_t L = hn::Lanes(d);
  for (int64_t i = 0; i < n; i += L)
    hn::StoreU(SquaredDeviation<decltype(d), V>(d, s, stride, centre, centre_stride, i), d, e + i);
}

// TrimmedCostRows with N ranks kept in registers (N >= kmax; the ranks past kmax only ever hold
// values no smaller than the kmax smallest, so the sums are those of TrimmedInsert + Finish).
template <int N>
void TrimmedCostRowsN(const float* HWY_RESTRICT e, int64_t e_stride, int voters, int64_t n,
                      const int* HWY_RESTRICT keep, int min_count, float* HWY_RESTRICT cost) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int64_t L = hn::Lanes(d);
  const V one = hn::Set(d, 1.0f), zero = hn::Zero(d);
  const V inf = hn::Set(d, std::numeric_limits<float>::infinity());
  const V all = hn::Set(d, static_cast<float>(voters));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int full_keep = keep[voters];
  const bool full_ok = voters >= min_count && voters > 0;
  HWY_ALIGN float ranks[N * (HWY_MAX_BYTES / sizeof(float))];
  HWY_ALIGN float counts[HWY_MAX_BYTES / sizeof(float)];
  for (int64_t i = 0; i < n; i += L) {
#if HWY_HAVE_SCALABLE
    // Sizeless vectors (SVE, RVV) cannot form an array: the ranks live in memory.
    for (int k = 0; k < N; ++k) hn::Store(inf, d, ranks + k * L);
#define DRLF_RANK_GET(k) hn::Load(d, ranks + (k)*L)
#define DRLF_RANK_SET(k, x) hn::Store((x), d, ranks + (k)*L)
#else
    V r[N];
    for (int k = 0; k < N; ++k) r[k] = inf;
#define DRLF_RANK_GET(k) r[k]
#define DRLF_RANK_SET(k, x) r[k] = (x)
#endif
    V cnt = zero;
    for (int j = 0; j < voters; ++j) {
      V v = hn::LoadU(d, e + j * e_stride + i);
      const auto valid = hn::Eq(v, v);
      cnt = hn::Add(cnt, hn::IfThenElseZero(valid, one));
      v = hn::IfThenElse(valid, v, inf);
      for (int k = 0; k < N; ++k) {
        const V old = DRLF_RANK_GET(k);
        DRLF_RANK_SET(k, hn::Min(old, v));
        v = hn::Max(old, v);
      }
    }
    if (full_ok && hn::AllTrue(d, hn::Eq(cnt, all))) {
      V sum = zero;
      for (int k = 0; k < full_keep; ++k) sum = hn::Add(sum, DRLF_RANK_GET(k));
      hn::StoreU(hn::Div(sum, hn::Set(d, static_cast<float>(full_keep))), d, cost + i);
      continue;
    }
#if !HWY_HAVE_SCALABLE
    for (int k = 0; k < N; ++k) hn::Store(r[k], d, ranks + k * L);
#endif
#undef DRLF_RANK_GET
#undef DRLF_RANK_SET
    hn::Store(cnt, d, counts);
    for (int64_t l = 0; l < L; ++l) {
      const int m = static_cast<int>(counts[l]);
      if (m == 0 || m < min_count) {
        cost[i + l] = nan;
        continue;
      }
      const int K = keep[m];
      float sum = 0;
      for (int k = 0; k < K; ++k) sum += ranks[k * L + l];
      cost[i + l] = sum / static_cast<float>(K);
    }
  }
}

void TrimmedCostRows(const float* HWY_RESTRICT e, int64_t e_stride, int voters, int64_t n,
                     const int* HWY_RESTRICT keep, int kmax, int min_count,
                     float* HWY_RESTRICT cost) {
  // Rank counts instantiated: the next one up from kmax (27 vectors of ranks and the few
  // temporaries fill AVX-512's 32 registers).
  if (kmax <= 8) return TrimmedCostRowsN<8>(e, e_stride, voters, n, keep, min_count, cost);
  if (kmax <= 14) return TrimmedCostRowsN<14>(e, e_stride, voters, n, keep, min_count, cost);
  if (kmax <= 20) return TrimmedCostRowsN<20>(e, e_stride, voters, n, keep, min_count, cost);
  if (kmax <= 27) return TrimmedCostRowsN<27>(e, e_stride, voters, n, keep, min_count, cost);
  return TrimmedCostRowsN<kMaxKeep>(e, e_stride, voters, n, keep, min_count, cost);
}

void TrimmedFinish(const float* HWY_RESTRICT acc, int64_t acc_stride, int64_t n,
                   const int* HWY_RESTRICT keep, int kmax, int voters, int min_count,
                   float* HWY_RESTRICT cost) {
  const hn::ScalableTag<float> d;
  const int64_t L = hn::Lanes(d);
  const float* count = acc + kmax * acc_stride;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int full_keep = keep[voters];
  const auto all = hn::Set(d, static_cast<float>(voters));
  for (int64_t i = 0; i < n; i += L) {
    if (voters >= min_count && voters > 0 && hn::AllTrue(d, hn::Eq(hn::LoadU(d, count + i), all))) {
      auto sum = hn::Zero(d);
      for (int k = 0; k < full_keep; ++k)
        sum = hn::Add(sum, hn::LoadU(d, acc + k * acc_stride + i));
      hn::StoreU(hn::Div(sum, hn::Set(d, static_cast<float>(full_keep))), d, cost + i);
      continue;
    }
    for (int64_t l = i; l < std::min(i + L, n); ++l) {
      const int m = static_cast<int>(count[l]);
      if (m == 0 || m < min_count) {
        cost[l] = nan;
        continue;
      }
      const int K = keep[m];
      float sum = 0;
      for (int k = 0; k < K; ++k) sum += acc[k * acc_stride + l];
      cost[l] = sum / static_cast<float>(K);
    }
  }
}

void RobustAccumulate(const float* HWY_RESTRICT s, int64_t stride, const float* HWY_RESTRICT centre,
                      int64_t centre_stride, int64_t n, float tau, float* HWY_RESTRICT acc,
                      int64_t acc_stride) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int64_t L = hn::Lanes(d);
  const V one = hn::Set(d, 1.0f), t = hn::Set(d, tau);
  for (int64_t i = 0; i < n; i += L) {
    const V e = SquaredDeviation<decltype(d), V>(d, s, stride, centre, centre_stride, i);
    const auto valid = hn::Eq(e, e);
    hn::StoreU(hn::Add(hn::LoadU(d, acc + i), hn::IfThenElseZero(valid, one)), d, acc + i);
    const V rho = hn::Div(hn::Mul(t, e), hn::Add(e, t));
    hn::StoreU(hn::Add(hn::LoadU(d, acc + acc_stride + i), hn::IfThenElseZero(valid, rho)), d,
               acc + acc_stride + i);
  }
}

void RobustFinish(const float* HWY_RESTRICT acc, int64_t acc_stride, int64_t n, int min_count,
                  float* HWY_RESTRICT cost) {
  const hn::ScalableTag<float> d;
  const int64_t L = hn::Lanes(d);
  const auto one = hn::Set(d, 1.0f);
  const auto nan = hn::Set(d, std::numeric_limits<float>::quiet_NaN());
  const auto min_n = hn::Set(d, static_cast<float>(std::max(min_count, 1)));
  for (int64_t i = 0; i < n; i += L) {
    const auto cnt = hn::LoadU(d, acc + i);
    const auto mean = hn::Div(hn::LoadU(d, acc + acc_stride + i), hn::Max(cnt, one));
    hn::StoreU(hn::IfThenElse(hn::Lt(cnt, min_n), nan, mean), d, cost + i);
  }
}

void ScoreRow(const float* HWY_RESTRICT cost, int64_t n, float neg_inv_two_tol2,
              float* HWY_RESTRICT score) {
  const hn::ScalableTag<float> d;
  const int64_t L = hn::Lanes(d);
  const auto k = hn::Set(d, neg_inv_two_tol2);
  for (int64_t i = 0; i < n; i += L) {
    const auto c = hn::LoadU(d, cost + i);
    const auto valid = hn::Eq(c, c);
    const auto e = hn::Exp(d, hn::Mul(hn::IfThenElseZero(valid, c), k));
    hn::StoreU(hn::IfThenElseZero(valid, e), d, score + i);
  }
}

void WindowedDeviationRow(const float* const* HWY_RESTRICT rows, int nrows, int64_t n, int radius,
                          const float* HWY_RESTRICT alpha, const float* HWY_RESTRICT own,
                          float* HWY_RESTRICT tmp, float* HWY_RESTRICT out) {
  const hn::ScalableTag<float> d;
  const int64_t L = hn::Lanes(d);
  const int64_t R = radius;
  // The column sums (valid values and their count) of the rows, at tmp + R and tmp + cnt + R,
  // with R zeros either side (the window is cut at the row's ends).
  const int64_t span = n + 2 * R + kPadFloats;
  float* sum = tmp;
  float* cnt = tmp + span;
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  for (int64_t i = 0; i < R; ++i) sum[i] = cnt[i] = sum[R + n + i] = cnt[R + n + i] = 0.0f;
  for (int64_t i = 0; i < n; i += L) {
    auto s = zero, c = zero;
    for (int r = 0; r < nrows; ++r) {
      const auto v = hn::LoadU(d, rows[r] + i);
      const auto valid = hn::Eq(v, v);
      s = hn::Add(s, hn::IfThenElseZero(valid, v));
      c = hn::Add(c, hn::IfThenElseZero(valid, one));
    }
    hn::StoreU(s, d, sum + R + i);
    hn::StoreU(c, d, cnt + R + i);
  }
  // The lanes past n that the loop above wrote are read below only for outputs past n.
  for (int64_t i = 0; i < R; ++i) sum[R + n + i] = cnt[R + n + i] = 0.0f;
  for (int64_t i = 0; i < n; i += L) {
    auto s = zero, c = zero;
    for (int64_t m = 0; m <= 2 * R; ++m) {
      s = hn::Add(s, hn::LoadU(d, sum + i + m));
      c = hn::Add(c, hn::LoadU(d, cnt + i + m));
    }
    const auto p = hn::LoadU(d, own + i);
    const auto a = hn::LoadU(d, alpha + i);
    const auto valid = hn::Eq(p, p);
    // p valid: it is one of the window's values, so c >= 1.
    const auto win = hn::Div(s, hn::Max(c, one));
    hn::StoreU(hn::IfThenElse(valid, hn::MulAdd(a, hn::Sub(win, p), p), p), d, out + i);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace drlf::sweep
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace drlf::sweep {

HWY_EXPORT(LerpRow);
HWY_EXPORT(CubicRow);
HWY_EXPORT(LerpRowU8);
HWY_EXPORT(CubicRowU8);
HWY_EXPORT(LerpVarianceAccumulateU8);
HWY_EXPORT(DeinterleaveU8);
HWY_EXPORT(VarianceAccumulate);
HWY_EXPORT(VarianceFinish);
HWY_EXPORT(TrimmedInsert);
HWY_EXPORT(TrimmedFinish);
HWY_EXPORT(SquaredDeviationRow);
HWY_EXPORT(TrimmedCostRows);
HWY_EXPORT(RobustAccumulate);
HWY_EXPORT(RobustFinish);
HWY_EXPORT(ScoreRow);
HWY_EXPORT(WindowedDeviationRow);

void LerpRow(const float* a, const float* b, int64_t n, float fx, float fy, float* out) {
  HWY_DYNAMIC_DISPATCH(LerpRow)(a, b, n, fx, fy, out);
}
void CubicRow(const float* const rows[4], int64_t n, const float wx[4], const float wy[4],
              float* tmp, float* out) {
  HWY_DYNAMIC_DISPATCH(CubicRow)(rows, n, wx, wy, tmp, out);
}
void LerpRowU8(const uint8_t* a, const uint8_t* b, int64_t n, float fx, float fy, float scale,
               float* out) {
  HWY_DYNAMIC_DISPATCH(LerpRowU8)(a, b, n, fx, fy, scale, out);
}
void CubicRowU8(const uint8_t* const rows[4], int64_t n, const float wx[4], const float wy[4],
                float scale, float* tmp, float* out) {
  HWY_DYNAMIC_DISPATCH(CubicRowU8)(rows, n, wx, wy, scale, tmp, out);
}
void LerpVarianceAccumulateU8(const uint8_t* row, int64_t channel_stride, int64_t row_stride,
                              int64_t n, float fx, float fy, float scale, const float* offset,
                              int64_t offset_stride, float* acc, int64_t acc_stride) {
  HWY_DYNAMIC_DISPATCH(LerpVarianceAccumulateU8)
  (row, channel_stride, row_stride, n, fx, fy, scale, offset, offset_stride, acc, acc_stride);
}
void DeinterleaveU8(const uint8_t* src, int channels, int64_t n, uint8_t* r, uint8_t* g,
                    uint8_t* b) {
  HWY_DYNAMIC_DISPATCH(DeinterleaveU8)(src, channels, n, r, g, b);
}
void VarianceAccumulate(const float* s, int64_t stride, const float* offset, int64_t offset_stride,
                        int64_t n, float* acc, int64_t acc_stride) {
  HWY_DYNAMIC_DISPATCH(VarianceAccumulate)(s, stride, offset, offset_stride, n, acc, acc_stride);
}
void VarianceFinish(const float* acc, int64_t acc_stride, int64_t n, int min_count, float* cost) {
  HWY_DYNAMIC_DISPATCH(VarianceFinish)(acc, acc_stride, n, min_count, cost);
}
void TrimmedInsert(const float* s, int64_t stride, const float* centre, int64_t centre_stride,
                   int64_t n, int kmax, float* acc, int64_t acc_stride) {
  HWY_DYNAMIC_DISPATCH(TrimmedInsert)(s, stride, centre, centre_stride, n, kmax, acc, acc_stride);
}
void TrimmedFinish(const float* acc, int64_t acc_stride, int64_t n, const int* keep, int kmax,
                   int voters, int min_count, float* cost) {
  HWY_DYNAMIC_DISPATCH(TrimmedFinish)(acc, acc_stride, n, keep, kmax, voters, min_count, cost);
}
void SquaredDeviationRow(const float* s, int64_t stride, const float* centre, int64_t centre_stride,
                         int64_t n, float* e) {
  HWY_DYNAMIC_DISPATCH(SquaredDeviationRow)(s, stride, centre, centre_stride, n, e);
}
void TrimmedCostRows(const float* e, int64_t e_stride, int voters, int64_t n, const int* keep,
                     int kmax, int min_count, float* cost) {
  HWY_DYNAMIC_DISPATCH(TrimmedCostRows)(e, e_stride, voters, n, keep, kmax, min_count, cost);
}
void RobustAccumulate(const float* s, int64_t stride, const float* centre, int64_t centre_stride,
                      int64_t n, float tau, float* acc, int64_t acc_stride) {
  HWY_DYNAMIC_DISPATCH(RobustAccumulate)(s, stride, centre, centre_stride, n, tau, acc, acc_stride);
}
void RobustFinish(const float* acc, int64_t acc_stride, int64_t n, int min_count, float* cost) {
  HWY_DYNAMIC_DISPATCH(RobustFinish)(acc, acc_stride, n, min_count, cost);
}
void ScoreRow(const float* cost, int64_t n, float neg_inv_two_tol2, float* score) {
  HWY_DYNAMIC_DISPATCH(ScoreRow)(cost, n, neg_inv_two_tol2, score);
}

void WindowedDeviationRow(const float* const* rows, int nrows, int64_t n, int radius,
                          const float* alpha, const float* own, float* tmp, float* out) {
  HWY_DYNAMIC_DISPATCH(WindowedDeviationRow)(rows, nrows, n, radius, alpha, own, tmp, out);
}

}  // namespace drlf::sweep
#endif  // HWY_ONCE
