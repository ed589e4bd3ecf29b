#pragma once
// Semi-global matching (Hirschmüller 2008) over the cost volume of a plane sweep: per pixel and
// plane, the sum over 8 straight image paths of the cheapest path cost that ends there, where a
// path pays its pixels' matching costs plus a penalty P1 for a change of one plane between
// neighbours and P2 for a larger jump. Smooth surfaces (slanted ones too: they change by one
// plane at a time) are cheap, and a well-matched pixel's choice propagates along the paths into
// weakly textured neighbours whose own costs barely tell the planes apart. P2 falls where the
// guide's colour changes (P2 / (1 + |dI| / colour_scale), at least P1), so depth edges stay on
// colour edges.

#include <vector>

#include "drlf/image/image.h"
#include "drlf/util/buffer_allocator.h"

namespace drlf {

struct SgmOptions {
  double p1 = 0.0025;  // penalty of a one-plane change between neighbours, in matching-cost units
  double p2 = 0.25;    // penalty of a larger jump inside a region of constant colour
  // Colour change (sRGB values in [0, 1], largest over the channels) that halves P2.
  double colour_scale = 0.04;
};

// A cost volume over a width x height image and `planes` planes, pixel-major: cost of pixel
// (x, y) on plane k at index (y * width + x) * planes + k. Costs are finite (callers map unknown
// costs to the largest cost).
struct CostVolume {
  int width = 0, height = 0, planes = 0;
  std::vector<float, BufferAllocator<float>> cost;  // large: huge pages (util/buffer_allocator.h)
  float at(int x, int y, int k) const {
    return cost[(static_cast<size_t>(y) * width + x) * planes + k];
  }
};

// The aggregated volume: the sum of the 8 path costs (same layout). guide: the view, the
// volume's size. Parallel over rows and columns (oneTBB); the result does not depend on the
// thread count. Throws std::invalid_argument for a guide of the wrong size or non-positive
// penalties.
CostVolume SemiGlobalAggregate(const CostVolume& volume, const Image& guide,
                               const SgmOptions& options);

}  // namespace drlf
