// drlf autofocus LF: auto-focus over a sweep of planes (thesis Chapter 10) for the view or a region
// of it, or, with --pixel, click-to-focus (Section 7.4): the depth that brings one pixel into focus
// and its 3-D point.

#include <cmath>
#include <memory>

#include "analysis_flags.h"
#include "cli_common.h"
#include "drlf/analysis/autofocus.h"
#include "drlf/util/log.h"
#include "flags_schema.h"
#include "flags_view.h"

namespace drlf::cli {
namespace {

struct AutofocusCommandOptions {
  std::string input, region, pixel,
      n_best = Field(Schema::kAutofocus, "autofocus.n_best").default_text;
  PlaneRange planes;
  ViewFlags view;
  LoaderFlags loader;
};

void RunAutofocus(AutofocusCommandOptions& opt) {
  opt.planes.Validate("--planes");
  opt.view.Validate();
  const int n_best = ParseFieldInteger("--n-best", opt.n_best, kAutoFocusNBestSpec);
  std::optional<PixelRegion> region;
  std::optional<Vec2> pixel;
  if (!opt.region.empty()) region = ParseRegion("--region", opt.region);
  if (!opt.pixel.empty()) pixel = ParsePixel("--pixel", opt.pixel);
  const LightField lf = opt.view.Load(opt.input, opt.loader);
  const DesiredCamera camera = opt.view.MakeCamera(lf);
  const PlaneStack stack = opt.planes.Make(lf, kAutoFocusPlanes);
  DRLF_LOG_INFO("sweeping {}", opt.planes.Describe(stack));

  if (pixel) {
    if (!(pixel->x() >= 0 && pixel->y() >= 0 && pixel->x() <= camera.width() - 1 &&
          pixel->y() <= camera.height() - 1))
      ThrowInputError("--pixel {}: outside the {}x{} view", opt.pixel, camera.width(),
                      camera.height());
    if (stack.size() < 3) ThrowUsageError("--planes: click-to-focus needs at least 3 planes");
    ClickFocusOptions co;
    co.scores.excluded = opt.view.MakeExcluded(lf);
    const ClickFocus f = ClickToFocus(lf, camera, pixel->x(), pixel->y(), stack, co);
    if (!f.found) ThrowInputError("--pixel {}: no camera sees this pixel's ray", opt.pixel);
    if (lf.disparity_model().depth_known())
      std::printf("pixel (%g, %g): depth %s, disparity %.4g, point (%.4g, %.4g, %.4g)\n",
                  pixel->x(), pixel->y(), FormatDepth(f.depth).c_str(), f.disparity, f.p_world.x(),
                  f.p_world.y(), f.p_world.z());
    else  // no calibration: the depth and the point are the disparity model's guess
      std::printf("pixel (%g, %g): disparity %.4g (depth unknown: no calibration)\n", pixel->x(),
                  pixel->y(), f.disparity);
    std::printf("focus on it: drlf render %s -o focused.png --focus-disparity %.4g\n",
                opt.input.c_str(), f.disparity);
    return;
  }
  AutoFocusOptions o;
  o.aperture = opt.view.MakeAperture();
  o.vignetting = opt.view.vignetting_mode();
  o.excluded = opt.view.MakeExcluded(lf);
  o.region = region;
  o.n_best = n_best;
  o.show_progress = true;
  const AutoFocusResult r = AutoFocus(lf, camera, stack, o);
  const double top = *std::max_element(r.energy.begin(), r.energy.end());
  // Depths only where the set states its calibration (DisparityModel::depth_known).
  const bool known = lf.disparity_model().depth_known();
  auto depth = [&](size_t k) { return known ? FormatDepth(stack.depth(k)) : std::string("-"); };
  std::printf("plane  depth        disparity  gradient energy\n");
  for (size_t k = 0; k < stack.size(); ++k) {
    const int bar = top > 0 ? static_cast<int>(std::lround(30 * r.energy[k] / top)) : 0;
    std::printf("%5zu  %-11s  %9.4g  %10.4g %s%s\n", k, depth(k).c_str(), stack.disparities[k],
                r.energy[k], std::string(bar, '#').c_str(),
                static_cast<int>(k) == r.best ? "  <- auto-focus" : "");
  }
  std::string best;
  for (int k : r.n_best)
    best += fmt::format("{}{}", best.empty() ? "" : ", ",
                        known ? depth(k) : fmt::format("{:.4g}", stack.disparities[k]));
  if (known)
    std::printf("auto-focus: depth %s (disparity %.4g); %zu best planes: %s\n",
                depth(r.best).c_str(), stack.disparities[r.best], r.n_best.size(), best.c_str());
  else
    std::printf(
        "auto-focus: disparity %.4g (depth unknown: no calibration); %zu best planes at "
        "disparities %s\n",
        stack.disparities[r.best], r.n_best.size(), best.c_str());
}

}  // namespace

Command AddAutofocusCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<AutofocusCommandOptions>(
      parent, "autofocus",
      "Auto-focus: the plane of most high-frequency energy (Ch. 10); --pixel: click-to-focus");
  const auto field = [](std::string_view path) -> const SchemaField& {
    return Field(Schema::kAutofocus, path);
  };
  AddFieldOption(app, field("autofocus.region"), &opt->region);
  AddFieldOption(app, field("autofocus.pixel"), &opt->pixel);
  AddFieldOption(app, field("autofocus.planes"), &opt->planes.text);
  AddFieldFlag(app, field("autofocus.disparities"), &opt->planes.as_disparity);
  AddFieldOption(app, field("autofocus.n_best"), &opt->n_best);
  // Auto-focus needs a shallow depth of field: AutoFocusOptions' wide aperture by default.
  const Aperture wide = AutoFocusOptions().aperture;
  opt->view.aperture = ToString(wide.shape());
  opt->view.aperture_size = fmt::format("{:g}", wide.size());
  ViewGroups groups;
  groups.focus = false;
  groups.view_file = false;
  opt->view.Add(app, groups);
  app->get_option("--aperture")->default_str(opt->view.aperture);
  app->get_option("--aperture-size")->default_str(opt->view.aperture_size);
  opt->loader.Add(app);
  app->footer(R"(Examples:
  drlf autofocus sample                                   # the whole view
  drlf autofocus sample --region 140,100,40,40 --planes 14:120:32
  drlf autofocus sample --pixel 160,120                   # click-to-focus
  drlf autofocus ../shared/data/stanford-lego-knights-17x17 --planes 3:-1:24 --disparity \
      --aperture-size 10)");
  return {app, [opt = opt] { RunAutofocus(*opt); }};
}

}  // namespace drlf::cli
