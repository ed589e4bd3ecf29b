#pragma once
// Flags shared by the analysis subcommands (scores, depth, autofocus, radiance): plane ranges, the
// colour cost, pixel regions. The multi-focal flags of render and integral are in flags_view.h.

#include <optional>
#include <string>

#include "cli_common.h"
#include "drlf/analysis/sampling.h"
#include "drlf/analysis/scores.h"
#include "flags_schema.h"

namespace drlf::cli {

// "NEAR:FAR:COUNT" as depths (uniform in 1/z; FAR may be 'inf') or, with as_disparity, as
// disparities (uniform). Empty: the suggested focus range of `drlf info` in default_count planes.
struct PlaneRange {
  std::string text;
  bool as_disparity = false;
  // UsageError naming flag for a malformed value.
  void Validate(const std::string& flag, int max_count = 4096) const;
  PlaneStack Make(const LightField& lf, int default_count) const;
  std::string Describe(const PlaneStack& s) const;
};

// --cost, --keep, --tolerance: the colour cost of the scores.
struct ScoreFlags {
  // Defaults: a plane set's schema rows (view/schema.h); keep's is the command's (default_keep).
  std::string cost = ViewField("focus.cost").default_text, keep;
  std::string tolerance = ViewField("focus.tolerance").default_text;
  double default_keep = 0.5;
  void Add(CLI::App* app);
  void Validate();
  ScoreOptions Make() const;

 private:
  ScoreOptions options_;
};

// "X,Y,W,H" pixel region; UsageError naming flag otherwise.
PixelRegion ParseRegion(const std::string& flag, const std::string& text);
// "X,Y" pixel position.
Vec2 ParsePixel(const std::string& flag, const std::string& text);

}  // namespace drlf::cli
