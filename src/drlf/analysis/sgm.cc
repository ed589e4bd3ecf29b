#include "drlf/analysis/sgm.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drlf/analysis/sampling.h"
#include "drlf/util/error.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

// One step of a path into pixel p: out = c + min(prev, prev -+ 1 + P1, min(prev) + P2) - min(prev);
// adds out to sum and returns min(out). Without a predecessor (prev null), out = c.
inline float PathStep(const float* c, const float* prev, float prev_min, float p1, float p2, int D,
                      float* out, float* sum) {
  float m = std::numeric_limits<float>::infinity();
  if (!prev) {
    for (int d = 0; d < D; ++d) {
      out[d] = c[d];
      sum[d] += c[d];
      m = std::min(m, c[d]);
    }
    return m;
  }
  const float jump = prev_min + p2;
  for (int d = 0; d < D; ++d) {
    const float lo = d > 0 ? prev[d - 1] : std::numeric_limits<float>::infinity();
    const float hi = d + 1 < D ? prev[d + 1] : std::numeric_limits<float>::infinity();
    const float v = std::min(std::min(prev[d], std::min(lo, hi) + p1), jump);
    const float o = c[d] + v - prev_min;
    out[d] = o;
    sum[d] += o;
    m = std::min(m, o);
  }
  return m;
}

}  // namespace

CostVolume SemiGlobalAggregate(const CostVolume& volume, const Image& guide,
                               const SgmOptions& options) {
  const int W = volume.width, H = volume.height, D = volume.planes;
  if (guide.width() != W || guide.height() != H)
    ThrowInvalidArgument("SemiGlobalAggregate: guide is {}x{}, volume {}x{}", guide.width(),
                         guide.height(), W, H);
  if (!(options.p1 > 0) || !(options.p2 > 0) || !(options.colour_scale > 0))
    ThrowInvalidArgument("SemiGlobalAggregate: penalties and colour scale must be > 0");
  CostVolume out;
  out.width = W;
  out.height = H;
  out.planes = D;
  out.cost.assign(volume.cost.size(), 0.0f);
  if (W == 0 || H == 0 || D == 0) return out;
  const RgbView rgb(guide, /*encoded=*/true);
  const float p1 = static_cast<float>(options.p1), p2 = static_cast<float>(options.p2);
  const float inv_scale = static_cast<float>(1.0 / options.colour_scale);
  auto penalty = [&](int x0, int y0, int x1, int y1) {
    const Vec3f d = (rgb.At(x0, y0) - rgb.At(x1, y1)).cwiseAbs();
    return std::max(p1, p2 / (1.0f + d.maxCoeff() * inv_scale));
  };
  const float* C = volume.cost.data();
  float* S = out.cost.data();
  auto idx = [&](int x, int y) { return (static_cast<size_t>(y) * W + x) * D; };

  // Left to right and right to left, parallel over rows.
  ParallelFor(0, H, [&](int64_t yy) {
    const int y = static_cast<int>(yy);
    std::vector<float> a(D), b(D);
    for (int dir = 0; dir < 2; ++dir) {
      float prev_min = 0;
      const float* prev = nullptr;
      for (int i = 0; i < W; ++i) {
        const int x = dir == 0 ? i : W - 1 - i;
        const float p2e = prev ? penalty(x, y, dir == 0 ? x - 1 : x + 1, y) : p2;
        prev_min = PathStep(C + idx(x, y), prev, prev_min, p1, p2e, D, a.data(), S + idx(x, y));
        std::swap(a, b);
        prev = b.data();
      }
    }
  });

  // Down and up, each with the three directions of dy = +-1 (dx = -1, 0, 1), row by row,
  // parallel over columns.
  std::vector<float> prev_rows(3 * static_cast<size_t>(W) * D), cur_rows(prev_rows.size());
  std::vector<float> prev_min(3 * static_cast<size_t>(W)), cur_min(prev_min.size());
  for (int dir = 0; dir < 2; ++dir) {
    const int dy = dir == 0 ? 1 : -1;
    for (int i = 0; i < H; ++i) {
      const int y = dir == 0 ? i : H - 1 - i;
      ParallelFor(0, W,
                  [&](int64_t xx) {
                    const int x = static_cast<int>(xx);
                    for (int dx = -1; dx <= 1; ++dx) {
                      const int r = dx + 1;
                      const int px = x - dx, py = y - dy;
                      const bool has_prev = i > 0 && px >= 0 && px < W;
                      const size_t slot = (static_cast<size_t>(r) * W + x) * D;
                      const float* prev =
                          has_prev ? &prev_rows[(static_cast<size_t>(r) * W + px) * D] : nullptr;
                      const float pm = has_prev ? prev_min[r * W + px] : 0.0f;
                      const float p2e = has_prev ? penalty(x, y, px, py) : p2;
                      cur_min[r * W + x] = PathStep(C + idx(x, y), prev, pm, p1, p2e, D,
                                                    &cur_rows[slot], S + idx(x, y));
                    }
                  },
                  {.grain = 16});
      std::swap(prev_rows, cur_rows);
      std::swap(prev_min, cur_min);
    }
  }
  return out;
}

}  // namespace drlf
