// drlf render LF -o OUT: one desired view with a chosen focal surface and aperture.

#include <chrono>
#include <memory>

#include "cli_common.h"
#include "drlf/util/log.h"
#include "drlf/view/view_file.h"
#include "flags_output.h"
#include "flags_view.h"

namespace drlf::cli {
namespace {

struct RenderOptions {
  std::string input, output, weights;
  bool dry_run = false;
  LoaderFlags loader;
  ViewFlags view;  // --view, camera, focus (one surface or a plane set), aperture, renderer
  OutputFlags out;
};

void RunRender(RenderOptions& opt) {
  opt.view.Validate();
  opt.out.Validate();
  CheckImageOutput("-o", opt.output);
  if (!opt.weights.empty()) {
    CheckImageOutput("--weights", opt.weights);
    if (fs::path(opt.weights).lexically_normal() == fs::path(opt.output).lexically_normal())
      ThrowUsageError("--weights {}: the same file as -o", opt.weights);
  }
  opt.out.WarnUnused(opt.output);
  // A plane set (Section 4.3) chooses its plane per ray: beyond what OpenGL's homographies of one
  // plane draw, so the coherent renderer's per-ray path draws it instead.
  opt.view.UseSessionRenderer();

  CliViewSession session(opt.view,
                         std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
  const LightField& lf = session.light_field();
  if (opt.dry_run) {
    // Everything checked, nothing rendered or written: the view as a view file would hold it.
    std::printf("%s\n", ViewToJson(ViewToSave(lf, opt.view.ViewFor(lf), opt.view.MakeCamera(lf)),
                                   fs::current_path())
                            .dump(2)
                            .c_str());
    return;
  }
  const ResolvedView view = session.Resolve();
  const DesiredCamera& camera = view.camera;
  DRLF_LOG_INFO("focus: {}", view.focus_description);
  DRLF_LOG_INFO("aperture: {}", view.aperture_description);
  if (!view.sampling_description.empty()) DRLF_LOG_INFO("sampling: {}", view.sampling_description);
  DRLF_LOG_INFO("desired camera: {}x{} at {}", camera.width(), camera.height(),
                FormatVec(camera.projection().centre()));

  const auto start = std::chrono::steady_clock::now();
  const RenderOutput result = session.Render(view);
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  DRLF_LOG_INFO("rendered {}x{} in {:.3f} s", camera.width(), camera.height(), secs);

  double coverage = 0;
  for (int y = 0; y < result.weight.height(); ++y)
    for (int x = 0; x < result.weight.width(); ++x)
      coverage += result.weight.at(x, y, 0) > 0 ? 1 : 0;
  if (coverage == 0)
    DRLF_LOG_WARN(
        "no desired ray met the data cameras: the image is black (check --position and the focus)");

  std::vector<PendingImage> images = {
      {opt.output, &result.color, opt.out.ForColor(lf, opt.output)}};
  if (!opt.weights.empty()) {
    WriteOptions w;
    w.overwrite = Globals().force;
    w.encoding = ColorEncoding::kLinear;  // weights are data, not colours
    w.bits = opt.out.ForColor(lf, opt.weights).bits;
    images.push_back({opt.weights, &result.weight, w});
  }
  WriteImagesAtomically(images);
  DRLF_LOG_INFO("wrote {}{}", opt.output, opt.weights.empty() ? "" : " and " + opt.weights);
  opt.view.SaveView(lf, view);
}

}  // namespace

Command AddRenderCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<RenderOptions>(
      parent, "render", "Render a view with a chosen focal surface, aperture and desired camera");
  app->add_option(
         "-o,--output", opt->output,
         "Output image; the format follows the extension (.png .jpg .tif .exr .pfm; EXR and "
         "PFM hold linear float)")
      ->type_name("OUT")
      ->required()
      ->group("Output");
  app->add_option(
         "--weights", opt->weights,
         "Also write the aperture coverage (sum of the normalised weights used, 1 inside the "
         "camera surface) as a one-channel image")
      ->type_name("FILE")
      ->group("Output");
  app->add_flag("--dry-run", opt->dry_run,
                "Check the flags, the view file and the light field, print the view as --save-view "
                "would write it, and stop: nothing is rendered or written")
      ->group("Output");
  opt->out.Add(app);
  opt->view.Add(app, RenderViewGroups());
  opt->loader.Add(app);
  app->footer(
      R"(Focus: give at most one --focus-* flag. Without one, drlf focuses on the plane in the middle
(in disparity) of the suggested focus range that `drlf info` prints.

View files (docs/view.md): --save-view v.json writes what a command line describes; --view v.json
renders it again (flags given with it override its fields), the same picture bit for bit.

Examples:
  drlf synth -o sample                                        # the built-in 16x16 sample
  drlf render sample -o pinhole.png                           # bilinear (tent 2), default focus
  drlf render sample -o near.png --focus-depth 15 --aperture disc --aperture-size 6
  drlf render sample -o far.png --focus-depth 110 --aperture disc --aperture-size 6
  drlf render sample -o see.png --focus-depth 40 --aperture disc --aperture-size 12
  drlf render sample -o tilt.png --focus-plane -20.75,0.5,47.5 -0.819,0,-0.574 --aperture-size 8
  drlf render sample -o tilt2.png --focus-points 0,0,20 0,10,20 10,0,80
  drlf render sample -o raw.png --position 5,4,-15 --aperture gaussian --aperture-size 10 \
      --focus-depth 40 --vignetting raw --weights coverage.png
  drlf render sample -o view.exr --camera-of 3,4 --exclude 3,4     # predict a held-out view
  drlf render sample -o big.png --position 0,0,-10 --look-at 10,0,60 --fov 60 --size 640x480
  drlf render sample -o gt.png --camera-of 7,7 --focus-depthmap sample/depth/depth_07_07.pfm
  drlf render sample -o gl.png --focus-depth 40 --aperture-size 8 --renderer gl   # OpenGL, headless
  drlf render ../shared/data/stanford-lego-knights-17x17 -o knights.png --focus-disparity 1 \
      --aperture disc --aperture-size 8
  drlf render sample -o allfocus.png --focus-planes 14:120:16 --squash-to 4 --aperture-size 3
  drlf render sample -o a.png --focus-depth 40 --aperture disc --aperture-size 8 --save-view v.json
  drlf render sample -o b.png --view v.json                   # the same picture as a.png
  drlf render sample -o c.png --view v.json --aperture-size 3 # the view with a smaller aperture
  drlf render sample -o allfocus2.png --focus-planes 24:3:32 --focus-planes-disparity \
      --squash-to 8 --n-best 2 --shrink-aperture --aperture gaussian --aperture-size 4)");
  return {app, [opt = opt] { RunRender(*opt); }};
}

}  // namespace drlf::cli
