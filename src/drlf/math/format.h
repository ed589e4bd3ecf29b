#pragma once
// Formatting vectors and depths for messages and descriptions.

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "drlf/math/math.h"

namespace drlf {

// "(x, y, z)" with 4 significant digits; round-off residue (1e-16 next to values of order 1, or
// -0) prints as 0.
inline std::string FormatVec(const Vec3& v) {
  const double scale = v.cwiseAbs().maxCoeff();
  auto clean = [&](double x) {
    return std::abs(x) < 1e-9 * scale || std::abs(x) < 1e-12 ? 0.0 : x;
  };
  return fmt::format("({:.4g}, {:.4g}, {:.4g})", clean(v.x()), clean(v.y()), clean(v.z()));
}

// A depth along the camera surface's normal: "40", "infinity", or "-80 (behind the camera
// surface)" for the planes beyond infinity of a converging set (views rectified on a plane).
inline std::string FormatDepth(double z) {
  if (std::isinf(z)) return z > 0 ? "infinity" : "-infinity";
  if (z < 0) return fmt::format("{:.4g} (behind the camera surface)", z);
  return fmt::format("{:.4g}", z);
}

}  // namespace drlf
