// drlf export-web LF -o DIR: the light field as a self-contained WebGL2 refocusing page
// (docs/web.md), written by drlf::ExportWeb (src/drlf/web).

#include <memory>

#include "cli_common.h"
#include "drlf/util/log.h"
#include "drlf/web/web_export.h"
#include "flags_schema.h"
#include "flags_view.h"

namespace drlf::cli {
namespace {

struct ExportWebOptions {
  std::string input, output, max_size, views, budget_mb, gpu_budget_mb, format, quality,
      max_texture, depth_planes;
  bool no_depth_map = false;
  LoaderFlags loader;
  ViewFlags view;
};

const SchemaField& ExportField(std::string_view path) { return Field(Schema::kExport, path); }

// The options from their flags: the library checks the ranges (Schema::kExport's specs) and main
// reports its ParameterError in flag terms.
WebExportOptions ExportOptionsFromFlags(const ExportWebOptions& opt) {
  WebExportOptions w;
  const auto integer = [](std::string_view path, const std::string& text, int* to) {
    const SchemaField& f = ExportField(path);
    if (!text.empty()) *to = ParseFieldInteger(std::string(f.flag), text, *f.spec);
  };
  integer("export.max_size", opt.max_size, &w.max_size);
  integer("export.max_texture_size", opt.max_texture, &w.max_texture_size);
  integer("export.jpeg_quality", opt.quality, &w.jpeg_quality);
  integer("export.depth_planes", opt.depth_planes, &w.depth_planes);
  w.depth_map = !opt.no_depth_map;
  if (!opt.budget_mb.empty()) {
    const double mb = ParseFieldNumber("--budget-mb", opt.budget_mb);
    kWebBudgetSpec.Check(mb);  // before the bytes are a whole number
    w.budget_bytes = static_cast<int64_t>(mb * 1048576.0);
  }
  if (!opt.gpu_budget_mb.empty()) {
    const double mb = ParseFieldNumber("--gpu-budget-mb", opt.gpu_budget_mb);
    kWebGpuBudgetSpec.Check(mb);
    w.gpu_budget_bytes = static_cast<int64_t>(mb * 1048576.0);
  }
  if (!opt.format.empty())
    w.format = ParseFieldEnum(ExportField("export.format"), kWebImageFormatNames, opt.format);
  if (!opt.views.empty()) {
    const size_t x = opt.views.find('x');
    if (x == std::string::npos) ThrowUsageError("--views: expected ROWSxCOLS, got '{}'", opt.views);
    w.views = GridShape{ParseFieldInteger("--views", opt.views.substr(0, x), kWebViewsSpec),
                        ParseFieldInteger("--views", opt.views.substr(x + 1), kWebViewsSpec)};
  }
  return w;
}

void RunExportWeb(ExportWebOptions& opt) {
  opt.view.Validate();
  WebExportOptions w = ExportOptionsFromFlags(opt);
  w.overwrite = Globals().force;
  w.show_progress = true;
  CheckOutputFolder(opt.output, {w.overwrite, "drlf-data.js"});

  // The view resolved through a session of the light field, as every front end resolves one.
  ViewSession session(std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
  WebExportReport r;
  try {
    r = ExportWeb(session, opt.view.ViewFor(session.light_field()), opt.output, w);
  } catch (const ParameterError& e) {
    // The view's fields that export-web has no flag for: they came from --view.
    if (e.parameter() == "aperture.shrink_at_edge") throw InputError("--view: " + e.message());
    if (e.parameter() == "focus") throw InputError("the focus: " + e.message());
    throw;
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
  for (const auto& [path, value] : {std::pair{"export.max_size", &opt->max_size},
                                    {"export.views", &opt->views},
                                    {"export.budget_mb", &opt->budget_mb},
                                    {"export.gpu_budget_mb", &opt->gpu_budget_mb},
                                    {"export.format", &opt->format},
                                    {"export.jpeg_quality", &opt->quality},
                                    {"export.max_texture_size", &opt->max_texture},
                                    {"export.depth_planes", &opt->depth_planes}})
    AddFieldOption(app, ExportField(path), value);
  AddFieldFlag(app, ExportField("export.depth_map"), &opt->no_depth_map);
  ViewGroups groups;
  groups.plane_set = false;
  groups.exclude = false;
  groups.renderer = false;
  opt->view.Add(app, groups);
  opt->loader.Add(app);
  app->footer(
      R"(The page opens at the view given (--view, or the focus and aperture flags; otherwise the data
set's default view; a default aperture is opened wider where refocusing would not show) and renders
it in a WebGL2 fragment shader with the ray model of `drlf render`: focus by wheel, slider or
keys, click to focus (in disparity where the set has no calibration), drag to move the camera
(held on the array), pinch to zoom, aperture shape, size, aspect and angle, a tilted focal plane,
"Copy view", whose view.json `drlf render LF --view` renders the same, "Save image", and an
address that follows the view. It loads the centre views first, fits phones, and works opened
from disk or from any static server; docs/web.md has the details.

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
