// drlf integral LF -o PRINT: an integral photograph for a lens array (thesis Ch. 8, Section 9.3).

#include <memory>

#include "cli_common.h"
#include "drlf/integral/integral.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"
#include "flags_output.h"
#include "flags_schema.h"
#include "flags_view.h"
#include "integral_flags.h"

namespace drlf::cli {
namespace {

struct IntegralCliOptions {
  std::string input, output, place, width, pdf;
  LensFlags lens;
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

void LensFlags::Add(CLI::App* app, const std::string& preset) {
  lens = preset;
  const auto field = [](std::string_view path) -> const SchemaField& {
    return Field(Schema::kIntegral, path);
  };
  CLI::Option* o = AddFieldOption(app, field("lens"), &lens);
  o->description(fmt::format("{}: {}", field("lens").help, field("lens").choices));
  if (preset.empty())
    o->default_str("");
  else
    o->default_str(preset);
  AddFieldOption(app, field("lens.layout"), &layout);
  AddFieldOption(app, field("lens.pitch_mm"), &pitch);
  AddFieldOption(app, field("lens.focal_mm"), &focal);
  AddFieldOption(app, field("lens.sheet_mm"), &sheet);
  AddFieldOption(app, field("lens.dpi"), &dpi);
}

LensArray LensFlags::Make() const {
  LensArrayRequest r;
  r.preset = lens;
  if (!layout.empty()) r.layout = layout;
  if (!pitch.empty()) r.pitch_mm = ParseFieldNumber("--pitch", pitch);
  if (!focal.empty()) r.focal_mm = ParseFieldNumber("--lens-focal", focal);
  if (!dpi.empty()) r.dpi = ParseFieldNumber("--dpi", dpi);
  if (!sheet.empty()) {
    const auto at = sheet.find('x');
    if (at == std::string::npos) ThrowUsageError("--sheet: expected WxH in mm, got '{}'", sheet);
    r.sheet_mm = {ParseFieldNumber("--sheet", sheet.substr(0, at)),
                  ParseFieldNumber("--sheet", sheet.substr(at + 1))};
  }
  return LensArray(ResolveLensArray(r));
}

namespace {

void RunIntegral(IntegralCliOptions& opt) {
  opt.view.Validate();
  opt.view.UseSessionRenderer();
  const LensArray array = opt.lens.Make();
  if (array.layout() == LensLayout::kLenticular)
    ThrowUsageError("--lens {}: a lenticular sheet; use `drlf lenticular` for it", opt.lens.lens);
  CheckImageOutput("-o", opt.output);
  const fs::path out(opt.output);
  CheckWritable(PrintInfoPath(out), Globals().force);
  if (!opt.pdf.empty()) CheckWritable(opt.pdf, Globals().force);
  std::optional<Vec3> place;
  if (!opt.place.empty()) place = ParseVec3("--place", opt.place, 1e9);
  std::optional<double> width;
  if (!opt.width.empty()) width = ParseFieldNumber("--array-width", opt.width);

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
  AddFieldOption(app, Field(Schema::kIntegral, "integral.place"), &opt->place);
  AddFieldOption(app, Field(Schema::kIntegral, "integral.array_width"), &opt->width);
  opt->lens.Add(app, "hex300");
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
With --focus-planes every print pixel's ray takes its best-scoring plane (Section 4.3),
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
