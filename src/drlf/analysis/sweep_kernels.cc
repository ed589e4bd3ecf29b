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
  const auto x0 = hn::Set(d, wx[0]), x1 = hn::Set(d, wx[1]), x2 = hn::Set(d, wx[2]),
             x3 = hn::Set(d, wx[3]);
  for (int64_t i = 0; i < n; i += L) {
    auto v = hn::Mul(x0, hn::LoadU(d, tmp + i));
    v = hn::MulAdd(x1, hn::LoadU(d, tmp + i + 1), v);
    v = hn::MulAdd(x2, hn::LoadU(d, tmp + i + 2), v);
    hn::StoreU(hn::MulAdd(x3, hn::LoadU(d, tmp + i + 3), v), d, out + i);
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
  const V one = hn::Set(d, 1.0f);
  for (int64_t i = 0; i < n; i += L) {
    const V r = hn::Sub(hn::LoadU(d, s + i), hn::LoadU(d, offset + i));
    const V g = hn::Sub(hn::LoadU(d, s + stride + i), hn::LoadU(d, offset + offset_stride + i));
    const V b =
        hn::Sub(hn::LoadU(d, s + 2 * stride + i), hn::LoadU(d, offset + 2 * offset_stride + i));
    const auto valid = hn::Eq(r, r);
    float* a = acc + i;
    hn::StoreU(hn::Add(hn::LoadU(d, a), hn::IfThenElseZero(valid, one)), d, a);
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

}  // namespace HWY_NAMESPACE
}  // namespace drlf::sweep
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace drlf::sweep {

HWY_EXPORT(LerpRow);
HWY_EXPORT(CubicRow);
HWY_EXPORT(VarianceAccumulate);
HWY_EXPORT(VarianceFinish);
HWY_EXPORT(TrimmedInsert);
HWY_EXPORT(TrimmedFinish);
HWY_EXPORT(RobustAccumulate);
HWY_EXPORT(RobustFinish);
HWY_EXPORT(ScoreRow);

void LerpRow(const float* a, const float* b, int64_t n, float fx, float fy, float* out) {
  HWY_DYNAMIC_DISPATCH(LerpRow)(a, b, n, fx, fy, out);
}
void CubicRow(const float* const rows[4], int64_t n, const float wx[4], const float wy[4],
              float* tmp, float* out) {
  HWY_DYNAMIC_DISPATCH(CubicRow)(rows, n, wx, wy, tmp, out);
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

}  // namespace drlf::sweep
#endif  // HWY_ONCE
