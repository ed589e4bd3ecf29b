#include "analysis_flags.h"

#include <cmath>
#include <limits>

#include "drlf/util/log.h"
#include "flags_schema.h"

namespace drlf::cli {

void PlaneRange::Validate(const std::string& flag, int max_count) const {
  if (text.empty()) return;
  const auto parts = Split(text, ':');
  if (parts.size() != 3) ThrowUsageError("{}: expected NEAR:FAR:COUNT, got '{}'", flag, text);
  if (as_disparity) {
    for (int i = 0; i < 2; ++i)
      if (std::abs(ParseNumber(flag, parts[i])) > 1e6)
        ThrowUsageError("{}: '{}' is out of range", flag, text);
  } else {
    ParsePositive(flag, parts[0], 1e12);
    if (parts[1] != "inf") ParsePositive(flag, parts[1], 1e12);
  }
  ParseInt(flag, parts[2], 1, max_count);
}

PlaneStack PlaneRange::Make(const LightField& lf, int default_count) const {
  if (text.empty()) {
    const FocusRange r = SuggestFocusRange(lf);
    return PlanesByDisparity(lf, r.near_disparity, r.far_disparity, default_count);
  }
  const auto parts = Split(text, ':');
  const int n = std::stoi(parts[2]);
  if (as_disparity) return PlanesByDisparity(lf, std::stod(parts[0]), std::stod(parts[1]), n);
  const double far =
      parts[1] == "inf" ? std::numeric_limits<double>::infinity() : std::stod(parts[1]);
  return PlanesByDepth(lf, std::stod(parts[0]), far, n);
}

std::string PlaneRange::Describe(const PlaneStack& s) const {
  const size_t n = s.size();
  return fmt::format("{} planes from depth {} (disparity {:.4g}) to {} (disparity {:.4g}){}", n,
                     FormatDepth(s.depth(0)), s.disparities[0], FormatDepth(s.depth(n - 1)),
                     s.disparities[n - 1], text.empty() ? ", the suggested focus range" : "");
}

void ScoreFlags::Add(CLI::App* app) {
  AddFieldOption(app, ViewField("focus.cost"), &cost);
  AddFieldOption(app, ViewField("focus.keep"), &keep)
      ->default_str(fmt::format("{:g}", default_keep));
  AddFieldOption(app, ViewField("focus.tolerance"), &tolerance);
}

void ScoreFlags::Validate() {
  // The same names and ranges as a plane set's (view/schema.h), in this command's terms.
  try {
    options_.cost = ParseFieldEnum(ViewField("focus.cost"), kColorCostNames, cost);
    options_.keep_fraction = keep.empty() ? default_keep : ParseFieldNumber("--keep", keep);
    kKeepFractionSpec.Check(options_.keep_fraction, "focus.keep");
    options_.tolerance = ParseFieldNumber("--tolerance", tolerance);
    kToleranceSpec.Check(options_.tolerance, "focus.tolerance");
  } catch (const ParameterError& e) {
    throw UsageError(InFlagTerms(e));
  }
}

ScoreOptions ScoreFlags::Make() const { return options_; }

PixelRegion ParseRegion(const std::string& flag, const std::string& text) {
  const auto parts = Split(text, ',');
  if (parts.size() != 4) ThrowUsageError("{}: expected X,Y,W,H, got '{}'", flag, text);
  PixelRegion r;
  r.x = ParseInt(flag, parts[0], 0, 1 << 20);
  r.y = ParseInt(flag, parts[1], 0, 1 << 20);
  r.width = ParseInt(flag, parts[2], 3, 1 << 20);
  r.height = ParseInt(flag, parts[3], 3, 1 << 20);
  return r;
}

Vec2 ParsePixel(const std::string& flag, const std::string& text) {
  const auto parts = Split(text, ',');
  if (parts.size() != 2) ThrowUsageError("{}: expected X,Y, got '{}'", flag, text);
  const double x = ParseNumber(flag, parts[0]), y = ParseNumber(flag, parts[1]);
  if (std::abs(x) > 1e7 || std::abs(y) > 1e7)
    ThrowUsageError("{}: '{}' is out of range", flag, text);
  return Vec2(x, y);
}

}  // namespace drlf::cli
