#pragma once
// Flags shared by the analysis subcommands (scores, depth, autofocus, radiance) and by the
// multi-focal options of `drlf render`: plane ranges, the colour cost, and the multi-focal set.

#include <optional>
#include <string>

#include "cli_common.h"
#include "drlf/analysis/multifocal.h"
#include "drlf/analysis/sampling.h"
#include "drlf/analysis/scores.h"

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
  std::string cost = "trimmed", keep, tolerance = "0.03";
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

// The multi-focal flags of `drlf render` (Section 4.3).
struct MultiFocalFlags {
  PlaneRange planes;
  std::string squash_to, squash_function = "max", n_best = "1", scores_camera;
  bool shrink = false;
  ScoreFlags scores;
  void Add(CLI::App* app);
  bool given() const { return !planes.text.empty(); }
  void Validate();
  // With the single-focus flags and the renderer of the same command: UsageError when both a
  // --focus-* flag and --focus-planes are given; a warning when --renderer is, since multi-focal
  // rendering is always ray traced.
  void CheckAgainst(const FocusFlags& focus, const RendererFlags& renderer) const;
  // Scores the planes at the reference camera (skipping excluded cameras) and squashes them;
  // *description says which planes were kept.
  FocalSurfaceSet MakeSet(const LightField& lf, const std::vector<uint8_t>& excluded,
                          std::string* description) const;
  // The settings of RenderMultiFocal for these flags (n best, shrink) with this aperture.
  MultiFocalSettings MakeSettings(const Aperture& aperture, Vignetting vignetting,
                                  const std::vector<uint8_t>& excluded) const;
  // MakeSet, then renders the desired camera with it.
  MultiFocalOutput Render(const LightField& lf, const DesiredCamera& camera,
                          const Aperture& aperture, Vignetting vignetting,
                          const std::vector<uint8_t>& excluded, std::string* description) const;

 private:
  int squash_ = 0, n_best_ = 1;
  SquashLambda lambda_ = SquashLambda::kMax;
  std::optional<CameraRef> scores_camera_;
};

}  // namespace drlf::cli
