#pragma once
// The range of one numeric parameter, stated once beside the struct that holds it and checked
// through it: the library's checks (ValidateView, ValidateDesiredCameraEdit, the analysis
// options) call Check, and the front ends read the same range for their widgets, help texts and
// docs (view/schema.h). A NaN never passes; +inf passes only where `infinity` says so.
//
//   inline constexpr ParameterSpec kApertureSize{"aperture.size", {0, 1000, kOpen, kClosed},
//                                                "a width", "camera spacings"};
//   kApertureSize.Check(0);  // ParameterError("aperture.size",
//                            //   "expected a width in (0, 1000] camera spacings, got 0")

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "drlf/util/error.h"

namespace drlf {

inline constexpr bool kOpen = true;     // the bound itself is outside the range
inline constexpr bool kClosed = false;  // the bound itself is inside

struct NumberRange {
  double lo = -std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::max();
  bool lo_open = kClosed, hi_open = kClosed;
  bool infinity = false;  // +inf is accepted too (a depth at infinity)
  bool nonzero = false;   // 0 is not (a depth on the camera surface)

  constexpr bool Contains(double v) const {
    if (std::isnan(v)) return false;
    if (v == std::numeric_limits<double>::infinity()) return infinity;
    if (nonzero && v == 0) return false;
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

struct ParameterSpec {
  std::string_view name;  // the parameter, as view.json names it ("aperture.size")
  NumberRange range;
  std::string_view noun;  // what a value is, for messages ("a width"); "" for integers
  std::string_view unit;  // "camera spacings", "degrees", "" for none
  bool integer = false;   // whole numbers only

  // "(0, 1000]" for numbers, "1..4096" for integers; "or inf" and "non-zero" as they apply.
  std::string RangeText() const;
  // What the range asks for: "expected a width in (0, 1000] camera spacings"; for integers
  // "expected 1..4096 planes".
  std::string Expected() const;
  // The message of a value outside the range: Expected() + ", got 0".
  std::string Refusal(double value) const;
  // ParameterError(name, Refusal(value)) when value is outside the range (or, for integers, not
  // whole).
  void Check(double value) const;
  // The same, naming the parameter `as` (a library call that names its own members, such as
  // ValidateDesiredCameraEdit's "fov_deg" for "camera.fov_deg").
  void Check(double value, const std::string& as) const;
  // An integer parameter's value read as a real number by a front end (so that 1.5, NaN and
  // 1e30 get the same message everywhere): Check, then the whole number.
  int CheckedInt(double value, const std::string& as) const {
    Check(value, as);
    return static_cast<int>(value);
  }
  int CheckedInt(double value) const { return CheckedInt(value, std::string(name)); }
  bool Accepts(double value) const {
    return range.Contains(value) && (!integer || value == std::floor(value));
  }
};

}  // namespace drlf
