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
#include "flags_schema.h"

namespace drlf::cli {
namespace {

// The defaults of the flags are their schema rows' (view/schema.h), the library's own.
std::string DefaultOf(std::string_view path) { return DepthField(path).default_text; }

struct DepthCommandOptions {
  std::string input, output, png, view, as = "disparity", range, truth;
  std::string planes = DefaultOf("planes"), method = DefaultOf("method");
  std::string aggregate = DefaultOf("aggregation.kind");
  std::string aggregate_radius = DefaultOf("aggregation.radius"), median_radius;
  std::string p1 = DefaultOf("sgm.p1"), p2 = DefaultOf("sgm.p2");
  std::string filter = DefaultOf("scores.filter"), focus_cue = DefaultOf("focus_weight");
  std::string focus_radius = DefaultOf("focus_radius");
  std::string deviation_window = DefaultOf("scores.deviation_window");
  std::string median_keep = DefaultOf("median_keep_steps");
  bool no_png = false, no_refine = false;
  LoaderFlags loader;
  ScoreFlags scores;
  std::vector<std::string> exclude;
};

// The options of the command line, checked as every front end checks them
// (ValidateDepthOptions, named by their schema rows' flags) before the light field is loaded.
DepthOptions ParseDepthOptions(DepthCommandOptions& opt) {
  DepthOptions d;
  d.planes = ParseFieldInteger("--planes", opt.planes, kDepthPlanesSpec);
  if (!opt.range.empty()) {
    const size_t colon = opt.range.find(':');
    if (colon == std::string::npos)
      ThrowUsageError("--range: expected NEAR:FAR disparities, got '{}'", opt.range);
    d.disparity_range = std::pair(ParseFieldNumber("--range", opt.range.substr(0, colon)),
                                  ParseFieldNumber("--range", opt.range.substr(colon + 1)));
  }
  const auto field_enum = [](const char* path, const auto& names, const std::string& text) {
    return ParseFieldEnum(DepthField(path), names, text);
  };
  d.aggregation.kind = field_enum("aggregation.kind", kCostAggregationNames, opt.aggregate);
  d.aggregation.radius =
      ParseFieldInteger("--aggregate-radius", opt.aggregate_radius, kAggregationRadiusSpec);
  if (!opt.median_radius.empty())
    d.median_radius = ParseFieldInteger("--median-radius", opt.median_radius, kMedianRadiusSpec);
  d.method = field_enum("method", kDepthMethodNames, opt.method);
  d.refine = !opt.no_refine;
  d.scores.cost = opt.scores.Make().cost;
  d.scores.keep_fraction = opt.scores.Make().keep_fraction;
  d.scores.tolerance = opt.scores.Make().tolerance;
  d.scores.filter = field_enum("scores.filter", kSampleFilterNames, opt.filter);
  d.scores.deviation_window =
      ParseFieldInteger("--deviation-window", opt.deviation_window, kDeviationWindowSpec);
  d.sgm.p1 = ParseFieldNumber("--p1", opt.p1);
  d.sgm.p2 = ParseFieldNumber("--p2", opt.p2);
  d.median_keep_steps = ParseFieldNumber("--median-keep", opt.median_keep);
  d.focus_weight = ParseFieldNumber("--focus-cue", opt.focus_cue);
  d.focus_radius = ParseFieldInteger("--focus-radius", opt.focus_radius, kFocusRadiusSpec);
  ValidateDepthOptions(d);
  return d;
}

void RunDepth(DepthCommandOptions& opt) {
  if (!IsFloatFormat(opt.output))
    ThrowUsageError("-o {}: expected a float image (.pfm or .exr)", opt.output);
  if (opt.as != "disparity" && opt.as != "depth")
    ThrowUsageError("--as: expected disparity or depth, got '{}'", opt.as);
  opt.scores.default_keep = 0.3;
  opt.scores.Validate();
  DepthOptions d;
  try {
    d = ParseDepthOptions(opt);
  } catch (const ParameterError& e) {
    throw UsageError(InFlagTerms(e));
  }
  std::optional<CameraRef> view;
  if (!opt.view.empty()) view = ParseCameraRef("--view", opt.view);
  std::vector<CameraRef> exclude;
  for (const auto& e : opt.exclude) exclude.push_back(ParseCameraRef("--exclude", e));
  CheckImageOutput("-o", opt.output);
  if (opt.png.empty() && !opt.no_png) opt.png = fs::path(opt.output).replace_extension(".png");
  if (!opt.png.empty()) CheckImageOutput("--png", opt.png);
  if (!opt.truth.empty()) RequireExists(opt.truth, "--truth");

  const LightField lf = LoadInput(opt.input, opt.loader);
  d.view = view ? ResolveCamera(lf, "--view", *view) : lf.CentreCamera();
  d.scores.show_progress = true;
  if (!exclude.empty()) {
    d.scores.excluded.assign(lf.size(), 0);
    for (const auto& e : exclude) d.scores.excluded[ResolveCamera(lf, "--exclude", e)] = 1;
  }
  if (!d.disparity_range) d.disparity_range = SuggestedDepthSweep(lf);
  DRLF_LOG_INFO("view {}: sweeping disparities {:.4g} .. {:.4g} in {} planes, cost {}, method {}",
                lf.camera(d.view).name, d.disparity_range->first, d.disparity_range->second,
                d.planes, ToString(d.scores.cost), ToString(d.method));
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
  auto [app, opt] = NewLightFieldSubcommand<DepthCommandOptions>(
      parent, "depth",
      "Depth from focus: a disparity or depth map of one view from the focus scores");
  app->add_option("-o,--output", opt->output, "Output PFM (or EXR): one float channel")
      ->type_name("OUT.pfm")
      ->required();
  app->add_option("--png", opt->png,
                  "Colour-mapped picture with a legend (default: OUT with the extension .png)")
      ->type_name("FILE");
  app->add_flag("--no-png", opt->no_png, "Do not write the picture");
  AddFieldOption(app, DepthField("view"), &opt->view);
  app->add_option("--as", opt->as,
                  "disparity: pixels per unit camera spacing, HCI sign (a pixel (x, y) of "
                  "disparity d appears in view (r, c) at (x - d (c - c0), y - d (r - r0))); "
                  "depth: distance from the camera surface in world units")
      ->type_name("disparity|depth")
      ->default_str("disparity");
  AddFieldOption(app, DepthField("disparity_range"), &opt->range);
  AddFieldOption(app, DepthField("planes"), &opt->planes);
  AddFieldOption(app, DepthField("method"), &opt->method);
  AddFieldOption(app, DepthField("sgm.p1"), &opt->p1);
  AddFieldOption(app, DepthField("sgm.p2"), &opt->p2);
  AddFieldOption(app, DepthField("scores.filter"), &opt->filter);
  AddFieldOption(app, DepthField("focus_weight"), &opt->focus_cue);
  AddFieldOption(app, DepthField("focus_radius"), &opt->focus_radius);
  AddFieldFlag(app, DepthField("refine"), &opt->no_refine);
  AddFieldOption(app, DepthField("aggregation.kind"), &opt->aggregate);
  AddFieldOption(app, DepthField("aggregation.radius"), &opt->aggregate_radius);
  AddFieldOption(app, DepthField("median_radius"), &opt->median_radius);
  AddFieldOption(app, DepthField("median_keep_steps"), &opt->median_keep);
  AddFieldOption(app, DepthField("scores.deviation_window"), &opt->deviation_window);
  app->add_option("--truth", opt->truth,
                  "Ground-truth disparity PFM: print BadPix(0.07) and MSE*100 (HCI metrics)")
      ->type_name("GT.pfm");
  AddFieldOption(app, DepthField("exclude"), &opt->exclude)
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
  return {app, [opt = opt] { RunDepth(*opt); }};
}

}  // namespace drlf::cli
