// drlf fourier fig6-1|fig6-2 -o DIR: every panel of the thesis' Figures 6-1 and 6-2, computed by
// the Appendix A pipeline (MakeEpi, MakeFilter, FTFilter, DownsampleEpi, ShowFT, ShowFilterAndFT).

#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "drlf/rayspace/fourier.h"
#include "drlf/rayspace/plot.h"
#include "drlf/util/log.h"
#include "drlf/util/progress.h"

namespace drlf::cli {
namespace {

struct FourierOptions {
  std::string figure, output, format = "png", rows_step = "16", cols_step = "2";
};

// A panel with axes: samples for EPIs, cycles per sample for spectra (DC at the centre).
PlotAxes PanelAxes(const FourierPanel& p, const std::string& figure) {
  PlotAxes ax;
  ax.title = fmt::format("Figure {} ({})", figure, p.name);
  ax.y_down = true;
  ax.equal_aspect = true;
  const int w = p.image.width(), h = p.image.height();
  if (p.spectrum) {
    ax.x_label = "k_u (cycles per sample)";
    ax.y_label = "k_s (cycles per sample)";
    ax.raster = PlotRaster{p.image, (-w / 2 - 0.5) / w, (w / 2 - 0.5) / w, (-h / 2 - 0.5) / h,
                           (h / 2 - 0.5) / h};
  } else {
    ax.x_label = "u (samples)";
    ax.y_label = "s (samples)";
    ax.raster = PlotRaster{p.image, 0.5, w + 0.5, 0.5, h + 0.5};  // MATLAB's 1-based pixels
  }
  return ax;
}

void RunFourier(FourierOptions& opt) {
  if (opt.figure != "fig6-1" && opt.figure != "fig6-2")
    ThrowUsageError("FIGURE: expected fig6-1 or fig6-2, got '{}'", opt.figure);
  if (opt.format != "png" && opt.format != "pdf")
    ThrowUsageError("--format: expected png or pdf, got '{}'", opt.format);
  FourierFigureParams params;
  params.rows_step = ParseInt("--rows-step", opt.rows_step, 1, 128);
  params.cols_step = ParseInt("--cols-step", opt.cols_step, 1, 128);
  if (kAppendixSize % params.rows_step != 0 || kAppendixSize % params.cols_step != 0)
    ThrowUsageError("--rows-step {} / --cols-step {}: must divide {}", params.rows_step,
                    params.cols_step, kAppendixSize);
  CheckOutputFolder(opt.output, OutputFolderPolicy());

  const std::string number = opt.figure.substr(3);
  Progress progress("figure " + number, 2);
  const FourierFigure fig = opt.figure == "fig6-1" ? MakeFigure61(params) : MakeFigure62(params);
  progress.Advance();

  StagedFolder staged(opt.output, OutputFolderPolicy());
  PlotFigure all;
  all.title = fmt::format("Figure {} (thesis Ch. 6; {} x {} sampling: every {} rows, {} columns)",
                          number, kAppendixSize, kAppendixSize, params.rows_step, params.cols_step);
  all.columns = 3;
  all.panel_width = 340;
  all.panel_height = 340;
  nlohmann::json panels = nlohmann::json::array();
  for (const auto& p : fig.panels) {
    PlotFigure one;
    one.panels = {PanelAxes(p, number)};
    one.panels[0].title += ": " + p.caption;
    one.panel_width = 560;
    one.panel_height = 560;
    const std::string name = "panel-" + p.name;
    SaveFigure(one, staged.path() / (name + "." + opt.format));
    // The bare panel, pixel for pixel, as MATLAB's imshow would show it.
    WriteImage(staged.path() / (name + "-pixels.png"), p.image);
    all.panels.push_back(PanelAxes(p, number));
    panels.push_back(
        {{"panel", p.name}, {"caption", p.caption}, {"file", name + "." + opt.format}});
  }
  SaveFigure(all, staged.path() / ("figure." + opt.format));
  nlohmann::json measures = nlohmann::json::object();
  for (const auto& [k, v] : fig.measures) measures[k] = v;
  std::ofstream(staged.path() / "measures.json") << nlohmann::json{{"figure", opt.figure},
                                                                   {"rows_step", params.rows_step},
                                                                   {"cols_step", params.cols_step},
                                                                   {"panels", panels},
                                                                   {"measures", measures}}
                                                        .dump(2)
                                                 << "\n";
  progress.Advance();
  progress.Finish();
  staged.Commit();
  for (const auto& [k, v] : fig.measures) fmt::print("{} = {:.4f}\n", k, v);
  DRLF_LOG_INFO("wrote {} panels, figure.{} and measures.json to {}", fig.panels.size(), opt.format,
                opt.output);
}

}  // namespace

Command AddFourierCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<FourierOptions>(
      parent, "fourier",
      "Reproduce Figures 6-1 and 6-2 (frequency-domain analysis, Appendix A) panel by panel");
  app->add_option("FIGURE", opt->figure, "fig6-1 or fig6-2")->required();
  AddOutputOption(app, &opt->output,
                  "Output folder: panel-a.png .. panel-f.png with axes, panel-*-pixels.png, "
                  "figure.png, measures.json",
                  "DIR");
  app->add_option("--format", opt->format, "png or pdf for the plotted panels")->default_str("png");
  AddValueOption(app, "--rows-step", &opt->rows_step,
                 "Camera-surface sampling: keep every N-th row (DownsampleEpi nh)", "N");
  AddValueOption(app, "--cols-step", &opt->cols_step, "Image sampling: keep every N-th column (nw)",
                 "N");
  app->footer(
      R"(Figure 6-1: one feature slightly off the focal plane; the prefilter route (red box, then the
separable blue box) blurs it, the sheared reconstruction filter recovers it. Figure 6-2: two
features; the wide aperture (thin green filter) leaves less aliased energy than the narrow one
(blue). The measured energy fractions are printed and written to measures.json.

Examples:
  drlf fourier fig6-1 -o fig6-1
  drlf fourier fig6-2 -o fig6-2 --format pdf
  drlf fourier fig6-1 -o coarse --rows-step 32)");
  return {app, [opt = opt] { RunFourier(*opt); }};
}

}  // namespace drlf::cli
