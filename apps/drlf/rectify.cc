// drlf rectify IMAGES --grid RxC -o DIR: two-axis rectification of a grid capture (thesis
// Section 9.2), written as a drlf folder with one P per camera at unit camera spacing.

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <memory>

#include "cli_common.h"
#include "drlf/capture/rectify.h"
#include "drlf/math/rotation.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"

namespace drlf::cli {
namespace {

struct RectifyCliOptions {
  std::string input, output, report, focal_px, check_aperture = "6";
  LoaderFlags loader;
  bool common_rotation = false, fixed_focal = false, warp = false, check = false;
  std::string max_features = "3000", search_px;
};

nlohmann::json StatsJson(const ResidualStats& s) {
  return {{"pairs", s.pairs},
          {"matches", s.matches},
          {"rms_px", s.rms_px},
          {"median_abs_px", s.median_abs_px},
          {"mean_pair_abs_px", s.mean_pair_abs_px},
          {"max_pair_abs_px", s.max_pair_abs_px}};
}

void PrintStats(const char* what, const ResidualStats& before, const ResidualStats& after) {
  DRLF_LOG_INFO("{}: {} pairs, {} matches", what, after.pairs, after.matches);
  DRLF_LOG_INFO("  per pair |median| mean {:8.4f} px -> {:8.4f} px   (max {:.4f} -> {:.4f})",
                before.mean_pair_abs_px, after.mean_pair_abs_px, before.max_pair_abs_px,
                after.max_pair_abs_px);
  DRLF_LOG_INFO("  all matches median |d| {:8.4f} px -> {:8.4f} px   (RMS {:.4f} -> {:.4f})",
                before.median_abs_px, after.median_abs_px, before.rms_px, after.rms_px);
}

void RunRectify(RectifyCliOptions& opt) {
  RectifyOptions ro;
  if (!opt.focal_px.empty()) ro.focal_px = ParsePositive("--focal-px", opt.focal_px, 1e6);
  ro.per_view = !opt.common_rotation;
  ro.estimate_focal = !opt.fixed_focal;
  MatchOptions mo;
  mo.max_features = ParseInt("--max-features", opt.max_features, 50, 100000);
  if (!opt.search_px.empty()) mo.search_px = ParsePositive("--search-px", opt.search_px, 1e5);
  const double check_aperture = ParsePositive("--check-aperture", opt.check_aperture, 1000);
  if (!opt.report.empty()) {
    const fs::path rp(opt.report);
    if (rp.extension() != ".json")
      ThrowUsageError("--report {}: expected a .json file", opt.report);
    CheckWritable(rp, Globals().force);
  }
  CheckOutputFolder(opt.output, OutputFolderPolicy());

  const LightField lf = LoadInput(opt.input, opt.loader);
  if (!lf.grid() || static_cast<size_t>(lf.grid()->rows) * lf.grid()->cols != lf.size())
    ThrowUsageError("{}: rectify needs a full grid of views (give --grid ROWSxCOLS)", opt.input);
  const GridShape grid = *lf.grid();
  if (grid.rows < 2 && grid.cols < 2) ThrowInputError("{}: a single view", opt.input);
  std::vector<Image> views;
  for (const DataCamera& c : lf.cameras()) views.push_back(c.image);

  const auto matches = MatchNeighbours(views, grid, mo);
  const Rectification rect = EstimateRectification(matches, grid, lf.width(), lf.height(), ro);
  DRLF_LOG_INFO("focal length {:.2f} px ({}), principal point ({:.1f}, {:.1f}), unit spacing",
                rect.focal_px, rect.focal_source, rect.principal.x(), rect.principal.y());
  double largest = 0;
  for (const Mat3& R : rect.rect_from_camera)
    largest = std::max(largest, RotationVector(R).norm() * 180 / M_PI);
  DRLF_LOG_INFO("rotations up to {:.3f} deg; columns move the camera {}x, rows {}y", largest,
                rect.col_sign > 0 ? "+" : "-", rect.row_sign > 0 ? "+" : "-");
  PrintStats("vertical disparity of horizontal neighbours", rect.horizontal_before,
             rect.horizontal_after);
  PrintStats("horizontal disparity of vertical neighbours", rect.vertical_before,
             rect.vertical_after);

  nlohmann::json report = {
      {"grid", {{"rows", grid.rows}, {"cols", grid.cols}}},
      {"focal_px", rect.focal_px},
      {"focal_source", rect.focal_source},
      {"principal_point", {rect.principal.x(), rect.principal.y()}},
      {"epipole_horizontal", {rect.epipole_h.x(), rect.epipole_h.y(), rect.epipole_h.z()}},
      {"epipole_vertical", {rect.epipole_v.x(), rect.epipole_v.y(), rect.epipole_v.z()}},
      {"col_sign", rect.col_sign},
      {"row_sign", rect.row_sign},
      {"max_disparity_px", rect.max_disparity_px},
      {"horizontal_neighbours_vertical_disparity",
       {{"before", StatsJson(rect.horizontal_before)},
        {"after", StatsJson(rect.horizontal_after)}}},
      {"vertical_neighbours_horizontal_disparity",
       {{"before", StatsJson(rect.vertical_before)}, {"after", StatsJson(rect.vertical_after)}}}};
  nlohmann::json rotations = nlohmann::json::array();
  for (const Mat3& R : rect.rect_from_camera) {
    const Vec3 w = RotationVector(R) * 180 / M_PI;
    rotations.push_back({w.x(), w.y(), w.z()});
  }
  report["rect_from_camera_deg"] = rotations;

  LightField out;
  if (opt.warp) {
    // Resampled views with the rotations applied: every camera then faces the same way.
    Rectification straight = rect;
    std::vector<Image> warped;
    for (size_t i = 0; i < views.size(); ++i)
      warped.push_back(WarpToRectified(views[i], rect, static_cast<int>(i)));
    straight.rect_from_camera.assign(views.size(), Mat3::Identity());
    out = RectifiedLightField(std::move(warped), straight);
  } else {
    out = RectifiedLightField(std::move(views), rect);
  }

  std::vector<Image> check_images;
  if (opt.check) {
    // Wide-aperture refocus sweeps of the shift-only grid and of the rectified set: sharper
    // refocus means the cameras agree better.
    const double dmax = std::max(1.0, 1.25 * rect.max_disparity_px);
    const FocusSweep before = SweepRefocus(lf, dmax, check_aperture);
    // The same grid with the motion directions found but no rotation (shift-only, unit
    // spacing, f = max(W, H)): separates what the directions and what the rotations give.
    Rectification shift_only = rect;
    shift_only.rect_from_camera.assign(lf.size(), Mat3::Identity());
    shift_only.focal_px = std::max(lf.width(), lf.height());
    std::vector<Image> originals;
    for (const DataCamera& c : lf.cameras()) originals.push_back(c.image);
    const FocusSweep directions =
        SweepRefocus(RectifiedLightField(std::move(originals), shift_only), dmax, check_aperture);
    const FocusSweep after = SweepRefocus(out, dmax, check_aperture);
    DRLF_LOG_INFO("refocus check (disc {}), gradient energy of the sharpest refocus:",
                  check_aperture);
    DRLF_LOG_INFO("  grid as loaded      {:.6f} (disparity {:.2f})", before.best_energy,
                  before.best_disparity);
    DRLF_LOG_INFO("  directions only     {:.6f} (disparity {:.2f})", directions.best_energy,
                  directions.best_disparity);
    DRLF_LOG_INFO(
        "  rectified           {:.6f} (disparity {:.2f}): x{:.3f} the grid as loaded, "
        "x{:.3f} directions only",
        after.best_energy, after.best_disparity, after.best_energy / before.best_energy,
        after.best_energy / directions.best_energy);
    auto sweep_json = [](const FocusSweep& s) {
      return nlohmann::json{{"disparity", s.best_disparity},
                            {"gradient_energy", s.best_energy},
                            {"sweep_disparities", s.disparities},
                            {"sweep_energies", s.energies}};
    };
    report["refocus_check"] = {{"aperture", check_aperture},
                               {"before", sweep_json(before)},
                               {"directions_only", sweep_json(directions)},
                               {"after", sweep_json(after)}};
    check_images = {before.best, directions.best, after.best};
  }

  StagedFolder staged(opt.output, OutputFolderPolicy());
  WriteManifestFolder(out, staged.path(), /*overwrite=*/false);
  {
    std::ofstream f(staged.path() / "rectification.json");
    f << report.dump(2) << "\n";
    if (!f) ThrowInputError("{}: cannot write rectification.json", opt.output);
  }
  if (!check_images.empty()) {
    WriteImage(staged.path() / "refocus_before.png", check_images[0]);
    WriteImage(staged.path() / "refocus_directions.png", check_images[1]);
    WriteImage(staged.path() / "refocus_after.png", check_images[2]);
  }
  staged.Commit();
  if (!opt.report.empty()) WriteFileAtomically(opt.report, report.dump(2) + "\n", Globals().force);
  DRLF_LOG_INFO("wrote {} cameras to {} (lightfield.json, views/, rectification.json)", out.size(),
                opt.output);
}

}  // namespace

Command AddRectifyCommand(CLI::App& parent) {
  auto [app, opt] = NewSubcommand<RectifyCliOptions>(
      parent, "rectify",
      "Two-axis rectification of a grid capture (thesis 9.2): one P per camera, unit spacing");
  app->add_option("IMAGES", opt->input, "Folder of grid views (or any light field drlf reads)")
      ->required();
  app->add_option("-o,--output", opt->output, "Output drlf folder (must not exist, unless --force)")
      ->type_name("DIR")
      ->required();
  app->add_option("--focal-px", opt->focal_px,
                  "Known focal length in pixels (default: estimated from the matches, else "
                  "max(W, H))")
      ->type_name("F");
  app->add_flag("--fixed-focal", opt->fixed_focal,
                "Do not refine the focal length (use --focal-px or max(W, H))");
  app->add_flag("--common-rotation", opt->common_rotation,
                "One rotation for all views (a single camera on an X-Y platform) instead of one "
                "per view");
  app->add_flag("--warp", opt->warp,
                "Resample the views into the rectified frame (black where no source pixel "
                "falls); by default the views are kept and each P carries its rotation");
  app->add_flag("--check", opt->check,
                "Also compare wide-aperture refocus sweeps before and after (gradient energy "
                "of the sharpest refocus; DIR/refocus_{before,directions,after}.png)");
  app->add_option("--check-aperture", opt->check_aperture,
                  "Disc aperture diameter of --check, in camera spacings")
      ->type_name("D")
      ->default_str("6");
  app->add_option("--max-features", opt->max_features, "SIFT features per view")
      ->type_name("N")
      ->default_str("3000");
  app->add_option("--search-px", opt->search_px,
                  "Largest displacement of a feature between neighbours (default 15% of the "
                  "image size)")
      ->type_name("PX");
  app->add_option("--report", opt->report, "Also write the report (rectification.json) here")
      ->type_name("FILE.json");
  opt->loader.Add(app);
  app->footer(
      R"(Matches SIFT features between each view and its right and lower neighbours, finds the
epipoles of the horizontal and the vertical camera motion, and rotates every view so both go to
infinity (rows of horizontal neighbours line up, and columns of vertical ones). One rotation per
view and the focal length are refined on the residual off-axis disparity. The principal point
is the image centre; the camera spacing is the unit of length. The report gives the residual
vertical disparity between horizontal neighbours (and horizontal between vertical ones) before
and after, per pair (median of its matches) and over all matches.

Examples:
  drlf rectify ../shared/data/toys-16x16 --grid 16x16 -o toys-rect
  drlf rectify ../shared/data/toys-16x16 --grid 16x16 -o toys-rect --check --report toys.json
  drlf rectify captures/ --grid 32x32 --pattern 'img*.png' --focal-px 820 -o rect
  drlf rectify captures/ --grid 16x16 --common-rotation --warp -o rect-warped
  drlf render toys-rect -o toys.png --focus-disparity 8 --aperture disc --aperture-size 8)");
  return {app, [opt = opt] { RunRectify(*opt); }};
}

}  // namespace drlf::cli
