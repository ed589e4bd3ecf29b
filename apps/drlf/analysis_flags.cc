#include "analysis_flags.h"

#include <cmath>
#include <limits>

#include "drlf/util/log.h"

namespace drlf::cli {

namespace {

std::vector<std::string> SplitOn(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t p = s.find(sep, start);
    parts.push_back(s.substr(start, p == std::string::npos ? std::string::npos : p - start));
    if (p == std::string::npos) return parts;
    start = p + 1;
  }
}

}  // namespace

void PlaneRange::Validate(const std::string& flag, int max_count) const {
  if (text.empty()) return;
  const auto parts = SplitOn(text, ':');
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
  const auto parts = SplitOn(text, ':');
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
  app->add_option("--cost", cost,
                  "Colour cost of the scores: trimmed (variance of the best --keep fraction of "
                  "the cameras about the median: robust to occluded cameras), variance (the "
                  "thesis' plain variance) or mad (median absolute deviation)")
      ->type_name("NAME")
      ->default_str(cost)
      ->group("Scores");
  app->add_option("--keep", keep, "trimmed cost: fraction of the cameras kept, in (0, 1]")
      ->type_name("F")
      ->default_str(fmt::format("{:g}", default_keep))
      ->group("Scores");
  app->add_option("--tolerance", tolerance,
                  "Colour spread (sRGB, per channel) at which the score falls to exp(-1.5); "
                  "score = exp(-cost / (2 tolerance^2))")
      ->type_name("T")
      ->default_str(tolerance)
      ->group("Scores");
}

void ScoreFlags::Validate() {
  try {
    options_.cost = ColorCostFromString(cost);
  } catch (const InputError& e) {
    ThrowUsageError("--cost: {}", e.what());
  }
  options_.keep_fraction = keep.empty() ? default_keep : ParsePositive("--keep", keep, 1.0);
  options_.tolerance = ParsePositive("--tolerance", tolerance, 10.0);
}

ScoreOptions ScoreFlags::Make() const { return options_; }

PixelRegion ParseRegion(const std::string& flag, const std::string& text) {
  const auto parts = SplitOn(text, ',');
  if (parts.size() != 4) ThrowUsageError("{}: expected X,Y,W,H, got '{}'", flag, text);
  PixelRegion r;
  r.x = ParseInt(flag, parts[0], 0, 1 << 20);
  r.y = ParseInt(flag, parts[1], 0, 1 << 20);
  r.width = ParseInt(flag, parts[2], 3, 1 << 20);
  r.height = ParseInt(flag, parts[3], 3, 1 << 20);
  return r;
}

Vec2 ParsePixel(const std::string& flag, const std::string& text) {
  const auto parts = SplitOn(text, ',');
  if (parts.size() != 2) ThrowUsageError("{}: expected X,Y, got '{}'", flag, text);
  const double x = ParseNumber(flag, parts[0]), y = ParseNumber(flag, parts[1]);
  if (std::abs(x) > 1e7 || std::abs(y) > 1e7)
    ThrowUsageError("{}: '{}' is out of range", flag, text);
  return Vec2(x, y);
}

void MultiFocalFlags::Add(CLI::App* app) {
  app->add_option("--focus-planes", planes.text,
                  "Multi-focal rendering (Section 4.3): score COUNT planes from depth NEAR to FAR "
                  "(uniform in 1/z; FAR may be inf) and render every ray with its best-scoring "
                  "plane")
      ->type_name("NEAR:FAR:COUNT")
      ->group("Multiple focal surfaces");
  app->add_flag("--focus-planes-disparity", planes.as_disparity,
                "Read --focus-planes as disparities (pixels per camera step) instead of depths")
      ->group("Multiple focal surfaces");
  app->add_option("--squash-to", squash_to,
                  "Squash the scores of the COUNT planes to K planes (Fig. 4-13) before rendering")
      ->type_name("K")
      ->group("Multiple focal surfaces");
  app->add_option("--squash-function", squash_function,
                  "Combining function lambda of the squash: max (the thesis), mean or sum")
      ->type_name("NAME")
      ->default_str("max")
      ->group("Multiple focal surfaces");
  app->add_option("--n-best", n_best, "Blend the N best-scoring planes per ray, weighted by score")
      ->type_name("N")
      ->default_str("1")
      ->group("Multiple focal surfaces");
  app->add_flag("--shrink-aperture", shrink,
                "Shrink the aperture near the edge of the camera surface so it stays inside")
      ->group("Multiple focal surfaces");
  app->add_option("--scores-camera", scores_camera,
                  "Data camera R,C whose pixels carry the score textures (default: the centre)")
      ->type_name("R,C")
      ->group("Multiple focal surfaces");
  scores.Add(app);
}

void MultiFocalFlags::Validate() {
  planes.Validate("--focus-planes");
  if (!given()) {
    for (const auto& [name, value] :
         {std::pair("--squash-to", squash_to), std::pair("--scores-camera", scores_camera)})
      if (!value.empty()) ThrowUsageError("{} needs --focus-planes", name);
    if (planes.as_disparity) ThrowUsageError("--focus-planes-disparity needs --focus-planes");
    return;
  }
  if (!squash_to.empty()) squash_ = ParseInt("--squash-to", squash_to, 1, 4096);
  try {
    lambda_ = SquashLambdaFromString(squash_function);
  } catch (const InputError& e) {
    ThrowUsageError("--squash-function: {}", e.what());
  }
  n_best_ = ParseInt("--n-best", n_best, 1, 4096);
  if (!scores_camera.empty()) scores_camera_ = ParseCameraRef("--scores-camera", scores_camera);
  scores.Validate();
  const int count = std::stoi(SplitOn(planes.text, ':')[2]);
  if (squash_ > count)
    ThrowUsageError("--squash-to {}: more than the {} planes of --focus-planes", squash_, count);
}

FocalSurfaceSet MultiFocalFlags::MakeSet(const LightField& lf, const std::vector<uint8_t>& excluded,
                                         std::string* description) const {
  const PlaneStack stack = planes.Make(lf, 16);
  const int ref =
      scores_camera_ ? ResolveCamera(lf, "--scores-camera", *scores_camera_) : lf.CentreCamera();
  ScoreOptions so = scores.Make();
  so.excluded = excluded;
  so.show_progress = true;
  DRLF_LOG_INFO("scoring {} at the pixels of camera {}", planes.Describe(stack),
                lf.camera(ref).name);
  ScoreVolume volume = ComputeScores(lf, DesiredCamera::OfDataCamera(lf, ref), stack, so);
  const int k = squash_ > 0 ? squash_ : static_cast<int>(stack.size());
  if (k < static_cast<int>(stack.size())) volume = SquashScores(lf, volume, k, lambda_);
  std::string planes_text;
  for (size_t i = 0; i < volume.size(); ++i)
    planes_text += (i ? ", " : "") + FormatDepth(1.0 / volume.inverse_depths[i]);
  if (description)
    *description = fmt::format(
        "{} planes{} at depths {}{}", volume.size(),
        k < static_cast<int>(stack.size())
            ? fmt::format(" (squashed from {} with {})", stack.size(), ToString(lambda_))
            : "",
        planes_text, n_best_ > 1 ? fmt::format(", {} best blended", n_best_) : "");
  return FocalSurfaceSet(std::move(volume));
}

MultiFocalSettings MultiFocalFlags::MakeSettings(const Aperture& aperture, Vignetting vignetting,
                                                 const std::vector<uint8_t>& excluded) const {
  MultiFocalSettings mf;
  mf.aperture = aperture;
  mf.vignetting = vignetting;
  mf.excluded = excluded;
  mf.n_best = n_best_;
  mf.shrink_at_edge = shrink;
  return mf;
}

void MultiFocalFlags::CheckAgainst(const FocusFlags& focus, const RendererFlags& renderer) const {
  if (!given()) return;
  if (focus.given())
    ThrowUsageError("--focus-planes and the --focus-* flags exclude each other: give one focus");
  if (renderer.given())
    DRLF_LOG_WARN("--renderer {} is not used: --focus-planes renders with the ray tracer",
                  renderer.name);
}

MultiFocalOutput MultiFocalFlags::Render(const LightField& lf, const DesiredCamera& camera,
                                         const Aperture& aperture, Vignetting vignetting,
                                         const std::vector<uint8_t>& excluded,
                                         std::string* description) const {
  return RenderMultiFocal(lf, camera, MakeSet(lf, excluded, description),
                          MakeSettings(aperture, vignetting, excluded));
}

}  // namespace drlf::cli
