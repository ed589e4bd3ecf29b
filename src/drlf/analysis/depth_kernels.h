#pragma once
// SIMD inner loops of the depth map's post-processing (depth_from_focus.cc), written once with
// Highway and dispatched at run time to the best target of the CPU. Internal to drlf::analysis.

#include <cstdint>

namespace drlf::depth {

// Lanes past n that PlaneFitSums may read: callers pad each array with that many values, the
// weights with zeros.
inline constexpr int kPadFloats = 64;

// The weighted sums of one robust step of the local plane fit d = a + b u + c v over n taps:
// with r_t = d_t - (a + b u_t + c v_t) and w_t = wc_t exp(-r_t^2 inv_r) (dropped when not above
// 1e-12, or NaN), sums = {sum w, w u, w v, w u u, w u v, w v v, w d, w d u, w d v}.
void PlaneFitSums(const float* wc, const float* d, const float* u, const float* v, int64_t n,
                  float a, float b, float c, float inv_r, double sums[9]);

// out[i] = conf[i] exp(-e[i] scale) for i in [0, n) (0 where that is NaN).
void WeightedNegExp(const float* conf, const float* e, int64_t n, float scale, float* out);

}  // namespace drlf::depth
