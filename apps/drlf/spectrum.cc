// drlf spectrum EPI.png -o OUT.png: the power spectrum of an EPI (thesis Ch. 6), with the lines
// on which features of given disparities put their energy.

#include <memory>

#include "cli_common.h"
#include "drlf/rayspace/fourier.h"
#include "drlf/rayspace/plot.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"
#include "flags_output.h"

namespace drlf::cli {
namespace {

struct SpectrumOptions {
  std::string input, output, raw;
  std::vector<std::string> disparities;
  bool no_window = false;
};

void RunSpectrum(SpectrumOptions& opt) {
  if (!IsFigureFormat(opt.output)) ThrowUsageError("-o {}: use .png or .pdf", opt.output);
  CheckWritable(opt.output, Globals().force);
  if (!opt.raw.empty()) {
    CheckImageOutput("--raw", opt.raw);
    if (!IsFloatFormat(opt.raw)) ThrowUsageError("--raw {}: use .exr or .pfm (float)", opt.raw);
  }
  std::vector<double> disparities;
  for (const auto& d : opt.disparities) disparities.push_back(ParseNumber("--disparity", d));
  RequireExists(opt.input, "the EPI image");
  const Image epi = ReadImage(opt.input);
  if (epi.width() < 2 || epi.height() < 2)
    ThrowInputError("{}: an EPI needs at least 2x2 pixels, got {}x{}", opt.input, epi.width(),
                    epi.height());
  drlf::SpectrumOptions so;
  so.window = !opt.no_window;
  const Grid power = PowerSpectrum(LuminanceGrid(epi), so);
  const Grid spec = (1.0 + power).log10();
  // Disparities beyond half the rows' Nyquist alias in k_s; search the unambiguous range.
  const double dominant = DominantDisparity(power, -2, 2, 0.01);
  fmt::print("dominant disparity (line k_s = d k_u with the most energy, |d| <= 2): {:.2f}\n",
             dominant);
  for (double d : disparities)
    fmt::print("disparity {:g}: {:.1f}% of the energy within one k_s bin of its line\n", d,
               100 * LineEnergyFraction(power, d));
  const int w = epi.width(), h = epi.height();
  const double hi = spec.maxCoeff();

  PlotFigure fig;
  fig.title = fmt::format("{}: {}x{} EPI and its power spectrum",
                          fs::path(opt.input).filename().string(), w, h);
  fig.columns = 2;
  fig.panel_width = 420;
  fig.panel_height = 380;
  PlotAxes a;
  a.title = "EPI (rows: cameras)";
  a.x_label = "u (pixels)";
  a.y_label = "s (camera index)";
  a.y_down = true;
  a.raster = PlotRaster{epi, -0.5, w - 0.5, -0.5, h - 0.5};
  fig.panels.push_back(a);

  // Column i of the shifted spectrum is frequency (i - floor(w/2)) / w cycles per pixel; pixels
  // are drawn centred on their frequency.
  PlotAxes b;
  b.title = "log10(1 + power)";
  b.x_label = "k_u (cycles per pixel)";
  b.y_label = "k_s (cycles per camera)";
  b.y_down = true;
  Image img(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y, 0) = static_cast<float>(spec(y, x));
  const double fx0 = (-std::floor(w / 2.0) - 0.5) / w, fx1 = (w - std::floor(w / 2.0) - 0.5) / w;
  const double fy0 = (-std::floor(h / 2.0) - 0.5) / h, fy1 = (h - std::floor(h / 2.0) - 0.5) / h;
  b.raster =
      PlotRaster{ApplyColorMap(img, 0, hi > 0 ? hi : 1, ColorMap::kHeat), fx0, fx1, fy0, fy1};
  b.x_range = {{fx0, fx1}};
  b.y_range = {{fy0, fy1}};
  // A feature of disparity d, I(u, s) = g(u + d s), has its spectrum on k_s = d k_u.
  for (size_t i = 0; i < disparities.size(); ++i) {
    PlotSeries s;
    const double d = disparities[i];
    s.points = {Vec2(-0.5, -0.5 * d), Vec2(0.5, 0.5 * d)};
    s.color = SeriesColor(static_cast<int>(i) + 2);
    s.dashed = true;
    s.label = fmt::format("disparity {:g}", d);
    b.series.push_back(s);
  }
  fig.panels.push_back(b);
  if (!opt.raw.empty()) {
    Image raw(w, h, 1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) raw.at(x, y, 0) = static_cast<float>(spec(y, x));
    WriteImage(opt.raw, raw, {8, ColorEncoding::kLinear, Globals().force});
  }
  SaveFigure(fig, opt.output, Globals().force);
  DRLF_LOG_INFO("wrote {}{}", opt.output, opt.raw.empty() ? "" : " and " + opt.raw);
}

}  // namespace

Command AddSpectrumCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<SpectrumOptions>(parent, "spectrum",
                                                   "Power spectrum of an EPI image (thesis Ch. 6)");
  app->add_option("EPI", opt->input, "An EPI image (rows: cameras), e.g. from `drlf epi`")
      ->required();
  AddOutputOption(app, &opt->output,
                  "Figure: the EPI and its centred log power spectrum (.png or .pdf)", "OUT");
  app->add_option(
         "--disparity", opt->disparities,
         "Draw the lines k_s = d k_u on which features of these disparities put their energy")
      ->type_name("D,...")
      ->delimiter(',')
      ->allow_extra_args(false);
  app->add_flag("--no-window", opt->no_window,
                "No Hann window (the image edges then streak the spectrum)");
  app->add_option("--raw", opt->raw,
                  "Also write log10(1 + power), centred, as a float image (.exr, .pfm)")
      ->type_name("FILE");
  app->footer(
      R"(The luminance of the EPI, mean removed and Hann-windowed, is transformed with FFTW. A feature of
disparity d is the line u + d s = const in the EPI, so its energy lies on the line k_s = d k_u
through the origin, perpendicular to the feature.

Examples:
  drlf epi ../shared/data/hci-backgammon --row 4 --v 260 -o epi.png
  drlf spectrum epi.png -o spectrum.png --disparity -1.5,0,0.5
  drlf spectrum epi.png -o spectrum.pdf --raw spectrum.exr)");
  return {app, [opt = opt] { RunSpectrum(*opt); }};
}

}  // namespace drlf::cli
