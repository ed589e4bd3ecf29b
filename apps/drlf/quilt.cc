// drlf quilt LF -o STEM: a Looking Glass quilt, named <stem>_qs<cols>x<rows>a<aspect>.png.

#include <memory>

#include "drlf/integral/quilt.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"
#include "flags_output.h"
#include "flags_view.h"
#include "integral_flags.h"

namespace drlf::cli {
namespace {

struct QuiltCliOptions {
  std::string input, output, device = "portrait", grid, size, aspect, from, to;
  LoaderFlags loader;
  ViewFlags view;  // --view, focus, aperture, renderer
};

void RunQuilt(QuiltCliOptions& opt) {
  opt.view.Validate();
  opt.view.UseSessionRenderer();  // a plane set (a view file's) is not drawn by GL
  const auto preset = FindQuiltPreset(opt.device);
  if (!preset) {
    std::string names;
    for (const auto& p : QuiltPresets()) names += (names.empty() ? "" : ", ") + p.name;
    ThrowUsageError("--device: unknown device '{}' (presets: {})", opt.device, names);
  }
  QuiltLayout layout = QuiltLayoutOf(*preset);
  if (!opt.grid.empty()) std::tie(layout.cols, layout.rows) = ParseSize("--tiles", opt.grid, 100);
  if (!opt.size.empty())
    std::tie(layout.width, layout.height) = ParseSize("--size", opt.size, 32768);
  if (!opt.aspect.empty()) layout.aspect = ParsePositive("--aspect", opt.aspect, 100);
  ValidateQuiltLayout(layout);
  // The output is a stem: the Looking Glass software reads the grid and aspect from the name.
  const fs::path out = QuiltOutputPath(opt.output, layout);
  CheckImageOutput("-o", out);

  CliViewSession session(opt.view,
                         std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
  const LightField& lf = session.light_field();
  const ResolvedView view = session.Resolve();
  const RenderSettings& settings = view.settings;
  const std::string& focus = view.focus_description;
  const QuiltCameraOptions co = ViewCameraOptions(lf, opt.view, view, opt.from, opt.to);
  const auto cameras = QuiltCameras(lf, layout, co);
  DRLF_LOG_INFO("{} views of {}x{} converging at {:.4g} camera spacings ({})", layout.views(),
                layout.tile_width(), layout.tile_height(), co.focus_depth, focus);
  const Renderer& renderer = session.renderer();
  const Image quilt = RenderQuilt(lf, layout, cameras, settings, renderer, !Globals().quiet);
  WriteOptions w = OutputImageOptions();
  WriteImagesAtomically({{out, &quilt, w}});
  DRLF_LOG_INFO("wrote {}", out.string());
}

}  // namespace

Command AddQuiltCommand(CLI::App& parent) {
  auto [app, opt] =
      NewLightFieldSubcommand<QuiltCliOptions>(parent, "quilt", "Render a Looking Glass quilt",
                                               "Light field folder, lightfield.json or quilt");
  AddOutputOption(app, &opt->output,
                  "Output stem; _qs<cols>x<rows>a<aspect>.png is appended (.jpg kept if given)",
                  "STEM")
      ->group("Output");
  std::string names;
  for (const auto& p : QuiltPresets()) names += (names.empty() ? "" : ", ") + p.name;
  app->add_option("--device", opt->device, "Device preset: " + names + " (default portrait)")
      ->group("Quilt");
  app->add_option("--tiles", opt->grid, "Override the tiles COLSxROWS")->group("Quilt");
  app->add_option("--size", opt->size, "Override the quilt size WxH in pixels")->group("Quilt");
  app->add_option("--aspect", opt->aspect, "Override the display aspect (width / height)")
      ->group("Quilt");
  AddCameraLineFlags(app, "Quilt", &opt->from, &opt->to, &opt->view, &opt->loader);
  app->footer(
      R"(Views from a horizontal line of camera positions (view 0 leftmost, the bottom-left tile), all
converging on the focal plane, which becomes the display's plane. drlf reads quilts back as 1 x N
light fields.

Examples:
  drlf quilt sample -o sample --focus-depth 40                    # sample_qs8x6a0.75.png
  drlf quilt sample -o big --device 16-landscape --focus-depth 40 --aperture-size 3
  drlf quilt sample -o q --tiles 5x9 --size 4096x4096 --aspect 0.75 --from -5 --to 5 --focus-depth 30
  drlf info sample_qs8x6a0.75.png)");
  return {app, [opt = opt] { RunQuilt(*opt); }};
}

}  // namespace drlf::cli
