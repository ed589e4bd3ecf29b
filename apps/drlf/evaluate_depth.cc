// drlf evaluate-depth DEPTH.pfm GT.pfm: the HCI benchmark's metrics of a disparity map.

#include <cmath>
#include <memory>

#include "cli_common.h"
#include "flags_output.h"
#include "drlf/analysis/depth_from_focus.h"
#include "drlf/analysis/visualize.h"
#include "drlf/image/image_io.h"
#include "drlf/util/log.h"

namespace drlf::cli {
namespace {

struct EvaluateOptions {
  std::string estimate, truth, threshold = "0.07", border = "15", error_map;
};

void RunEvaluate(EvaluateOptions& opt) {
  const double threshold = ParsePositive("--threshold", opt.threshold, 1e6);
  const int border = ParseInt("--border", opt.border, 0, 1 << 20);
  RequireExists(opt.estimate, "disparity map");
  RequireExists(opt.truth, "ground truth");
  if (!opt.error_map.empty()) CheckImageOutput("--error-map", opt.error_map);
  const Image est = ReadImage(opt.estimate), truth = ReadImage(opt.truth);
  const DisparityErrors e = EvaluateDisparity(est, truth, threshold, border);
  std::printf("BadPix(%g) %.2f%%  MSE*100 %.3f  (%zu pixels, %d-pixel border left out)\n",
              threshold, e.bad_pixel_percent, e.mse_x100, e.pixels, border);
  if (opt.error_map.empty()) return;
  Image err(truth.width(), truth.height(), 1);
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x)
      err.at(x, y, 0) = std::abs(est.LinearAt(x, y, 0) - truth.LinearAt(x, y, 0));
  // Up to 4 thresholds of error, so the bad pixels stand out (warm) against the good (blue).
  const Image picture =
      ColorMappedWithLegend(err, 0.0, 4 * threshold, ColorMapKind::kTurbo, "|error| px");
  WriteOptions w;
  w.overwrite = Globals().force;
  WriteImage(opt.error_map, picture, w);
  DRLF_LOG_INFO("wrote {}", opt.error_map);
}

}  // namespace

Command AddEvaluateDepthCommand(CLI::App& parent) {
  auto opt = std::make_shared<EvaluateOptions>();
  CLI::App* app = parent.add_subcommand(
      "evaluate-depth",
      "BadPix and MSE*100 of a disparity map against ground truth (HCI benchmark metrics)");
  app->add_option("DEPTH", opt->estimate, "Estimated disparity (PFM or EXR)")->required();
  app->add_option("GT", opt->truth, "Ground-truth disparity (PFM or EXR), the same size")
      ->required();
  app->add_option("--threshold", opt->threshold, "BadPix threshold in pixels")
      ->type_name("T")
      ->default_str("0.07");
  app->add_option("--border", opt->border, "Pixels left out at each edge")
      ->type_name("N")
      ->default_str("15");
  app->add_option("--error-map", opt->error_map, "Write |error| as a colour-mapped picture")
      ->type_name("FILE.png");
  app->footer(R"(Examples:
  drlf evaluate-depth backgammon.pfm ../shared/data/hci-backgammon/gt_disp_lowres.pfm
  drlf evaluate-depth backgammon.pfm gt.pfm --threshold 0.03 --error-map errors.png)");
  return {app, [opt] { RunEvaluate(*opt); }};
}

}  // namespace drlf::cli
