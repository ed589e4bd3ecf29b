// drlf depth LF -o OUT.pfm: depth from focus (thesis Chapter 10) for one view of the light field,
// as a float PFM of disparity (HCI sign) or depth, plus a colour-mapped PNG with a legend.

#include <cmath>
#include <memory>

#include "analysis_flags.h"
#include "cli_common.h"
#include "drlf/analysis/depth_from_focus.h"
#include "drlf/analysis/visualize.h"
#include "drlf/image/image_io.h"
#include "drlf/util/log.h"
#include "flags_output.h"

namespace drlf::cli {
namespace {

struct DepthCommandOptions {
  std::string input, output, png, view, as = "disparity", range, planes = "64", truth;
  std::string method = "sgm", aggregate = "none", aggregate_radius = "4", median_radius;
  std::string p1 = "0.0025", p2 = "0.25", filter = "cubic", focus_cue = "0", focus_radius = "3";
  std::string deviation_window = "1", median_keep = "2";
  bool no_png = false, no_refine = false;
  LoaderFlags loader;
  ScoreFlags scores;
  std::vector<std::string> exclude;
};

void RunDepth(DepthCommandOptions& opt) {
  if (!IsFloatFormat(opt.output))
    ThrowUsageError("-o {}: expected a float image (.pfm or .exr)", opt.output);
  if (opt.as != "disparity" && opt.as != "depth")
    ThrowUsageError("--as: expected disparity or depth, got '{}'", opt.as);
  opt.scores.default_keep = 0.3;
  opt.scores.Validate();
  const int planes = ParseInt("--planes", opt.planes, 3, 4096);
  std::optional<std::pair<double, double>> range;
  if (!opt.range.empty()) {
    const size_t colon = opt.range.find(':');
    if (colon == std::string::npos)
      ThrowUsageError("--range: expected NEAR:FAR disparities, got '{}'", opt.range);
    range = std::pair(ParseNumber("--range", opt.range.substr(0, colon)),
                      ParseNumber("--range", opt.range.substr(colon + 1)));
    if (range->first == range->second || std::abs(range->first) > 1e6 ||
        std::abs(range->second) > 1e6)
      ThrowUsageError("--range: '{}' is empty or out of range", opt.range);
  }
  CostAggregation agg;
  if (opt.aggregate == "none")
    agg.kind = CostAggregation::Kind::kNone;
  else if (opt.aggregate == "box")
    agg.kind = CostAggregation::Kind::kBox;
  else if (opt.aggregate == "guided")
    agg.kind = CostAggregation::Kind::kGuided;
  else
    ThrowUsageError("--aggregate: expected none, box or guided, got '{}'", opt.aggregate);
  agg.radius = ParseInt("--aggregate-radius", opt.aggregate_radius, 0, 100);
  const int median =
      opt.median_radius.empty() ? -1 : ParseInt("--median-radius", opt.median_radius, 0, 100);
  DepthMethod method;
  try {
    method = DepthMethodFromString(opt.method);
  } catch (const InputError& e) {
    ThrowUsageError("--method: {}", e.what());
  }
  const double p1 = ParsePositive("--p1", opt.p1, 1e6), p2 = ParsePositive("--p2", opt.p2, 1e6);
  const double focus_cue = ParseNumber("--focus-cue", opt.focus_cue);
  if (!(focus_cue >= 0 && focus_cue <= 1))
    ThrowUsageError("--focus-cue: expected a share in [0, 1], got '{}'", opt.focus_cue);
  if (focus_cue > 0 && method != DepthMethod::kSemiGlobal)
    ThrowUsageError("--focus-cue: needs --method sgm");
  const int focus_radius = ParseInt("--focus-radius", opt.focus_radius, 0, 64);
  const int deviation_window =
      ParseInt("--deviation-window", opt.deviation_window, 0, kMaxDeviationWindow);
  const double median_keep = ParseNumber("--median-keep", opt.median_keep);
  if (!(median_keep >= 0 && median_keep <= 1000))
    ThrowUsageError("--median-keep: expected plane steps in [0, 1000], got '{}'", opt.median_keep);
  std::optional<CameraRef> view;
  if (!opt.view.empty()) view = ParseCameraRef("--view", opt.view);
  std::vector<CameraRef> exclude;
  for (const auto& e : opt.exclude) exclude.push_back(ParseCameraRef("--exclude", e));
  CheckImageOutput("-o", opt.output);
  if (opt.png.empty() && !opt.no_png) opt.png = fs::path(opt.output).replace_extension(".png");
  if (!opt.png.empty()) CheckImageOutput("--png", opt.png);
  if (!opt.truth.empty()) RequireExists(opt.truth, "--truth");

  const LightField lf = LoadInput(opt.input, opt.loader);
  DepthOptions d;
  d.view = view ? ResolveCamera(lf, "--view", *view) : lf.CentreCamera();
  d.planes = planes;
  d.scores = opt.scores.Make();
  d.scores.show_progress = true;
  if (!exclude.empty()) {
    d.scores.excluded.assign(lf.size(), 0);
    for (const auto& e : exclude) d.scores.excluded[ResolveCamera(lf, "--exclude", e)] = 1;
  }
  d.aggregation = agg;
  d.median_radius = median;
  d.method = method;
  d.refine = !opt.no_refine;
  if (opt.filter == "cubic")
    d.scores.filter = SampleFilter::kCubic;
  else if (opt.filter == "bilinear")
    d.scores.filter = SampleFilter::kBilinear;
  else
    ThrowUsageError("--filter: expected cubic or bilinear, got '{}'", opt.filter);
  d.sgm.p1 = p1;
  d.sgm.p2 = p2;
  d.scores.deviation_window = deviation_window;
  d.median_keep_steps = median_keep;
  d.focus_weight = focus_cue;
  d.focus_radius = focus_radius;
  if (range) {
    d.disparity_range = range;
  } else {
    const FocusRange r = SuggestFocusRange(lf);
    const double m = 0.1 * std::abs(r.near_disparity - r.far_disparity);
    const bool up = r.near_disparity > r.far_disparity;
    d.disparity_range =
        std::pair(r.near_disparity + (up ? m : -m), r.far_disparity - (up ? m : -m));
  }
  DRLF_LOG_INFO("view {}: sweeping disparities {:.4g} .. {:.4g} in {} planes, cost {}, method {}",
                lf.camera(d.view).name, d.disparity_range->first, d.disparity_range->second, planes,
                ToString(d.scores.cost), ToString(d.method));
  const DepthMap m = DepthFromFocus(lf, d);
  const bool as_depth = opt.as == "depth";
  const Image& out = as_depth ? m.depth : m.disparity;

  if (!opt.truth.empty()) {
    if (as_depth)
      DRLF_LOG_WARN("--truth compares disparities; it is skipped with --as depth");
    else {
      const DisparityErrors e = EvaluateDisparity(m.disparity, ReadImage(opt.truth));
      std::printf("BadPix(0.07) %.2f%%  MSE*100 %.3f  (%zu pixels, 15-pixel border left out)\n",
                  e.bad_pixel_percent, e.mse_x100, e.pixels);
    }
  }
  std::vector<PendingImage> images;
  WriteOptions w;
  w.overwrite = Globals().force;
  w.encoding = ColorEncoding::kLinear;
  images.push_back({opt.output, &out, w});
  Image picture;
  if (!opt.png.empty()) {
    double lo = std::min(d.disparity_range->first, d.disparity_range->second);
    double hi = std::max(d.disparity_range->first, d.disparity_range->second);
    if (as_depth) {
      lo = std::numeric_limits<double>::infinity();
      hi = 0;
      for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
          if (std::isfinite(out.at(x, y, 0))) {
            lo = std::min<double>(lo, out.at(x, y, 0));
            hi = std::max<double>(hi, out.at(x, y, 0));
          }
      if (!(hi > lo)) hi = lo + 1;
    }
    // Near is warm in both: disparity grows towards the camera, depth away from it.
    picture = ColorMappedWithLegend(out, as_depth ? hi : lo, as_depth ? lo : hi,
                                    ColorMapKind::kTurbo, as_depth ? "depth" : "disparity");
    WriteOptions p;
    p.overwrite = Globals().force;
    images.push_back({opt.png, &picture, p});
  }
  WriteImagesAtomically(images);
  DRLF_LOG_INFO("wrote {}{}", opt.output, opt.png.empty() ? "" : " and " + opt.png);
}

}  // namespace

Command AddDepthCommand(CLI::App& parent) {
  auto opt = std::make_shared<DepthCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "depth", "Depth from focus: a disparity or depth map of one view from the focus scores");
  app->add_option("LF", opt->input, "Light field folder or lightfield.json")->required();
  app->add_option("-o,--output", opt->output, "Output PFM (or EXR): one float channel")
      ->type_name("OUT.pfm")
      ->required();
  app->add_option("--png", opt->png,
                  "Colour-mapped picture with a legend (default: OUT with the extension .png)")
      ->type_name("FILE");
  app->add_flag("--no-png", opt->no_png, "Do not write the picture");
  app->add_option("--view", opt->view, "Data camera R,C (or index I) to estimate (default: centre)")
      ->type_name("R,C");
  app->add_option("--as", opt->as,
                  "disparity: pixels per unit camera spacing, HCI sign (a pixel (x, y) of "
                  "disparity d appears in view (r, c) at (x - d (c - c0), y - d (r - r0))); "
                  "depth: distance from the camera surface in world units")
      ->type_name("disparity|depth")
      ->default_str("disparity");
  app->add_option("--range", opt->range,
                  "Disparities to sweep, NEAR:FAR (default: the suggested focus range + 10%)")
      ->type_name("A:B");
  app->add_option("--planes", opt->planes, "Number of planes in the sweep")
      ->type_name("N")
      ->default_str("64");
  app->add_option("--method", opt->method,
                  "sgm: semi-global matching over the cost volume (colour-adaptive penalties), "
                  "parabola refinement, weighted median r 4; wta: winner-take-all per pixel, "
                  "parabola, weighted median r 12 (the method before SGM)")
      ->type_name("sgm|wta")
      ->default_str("sgm");
  app->add_option("--p1", opt->p1,
                  "sgm: penalty of a one-plane change between neighbours (matching cost 1 - score "
                  "is in [0, 1])")
      ->type_name("P")
      ->default_str("0.0025");
  app->add_option("--p2", opt->p2, "sgm: penalty of a larger jump where the colour is constant")
      ->type_name("P")
      ->default_str("0.25");
  app->add_option("--filter", opt->filter,
                  "How views are sampled between pixels: cubic (Catmull-Rom; no pull towards "
                  "whole-pixel shifts) or bilinear")
      ->type_name("cubic|bilinear")
      ->default_str("cubic");
  app->add_option("--focus-cue", opt->focus_cue,
                  "sgm: share of the matching cost taken from the focus cue (Chapter 10: the "
                  "gradient energy of the image refocused on each plane); 0 uses the "
                  "correspondence cue alone. Off by default: on the test scenes it did not help "
                  "(docs/focus.md)")
      ->type_name("W")
      ->default_str("0");
  app->add_option("--focus-radius", opt->focus_radius,
                  "Window radius of the focus cue's gradient energy")
      ->type_name("R")
      ->default_str("3");
  app->add_flag("--no-refine", opt->no_refine,
                "Keep the winning plane's disparity (no parabola between planes)");
  app->add_option("--aggregate", opt->aggregate,
                  "Cost aggregation before the choice: none, box or guided (guided filter)")
      ->type_name("KIND")
      ->default_str("none");
  app->add_option("--aggregate-radius", opt->aggregate_radius, "Aggregation window radius")
      ->type_name("R")
      ->default_str("4");
  app->add_option("--median-radius", opt->median_radius,
                  "Radius of the edge-aware weighted median filter after the choice (0: none; "
                  "default: 4 with sgm, 12 with wta)")
      ->type_name("R");
  app->add_option("--median-keep", opt->median_keep,
                  "sgm: the median replaces only disparities more than this many plane steps "
                  "from it (0: every pixel takes the median)")
      ->type_name("STEPS")
      ->default_str("2");
  app->add_option("--deviation-window", opt->deviation_window,
                  "Trimmed cost: where the view's texture is weak (under 3 codes per pixel), "
                  "average each camera's deviations over a (2R+1)^2 window before ranking, so "
                  "8-bit views are not pulled to whole-pixel disparities (0: per pixel)")
      ->type_name("R")
      ->default_str("1");
  app->add_option("--truth", opt->truth,
                  "Ground-truth disparity PFM: print BadPix(0.07) and MSE*100 (HCI metrics)")
      ->type_name("GT.pfm");
  app->add_option("--exclude", opt->exclude, "Leave data camera R,C out of the scores; repeatable")
      ->type_name("R,C")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  opt->scores.default_keep = 0.3;
  opt->scores.Add(app);
  opt->loader.Add(app);
  app->footer(R"(Examples:
  drlf depth ../shared/data/hci-backgammon -o backgammon.pfm --range=-2:1 --planes 80 \
      --truth ../shared/data/hci-backgammon/gt_disp_lowres.pfm
  drlf depth sample -o depth.pfm --as depth --view 7,7
  drlf depth sample -o plain.pfm --method wta --cost variance --aggregate box \
      --aggregate-radius 3 --median-radius 0 --no-refine --filter bilinear  # the plain sweep
  drlf evaluate-depth backgammon.pfm ../shared/data/hci-backgammon/gt_disp_lowres.pfm)");
  return {app, [opt] { RunDepth(*opt); }};
}

}  // namespace drlf::cli
