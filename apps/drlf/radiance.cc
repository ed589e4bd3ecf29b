// drlf radiance LF --pixel X,Y -o OUT.png: the radiance images of one desired ray over several
// focal depths, each beside the colour-cube scatter of its colours (thesis Fig. 4-12).

#include <memory>

#include "analysis_flags.h"
#include "cli_common.h"
#include "drlf/analysis/radiance.h"
#include "drlf/analysis/visualize.h"
#include "drlf/util/log.h"
#include "flags_output.h"
#include "flags_view.h"

namespace drlf::cli {
namespace {

struct RadianceCommandOptions {
  std::string input, output, pixel, cell = "16";
  PlaneRange planes;
  ViewFlags view;
  ScoreFlags scores;
  LoaderFlags loader;
};

void RunRadiance(RadianceCommandOptions& opt) {
  opt.planes.Validate("--depths", 64);
  opt.view.Validate();
  opt.scores.Validate();
  const Vec2 pixel = ParsePixel("--pixel", opt.pixel);
  const int cell = ParseInt("--cell", opt.cell, 1, 256);
  CheckImageOutput("-o", opt.output);
  const LightField lf = opt.view.Load(opt.input, opt.loader);
  if (!lf.grid()) ThrowInputError("{}: radiance images need a camera grid", opt.input);
  const DesiredCamera camera = opt.view.MakeCamera(lf);
  if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() <= camera.width() - 1 &&
        pixel.y() <= camera.height() - 1))
    ThrowInputError("--pixel {}: outside the {}x{} view", opt.pixel, camera.width(),
                    camera.height());
  const PlaneStack stack = opt.planes.Make(lf, 6);
  const Ray ray = camera.projection().RayThrough(pixel.x(), pixel.y());
  ScoreOptions so = opt.scores.Make();
  so.excluded = opt.view.MakeExcluded(lf);
  std::vector<Image> rows;
  int best = -1;
  float best_cost = 0;
  std::printf("plane  depth        disparity  cost        score\n");
  for (size_t k = 0; k < stack.size(); ++k) {
    const RadianceImage r = RadianceAt(lf, ray, stack.planes[k], so);
    const Image cells = EnlargeCells(r.image, r.valid, cell);
    const Image cube = ColorCubeScatter(r.colors, std::max(96, cells.height()));
    rows.push_back(Montage({cells, cube}, true, 8));
    std::printf("%5zu  %-11s  %9.4g  %-10.4g  %.3f\n", k, FormatDepth(stack.depth(k)).c_str(),
                stack.disparities[k], r.cost, r.score);
    if (std::isfinite(r.cost) && (best < 0 || r.cost < best_cost)) {
      best = static_cast<int>(k);
      best_cost = r.cost;
    }
  }
  if (best >= 0)
    std::printf("smoothest radiance image: plane %d, depth %s\n", best,
                FormatDepth(stack.depth(best)).c_str());
  const Image picture = Montage(rows, false, 8);
  WriteOptions w = OutputImageOptions();
  WriteImage(opt.output, picture, w);
  DRLF_LOG_INFO("wrote {} ({} radiance images, nearest at the top)", opt.output, rows.size());
}

}  // namespace

Command AddRadianceCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<RadianceCommandOptions>(
      parent, "radiance", "Radiance images of one desired ray over several depths (Fig. 4-12)");
  app->add_option("--pixel", opt->pixel, "The desired ray: pixel X,Y of the desired camera")
      ->type_name("X,Y")
      ->required();
  AddOutputOption(app, &opt->output,
                  "Picture: one row per depth, the radiance image (one cell per camera) and its "
                  "colour cube",
                  "OUT.png");
  app->add_option("--depths", opt->planes.text,
                  "Depths NEAR:FAR:COUNT (uniform in 1/z; default: 6 over the suggested range)")
      ->type_name("NEAR:FAR:COUNT");
  app->add_flag("--disparity", opt->planes.as_disparity, "Read --depths as disparities");
  AddValueOption(app, "--cell", &opt->cell, "Pixels per camera cell in the picture", "N");
  ViewGroups groups;
  groups.focus = false;
  groups.view_file = false;
  opt->view.Add(app, groups);
  opt->scores.Add(app);
  opt->loader.Add(app);
  app->footer(R"(Examples:
  drlf radiance sample --pixel 160,120 -o column.png --depths 20:110:5
  drlf radiance sample --pixel 40,60 -o column.png --depths 30:3:6 --disparity --camera-of 7,7)");
  return {app, [opt = opt] { RunRadiance(*opt); }};
}

}  // namespace drlf::cli
