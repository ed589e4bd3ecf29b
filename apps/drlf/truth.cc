// drlf truth LF -o OUT: the exact picture of a view of a synthetic set (drlf synth), ray cast
// from its scene: a true thin lens focused on the view's focal plane with the view's aperture
// sampled densely (what the data cameras' synthetic aperture approximates), or the pinhole view
// at any pose, with its depth. Ground truth for `drlf render` of the same view.

#include <chrono>
#include <cmath>
#include <memory>

#include "cli_common.h"
#include "drlf/lightfield/json_reader.h"
#include "drlf/synth/synthetic.h"
#include "drlf/util/log.h"
#include "flags_output.h"
#include "flags_view.h"

namespace drlf::cli {
namespace {

struct TruthOptions {
  std::string input, output, depth, samples = "32";
  bool pinhole = false;
  LoaderFlags loader;
  ViewFlags view;
  OutputFlags out;
};

// The scene a synthetic set was cast from: its scene.json's "scene" (the default scene when the
// file predates that field); InputError when the folder has no scene.json.
SyntheticScene SceneOf(const fs::path& input) {
  const fs::path dir = fs::is_directory(input) ? input : input.parent_path();
  const fs::path file = dir / "scene.json";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    ThrowInputError("{}: no scene.json: not a synthetic set written by drlf synth", dir.string());
  const Json j = ReadJsonFile(file);
  const Json* scene = j.is_object() && j.contains("scene") ? &j["scene"] : nullptr;
  if (scene && !scene->is_string())
    ThrowInputError("{}: \"scene\" is {}, not a scene name", file.string(), JsonShape(*scene));
  const std::string name = scene ? scene->get<std::string>() : "default";
  if (const auto kind = kSceneKindNames.Find(name)) return SyntheticScene::Make(*kind);
  ThrowInputError("{}: unknown scene '{}' (expected {})", file.string(), name,
                  kSceneKindNames.Choices());
}

void RunTruth(TruthOptions& opt) {
  opt.view.Validate();
  opt.out.Validate();
  CheckImageOutput("-o", opt.output);
  if (!opt.depth.empty()) {
    CheckImageOutput("--depth", opt.depth);
    if (!opt.pinhole) ThrowUsageError("--depth: only with --pinhole (a thin lens has no depth)");
  }
  const int samples = ParseInt("--lens-samples", opt.samples, 2, 256);
  const SyntheticScene scene = SceneOf(opt.input);
  CliViewSession session(opt.view,
                         std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
  const LightField& lf = session.light_field();
  const ResolvedView view = session.Resolve();
  const DesiredCamera& camera = view.camera;
  const auto start = std::chrono::steady_clock::now();
  Image color, depth;
  if (opt.pinhole) {
    color = scene.RenderView(camera.projection(), camera.width(), camera.height(), 4, &depth);
  } else {
    const auto* plane = std::get_if<FocalPlane>(&view.settings.focal);
    if (!plane)
      ThrowUsageError("the thin lens focuses on a plane: give a plane focus, or --pinhole");
    const Aperture& aperture = view.settings.aperture;
    SyntheticScene::ThinLens lens;
    lens.surface = lf.surface();
    lens.focus = plane->plane();
    lens.weight = [&aperture](double s, double t) { return aperture.Weight(s, t); };
    // A turned filter's support stays within the unturned square's circumcircle.
    lens.half_width = aperture.half_width() * (aperture.elliptical() ? std::sqrt(2.0) : 1.0);
    lens.samples = samples;
    DRLF_LOG_INFO("focus: {}; aperture: {}; {}x{} lens samples per pixel", view.focus_description,
                  view.aperture_description, samples, samples);
    color = scene.RenderThinLens(camera.projection(), camera.width(), camera.height(), lens);
  }
  DRLF_LOG_INFO("ray cast {}x{} in {:.2f} s", camera.width(), camera.height(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::vector<PendingImage> images = {{opt.output, &color, opt.out.ForColor(lf, opt.output)}};
  if (!opt.depth.empty()) {
    WriteOptions w;
    w.overwrite = Globals().force;
    w.encoding = ColorEncoding::kLinear;
    images.push_back({opt.depth, &depth, w});
  }
  WriteImagesAtomically(images);
  DRLF_LOG_INFO("wrote {}{}", opt.output, opt.depth.empty() ? "" : " and " + opt.depth);
}

}  // namespace

Command AddTruthCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<TruthOptions>(
      parent, "truth",
      "Ray cast the exact picture of a view of a synthetic set: a true thin lens, or the pinhole",
      "A synthetic set written by drlf synth (its folder holds scene.json)");
  app->add_option("-o,--output", opt->output,
                  "Output image (.exr or .pfm keep linear float; .png is sRGB 8-bit)")
      ->type_name("OUT")
      ->required()
      ->group("Output");
  app->add_flag("--pinhole", opt->pinhole,
                "The pinhole view of the desired camera (any pose) instead of the thin lens")
      ->group("Output");
  app->add_option("--depth", opt->depth,
                  "With --pinhole: also write its camera-space depth (one channel, inf on a miss)")
      ->type_name("FILE")
      ->group("Output");
  AddValueOption(app, "--lens-samples", &opt->samples,
                 "Lens samples per axis over the aperture's support (2..256; each with its own "
                 "point of the pixel)",
                 "N");
  opt->out.Add(app);
  ViewGroups groups;
  opt->view.Add(app, groups);
  opt->loader.Add(app);
  app->footer(
      R"(The view flags are drlf render's: the same view (--view v.json, or --focus-depth, --aperture,
--position, ...) gives render's picture of the data cameras and truth's exact one, so
`drlf render` can be scored against it. The thin lens' pupil lies on the camera surface, centred
where each desired ray crosses it, and weighs each pupil point by the aperture filter (thesis
Section 4.1): the limit of the synthetic aperture as its cameras grow dense, without the repeated
copies (ghosts) that sparse cameras give a wide defocus.

Examples:
  drlf synth -o sample --rows 8 --cols 8 --size 160x120
  drlf render sample -o render.exr --focus-depth 20 --aperture disc --aperture-size 6
  drlf truth sample -o truth.exr --focus-depth 20 --aperture disc --aperture-size 6
  drlf truth sample -o novel.png --pinhole --position 2.5,1,-4 --look-at 0,0,40 --depth novel.pfm)");
  return {app, [opt = opt] { RunTruth(*opt); }};
}

}  // namespace drlf::cli
