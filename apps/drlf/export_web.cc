// drlf export-web LF -o DIR: the light field as a self-contained WebGL2 refocusing page
// (docs/web.md), written by drlf::ExportWeb (src/drlf/web).

#include <map>
#include <memory>

#include "cli_common.h"
#include "drlf/util/log.h"
#include "drlf/web/web_export.h"
#include "flags_view.h"

namespace drlf::cli {
namespace {

struct ExportWebOptions {
  std::string input, output, max_size = "1024", views, budget_mb = "32", format = "jpeg",
                             quality = "90", max_texture = "4096", depth_planes = "48";
  bool no_depth_map = false;
  LoaderFlags loader;
  ViewFlags view;
};

void RunExportWeb(ExportWebOptions& opt) {
  opt.view.Validate();
  WebExportOptions w;
  w.max_size = ParseInt("--max-size", opt.max_size, 16, 16384);
  w.max_texture_size = ParseInt("--max-texture", opt.max_texture, 256, 16384);
  w.jpeg_quality = ParseInt("--quality", opt.quality, 1, 100);
  w.depth_planes = ParseInt("--depth-planes", opt.depth_planes, 3, 1024);
  w.depth_map = !opt.no_depth_map;
  const double mb = ParsePositive("--budget-mb", opt.budget_mb, 1e6);
  if (mb < 0.0625)
    ThrowUsageError("--budget-mb {}: expected at least 0.0625 (64 KiB)", opt.budget_mb);
  w.budget_bytes = static_cast<int64_t>(mb * 1048576.0);
  if (opt.format == "jpeg" || opt.format == "jpg")
    w.format = WebImageFormat::kJpeg;
  else if (opt.format == "png")
    w.format = WebImageFormat::kPng;
  else
    ThrowUsageError("--image-format: expected jpeg or png, got '{}'", opt.format);
  if (!opt.views.empty()) {
    const size_t x = opt.views.find('x');
    if (x == std::string::npos) ThrowUsageError("--views: expected ROWSxCOLS, got '{}'", opt.views);
    w.views = GridShape{ParseInt("--views", opt.views.substr(0, x), 1, 4096),
                        ParseInt("--views", opt.views.substr(x + 1), 1, 4096)};
  }
  w.overwrite = Globals().force;
  w.show_progress = true;
  CheckOutputFolder(opt.output, {w.overwrite, "drlf-data.js"});

  // The view resolved through a session of the light field, as every front end resolves one.
  ViewSession session(std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
  WebExportReport r;
  try {
    r = ExportWeb(session, opt.view.ViewFor(session.light_field()), opt.output, w);
  } catch (const ParameterError& e) {
    static const std::map<std::string, std::string> kFlags = {{"max_size", "--max-size"},
                                                              {"views", "--views"},
                                                              {"budget_bytes", "--budget-mb"},
                                                              {"jpeg_quality", "--quality"},
                                                              {"max_texture_size", "--max-texture"},
                                                              {"aperture.shape", "--aperture"},
                                                              {"aperture.shrink_at_edge", "--view"},
                                                              {"focus", "the focus"}};
    const auto it = kFlags.find(e.parameter());
    if (it == kFlags.end()) throw;
    throw InputError(it->second + ": " + e.message());
  }
  if (Globals().quiet) return;
  std::printf("wrote %s: %.2f MiB of a %.2f MiB budget (%d files)\n", opt.output.c_str(),
              r.total_bytes / 1048576.0, r.budget_bytes / 1048576.0,
              static_cast<int>(r.files.size()) + 1);
  std::printf("  views: %d of %d, %dx%d in the page (source %dx%d), in %d atlas%s of %dx%d\n",
              r.kept_views, r.source_views, r.view_width, r.view_height, r.source_width,
              r.source_height, r.atlases, r.atlases == 1 ? "" : "es", r.atlas_width,
              r.atlas_height);
  for (const auto& note : r.notes) std::printf("  %s\n", note.c_str());
  if (!r.dropped_views.empty()) {
    std::string list;
    for (size_t i = 0; i < r.dropped_views.size() && i < 12; ++i)
      list += (i ? " " : "") + r.dropped_views[i];
    if (r.dropped_views.size() > 12) list += " ...";
    std::printf("  dropped %zu views: %s (all in manifest.json)\n", r.dropped_views.size(),
                list.c_str());
  }
  std::printf("  open %s/index.html in a browser with WebGL2\n", opt.output.c_str());
}

}  // namespace

Command AddExportWebCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<ExportWebOptions>(
      parent, "export-web",
      "Write a self-contained WebGL2 web page that refocuses the light field");
  AddOutputOption(app, &opt->output,
                  "Output folder (index.html, its scripts, the view atlases, manifest.json); must "
                  "not exist unless --force",
                  "DIR");
  AddValueOption(app, "--max-size", &opt->max_size,
                 "Longest side of a view in the page, pixels (views are resized in linear light)",
                 "PX");
  app->add_option("--views", opt->views,
                  "Keep ROWSxCOLS views of the grid, spread evenly over it (corners kept)")
      ->type_name("RxC");
  AddValueOption(app, "--budget-mb", &opt->budget_mb,
                 "Download budget in MiB: the views are resized, then subsampled, until the "
                 "folder fits; what was dropped is printed and recorded in manifest.json",
                 "N");
  AddValueOption(app, "--image-format", &opt->format,
                 "Atlas images: jpeg (smaller) or png (lossless)", "jpeg|png");
  AddValueOption(app, "--quality", &opt->quality, "JPEG quality, 1..100", "Q");
  AddValueOption(app, "--max-texture", &opt->max_texture,
                 "Largest atlas side in pixels (WebGL2 guarantees 4096)", "PX");
  AddValueOption(app, "--depth-planes", &opt->depth_planes,
                 "Planes of the depth-from-focus sweep behind click-to-focus", "N");
  app->add_flag("--no-depth-map", opt->no_depth_map,
                "Skip the click-to-focus depth map (faster export; clicks then do nothing)");
  ViewGroups groups;
  groups.plane_set = false;
  groups.exclude = false;
  groups.renderer = false;
  opt->view.Add(app, groups);
  opt->loader.Add(app);
  app->footer(
      R"(The page opens at the view given (--view, or the focus and aperture flags; otherwise the data
set's default view) and renders it in a WebGL2 fragment shader with the ray model of
`drlf render`: focus by wheel or slider, click to focus, drag to move the camera, aperture shape,
size, aspect and angle (round or elliptical), a tilted focal plane, and "Copy view", whose
view.json `drlf render LF --view` renders the same. It works opened from disk or from any static
server; docs/web.md has the details.

Examples:
  drlf synth -o sample
  drlf export-web sample -o sample-web                        # then open sample-web/index.html
  drlf export-web sample -o web --focus-depth 40 --aperture disc --aperture-size 8
  drlf export-web sample -o web --view v.json --force         # open at a saved view
  drlf export-web ../shared/data/stanford-lego-knights-17x17 -o knights-web --views 9x9 \
      --max-size 256 --budget-mb 8
  drlf export-web sample -o web-png --image-format png              # lossless atlases)");
  return {app, [opt = opt] { RunExportWeb(*opt); }};
}

}  // namespace drlf::cli
