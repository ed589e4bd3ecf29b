// drlf ghosting LF: renders a view (the flags of `drlf render`) and measures its ghosting, the
// energy of the repeated copies a sparsely sampled aperture leaves (analysis/ghosting.h).

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "cli_common.h"
#include "drlf/analysis/ghosting.h"
#include "drlf/analysis/visualize.h"
#include "drlf/image/image_io.h"
#include "drlf/util/log.h"
#include "flags_output.h"
#include "flags_view.h"

namespace drlf::cli {
namespace {

// The colour map's top: the map's mean over the measured pixels is G (at most 1), so 2 leaves room
// for the pixels where the copies stand out, the same for every picture.
constexpr double kMapTop = 2.0;

struct GhostingCommandOptions {
  std::string input, output, map, disparity_map;
  std::string threshold = fmt::format("{:g}", GhostingOptions().threshold);  // the library's
  bool json = false;
  LoaderFlags loader;
  ViewFlags view;
  OutputFlags out;
};

void RunGhosting(GhostingCommandOptions& opt) {
  opt.view.Validate();
  opt.out.Validate();
  GhostingOptions g;
  g.threshold = ParseNumber("--threshold", opt.threshold);
  if (!kGhostThresholdSpec.Accepts(g.threshold))
    ThrowUsageError("--threshold: {}", kGhostThresholdSpec.Refusal(g.threshold));
  if (!opt.output.empty()) CheckImageOutput("-o", opt.output);
  if (!opt.map.empty()) {
    CheckImageOutput("--map", opt.map);
    if (!opt.output.empty() &&
        fs::path(opt.map).lexically_normal() == fs::path(opt.output).lexically_normal())
      ThrowUsageError("--map {}: the same file as -o", opt.map);
  }
  std::optional<Image> disparity;
  if (!opt.disparity_map.empty()) {
    RequireExists(opt.disparity_map, "--disparity-map");
    disparity = ReadImage(opt.disparity_map);
  }
  opt.view.UseSessionRenderer();

  CliViewSession session(opt.view,
                         std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
  const LightField& lf = session.light_field();
  const ResolvedView view = session.Resolve();
  const int nearest = NearestDataCamera(lf, view.camera);
  const std::string scene = disparity ? "disparity map " + opt.disparity_map
                                      : "depth from focus of view " + lf.camera(nearest).name;
  // A given map is checked before anything is printed; depth from focus takes a while, so it is
  // announced first.
  const auto scene_surface = [&] {
    try {
      return GhostingSceneSurface(lf, view.camera, disparity ? &*disparity : nullptr);
    } catch (const InputError& e) {
      if (!disparity) throw;
      std::string message = e.what();
      if (message.rfind("disparity: ", 0) == 0) message = message.substr(11);
      throw InputError("--disparity-map " + opt.disparity_map + ": " + message);
    }
  };
  std::shared_ptr<const DepthMapSurface> surface;
  if (disparity) surface = scene_surface();
  DRLF_LOG_INFO("focus: {}", view.focus_description);
  DRLF_LOG_INFO("aperture: {}", view.aperture_description);
  DRLF_LOG_INFO("scene surface: {}", scene);
  if (!surface) surface = scene_surface();
  const RenderOutput render = session.Render(view);
  const Image displacements = CopyDisplacements(lf, view.camera, view.settings.focal, surface);
  const GhostingResult r = MeasureGhosting(render.color, displacements, g);

  if (opt.json) {
    nlohmann::json j = {{"energy", r.energy},
                        {"fraction", r.fraction},
                        {"pixels", r.pixels},
                        {"threshold", g.threshold},
                        {"scene", scene},
                        {"focus", view.focus_description},
                        {"aperture", view.aperture_description}};
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("ghost energy %.4f over %.0f%% of the pixels (defocus >= %g px per spacing)\n",
                r.energy, 100 * r.fraction, g.threshold);
  }
  std::vector<PendingImage> images;
  if (!opt.output.empty())
    images.push_back({opt.output, &render.color, opt.out.ForColor(lf, opt.output)});
  Image picture;
  if (!opt.map.empty()) {
    picture = Montage(
        {render.color, ColorMappedWithLegend(r.map, 0, kMapTop, ColorMapKind::kTurbo, "ghosts")},
        true);
    WriteOptions p;
    p.overwrite = Globals().force;
    images.push_back({opt.map, &picture, p});
  }
  WriteImagesAtomically(images);
  opt.view.SaveView(lf, view);
}

}  // namespace

Command AddGhostingCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<GhostingCommandOptions>(
      parent, "ghosting",
      "Measure the ghosts of a view: the energy of the repeated copies a sparse aperture leaves");
  app->add_option("-o,--output", opt->output, "Also write the render (as drlf render -o)")
      ->type_name("OUT")
      ->group("Output");
  app->add_option("--map", opt->map,
                  "Write a picture: the render beside its ghost map (black: not measured; the "
                  "map's mean over the measured pixels is the ghost energy)")
      ->type_name("OUT.png")
      ->group("Output");
  app->add_flag("--json", opt->json, "Print the result as JSON")->group("Output");
  AddValueOption(app, "--disparity-map", &opt->disparity_map,
                 "Disparity map (PFM, pixels per camera spacing, HCI sign) of the data camera "
                 "nearest the desired camera, e.g. from drlf depth or a ground truth; default: "
                 "drlf's depth from focus of that camera",
                 "FILE")
      ->group("Measure");
  AddValueOption(app, "--threshold", &opt->threshold,
                 "Measure the pixels whose copies lie at least this many pixels apart per camera "
                 "spacing (below about 1 they merge); " +
                     kGhostThresholdSpec.RangeText(),
                 "PX")
      ->group("Measure");
  opt->out.Add(app);
  opt->view.Add(app, RenderViewGroups());
  opt->loader.Add(app);
  app->footer(
      R"(What it measures (docs/focus.md, "Ghosts"): the exact synthetic-aperture sum of a point off
the focal surface is one copy per camera, (d_Y - d_F) pixels apart per camera spacing (d_Y: the
disparity of what the ray sees, d_F: that of the focus on it). A box as long as that spacing turns
a staircase of copies into a ramp but leaves a smooth blur alone. The ghost energy G is the ripple
the box removes over the ripple plus the image's change across one spacing: 0 for a smooth blur,
1/2 for the copies of an edge, near 1 for the copies of a thin line. Only pixels whose copies lie
at least --threshold apart, and whose neighbours one spacing away have the same defocus, count.
The scene's disparities come from depth from focus of the data camera nearest the desired
camera, or from --disparity-map.

Examples:
  drlf ghosting sample --aperture disc --aperture-size 8                  # default focus
  drlf ghosting sample --focus-depth 15 --aperture disc --aperture-size 8 --map ghosts.png
  drlf ghosting ../shared/data/hci-backgammon --aperture disc --aperture-size 8 --json \
      --disparity-map ../shared/data/hci-backgammon/gt_disp_lowres.pfm
  drlf ghosting sample --view v.json --map ghosts.png -o render.png)");
  return {app, [opt = opt] { RunGhosting(*opt); }};
}

}  // namespace drlf::cli
