// Depth accuracy of three methods on the synthetic depth scenes (synth/synthetic.h, SceneKind)
// and, when given, HCI backgammon, measured in one run: the HCI metrics BadPix(0.07),
// BadPix(0.03) and MSE x 100 (15-pixel border left out) and the time of each estimate.
//   build/bench/drlf_depth_eval [HCI_DIR] [PLANES]
// Methods: "plain" (plane sweep: colour variance, 7x7 box, winner-take-all), "wta" (the
// occlusion-aware trimmed cost, parabola, weighted median r 12: the method before SGM) and "sgm"
// (drlf depth's default). DRLF_DEPTH_EVAL_OBJECTS=1 adds each synthetic object's median error and
// BadPix(0.07); DRLF_DEPTH_EVAL_VIEWS and DRLF_DEPTH_EVAL_SIZE render the synthetic scenes with
// other grids and sizes (default 7 views of 160 px).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "drlf/analysis/analysis_testing.h"
#include "drlf/analysis/depth_from_focus.h"
#include "drlf/analysis/visualize.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/loaders.h"

namespace drlf {
namespace {

DepthOptions Method(const std::string& name) {
  DepthOptions o;
  if (name == "plain") {
    o.method = DepthMethod::kWinnerTakeAll;
    o.scores.cost = ColorCost::kVariance;
    o.aggregation.kind = CostAggregation::Kind::kBox;
    o.aggregation.radius = 3;
    o.refine = false;
    o.median_radius = 0;
    o.scores.filter = SampleFilter::kBilinear;
  } else if (name == "wta") {
    o.method = DepthMethod::kWinnerTakeAll;
    o.scores.filter = SampleFilter::kBilinear;
  } else if (name == "wta-cubic") {
    o.method = DepthMethod::kWinnerTakeAll;
  } else if (name.rfind("x-", 0) == 0) {
    // x-COST-AGG-R-P1-P2: experiments (also PF_R, PF_C, PF_S: the plane fit; WMF_R: the median's
    // radius; MKS: median_keep_steps; DW: the deviation window; WG_LO, WG_HI: its gradients)
    char cost[32], agg[32];
    int r;
    double p1, p2;
    std::sscanf(name.c_str(), "x-%31[^-]-%31[^-]-%d-%lf-%lf", cost, agg, &r, &p1, &p2);
    o.scores.cost = ColorCostFromString(cost);
    o.aggregation.kind = std::string(agg) == "box"      ? CostAggregation::Kind::kBox
                         : std::string(agg) == "guided" ? CostAggregation::Kind::kGuided
                                                        : CostAggregation::Kind::kNone;
    o.aggregation.radius = r;
    o.aggregation.eps = 1e-3;
    o.sgm.p1 = p1;
    o.sgm.p2 = p2;
    if (const char* e = std::getenv("PF_R")) o.plane_fit.radius = std::atoi(e);
    if (const char* e = std::getenv("PF_C")) o.plane_fit.colour_sigma = std::atof(e);
    if (const char* e = std::getenv("PF_S")) o.plane_fit.residual_sigma = std::atof(e);
    if (const char* e = std::getenv("WMF_R")) o.median_radius = std::atoi(e);
    if (const char* e = std::getenv("DW")) o.scores.deviation_window = std::atoi(e);
    if (const char* e = std::getenv("WG_LO")) o.scores.window_gradient[0] = std::atof(e);
    if (const char* e = std::getenv("WG_HI")) o.scores.window_gradient[1] = std::atof(e);
    if (const char* e = std::getenv("MKS")) o.median_keep_steps = std::atof(e);
  } else if (name == "sgm-robust") {
    o.scores.cost = ColorCost::kRobust;
  } else if (name == "wta-robust") {
    o.method = DepthMethod::kWinnerTakeAll;
    o.scores.cost = ColorCost::kRobust;
  } else if (name.rfind("sgm-focus-", 0) == 0) {
    // sgm-focus-WEIGHT-RADIUS: the default with the focus cue (Chapter 10) mixed in
    std::sscanf(name.c_str(), "sgm-focus-%lf-%d", &o.focus_weight, &o.focus_radius);
  } else if (name == "sgm-bilinear") {
    o.scores.filter = SampleFilter::kBilinear;
  }
  return o;
}

const Image* g_ids = nullptr;
void Evaluate(const std::string& scene, const LightField& lf, int view, const Image& truth,
              std::pair<double, double> range, int planes) {
  static const std::vector<std::string> methods = [] {
    std::vector<std::string> m;
    const char* env = std::getenv("DRLF_DEPTH_EVAL_METHODS");
    std::string list = env ? env : "plain,wta,sgm";
    for (size_t a = 0; a <= list.size();) {
      const size_t b = std::min(list.find(',', a), list.size());
      m.push_back(list.substr(a, b - a));
      a = b + 1;
    }
    return m;
  }();
  for (const std::string& m : methods) {
    DepthOptions o = Method(m);
    o.view = view;
    o.disparity_range = range;
    o.planes = planes;
    const auto t0 = std::chrono::steady_clock::now();
    const DepthMap d = DepthFromFocus(lf, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const DisparityErrors e7 = EvaluateDisparity(d.disparity, truth, 0.07);
    const DisparityErrors e3 = EvaluateDisparity(d.disparity, truth, 0.03);
    std::vector<float> err;
    for (int y = 15; y < truth.height() - 15; ++y)
      for (int x = 15; x < truth.width() - 15; ++x)
        err.push_back(d.disparity.at(x, y, 0) - truth.at(x, y, 0));
    std::sort(err.begin(), err.end());
    std::printf("| %s | %s | %.2f%% | %.2f%% | %.3f | %.2f s | median err %.3f |\n", scene.c_str(),
                m.c_str(), e7.bad_pixel_percent, e3.bad_pixel_percent, e7.mse_x100, s,
                err[err.size() / 2]);
    if (g_ids && std::getenv("DRLF_DEPTH_EVAL_OBJECTS")) {
      std::map<int, std::vector<float>> per;
      for (int y = 15; y < truth.height() - 15; ++y)
        for (int x = 15; x < truth.width() - 15; ++x)
          per[(int)std::lround(g_ids->at(x, y, 0))].push_back(d.disparity.at(x, y, 0) -
                                                              truth.at(x, y, 0));
      for (auto& [id, v] : per) {
        std::sort(v.begin(), v.end());
        int bad = 0;
        for (float e : v) bad += !(std::abs(e) <= 0.07f);
        std::printf("   obj %d: %zu px, median %.3f, bad %.1f%%\n", id, v.size(), v[v.size() / 2],
                    100.0 * bad / v.size());
      }
    }
    if (const char* dir = std::getenv("DRLF_DEPTH_EVAL_DUMP"); dir && *dir) {
      Image e(truth.width(), truth.height(), 1);
      for (int y = 0; y < truth.height(); ++y)
        for (int x = 0; x < truth.width(); ++x)
          e.at(x, y, 0) = std::abs(d.disparity.at(x, y, 0) - truth.at(x, y, 0));
      WriteOptions w;
      w.overwrite = true;
      WriteImage(std::filesystem::path(dir) / (scene + "_" + m + "_err.png"),
                 ColorMapped(e, 0, 0.28, ColorMapKind::kTurbo), w);
      WriteImage(std::filesystem::path(dir) / (scene + "_" + m + "_disp.png"),
                 ColorMapped(d.disparity, range.second, range.first, ColorMapKind::kTurbo), w);
      WriteImage(std::filesystem::path(dir) / (scene + "_view.png"), lf.camera(view).image, w);
    }
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace drlf

int main(int argc, char** argv) {
  using namespace drlf;
  const int planes = argc > 2 ? std::stoi(argv[2]) : 80;
  std::printf(
      "| scene | method | BadPix(0.07) | BadPix(0.03) | MSE x 100 | time "
      "|\n|---|---|---|---|---|---|\n");
  for (SceneKind k : {SceneKind::kSlanted, SceneKind::kWeakTexture, SceneKind::kFineOccluders,
                      SceneKind::kDefault}) {
    const char* views = std::getenv("DRLF_DEPTH_EVAL_VIEWS");
    const char* size = std::getenv("DRLF_DEPTH_EVAL_SIZE");
    const testing::DepthScene d =
        testing::MakeDepthScene(k, views ? std::atoi(views) : 7, size ? std::atoi(size) : 160);
    const double m = 0.05 * (d.max_disparity - d.min_disparity);
    g_ids = &d.s.ids[d.view];
    Evaluate(ToString(k), d.s.lf, d.view, d.truth, {d.max_disparity + m, d.min_disparity - m},
             planes);
  }
  if (argc > 1 && std::string(argv[1]) != "-" && std::string(argv[1]) != "--") {
    LoadOptions lo;
    lo.show_progress = false;
    const LightField lf = LoadLightField(argv[1], lo);
    const Image truth = ReadImage(std::filesystem::path(argv[1]) / "gt_disp_lowres.pfm");
    Evaluate("hci-backgammon", lf, lf.CentreCamera(), truth, {-2.0, 1.0}, planes);
  }
  return 0;
}
