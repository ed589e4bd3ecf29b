// drlf epi LF --row T --v V -o OUT: epipolar plane images of a light field (thesis Section 5.3,
// Figs. 5-3 and 5-4), reparameterized by a focal plane or a tilted focal plane.

#include <memory>

#include "cli_common.h"
#include "drlf/rayspace/epi.h"
#include "drlf/rayspace/plot.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"
#include "flags_output.h"
#include "flags_view.h"

namespace drlf::cli {
namespace {

struct EpiOptions {
  std::string input, output, sheared, figure;
  std::string row, col, v, u;
  std::string focus_disparity, focus_depth, feature, tilt;
  std::string measure, search = "-4:4";
  LoaderFlags loader;
};

// Comma-separated values, each parsed by parse(flag, piece).
template <typename Parse>
auto ParseList(const std::string& flag, const std::string& text, Parse&& parse) {
  std::vector<decltype(parse(flag, text))> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    out.push_back(parse(flag, text.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// Comma-separated integers in [lo, hi].
std::vector<int> ParseIntList(const std::string& flag, const std::string& text, int lo, int hi) {
  return ParseList(flag, text, [&](const std::string& f, const std::string& t) {
    return ParseInt(f, t, lo, hi);
  });
}

std::vector<double> ParseNumberList(const std::string& flag, const std::string& text) {
  return ParseList(flag, text,
                   [](const std::string& f, const std::string& t) { return ParseNumber(f, t); });
}

// OUT for the first pixel line, OUT_v<V>.ext (or _u<U>) for further ones.
fs::path OutputFor(const fs::path& base, size_t i, const EpiSlice& slice) {
  if (i == 0) return base;
  const std::string tag = fmt::format("_{}{}", slice.axis == EpiAxis::kSU ? "v" : "u", slice.pixel);
  return base.parent_path() / (base.stem().string() + tag + base.extension().string());
}

PlotColor LineColor(size_t i) {
  // The thesis' Fig. 5-3 uses green, blue and red lines.
  static const PlotColor kColors[] = {{0.1, 0.75, 0.1}, {0.15, 0.35, 1.0}, {0.9, 0.1, 0.1}};
  return kColors[i % 3];
}

PlotAxes EpiAxes(const Epi& epi, const std::string& title) {
  PlotAxes ax;
  ax.title = title;
  const bool su = epi.slice.axis == EpiAxis::kSU;
  ax.x_label = su ? "u (pixels of image row v)" : "v (pixels of image column u)";
  ax.y_label = su ? "s (camera spacings)" : "t (camera spacings)";
  ax.y_down = true;
  const double step = epi.s.size() > 1 ? (epi.s.back() - epi.s.front()) / (epi.s.size() - 1) : 1;
  ax.raster = PlotRaster{epi.image, -0.5, epi.image.width() - 0.5, epi.s.front() - 0.5 * step,
                         epi.s.back() + 0.5 * step};
  return ax;
}

// The command line, parsed and checked before the light field is read.
struct EpiRequest {
  bool by_row = true;  // an s-u slice (--row with --v), else a t-v one (--col with --u)
  EpiAxis axis = EpiAxis::kSU;
  int line = 0;
  std::vector<int> pixels;
  std::optional<double> disparity, depth;
  std::vector<double> features, tilt, measure;
  SlopeSearch search;
};

// --row/--col and --v/--u: which slice, and which pixel lines of it.
void ParseSlice(const EpiOptions& opt, EpiRequest* q) {
  const bool by_row = !opt.row.empty();
  if (by_row == !opt.col.empty())
    ThrowUsageError("give either --row T (with --v) or --col S (with --u)");
  if (by_row ? opt.v.empty() : opt.u.empty())
    ThrowUsageError("{}", by_row ? "--row needs --v V (the image row)"
                                 : "--col needs --u U (the image column)");
  if (by_row ? !opt.u.empty() : !opt.v.empty())
    ThrowUsageError("{}",
                    by_row ? "--u goes with --col, not --row" : "--v goes with --row, not --col");
  q->by_row = by_row;
  q->axis = by_row ? EpiAxis::kSU : EpiAxis::kTV;
}

EpiRequest ParseEpiFlags(const EpiOptions& opt) {
  EpiRequest q;
  ParseSlice(opt, &q);
  const bool by_row = q.by_row;
  const int given = !opt.focus_disparity.empty() + !opt.focus_depth.empty() + !opt.feature.empty() +
                    !opt.tilt.empty();
  if (given > 1)
    ThrowUsageError("give at most one of --focus-disparity, --focus-depth, --feature, --tilt");
  if (!opt.sheared.empty() && given == 0)
    ThrowUsageError(
        "--sheared needs a focal plane: --focus-disparity, --focus-depth, --feature or --tilt");
  q.line = ParseInt(by_row ? "--row" : "--col", by_row ? opt.row : opt.col, 0, 100000);
  q.pixels = ParseIntList(by_row ? "--v" : "--u", by_row ? opt.v : opt.u, 0, 1000000);
  if (q.pixels.size() > 3) ThrowUsageError("{}: at most three lines", by_row ? "--v" : "--u");
  if (!opt.focus_disparity.empty()) q.disparity = ParseFocusDisparity(opt.focus_disparity);
  if (!opt.focus_depth.empty()) q.depth = ParseFocusDepth(opt.focus_depth);
  if (!opt.feature.empty()) {
    q.features = ParseNumberList("--feature", opt.feature);
    if (q.features.size() > 2)
      ThrowUsageError("--feature: one column U, or two U1,U2 for a tilted plane");
  }
  if (!opt.tilt.empty()) {
    q.tilt = ParseNumberList("--tilt", opt.tilt);
    if (q.tilt.size() != 2) ThrowUsageError("--tilt: expected D_LEFT,D_RIGHT, got '{}'", opt.tilt);
  }
  if (!opt.measure.empty()) q.measure = ParseNumberList("--measure", opt.measure);
  const size_t colon = opt.search.find(':');
  if (colon == std::string::npos)
    ThrowUsageError("--search: expected MIN:MAX, got '{}'", opt.search);
  q.search.min_disparity = ParseNumber("--search", opt.search.substr(0, colon));
  q.search.max_disparity = ParseNumber("--search", opt.search.substr(colon + 1));
  if (!(q.search.max_disparity > q.search.min_disparity) ||
      q.search.max_disparity - q.search.min_disparity > 1000)
    ThrowUsageError("--search: expected MIN < MAX, got '{}'", opt.search);
  return q;
}

// Every output must be writable and named once.
void CheckEpiOutputs(const EpiOptions& opt, const EpiRequest& q) {
  std::vector<fs::path> outputs;
  for (size_t i = 0; i < q.pixels.size(); ++i) {
    outputs.push_back(OutputFor(opt.output, i, {q.axis, q.line, q.pixels[i]}));
    CheckImageOutput("-o", outputs.back());
    if (!opt.sheared.empty()) {
      outputs.push_back(OutputFor(opt.sheared, i, {q.axis, q.line, q.pixels[i]}));
      CheckImageOutput("--sheared", outputs.back());
    }
  }
  if (!opt.figure.empty()) {
    if (!IsFigureFormat(opt.figure)) ThrowUsageError("--figure {}: use .png or .pdf", opt.figure);
    CheckWritable(opt.figure, Globals().force);
    outputs.push_back(opt.figure);
  }
  for (size_t i = 0; i < outputs.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (outputs[i].lexically_normal() == outputs[j].lexically_normal())
        ThrowUsageError("{}: given twice as an output", outputs[i].string());
}

// The focal line, named by a disparity, a depth, the features it should make vertical, or the
// disparities at the EPI's two ends (a tilted plane); none when no flag names one. *text says
// which, for the log and the figure.
std::optional<EpiFocus> ChooseFocus(const LightField& lf, const Epi& first, const EpiRequest& q,
                                    const std::string& search_text, std::string* text) {
  std::optional<EpiFocus> focus;
  if (q.disparity) {
    focus = EpiFocus{*q.disparity};
    *text = fmt::format("focal plane at disparity {:.3f}", *q.disparity);
  } else if (q.depth) {
    focus = EpiFocus{lf.disparity_model().DisparityFromDepth(*q.depth)};
    *text = fmt::format("focal plane at depth {} (disparity {:.3f})", FormatDepth(*q.depth),
                        focus->disparity);
  } else if (!q.features.empty()) {
    const std::vector<double>& features = q.features;
    std::vector<double> d;
    for (double u : features) {
      const SlopeEstimate e = MeasureEpiDisparity(first, u, q.search);
      if (!e.valid)
        ThrowInputError(
            "--feature {}: no clear EPI line there (no texture, or a slope outside --search {})", u,
            search_text);
      DRLF_LOG_INFO("feature at u = {:g}: disparity {:.3f} (slope du/ds = {:.3f})", u, e.disparity,
                    -e.disparity);
      d.push_back(e.disparity);
    }
    focus = features.size() == 1 ? EpiFocus{d[0]}
                                 : EpiFocus::Through(features[0], d[0], features[1], d[1]);
    *text = features.size() == 1
                ? fmt::format("focal plane through the feature at {:g} (disparity {:.3f})",
                              features[0], d[0])
                : fmt::format("tilted focal plane through the features at {:g} and {:g}",
                              features[0], features[1]);
  } else if (!q.tilt.empty()) {
    focus = EpiFocus::Through(0, q.tilt[0], first.image.width() - 1, q.tilt[1]);
    *text = fmt::format("tilted focal plane, disparity {:g} to {:g}", q.tilt[0], q.tilt[1]);
  }
  return focus;
}

// Fig. 5-3a: three views of the line (first, reference, last) with the pixel lines used.
void AddViewPanels(const LightField& lf, const Epi& first, const EpiRequest& q, PlotFigure* fig) {
  const bool by_row = q.by_row;
  const std::vector<int>& pixels = q.pixels;
  const std::vector<size_t> rows = {0, static_cast<size_t>(first.reference_row),
                                    first.cameras.size() - 1};
  for (size_t r : rows) {
    const DataCamera& cam = lf.camera(first.cameras[r]);
    PlotAxes ax;
    ax.title = fmt::format("view at {} = {:.2f}", by_row ? "s" : "t", first.s[r]);
    ax.x_label = "x (pixels)";
    ax.y_label = "y (pixels)";
    ax.y_down = true;
    ax.equal_aspect = true;
    ax.raster = PlotRaster{cam.image, -0.5, lf.width() - 0.5, -0.5, lf.height() - 0.5, true};
    for (size_t i = 0; i < pixels.size(); ++i) {
      PlotSeries s;
      s.points = by_row
                     ? std::vector<Vec2>{Vec2(-0.5, pixels[i]), Vec2(lf.width() - 0.5, pixels[i])}
                     : std::vector<Vec2>{Vec2(pixels[i], -0.5), Vec2(pixels[i], lf.height() - 0.5)};
      s.color = LineColor(i);
      s.label = fmt::format("{} = {}", by_row ? "v" : "u", pixels[i]);
      ax.series.push_back(s);
    }
    ax.legend = r == rows.front();
    fig->panels.push_back(ax);
  }
}

// Fig. 5-3b-d: the EPIs; Fig. 5-4: the same reparameterized, on a row of their own.
void AddEpiPanels(const std::vector<Epi>& epis, const std::vector<Epi>& reparam,
                  const EpiRequest& q, PlotFigure* fig) {
  const char* axis = q.by_row ? "v" : "u";
  for (size_t i = 0; i < epis.size(); ++i) {
    PlotAxes ax = EpiAxes(epis[i], fmt::format("EPI at {} = {}", axis, q.pixels[i]));
    PlotSeries edge;  // a coloured rule under the title ties it to its line in the views
    edge.points = {Vec2(-0.5, epis[i].s.front()), Vec2(-0.5, epis[i].s.back())};
    edge.color = LineColor(i);
    edge.width = 6;
    ax.series.push_back(edge);
    fig->panels.push_back(ax);
  }
  if (!reparam.empty())  // blank panels, so the reparameterized EPIs start a new row
    while (fig->panels.size() % 3 != 0) fig->panels.push_back(PlotAxes{});
  for (size_t i = 0; i < reparam.size(); ++i) {
    PlotAxes ax = EpiAxes(reparam[i], fmt::format("reparameterized, {} = {}", axis, q.pixels[i]));
    ax.title += q.features.empty() ? "" : " (features dashed)";
    for (double u : q.features) {
      PlotSeries s;
      s.points = {Vec2(u, reparam[i].s.front()), Vec2(u, reparam[i].s.back())};
      s.color = {1, 1, 0};
      s.dashed = true;
      s.width = 1;
      ax.series.push_back(s);
    }
    fig->panels.push_back(ax);
  }
}

PlotFigure EpiFigure(const LightField& lf, const EpiOptions& opt, const EpiRequest& q,
                     const std::vector<Epi>& epis, const std::vector<Epi>& reparam,
                     const std::string& focus_text) {
  const Epi& first = epis[0];
  PlotFigure fig;
  fig.title = fmt::format("{}: {}", fs::path(opt.input).filename().string(), Describe(first.slice));
  fig.columns = 3;
  fig.panel_width = 330;
  fig.panel_height = 300;
  AddViewPanels(lf, first, q, &fig);
  AddEpiPanels(epis, reparam, q, &fig);
  if (!focus_text.empty()) fig.title += "; bottom: " + focus_text;
  return fig;
}

void RunEpi(EpiOptions& opt) {
  const EpiRequest q = ParseEpiFlags(opt);
  CheckEpiOutputs(opt, q);

  const LightField lf = LoadInput(opt.input, opt.loader);
  std::vector<Epi> epis;
  for (int p : q.pixels) epis.push_back(ExtractEpi(lf, {q.axis, q.line, p}));
  const Epi& first = epis[0];
  for (double u : q.features)
    if (!(u >= 0 && u <= first.image.width() - 1))
      ThrowUsageError("--feature {}: outside the EPI's columns 0..{}", u, first.image.width() - 1);

  std::string focus_text;
  const std::optional<EpiFocus> focus = ChooseFocus(lf, first, q, opt.search, &focus_text);
  if (focus) DRLF_LOG_INFO("{}", focus_text);

  for (double u : q.measure) {
    const SlopeEstimate e = MeasureEpiDisparity(first, u, q.search);
    fmt::print("u {:g}: disparity {:.4f}  slope du/ds {:.4f}  cost {:.3g}  texture {:.3g}{}\n", u,
               e.disparity, -e.disparity, e.cost, e.contrast, e.valid ? "" : "  (unreliable)");
  }

  std::vector<Epi> reparam;
  if (focus)
    for (const Epi& e : epis) reparam.push_back(ReparameterizeEpi(e, *focus));

  std::vector<PendingImage> images;
  const WriteOptions raw_opts{8, std::nullopt, Globals().force};
  for (size_t i = 0; i < epis.size(); ++i) {
    WriteOptions o = raw_opts;
    o.bits = epis[i].image.format() == PixelFormat::kU8 ? 8 : 16;
    images.push_back({OutputFor(opt.output, i, epis[i].slice), &epis[i].image, o});
    if (!opt.sheared.empty())
      images.push_back({OutputFor(opt.sheared, i, epis[i].slice), &reparam[i].image, o});
  }

  if (!opt.figure.empty()) {
    const PlotFigure fig = EpiFigure(lf, opt, q, epis, reparam, focus_text);
    WriteImagesAtomically(images);
    try {
      SaveFigure(fig, opt.figure, Globals().force);
    } catch (...) {
      std::error_code ec;
      for (const auto& im : images) fs::remove(im.path, ec);  // all or nothing
      throw;
    }
  } else {
    WriteImagesAtomically(images);
  }
  for (const auto& im : images) DRLF_LOG_INFO("wrote {}", im.path.string());
  if (!opt.figure.empty()) DRLF_LOG_INFO("wrote {}", opt.figure);
}

}  // namespace

Command AddEpiCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<EpiOptions>(
      parent, "epi",
      "Epipolar plane images (ray-space slices) of a light field, and their reparameterization");
  AddOutputOption(
      app, &opt->output,
      "The EPI: one image row per camera of the line, left (top) camera first, the "
      "pixels of the image line unchanged. With several lines, OUT_v<V>.ext for the others",
      "OUT")
      ->group("Output");
  app->add_option("--row", opt->row, "Grid row T of the cameras (an s-u slice)")
      ->type_name("T")
      ->group("Slice");
  app->add_option("--v", opt->v, "Image row(s) V, up to three: V or V1,V2,V3")
      ->type_name("V")
      ->group("Slice");
  app->add_option("--col", opt->col, "Grid column S of the cameras (a t-v slice)")
      ->type_name("S")
      ->group("Slice");
  app->add_option("--u", opt->u, "Image column(s) U for --col")->type_name("U")->group("Slice");
  app->add_option("--focus-disparity", opt->focus_disparity,
                  "Reparameterize by the focal plane of this disparity (a shear, Fig. 5-1c)")
      ->type_name("D")
      ->group("Reparameterization");
  app->add_option("--focus-depth", opt->focus_depth,
                  "... by the plane parallel to the cameras at depth Z")
      ->type_name("Z")
      ->group("Reparameterization");
  app->add_option(
         "--feature", opt->feature,
         "... by the plane that makes the EPI feature at column U vertical; U1,U2: the tilted "
         "plane through two features (Fig. 5-1d)")
      ->type_name("U")
      ->group("Reparameterization");
  app->add_option(
         "--tilt", opt->tilt,
         "... by a tilted plane of disparity D_LEFT at the first column and D_RIGHT at the last")
      ->type_name("DL,DR")
      ->group("Reparameterization");
  app->add_option("--sheared", opt->sheared, "Write the reparameterized EPI (float, linear) here")
      ->type_name("FILE")
      ->group("Output");
  app->add_option(
         "--figure", opt->figure,
         "Figure (.png or .pdf) as Figs. 5-3/5-4: three views with the lines used, the EPIs, and "
         "the reparameterized EPIs")
      ->type_name("FIG")
      ->group("Output");
  app->add_option(
         "--measure", opt->measure,
         "Print the disparity (and slope du/ds = -disparity) of the features at these columns")
      ->type_name("U,...")
      ->group("Reparameterization");
  AddValueOption(app, "--search", &opt->search,
                 "Disparity range searched by --feature and --measure", "MIN:MAX")
      ->group("Reparameterization");
  opt->loader.Add(app);
  app->footer(
      R"(A feature of disparity d (pixels per camera spacing) is a line of slope du/ds = -d in the EPI;
reparameterizing by its focal plane makes it vertical (thesis Ch. 5).

Examples:
  drlf epi ../shared/data/stanford-lego-knights-17x17 --row 8 --v 60,128,200 -o knights_epi.png \
      --figure fig5-3.png
  drlf epi ../shared/data/hci-backgammon --row 4 --v 260 -o epi.png --measure 90,350
  drlf epi ../shared/data/hci-backgammon --row 4 --v 260 -o epi.png --feature 350 \
      --sheared epi_sheared.png --figure fig5-4.png
  drlf epi ../shared/data/hci-backgammon --row 4 --v 260 -o epi.png --feature 90,350 --sheared tilted.png
  drlf epi sample --col 8 --u 160 -o tv.png --focus-depth 40 --sheared tv_focused.png)");
  return {app, [opt = opt] { RunEpi(*opt); }};
}

}  // namespace drlf::cli
