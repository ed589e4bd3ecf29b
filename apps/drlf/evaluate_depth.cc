// drlf evaluate-depth DEPTH.pfm GT.pfm: the HCI benchmark's metrics of a disparity map.

#include <cmath>
#include <memory>

#include "cli_common.h"
#include "drlf/analysis/depth_from_focus.h"
#include "drlf/analysis/visualize.h"
#include "drlf/image/image_io.h"
#include "drlf/util/log.h"
#include "flags_output.h"

namespace drlf::cli {
namespace {

struct EvaluateOptions {
  std::string estimate, truth, threshold = "0.07", border = "15", error_map;
  bool no_error_map = false;
};

void RunEvaluate(EvaluateOptions& opt) {
  const double threshold = ParsePositive("--threshold", opt.threshold, 1e6);
  const int border = ParseInt("--border", opt.border, 0, 1 << 20);
  RequireExists(opt.estimate, "disparity map");
  RequireExists(opt.truth, "ground truth");
  if (opt.error_map.empty() && !opt.no_error_map)
    opt.error_map = fs::path(opt.estimate).replace_extension("").string() + "_error.png";
  if (!opt.no_error_map) CheckImageOutput("--error-map", opt.error_map);
  const Image est = ReadImage(opt.estimate), truth = ReadImage(opt.truth);
  if (est.width() != truth.width() || est.height() != truth.height())
    ThrowInputError("{}: {}x{}, but the ground truth {} is {}x{}", opt.estimate, est.width(),
                    est.height(), opt.truth, truth.width(), truth.height());
  const DisparityErrors e = EvaluateDisparity(est, truth, threshold, border);
  std::printf("BadPix(%g) %.2f%%  MSE*100 %.3f  (%zu pixels, %d-pixel border left out)\n",
              threshold, e.bad_pixel_percent, e.mse_x100, e.pixels, border);
  if (opt.no_error_map) return;
  Image err(truth.width(), truth.height(), 1);
  std::vector<uint8_t> bad(static_cast<size_t>(truth.width()) * truth.height(), 0);
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      const double e = std::abs(est.LinearAt(x, y, 0) - truth.LinearAt(x, y, 0));
      err.at(x, y, 0) = static_cast<float>(std::isfinite(e) ? e : threshold);
      bad[static_cast<size_t>(y) * truth.width() + x] = !(e <= threshold);
    }
  // |error| from 0 to the threshold in turbo; bad pixels (off by more, or not finite) magenta.
  Image picture = ColorMappedWithLegend(err, 0.0, threshold, ColorMapKind::kTurbo,
                                        fmt::format("|error| px (magenta > {:g})", threshold));
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x)
      if (bad[static_cast<size_t>(y) * truth.width() + x]) {
        for (int c = 0; c < 3; ++c) {
          const bool on = c != 1;  // magenta: the same in every encoding
          if (picture.format() == PixelFormat::kU8)
            picture.data<uint8_t>()[(static_cast<size_t>(y) * picture.width() + x) *
                                        picture.channels() +
                                    c] = on ? 255 : 0;
          else
            picture.at(x, y, c) = on ? 1.0f : 0.0f;
        }
      }
  WriteOptions w = OutputImageOptions();
  WriteImage(opt.error_map, picture, w);
  DRLF_LOG_INFO("wrote {}", opt.error_map);
}

}  // namespace

Command AddEvaluateDepthCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<EvaluateOptions>(
      parent, "evaluate-depth",
      "BadPix and MSE*100 of a disparity map against ground truth (HCI benchmark metrics)");
  app->add_option("DEPTH", opt->estimate, "Estimated disparity (PFM or EXR)")->required();
  app->add_option("GT", opt->truth, "Ground-truth disparity (PFM or EXR), the same size")
      ->required();
  AddValueOption(app, "--threshold", &opt->threshold, "BadPix threshold in pixels", "T");
  AddValueOption(app, "--border", &opt->border, "Pixels left out at each edge", "N");
  app->add_option("--error-map", opt->error_map,
                  "The error picture: |error| from 0 to the threshold colour-mapped, bad pixels "
                  "magenta (default: DEPTH_error.png beside DEPTH)")
      ->type_name("FILE.png");
  app->add_flag("--no-error-map", opt->no_error_map, "Do not write the error picture");
  app->footer(R"(Examples:
  drlf evaluate-depth backgammon.pfm ../shared/data/hci-backgammon/gt_disp_lowres.pfm
  drlf evaluate-depth backgammon.pfm gt.pfm --threshold 0.03 --error-map errors.png)");
  return {app, [opt = opt] { RunEvaluate(*opt); }};
}

}  // namespace drlf::cli
