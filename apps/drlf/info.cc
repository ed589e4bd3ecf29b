// drlf info LF: what a light field holds, and where to focus in it.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli_common.h"

namespace drlf::cli {
namespace {

// How well the camera surface of an unstructured set holds its cameras, in camera spacings: the
// RMS spread of their (s, t), the RMS distance of their centres from the surface, and the mean
// angle between their viewing directions and its normal.
struct SurfaceFit {
  double spread_s = 0, spread_t = 0, residual = 0, angle_deg = 0;
};
SurfaceFit FitOf(const LightField& lf) {
  SurfaceFit f;
  const CameraSurface& c = lf.surface();
  const double spacing = c.s_axis().norm();
  Vec2 mean = Vec2::Zero();
  for (const DataCamera& cam : lf.cameras()) mean += cam.st;
  mean /= static_cast<double>(lf.size());
  for (const DataCamera& cam : lf.cameras()) {
    f.spread_s += std::pow(cam.st.x() - mean.x(), 2);
    f.spread_t += std::pow(cam.st.y() - mean.y(), 2);
    f.residual += std::pow(c.Distance(cam.centre()) / spacing, 2);
    f.angle_deg += std::acos(std::clamp(c.normal().dot(cam.projection.forward()), -1.0, 1.0));
  }
  const double n = static_cast<double>(lf.size());
  f.spread_s = std::sqrt(f.spread_s / n);
  f.spread_t = std::sqrt(f.spread_t / n);
  f.residual = std::sqrt(f.residual / n);
  f.angle_deg = f.angle_deg / n * 180.0 / kPi;
  return f;
}

struct InfoOptions {
  std::string input;
  LoaderFlags loader;
  bool json = false;
};

nlohmann::json JsonVec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json JsonVec(const Vec2& v) { return {v.x(), v.y()}; }
// JSON has no infinity: null stands for it.
nlohmann::json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string EncodingName(ColorEncoding e) { return e == ColorEncoding::kSRGB ? "srgb" : "linear"; }

std::string CameraLabel(const LightField& lf, int i) {
  const DataCamera& c = lf.camera(i);
  if (c.grid) return fmt::format("#{} (row {}, col {})", i, c.grid->row, c.grid->col);
  return fmt::format("#{}", i);
}

// The provenance entries in the order `drlf info` prints them.
std::vector<std::pair<const char*, const Provenance*>> ProvenanceEntries(const LightField& lf) {
  const LightFieldProvenance& p = lf.provenance;
  return {{"grid", &p.grid},
          {"positions", &p.positions},
          {"focal_length", &p.intrinsics},
          {"baseline", &p.baseline},
          {"depth_range", &p.disparity_range},
          {"default_focus", &p.default_focus}};
}

// A depth where the disparity model knows depths (DisparityModel::depth_known), else null.
nlohmann::json JsonDepth(const DisparityModel& dm, double z) {
  return dm.depth_known() ? JsonNumber(z) : nlohmann::json(nullptr);
}

// The disparity model's line: the fit where depths are known, the guess named where not.
std::string DisparityModelLine(const DisparityModel& dm) {
  if (!dm.depth_known())
    return fmt::format(
        "disparity only (d: pixels per camera spacing); no calibration, so the depth of a "
        "disparity is unknown (the guess d = {:.6g} / z puts the plane at infinity at d = 0)",
        dm.alpha);
  const double beta = std::abs(dm.beta) < 1e-12 * std::abs(dm.alpha) ? 0.0 : std::abs(dm.beta);
  return fmt::format(
      "d = {:.6g} / z {} {:.6g}  (d: pixels per camera spacing, z: distance from the camera "
      "surface)",
      dm.alpha, dm.beta < 0 ? '-' : '+', beta);
}

// drlf info --json: the same facts as the text, as one JSON object.
void PrintInfoJson(const InfoOptions& opt, const LightField& lf, const FocusRange& range) {
  const DisparityModel& dm = lf.disparity_model();
  const CameraSurface& surface = lf.surface();
  const int ref = lf.CentreCamera();
  const DataCamera& ref_cam = lf.camera(ref);
  const Image& view = ref_cam.image;
  const double mb = lf.MemoryBytes() / 1e6;
  const double middle = range.MiddleDisparity();
  nlohmann::json j;
  j["path"] = opt.input;
  j["format"] = lf.source_format();
  j["cameras"] = lf.size();
  j["grid"] = lf.grid() ? nlohmann::json{{"rows", lf.grid()->rows}, {"cols", lf.grid()->cols}}
                        : nlohmann::json(nullptr);
  j["width"] = lf.width();
  j["height"] = lf.height();
  j["channels"] = view.channels();
  j["pixel_format"] = ToString(view.format());
  j["encoding"] = EncodingName(view.encoding());
  j["calibrated"] = lf.calibrated();
  j["camera_spacing"] = {{"s", surface.s_axis().norm()}, {"t", surface.t_axis().norm()}};
  j["surface"] = {{"origin", JsonVec(surface.origin())},
                  {"s_axis", JsonVec(surface.s_axis())},
                  {"t_axis", JsonVec(surface.t_axis())},
                  {"normal", JsonVec(surface.normal())}};
  if (!lf.grid()) {
    const SurfaceFit fit = FitOf(lf);
    j["surface"]["fit"] = {{"spread_s", fit.spread_s},
                           {"spread_t", fit.spread_t},
                           {"residual", fit.residual},
                           {"view_angle_deg", fit.angle_deg}};
  }
  nlohmann::json r = {{"index", ref},
                      {"name", ref_cam.name},
                      {"st", JsonVec(ref_cam.st)},
                      {"centre", JsonVec(ref_cam.centre())}};
  if (ref_cam.grid) {
    r["row"] = ref_cam.grid->row;
    r["col"] = ref_cam.grid->col;
  }
  j["reference_camera"] = r;
  j["disparity_model"] = {
      {"alpha", dm.alpha}, {"beta", dm.beta}, {"depth_known", dm.depth_known()}};
  nlohmann::json f;
  f["source"] = range.source;
  f["disparities"] = {range.near_disparity, range.far_disparity};
  f["depths"] =
      range.depths
          ? nlohmann::json{JsonNumber(range.depths->first), JsonNumber(range.depths->second)}
          : nlohmann::json{JsonDepth(dm, dm.DepthFromDisparity(range.near_disparity)),
                           JsonDepth(dm, dm.DepthFromDisparity(range.far_disparity))};
  if (lf.default_focus_depth) {
    f["default_disparity"] = dm.DisparityFromDepth(*lf.default_focus_depth);
    f["default_depth"] = JsonDepth(dm, *lf.default_focus_depth);
    f["default_source"] = "data set";
  } else {
    f["default_disparity"] = middle;
    f["default_depth"] = JsonDepth(dm, dm.DepthFromDisparity(middle));
    f["default_source"] = "middle of the range";
  }
  f["default_aperture_diameter"] = lf.default_aperture_diameter
                                       ? nlohmann::json(*lf.default_aperture_diameter)
                                       : nlohmann::json(nullptr);
  f["explanation"] = range.explanation;
  j["focus_range"] = f;
  nlohmann::json prov;
  for (const auto& [key, entry] : ProvenanceEntries(lf))
    prov[key] = {{"origin", ToString(entry->origin)}, {"detail", entry->detail}};
  prov["notes"] = lf.provenance.notes;
  j["provenance"] = prov;
  j["memory_mb"] = mb;
  std::cout << j.dump(2) << "\n";
}

void RunInfo(const InfoOptions& opt) {
  const LightField lf = LoadInput(opt.input, opt.loader);
  const DisparityModel& dm = lf.disparity_model();
  const FocusRange range = SuggestFocusRange(lf);
  if (opt.json) {
    PrintInfoJson(opt, lf, range);
    return;
  }
  const CameraSurface& surface = lf.surface();
  const int ref = lf.CentreCamera();
  const DataCamera& ref_cam = lf.camera(ref);
  const Image& view = ref_cam.image;
  const double mb = lf.MemoryBytes() / 1e6;
  const double middle = range.MiddleDisparity();

  std::string grid =
      lf.grid() ? fmt::format("{} x {} grid (rows x cols)", lf.grid()->rows, lf.grid()->cols)
                : std::string("unstructured (no grid)");
  fmt::print("light field      {}\n", opt.input);
  fmt::print("format           {}\n", lf.source_format());
  fmt::print("cameras          {}, {}\n", lf.size(), grid);
  fmt::print("resolution       {} x {} pixels, {} channels\n", lf.width(), lf.height(),
             view.channels());
  fmt::print("pixel format     {}, {}\n", ToString(view.format()), EncodingName(view.encoding()));
  fmt::print("calibration      {}\n",
             lf.calibrated()
                 ? "calibrated (per-camera projections from the data)"
                 : "shift-only (no calibration: cameras assumed on a unit grid, looking "
                   "straight ahead; refocus by disparity)");
  fmt::print("camera spacing   {:.6g} world units per unit of s (|s_axis|), {:.6g} per unit of t\n",
             surface.s_axis().norm(), surface.t_axis().norm());
  fmt::print("camera surface   origin {}, s axis {}, t axis {}, normal {}\n",
             FormatVec(surface.origin()), FormatVec(surface.s_axis()), FormatVec(surface.t_axis()),
             FormatVec(surface.normal()));
  if (!lf.grid()) {
    const SurfaceFit fit = FitOf(lf);
    fmt::print(
        "camera layout    {:.3g} x {:.3g} camera spacings (s x t, RMS spread), {:.3g} spacings "
        "RMS off the surface; views {:.1f} degrees from its normal on average\n",
        fit.spread_s, fit.spread_t, fit.residual, fit.angle_deg);
  }
  fmt::print("reference camera {} {}, st ({:.4g}, {:.4g}), centre {}\n", CameraLabel(lf, ref),
             ref_cam.name, ref_cam.st.x(), ref_cam.st.y(), FormatVec(ref_cam.centre()));
  fmt::print("disparity model  {}\n", DisparityModelLine(dm));
  if (!dm.depth_known()) {
    fmt::print(
        "focus range      disparities {:.4g} .. {:.4g} pixels per camera spacing  (from the {})\n",
        range.near_disparity, range.far_disparity, range.source);
  } else if (range.depths) {
    fmt::print("focus range      depths {} .. {}  =  disparities {:.4g} .. {:.4g}  (from the {})\n",
               FormatDepth(range.depths->first), FormatDepth(range.depths->second),
               range.near_disparity, range.far_disparity, range.source);
  } else {
    fmt::print("focus range      disparities {:.4g} .. {:.4g}  =  depths {} .. {}  (from the {})\n",
               range.near_disparity, range.far_disparity,
               FormatDepth(dm.DepthFromDisparity(range.near_disparity)),
               FormatDepth(dm.DepthFromDisparity(range.far_disparity)), range.source);
  }
  fmt::print("                 {}{}\n", range.explanation, range.depths ? "" : " (`drlf sweep`)");
  const std::string aperture_note =
      lf.default_aperture_diameter
          ? fmt::format("; its aperture: a disc {:.4g} camera spacings wide",
                        *lf.default_aperture_diameter)
          : std::string();
  if (lf.default_focus_depth && dm.depth_known())
    fmt::print("default focus    depth {} (disparity {:.4g}), the data set's own{}\n",
               FormatDepth(*lf.default_focus_depth), dm.DisparityFromDepth(*lf.default_focus_depth),
               aperture_note);
  else if (lf.default_focus_depth)
    fmt::print("default focus    disparity {:.4g}, the data set's own{}\n",
               dm.DisparityFromDepth(*lf.default_focus_depth), aperture_note);
  else
    fmt::print("default focus    disparity {:.4g}{}, the middle of the range in disparity\n",
               middle, DepthNote(dm, middle));
  if (lf.default_aperture_diameter && !lf.default_focus_depth)
    fmt::print("default aperture a disc {:.4g} camera spacings wide{}\n",
               *lf.default_aperture_diameter,
               lf.grid() ? "" : ", reaching the 4 cameras nearest the mean pose");
  // Where each quantity came from: the file names, a cfg, a manifest, or guessed.
  const char* labels[] = {"grid",     "positions",   "focal length",
                          "baseline", "depth range", "default focus"};
  int row = 0;
  for (const auto& [key, entry] : ProvenanceEntries(lf)) {
    fmt::print("{:<17}{:<14}{}{}\n", row == 0 ? "where from" : "", labels[row],
               ToString(entry->origin), entry->detail.empty() ? "" : ": " + entry->detail);
    ++row;
  }
  for (const auto& note : lf.provenance.notes) fmt::print("note             {}\n", note);
  fmt::print("memory           {:.1f} MB in view images\n", mb);
}

}  // namespace

Command AddInfoCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<InfoOptions>(
      parent, "info", "Describe a light field: cameras, grid, calibration, focus range");
  app->add_flag("--json", opt->json, "Print machine-readable JSON instead of text");
  opt->loader.Add(app);
  app->footer(R"(Examples:
  drlf info sample/                      # a folder written by `drlf synth` or `drlf convert`
  drlf info ../shared/data/hci-backgammon --json
  drlf info views/ --format grid --grid 16x16 --pattern 'lowtoys*.png'
  drlf info shop/                        # light-field-renderer: names give the cameras, config.cfg the view
  drlf info buddha/lf.h5                 # the old HCI archive's HDF5 file

The suggested focus range comes from the data set's known depth range when it has one; otherwise it
is a disparity range derived from the image size. `drlf render` focuses in its middle by default,
or on the data set's own default focus when it states one. "where from" says, for each quantity,
whether the file names, a cfg, a manifest or HDF5 attributes stated it, or it was guessed.)");
  return {app, [opt = opt] { RunInfo(*opt); }};
}

}  // namespace drlf::cli
