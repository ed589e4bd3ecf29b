// drlf lenticular LF -o PRINT: views interlaced for a lenticular sheet; --test-strip makes the
// printer's pitch calibration strip instead.

#include <memory>

#include "drlf/integral/integral.h"
#include "drlf/integral/lenticular.h"
#include "drlf/integral/quilt.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"
#include "flags_output.h"
#include "flags_schema.h"
#include "flags_view.h"
#include "integral_flags.h"

namespace drlf::cli {
namespace {

struct LenticularCliOptions {
  std::string input, output, views, pdf, from, to, step = "0.1", bands = "5";
  LensFlags lens;
  bool test_strip = false;
  LoaderFlags loader;
  ViewFlags view;  // --view, focus, aperture, renderer
};

void RunLenticular(LenticularCliOptions& opt) {
  CheckImageOutput("-o", opt.output);
  if (!opt.pdf.empty()) CheckWritable(opt.pdf, Globals().force);
  LensArray array = opt.lens.Make();
  if (array.layout() != LensLayout::kLenticular)
    ThrowUsageError("--lens {}: not a lenticular sheet (use drlf integral for fly's-eye arrays)",
                    opt.lens.lens);
  Image print;
  if (opt.test_strip) {
    if (!opt.input.empty())
      DRLF_LOG_WARN("--test-strip renders no light field; {} is ignored", opt.input);
    PitchTestOptions o;
    o.nominal_lpi = array.LensesPerInch();
    o.step_lpi = ParsePositive("--step", opt.step, 100);
    o.bands_each_side = ParseInt("--bands", opt.bands, 0, 50);
    o.dpi = array.spec().dpi;
    o.width_mm = array.spec().width_mm;
    print = MakePitchTestStrip(o).image;
    DRLF_LOG_INFO("pitch test strip: {} bands from {:.3f} to {:.3f} lpi", 2 * o.bands_each_side + 1,
                  o.nominal_lpi - o.bands_each_side * o.step_lpi,
                  o.nominal_lpi + o.bands_each_side * o.step_lpi);
  } else {
    if (opt.input.empty()) ThrowUsageError("give a light field (or --test-strip)");
    opt.view.Validate();
    opt.view.UseSessionRenderer();  // a plane set (a view file's) is not drawn by GL
    const int n = opt.views.empty() ? DefaultLenticularViews(array)
                                    : ParseFieldInteger("--views", opt.views, kLenticularViewsSpec);
    CliViewSession session(
        opt.view, std::make_shared<const LightField>(opt.view.Load(opt.input, opt.loader)));
    const LightField& lf = session.light_field();
    const ResolvedView view = session.Resolve();
    const QuiltCameraOptions co = ViewCameraOptions(lf, opt.view, view, opt.from, opt.to);
    DRLF_LOG_INFO("{} views for {} ({})", n, array.Describe(), view.focus_description);
    print = RenderLenticular(lf, array, n, co, view.settings, session.renderer());
  }
  WriteOptions w = OutputImageOptions();
  w.dpi = array.spec().dpi;
  WriteImagesAtomically({{opt.output, &print, w}});
  if (!opt.pdf.empty()) WritePrintPdf(opt.pdf, print, array.spec().dpi, Globals().force);
  DRLF_LOG_INFO("wrote {} ({} x {} px at {:g} dpi)", opt.output, print.width(), print.height(),
                array.spec().dpi);
}

}  // namespace

Command AddLenticularCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<LenticularCliOptions>(
      parent, "lenticular",
      "Interlace views for a lenticular sheet, or print its pitch test strip");
  app->add_option("LF", opt->input, "Light field folder, lightfield.json or quilt");
  AddOutputOption(app, &opt->output, "The print: PNG or TIFF with the dpi in the file", "PRINT")
      ->group("Output");
  app->add_option("--pdf", opt->pdf, "Also write a one-page PDF at true size")->group("Output");
  AddFieldOption(app, Field(Schema::kIntegral, "lenticular.views"), &opt->views);
  app->add_flag("--test-strip", opt->test_strip,
                "Print the pitch calibration strip: bands interlaced at nominal +- k * step lpi")
      ->group("Test strip");
  app->add_option("--step", opt->step, "Pitch step between bands, lpi (default 0.1)")
      ->group("Test strip");
  app->add_option("--bands", opt->bands, "Bands each side of the nominal pitch (default 5)")
      ->group("Test strip");
  opt->lens.Add(app, "lpi60");
  AddCameraLineFlags(app, "Views", &opt->from, &opt->to, &opt->view, &opt->loader);
  app->footer(
      R"(Printers and sheets never agree exactly on the pitch: print the test strip first, look through
the sheet, and use the pitch of the band that looks flat (--pitch 25.4/LPI) for the real print.

Examples:
  drlf lenticular -o strip.png --test-strip --lens lpi60 --step 0.05
  drlf lenticular sample -o print.png --lens lpi60 --focus-depth 40          # 10 views at 600 dpi
  drlf lenticular sample -o print.tif --lens lpi75 --pitch 0.33889 --views 8 --focus-depth 40 --pdf print.pdf)");
  return {app, [opt = opt] { RunLenticular(*opt); }};
}

}  // namespace drlf::cli
