// Highway kernels of the depth map's post-processing; see depth_kernels.h. Compiled once per SIMD
// target (foreach_target), dispatched at run time to the best target of the CPU.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "drlf/analysis/depth_kernels.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "drlf/analysis/depth_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace drlf::depth {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void PlaneFitSums(const float* HWY_RESTRICT wc, const float* HWY_RESTRICT d,
                  const float* HWY_RESTRICT u, const float* HWY_RESTRICT v, int64_t n, float a,
                  float b, float c, float inv_r, double* HWY_RESTRICT sums) {
  const hn::ScalableTag<float> df;
  const int64_t L = hn::Lanes(df);
  const auto va = hn::Set(df, a), vb = hn::Set(df, b), vc = hn::Set(df, c);
  const auto neg_inv = hn::Set(df, -inv_r), tiny = hn::Set(df, 1e-12f);
  auto s1 = hn::Zero(df), su = s1, sv = s1, suu = s1, suv = s1, svv = s1, sd = s1, sdu = s1,
       sdv = s1;
  for (int64_t i = 0; i < n; i += L) {
    const auto vu = hn::LoadU(df, u + i), vv = hn::LoadU(df, v + i), vd = hn::LoadU(df, d + i);
    const auto r = hn::Sub(vd, hn::MulAdd(vc, vv, hn::MulAdd(vb, vu, va)));
    auto w = hn::Mul(hn::LoadU(df, wc + i), hn::Exp(df, hn::Mul(neg_inv, hn::Mul(r, r))));
    auto keep = hn::Gt(w, tiny);  // false for NaN
    if (i + L > n) keep = hn::And(keep, hn::FirstN(df, static_cast<size_t>(n - i)));
    w = hn::IfThenElseZero(keep, w);
    const auto wu = hn::Mul(w, vu), wv = hn::Mul(w, vv), wd = hn::Mul(w, vd);
    s1 = hn::Add(s1, w);
    su = hn::Add(su, wu);
    sv = hn::Add(sv, wv);
    suu = hn::MulAdd(wu, vu, suu);
    suv = hn::MulAdd(wu, vv, suv);
    svv = hn::MulAdd(wv, vv, svv);
    sd = hn::Add(sd, wd);
    sdu = hn::MulAdd(wd, vu, sdu);
    sdv = hn::MulAdd(wd, vv, sdv);
  }
  sums[0] = hn::GetLane(hn::SumOfLanes(df, s1));
  sums[1] = hn::GetLane(hn::SumOfLanes(df, su));
  sums[2] = hn::GetLane(hn::SumOfLanes(df, sv));
  sums[3] = hn::GetLane(hn::SumOfLanes(df, suu));
  sums[4] = hn::GetLane(hn::SumOfLanes(df, suv));
  sums[5] = hn::GetLane(hn::SumOfLanes(df, svv));
  sums[6] = hn::GetLane(hn::SumOfLanes(df, sd));
  sums[7] = hn::GetLane(hn::SumOfLanes(df, sdu));
  sums[8] = hn::GetLane(hn::SumOfLanes(df, sdv));
}

void WeightedNegExp(const float* HWY_RESTRICT conf, const float* HWY_RESTRICT e, int64_t n,
                    float scale, float* HWY_RESTRICT out) {
  const hn::ScalableTag<float> df;
  const int64_t L = hn::Lanes(df);
  const auto neg = hn::Set(df, -scale);
  for (int64_t i = 0; i < n; i += L) {
    const auto w =
        hn::Mul(hn::LoadU(df, conf + i), hn::Exp(df, hn::Mul(neg, hn::LoadU(df, e + i))));
    hn::StoreU(hn::IfThenElseZero(hn::Eq(w, w), w), df, out + i);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace drlf::depth
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace drlf::depth {

HWY_EXPORT(PlaneFitSums);
HWY_EXPORT(WeightedNegExp);

void PlaneFitSums(const float* wc, const float* d, const float* u, const float* v, int64_t n,
                  float a, float b, float c, float inv_r, double sums[9]) {
  HWY_DYNAMIC_DISPATCH(PlaneFitSums)(wc, d, u, v, n, a, b, c, inv_r, sums);
}
void WeightedNegExp(const float* conf, const float* e, int64_t n, float scale, float* out) {
  HWY_DYNAMIC_DISPATCH(WeightedNegExp)(conf, e, n, scale, out);
}

}  // namespace drlf::depth
#endif  // HWY_ONCE
