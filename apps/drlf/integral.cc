// drlf integral LF -o PRINT: an integral photograph for a lens array (thesis Ch. 8, Section 9.3).

#include <memory>

#include "cli_common.h"
#include "drlf/integral/integral.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"
#include "flags_output.h"
#include "flags_view.h"
#include "integral_flags.h"

namespace drlf::cli {
namespace {

struct IntegralCliOptions {
  std::string input, output, lens = "hex300", place, width, pitch, focal, sheet, dpi, layout, pdf;
  LoaderFlags loader;
  // --view (whose camera places the sheet), focus, plane sets (Section 4.3), aperture, renderer.
  ViewFlags view;
};

}  // namespace

QuiltCameraOptions ViewCameraOptions(const LightField& lf, const ViewFlags& flags,
                                     const ResolvedView& view, const std::string& from,
                                     const std::string& to) {
  std::optional<double> s_min, s_max;
  if (!from.empty()) s_min = ParseNumber("--from", from);
  if (!to.empty()) s_max = ParseNumber("--to", to);
  try {
    return QuiltCameraOptionsForView(
        lf, view.settings.focal, flags.view_file.empty() ? nullptr : &view.camera, s_min, s_max);
  } catch (const ParameterError& e) {
    if (e.parameter() != "focus") throw;
    ThrowUsageError(
        "the focus is at infinity (or on the camera surface): give a finite --focus-depth");
  }
}

void AddCameraLineFlags(CLI::App* app, const std::string& group, std::string* from, std::string* to,
                        ViewFlags* view, LoaderFlags* loader) {
  app->add_option("--from", *from, "First camera's s (default: the light field's left edge)")
      ->group(group);
  app->add_option("--to", *to, "Last camera's s (default: the right edge)")->group(group);
  ViewGroups groups;
  groups.camera = false;  // the views' cameras span the camera surface
  groups.exclude = false;
  view->Add(app, groups);
  loader->Add(app);
}

// The lens array from --lens and its overrides; shared with integral-view and lenticular.
LensArray MakeLensArrayFromFlags(const std::string& lens, const std::string& layout,
                                 const std::string& pitch, const std::string& focal,
                                 const std::string& sheet, const std::string& dpi) {
  auto spec = FindLensArrayPreset(lens);
  if (!spec) {
    std::string names;
    for (const auto& p : LensArrayPresets()) names += (names.empty() ? "" : ", ") + p.name;
    ThrowUsageError("--lens: unknown lens array '{}' (presets: {})", lens, names);
  }
  if (!layout.empty()) {
    try {
      spec->layout = kLensLayoutNames.Parse(layout, "layout");
    } catch (const ParameterError& e) {
      ThrowUsageError("--layout: {}", e.message());
    }
    spec->name = "custom";
  }
  if (!pitch.empty()) spec->pitch_mm = ParsePositive("--pitch", pitch, 1000);
  if (!focal.empty()) spec->focal_mm = ParsePositive("--lens-focal", focal, 1000);
  if (!sheet.empty()) {
    const auto at = sheet.find('x');
    if (at == std::string::npos) ThrowUsageError("--sheet: expected WxH in mm, got '{}'", sheet);
    spec->width_mm = ParsePositive("--sheet", sheet.substr(0, at), 5000);
    spec->height_mm = ParsePositive("--sheet", sheet.substr(at + 1), 5000);
  }
  if (!dpi.empty()) spec->dpi = ParsePositive("--dpi", dpi, 20000);
  return LensArray(*spec);
}

void AddLensFlags(CLI::App* app, std::string* lens, std::string* layout, std::string* pitch,
                  std::string* focal, std::string* sheet, std::string* dpi) {
  std::string names;
  for (const auto& p : LensArrayPresets()) names += (names.empty() ? "" : ", ") + p.name;
  app->add_option("--lens", *lens, "Lens array preset: " + names)->group("Lens array");
  app->add_option("--layout", *layout, "Override the layout: hex, square or lenticular")
      ->group("Lens array");
  app->add_option("--pitch", *pitch, "Override the lens pitch, mm")
      ->type_name("MM")
      ->group("Lens array");
  app->add_option("--lens-focal", *focal, "Override the lens focal length (= thickness), mm")
      ->type_name("MM")
      ->group("Lens array");
  app->add_option("--sheet", *sheet, "Sheet size WxH in mm (default 100x75)")
      ->type_name("WxH")
      ->group("Lens array");
  app->add_option("--dpi", *dpi, "Print resolution, dots per inch")->group("Lens array");
}

namespace {

void RunIntegral(IntegralCliOptions& opt) {
  opt.view.Validate();
  opt.view.UseSessionRenderer();
  const LensArray array =
      MakeLensArrayFromFlags(opt.lens, opt.layout, opt.pitch, opt.focal, opt.sheet, opt.dpi);
  if (array.layout() == LensLayout::kLenticular)
    ThrowUsageError("--lens {}: a lenticular sheet; use `drlf lenticular` for it", opt.lens);
  CheckImageOutput("-o", opt.output);
  const fs::path out(opt.output);
  CheckWritable(PrintInfoPath(out), Globals().force);
  if (!opt.pdf.empty()) CheckWritable(opt.pdf, Globals().force);
  std::optional<Vec3> place;
  if (!opt.place.empty()) place = ParseVec3("--place", opt.place, 1e9);
  std::optional<double> width;
  if (!opt.width.empty()) width = ParsePositive("--array-width", opt.width, 1e9);

  CliViewSession session(opt.view,
                         std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
  const LightField& lf = session.light_field();
  DRLF_LOG_INFO("lens array {}", array.Describe());
  // The view: with --view, its camera places the sheet (Section 9.3: the viewer's camera feeds
  // the autostereoscopic renderer); otherwise the default view does. With a plane set (Section
  // 4.3) every print pixel's ray takes its best-scoring plane; the plane the camera's central ray
  // picks places the sheet.
  const ResolvedView view = session.Resolve();
  const RenderSettings& settings = view.settings;
  const std::string& focus = view.focus_description;
  ArrayPlacement placement;
  try {
    placement = PlacementForView(lf, array, settings.focal,
                                 opt.view.view_file.empty() ? nullptr : &view.camera, place, width);
  } catch (const ParameterError& e) {
    if (e.parameter() != "focus") throw;
    if (!opt.view.view_file.empty())
      ThrowUsageError(
          "{}: the view's focus does not meet its camera's axis in front of it (at infinity?); "
          "give a finite focus or the sheet's position with --place",
          opt.view.view_file);
    ThrowUsageError(
        "the focus is at infinity (or on the camera surface): give a finite --focus-depth, or "
        "the sheet's position with --place");
  }
  DRLF_LOG_INFO("focus: {}; sheet at {} ({:.4g} world units wide)", focus,
                FormatVec(placement.centre), placement.world_per_mm * array.spec().width_mm);

  const Renderer& renderer = session.renderer();
  IntegralOptions io;
  io.show_progress = !Globals().quiet;
  // One OpenGL context serves one thread; the CPU renderers take lenslets concurrently.
  io.parallel_lenslets = renderer.kind() != RendererKind::kGl;
  IntegralStats stats;
  const Image print = RenderIntegral(lf, array, placement, settings, renderer, io, &stats);
  DRLF_LOG_INFO(
      "{} lenslets, {} x {} px print in {:.2f} s; {:.0f}% of the lenslets' pixels met data "
      "cameras; the scene appears {}",
      stats.lenslets, print.width(), print.height(), stats.seconds, 100 * stats.coverage,
      ToString(stats.side));
  if (stats.coverage < 0.2)
    DRLF_LOG_WARN(
        "most sub-image pixels see past the camera surface (black): move the sheet nearer the "
        "cameras (--place) or use a lens with a narrower view (--lens-focal)");

  WriteOptions w = OutputImageOptions();
  w.dpi = array.spec().dpi;
  WriteImagesAtomically({{out, &print, w}});
  WritePrintInfo(PrintInfoPath(out), {array.spec(), placement, stats.side}, true);
  if (!opt.pdf.empty()) WritePrintPdf(opt.pdf, print, array.spec().dpi, Globals().force);
  DRLF_LOG_INFO("wrote {} ({:g} dpi, {:g} x {:g} mm) and {}{}", opt.output, array.spec().dpi,
                array.spec().width_mm, array.spec().height_mm, PrintInfoPath(out).string(),
                opt.pdf.empty() ? "" : " and " + opt.pdf);
}

}  // namespace

Command AddIntegralCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<IntegralCliOptions>(
      parent, "integral",
      "Render an integral photograph to print under a fly's-eye lens array (Ch. 8)",
      "Light field folder, lightfield.json or quilt");
  AddOutputOption(app, &opt->output,
                  "The print: PNG or TIFF (with the dpi in the file); PRINT.json beside it "
                  "records the lens and placement for integral-view",
                  "PRINT")
      ->group("Output");
  app->add_option("--pdf", opt->pdf, "Also write a one-page PDF at true size")
      ->type_name("FILE")
      ->group("Output");
  app->add_option("--place", opt->place,
                  "Sheet centre S,T,Z: (s, t) on the camera surface and Z camera spacings along "
                  "its normal (default: 0,0 on the focal plane)")
      ->type_name("S,T,Z")
      ->group("Lens array");
  app->add_option("--array-width", opt->width,
                  "Width of the sheet in world units (default: the centre view's field of view)")
      ->type_name("W")
      ->group("Lens array");
  AddLensFlags(app, &opt->lens, &opt->layout, &opt->pitch, &opt->focal, &opt->sheet, &opt->dpi);
  ViewGroups groups;
  groups.camera = false;  // the lens array places the cameras; --view's camera places the array
  groups.exclude = false;
  groups.plane_set = true;
  opt->view.Add(app, groups);
  opt->loader.Add(app);
  app->footer(
      R"(Each lenslet's sub-image is rendered from its principal point, image plane parallel to the sheet.
A sheet in front of an object (nearer the cameras) shows it behind the display; a sheet behind
it makes it float in front (the thesis' choice). Objects on the focal plane appear on the print.
With --focus-planes every print pixel's ray takes its best-scoring plane (Section 4.3, ray traced),
so objects at several depths are all sharp; the plane of the central view's centre places the sheet.
With --view, the view file's camera places the sheet: facing that camera, centred on its axis
where the axis meets the focus, as wide as its field of view there (Section 9.3), so the print
shows what `drlf render LF --view` shows.

Examples:
  drlf synth -o sample
  drlf integral sample -o print.png --lens hex300 --focus-depth 40          # 100 x 75 mm, 300 dpi
  drlf integral sample -o print.tif --lens hex300 --focus-depth 40 --place 0,0,60 --pdf print.pdf
  drlf integral sample -o small.png --lens hex1mm --sheet 60x45 --focus-depth 30 --array-width 8
  drlf integral sample -o allfocus.png --focus-planes 14:120:16 --squash-to 4   # multi-focal
  drlf integral sample -o seen.png --view v.json            # the sheet where the view's camera looks
  drlf integral-view print.png --eye 0,0,300 -o seen.png --animate walk.gif)");
  return {app, [opt = opt] { RunIntegral(*opt); }};
}

}  // namespace drlf::cli
