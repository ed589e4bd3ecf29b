// drlf raydiagram -o FIG: the synthetic ray-space diagrams of thesis Fig. 5-1 (Section 5.2): four
// point features, three focal lines, their (s, f) slices (Eqs. 5.1-5.3), three aperture filters
// drawn on the slice and the line images they reconstruct.

#include <limits>
#include <memory>

#include "cli_common.h"
#include "drlf/rayspace/diagram.h"
#include "drlf/rayspace/plot.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"

namespace drlf::cli {
namespace {

struct DiagramOptions {
  std::string output;
  std::vector<std::string> apertures = {"0.1", "0.5", "1.5"};
};

Image SliceImage(const Grid& g) {
  Image img(static_cast<int>(g.cols()), static_cast<int>(g.rows()), 1);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) img.at(x, y, 0) = static_cast<float>(g(y, x));
  return ApplyColorMap(img, 0, 1, ColorMap::kGray);
}

PlotAxes SliceAxes(const Grid& g, const DiagramRaster& r, const std::string& title) {
  PlotAxes ax;
  ax.title = title;
  ax.x_label = "f (focal line)";
  ax.y_label = "s (camera line)";
  ax.y_down = true;
  const double ds = (r.s_max - r.s_min) / (r.rows - 1), df = (r.f_max - r.f_min) / (r.cols - 1);
  ax.raster = PlotRaster{SliceImage(g),    r.f_min - df / 2, r.f_max + df / 2,
                         r.s_min - ds / 2, r.s_max + ds / 2, true};
  return ax;
}

void RunDiagram(DiagramOptions& opt) {
  if (!IsFigureFormat(opt.output)) ThrowUsageError("-o {}: use .png or .pdf", opt.output);
  CheckWritable(opt.output, Globals().force);
  std::vector<double> apertures;
  for (const auto& a : opt.apertures) apertures.push_back(ParsePositive("--apertures", a, 2.0));
  if (apertures.size() > 3) ThrowUsageError("--apertures: at most three extents");

  // Fig. 5-1a: a point at infinity (dotted in the thesis), one on F1, one beyond, one nearer.
  const std::vector<DiagramFeature> features = {{Vec2(-0.6, 1e6), 0.6},
                                                {Vec2(-0.2, 1.0), 1.0},
                                                {Vec2(0.5, 2.0), 0.9, 0.1},
                                                {Vec2(0.25, 0.6), 0.8}};
  RaySpaceLines f1, f2, f3;  // cameras on y = 0 along x
  f1.F0 = Vec2(0, 1);
  f2.F0 = Vec2(0, 2);
  f3.F0 = Vec2(0, 1.2);
  f3.Fd = Vec2(1, 0.45).normalized();
  DiagramRaster r;
  r.s_min = -1;
  r.s_max = 1;
  r.f_min = -1.5;
  r.f_max = 1.5;
  r.rows = 201;
  r.cols = 301;
  r.width = 0.02;
  const Grid b = RasterizeRaySpace(features, f1, r), c = RasterizeRaySpace(features, f2, r),
             d = RasterizeRaySpace(features, f3, r);

  PlotFigure fig;
  fig.title = "Figure 5-1: ray space of four points under three focal lines";
  fig.columns = 4;
  fig.panel_width = 330;
  fig.panel_height = 300;
  PlotAxes a;
  a.title = "(a) world: cameras, focal lines, points";
  a.x_label = "x";
  a.y_label = "y (depth)";
  a.x_range = {{-1.6, 1.6}};
  a.y_range = {{-0.2, 2.6}};
  a.series.push_back({{Vec2(-1, 0), Vec2(1, 0)}, {0, 0, 0}, 3, "camera line S"});
  const auto focal = [](const RaySpaceLines& l, PlotColor col, const std::string& name) {
    return PlotSeries{{l.F0 - 2 * l.Fd, l.F0 + 2 * l.Fd}, col, 1.5, name};
  };
  a.series.push_back(focal(f1, SeriesColor(0), "F1"));
  a.series.push_back(focal(f2, SeriesColor(1), "F2"));
  a.series.push_back(focal(f3, SeriesColor(2), "F3 (tilted)"));
  PlotSeries pts{{}, {0.3, 0.3, 0.3}, 1, "points (one at infinity)", false, false, true};
  for (size_t i = 1; i < features.size(); ++i) {  // NaN between points: markers, no line
    if (i > 1) pts.points.push_back(Vec2::Constant(std::numeric_limits<double>::quiet_NaN()));
    pts.points.push_back(features[i].p);
  }
  a.series.push_back(pts);
  PlotSeries inf{{Vec2(0, 0), Vec2(-0.6 * 2.5 / 1e6, 2.5)}, {0.3, 0.3, 0.3}, 1, "", true};
  a.series.push_back(inf);
  fig.panels.push_back(a);
  fig.panels.push_back(SliceAxes(b, r, "(b) s-f1 slice"));
  fig.panels.push_back(SliceAxes(c, r, "(c) s-f2 slice: a shear of (b)"));
  fig.panels.push_back(SliceAxes(d, r, "(d) s-f3 slice: rows scaled, shifted"));

  PlotAxes e = SliceAxes(b, r, "(e) aperture filters on (b)");
  PlotAxes f, g;
  f.title = "(f) line images from (b)";
  g.title = "(g) line images from (c)";
  for (PlotAxes* ax : {&f, &g}) {
    ax->x_label = "f";
    ax->y_label = "radiance";
    ax->y_range = {{0, 1.15}};
  }
  for (size_t i = 0; i < apertures.size(); ++i) {
    const PlotColor col = SeriesColor(static_cast<int>(i) + 3);
    const double fx = -0.9 + 0.9 * static_cast<double>(i);
    e.series.push_back({{Vec2(fx, -apertures[i] / 2), Vec2(fx, apertures[i] / 2)},
                        col,
                        3,
                        fmt::format("extent {:g}", apertures[i]),
                        true});
    for (auto [slice, ax] : {std::pair{&b, &f}, std::pair{&c, &g}}) {
      const std::vector<double> line = LineImage(*slice, r, 0, apertures[i]);
      PlotSeries s{{}, col, 1.5, fmt::format("aperture {:g}", apertures[i])};
      for (int k = 0; k < r.cols; ++k) s.points.push_back(Vec2(r.F(k), line[k]));
      ax->series.push_back(s);
    }
  }
  fig.panels.push_back(e);
  fig.panels.push_back(f);
  fig.panels.push_back(g);
  SaveFigure(fig, opt.output, Globals().force);
  DRLF_LOG_INFO("wrote {}", opt.output);
}

}  // namespace

Command AddRayDiagramCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<DiagramOptions>(
      parent, "raydiagram",
      "Synthetic ray-space diagrams of point features (thesis Fig. 5-1, Eqs. 5.1-5.3)");
  AddOutputOption(app, &opt->output, "Figure (.png or .pdf)", "FIG");
  app->add_option("--apertures", opt->apertures,
                  "Up to three aperture extents along s (camera-line units) for panels e-g")
      ->type_name("A,B,C")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->default_str("0.1,0.5,1.5");
  app->footer(
      R"(Each point is a curve f(s) in the slice (Eq. 5.1; a line, Eq. 5.3, when the focal line is
parallel to the cameras): vertical on the focal line, slope 1 at infinity, negative nearer.
A wider aperture averages more rows: points off the focal line blur, points on it stay sharp.

Examples:
  drlf raydiagram -o fig5-1.png
  drlf raydiagram -o fig5-1.pdf --apertures 0.05,0.4,1.2)");
  return {app, [opt = opt] { RunDiagram(*opt); }};
}

}  // namespace drlf::cli
