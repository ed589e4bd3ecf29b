// drlf scores LF -o DIR: focus scores on many planes (thesis Section 4.3), squashed to a few, as
// score textures per plane (float EXR and a grey PNG, white = likely surface, Fig. 4-14) with a
// scores.json describing the planes, and a picture of the best plane per pixel.

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "analysis_flags.h"
#include "cli_common.h"
#include "drlf/analysis/visualize.h"
#include "drlf/image/image_io.h"
#include "drlf/util/log.h"

namespace drlf::cli {
namespace {

struct ScoresCommandOptions {
  std::string input, output, view, squash_to, squash_function = "max", aggregate_radius = "0";
  PlaneRange planes;
  ScoreFlags scores;
  LoaderFlags loader;
  std::vector<std::string> exclude;
};

void RunScores(ScoresCommandOptions& opt) {
  opt.planes.Validate("--planes");
  opt.scores.Validate();
  int squash = 0;
  if (!opt.squash_to.empty()) squash = ParseInt("--squash-to", opt.squash_to, 1, 4096);
  SquashLambda lambda;
  try {
    lambda = kSquashLambdaNames.Parse(opt.squash_function, "focus.squash_function");
  } catch (const ParameterError& e) {
    throw UsageError(InFlagTerms(e));
  }
  const int radius = ParseInt("--aggregate-radius", opt.aggregate_radius, 0, 100);
  std::optional<CameraRef> view;
  if (!opt.view.empty()) view = ParseCameraRef("--view", opt.view);
  std::vector<CameraRef> exclude;
  for (const auto& e : opt.exclude) exclude.push_back(ParseCameraRef("--exclude", e));
  CheckOutputFolder(opt.output, OutputFolderPolicy());

  const LightField lf = LoadInput(opt.input, opt.loader);
  const int ref = view ? ResolveCamera(lf, "--view", *view) : lf.CentreCamera();
  const PlaneStack stack = opt.planes.Make(lf, 64);
  if (squash > static_cast<int>(stack.size()))
    ThrowUsageError("--squash-to {}: more than the {} planes", squash, stack.size());
  ScoreOptions so = opt.scores.Make();
  so.show_progress = true;
  if (!exclude.empty()) {
    so.excluded.assign(lf.size(), 0);
    for (const auto& e : exclude) so.excluded[ResolveCamera(lf, "--exclude", e)] = 1;
  }
  DRLF_LOG_INFO("scoring {} at the pixels of {}", opt.planes.Describe(stack), lf.camera(ref).name);
  ScoreVolume v = ComputeScores(lf, DesiredCamera::OfDataCamera(lf, ref), stack, so);
  if (radius > 0)
    AggregateCosts(&v, lf.camera(ref).image, {CostAggregation::Kind::kGuided, radius, 1e-2},
                   so.tolerance);
  if (squash > 0 && squash < static_cast<int>(v.size())) v = SquashScores(lf, v, squash, lambda);

  StagedFolder staged(opt.output, OutputFolderPolicy());
  nlohmann::json j;
  j["reference_camera"] = lf.camera(ref).name;
  j["width"] = v.width;
  j["height"] = v.height;
  j["cost"] = ToString(so.cost);
  j["keep_fraction"] = so.keep_fraction;
  j["tolerance"] = so.tolerance;
  j["squashed_from"] = stack.size();
  j["squash_function"] = ToString(lambda);
  j["score"] = "exp(-cost / (2 tolerance^2)); texel (x, y) is the reference camera's pixel";
  WriteOptions w;
  for (size_t k = 0; k < v.size(); ++k) {
    const std::string stem = fmt::format("score_{:02d}", k);
    WriteImage(staged.path() / (stem + ".exr"), v.score[k], w);
    WriteImage(staged.path() / (stem + ".png"), ColorMapped(v.score[k], 0, 1, ColorMapKind::kGrey),
               w);
    const double q = v.inverse_depths[k];
    j["planes"].push_back({{"texture", stem + ".exr"},
                           {"picture", stem + ".png"},
                           {"disparity", v.disparities[k]},
                           {"inverse_depth", q},
                           {"depth", q == 0 ? nlohmann::json("inf") : nlohmann::json(1.0 / q)}});
  }
  // The best plane per pixel, as its disparity.
  const std::vector<int> best = BestPlanePerPixel(v);
  Image best_disparity(v.width, v.height, 1);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      const int b = best[static_cast<size_t>(y) * v.width + x];
      best_disparity.at(x, y, 0) = b < 0 ? std::nanf("") : static_cast<float>(v.disparities[b]);
    }
  const double lo = std::min(v.disparities.front(), v.disparities.back());
  const double hi = std::max(v.disparities.front(), v.disparities.back());
  WriteImage(staged.path() / "best_plane.png",
             ColorMappedWithLegend(best_disparity, lo, hi == lo ? lo + 1 : hi, ColorMapKind::kTurbo,
                                   "disparity"),
             w);
  std::ofstream(staged.path() / "scores.json") << j.dump(2) << "\n";
  staged.Commit();
  DRLF_LOG_INFO("wrote {} score textures to {}", v.size(), opt.output);
}

}  // namespace

Command AddScoresCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<ScoresCommandOptions>(
      parent, "scores",
      "Focus scores on many planes, squashed to a few, as score textures (Sec. 4.3)");
  AddOutputOption(app, &opt->output,
                  "Output folder: scores.json, score_KK.exr/.png per plane, best_plane.png", "DIR");
  app->add_option("--planes", opt->planes.text,
                  "Planes NEAR:FAR:COUNT as depths (uniform in 1/z; FAR may be inf); default: 64 "
                  "planes over the suggested focus range")
      ->type_name("NEAR:FAR:COUNT");
  app->add_flag("--disparity", opt->planes.as_disparity, "Read --planes as disparities");
  app->add_option("--squash-to", opt->squash_to, "Squash the scores to K planes (Fig. 4-13)")
      ->type_name("K");
  AddValueOption(app, "--squash-function", &opt->squash_function,
                 "Combining function lambda: max (the thesis), mean or sum", "NAME");
  app->add_option("--view", opt->view,
                  "Data camera R,C whose pixels carry the textures (default: the centre)")
      ->type_name("R,C");
  AddValueOption(app, "--aggregate-radius", &opt->aggregate_radius,
                 "Guided-filter aggregation of the costs over this radius before scoring (0: "
                 "none)",
                 "R");
  app->add_option("--exclude", opt->exclude, "Leave data camera R,C out; repeatable")
      ->type_name("R,C")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  opt->scores.Add(app);
  opt->loader.Add(app);
  app->footer(R"(Examples:
  drlf scores sample -o scores --planes 14:120:64 --squash-to 4     # Fig. 4-13 and 4-14
  drlf scores sample -o scores_mean --planes 14:120:16 --squash-to 4 --squash-function mean
  drlf scores ../shared/data/hci-backgammon -o hci-scores --planes 1:-2:32 --disparity)");
  return {app, [opt = opt] { RunScores(*opt); }};
}

}  // namespace drlf::cli
