// light-field-renderer folders (FORMATS.md): the Blender exports of the open-source DRLF viewer
// light-field-renderer. Each view is named <camera>_<j>_<i>_<-v>_<u>_<lens mm>_<sensor width
// mm>.<ext>: the exporter puts camera (j, i) at u millimetres along the Blender camera's right
// axis and v along its up axis from the centre camera, with u falling as i grows and v rising
// with j, so the names count columns from the right and rows from the bottom. The viewer reads
// the cameras as pinholes looking straight ahead with a focal length of lens / sensor width
// times the image width (pixels); an optional config.cfg holds its initial settings, one
// "name start min max" line per property.
//
// drlf's frame here is the centre camera's (x right, y down, z forward, metres), so a view sits at
// (u, -v, 0) / 1000 = (field 5, field 4) / 1000 of its name, and the grid is reordered so that row
// 0 is the top and column 0 the left, as for every other loader.

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "drlf/lightfield/loaders.h"
#include "drlf/lightfield/loaders_internal.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

struct LfrView {
  fs::path path;
  LightFieldRendererName name;
};

struct LfrProperty {
  double start = 0, min = 0, max = 0;
};

// The viewer's property names (its source/core/config.cpp), so that a misspelt name is warned
// about instead of silently ignored as the viewer does.
const std::set<std::string>& ViewerProperties() {
  static const std::set<std::string> k = {"focal-length",
                                          "sensor-width",
                                          "sensor-size",
                                          "f-stop",
                                          "focus-distance",
                                          "st-width",
                                          "st-distance",
                                          "aperture-falloff",
                                          "target-x",
                                          "target-y",
                                          "target-z",
                                          "speed",
                                          "x",
                                          "y",
                                          "z",
                                          "animation-sway",
                                          "animation-depth",
                                          "animation-cycles",
                                          "animation-scale",
                                          "animation-duration",
                                          "autofocus-x",
                                          "autofocus-y",
                                          "template-size",
                                          "search-scale",
                                          "width",
                                          "height",
                                          "exposure",
                                          "pitch",
                                          "yaw"};
  return k;
}

// The viewer's defaults for the properties drlf uses (its config.cpp): lens 50 mm, f-stop 1,
// focus distance 1 m from the eye, and the eye 0.2 m behind the camera plane.
constexpr double kViewerLensMm = 50.0, kViewerFStop = 1.0, kViewerFocusM = 1.0, kViewerEyeZ = 0.2;

std::map<std::string, LfrProperty> ReadLfrConfig(const fs::path& file) {
  std::ifstream in(file);
  if (!in) ThrowInputError("{}: cannot open", file.string());
  std::map<std::string, LfrProperty> props;
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const size_t hash = raw.find('#');
    std::istringstream ss(hash == std::string::npos ? raw : raw.substr(0, hash));
    std::string name;
    if (!(ss >> name)) continue;
    LfrProperty p;
    std::string extra;
    if (!(ss >> p.start >> p.min >> p.max) || (ss >> extra) || !std::isfinite(p.start) ||
        !std::isfinite(p.min) || !std::isfinite(p.max))
      ThrowInputError("{}:{}: expected 'name start min max' (three numbers), got '{}'",
                      file.string(), line, raw);
    if (!ViewerProperties().count(name)) {
      DRLF_LOG_WARN("{}:{}: '{}' is not a light-field-renderer property; ignored", file.string(),
                    line, name);
      continue;
    }
    props[name] = p;
  }
  return props;
}

// Least-squares slope of v against u over the views; 0 when u does not vary.
template <typename U, typename V>
double Slope(const std::vector<LfrView>& views, U u, V v) {
  double mu = 0, mv = 0;
  for (const auto& x : views) {
    mu += u(x);
    mv += v(x);
  }
  mu /= views.size();
  mv /= views.size();
  double suv = 0, suu = 0;
  for (const auto& x : views) {
    suv += (u(x) - mu) * (v(x) - mv);
    suu += (u(x) - mu) * (u(x) - mu);
  }
  return suu > 0 ? suv / suu : 0.0;
}

}  // namespace

std::optional<LightFieldRendererName> ParseLightFieldRendererName(const fs::path& path) {
  if (!internal::IsImageFile(path)) return std::nullopt;
  // <camera>_<row>_<col>_<y>_<x>_<lens>_<sensor>: no field but the camera's holds an underscore,
  // so the last six are the fields (parsed by hand: std::regex backtracked for seconds on long
  // names of digits, found by fuzzing).
  const std::string stem = path.stem().string();
  std::array<std::string, 7> m;
  size_t end = stem.size();
  for (int k = 6; k >= 1; --k) {
    const size_t u = end == 0 ? std::string::npos : stem.rfind('_', end - 1);
    if (u == std::string::npos) return std::nullopt;
    m[k] = stem.substr(u + 1, end - u - 1);
    end = u;
  }
  m[0] = stem.substr(0, end);
  const auto digits = [](const std::string& t, size_t i) {
    size_t j = i;
    while (j < t.size() && t[j] >= '0' && t[j] <= '9') ++j;
    return j - i;
  };
  // [-+]?[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?
  const auto number = [&](const std::string& t) {
    size_t i = t.size() > 0 && (t[0] == '+' || t[0] == '-') ? 1 : 0;
    const size_t whole = digits(t, i);
    i += whole;
    if (i < t.size() && t[i] == '.') {
      const size_t frac = digits(t, i + 1);
      if (frac == 0) return false;
      i += 1 + frac;
    } else if (whole == 0) {
      return false;
    }
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
      ++i;
      if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
      const size_t e = digits(t, i);
      if (e == 0) return false;
      i += e;
    }
    return i == t.size();
  };
  const auto index = [&](const std::string& t) {
    return !t.empty() && t.size() <= 6 && digits(t, 0) == t.size();
  };
  if (m[0].empty() || !index(m[1]) || !index(m[2]) || !number(m[3]) || !number(m[4]) ||
      !number(m[5]) || !number(m[6]))
    return std::nullopt;
  LightFieldRendererName n;
  try {
    n.camera = m[0];
    n.row = std::stoi(m[1]);
    n.col = std::stoi(m[2]);
    n.y_mm = std::stod(m[3]);
    n.x_mm = std::stod(m[4]);
    n.lens_mm = std::stod(m[5]);
    n.sensor_width_mm = std::stod(m[6]);
  } catch (const std::exception&) {
    return std::nullopt;  // out of range
  }
  if (!(n.lens_mm > 0) || !(n.sensor_width_mm > 0) || !std::isfinite(n.x_mm) ||
      !std::isfinite(n.y_mm))
    return std::nullopt;
  return n;
}

LightField LoadLightFieldRenderer(const fs::path& folder, const LoadOptions& options) {
  internal::RequireFolder(folder, "light-field-renderer");
  std::vector<LfrView> views;
  std::vector<fs::path> others;
  for (const auto& path : internal::ListImageFiles(folder)) {
    if (auto n = ParseLightFieldRendererName(path))
      views.push_back({path, *n});
    else
      others.push_back(path);
  }
  if (views.empty())
    ThrowInputError(
        "{}: no light-field-renderer views (<camera>_<row>_<col>_<y>_<x>_<lens>_<sensor>.jpg) "
        "found",
        folder.string());
  if (!others.empty())
    DRLF_LOG_WARN("{}: ignoring {} image(s) not named like light-field-renderer views, e.g. {}",
                  folder.string(), others.size(), others[0].filename().string());

  const internal::GridPlacement placement = internal::PlaceViewsOnGrid(views, folder);
  const GridShape grid = placement.grid;
  // Reorder the grid so that the column grows with x (right) and the row with y (down).
  const bool flip_cols = Slope(
                             views, [](const LfrView& v) { return v.name.col; },
                             [](const LfrView& v) { return v.name.x_mm; }) < 0;
  const bool flip_rows = Slope(
                             views, [](const LfrView& v) { return v.name.row; },
                             [](const LfrView& v) { return v.name.y_mm; }) < 0;
  for (auto& v : views) {
    if (flip_cols) v.name.col = grid.cols - 1 - v.name.col;
    if (flip_rows) v.name.row = grid.rows - 1 - v.name.row;
  }
  std::sort(views.begin(), views.end(), [](const LfrView& a, const LfrView& b) {
    return std::pair(a.name.row, a.name.col) < std::pair(b.name.row, b.name.col);
  });

  std::vector<fs::path> paths;
  for (const auto& v : views) paths.push_back(v.path);
  std::vector<Image> images = internal::DecodeViews(paths, options);
  const int width = images[0].width(), height = images[0].height();
  std::set<std::pair<double, double>> lenses;
  std::vector<DataCamera> cameras(views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    const auto& n = views[i].name;
    lenses.insert({n.lens_mm, n.sensor_width_mm});
    // The viewer's perspectiveProjection: the sensor width spans the image width.
    const double f = n.lens_mm / n.sensor_width_mm * width;
    Mat3 K;
    K << f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1;
    const Vec3 centre(n.x_mm / 1000.0, n.y_mm / 1000.0, 0.0);
    cameras[i] = internal::GridCamera(std::move(images[i]), {n.row, n.col}, K, centre,
                                      views[i].path.string());
  }
  LightField lf(std::move(cameras), grid);
  lf.set_calibrated(true);
  lf.set_source_format("lfr");
  const double spacing_s = lf.surface().s_axis().norm(), spacing_t = lf.surface().t_axis().norm();
  const double baseline = grid.cols > 1 && grid.rows > 1 ? 0.5 * (spacing_s + spacing_t)
                          : grid.cols > 1                ? spacing_s
                                                         : spacing_t;

  LightFieldProvenance& p = lf.provenance;
  std::string order;
  if (flip_rows || flip_cols)
    order = fmt::format(
        "; the names count {}{}{}, reordered to row 0 at the top, column 0 at "
        "the left",
        flip_rows ? "rows from the bottom" : "", flip_rows && flip_cols ? " and " : "",
        flip_cols ? "columns from the right" : "");
  p.grid = {Origin::kFileNames, internal::DescribePlacement(placement) + order};
  p.positions = {Origin::kFileNames, "the names' <y mm>_<x mm> offsets from the centre camera"};
  p.intrinsics = {
      Origin::kFileNames,
      lenses.size() == 1
          ? fmt::format("the names' lens {:g} mm, sensor width {:g} mm: f = {:.6g} px",
                        lenses.begin()->first, lenses.begin()->second,
                        lenses.begin()->first / lenses.begin()->second * width)
          : fmt::format("the names' lens and sensor width ({} different)", lenses.size())};
  p.baseline = {Origin::kFileNames,
                fmt::format("{:.6g} mm between neighbouring cameras, from the names' positions",
                            baseline * 1000.0)};

  // The viewer's initial settings become the default view: the plane its eye focuses on, and the
  // aperture it sees through, where that aperture's cone towards the focus crosses the cameras.
  const fs::path cfg = folder / "config.cfg";
  std::error_code ec;
  if (!fs::is_regular_file(cfg, ec)) return lf;
  const auto props = ReadLfrConfig(cfg);
  auto value = [&](const char* name, double fallback) {
    const auto it = props.find(name);
    return it == props.end() ? fallback : it->second.start;
  };
  const double focus = value("focus-distance", kViewerFocusM);
  const double eye_z = value("z", kViewerEyeZ);
  const double f_stop = value("f-stop", kViewerFStop);
  const double lens_mm = value("focal-length", kViewerLensMm);
  const double depth = focus - eye_z;
  if (!(focus > 0) || !(depth > 0) || !(f_stop > 0) || !(lens_mm > 0)) {
    DRLF_LOG_WARN(
        "{}: focus-distance {:g} m from an eye at z {:g} m, f-stop {:g}, focal-length {:g} mm: no "
        "plane in front of the cameras; no default focus",
        cfg.string(), focus, eye_z, f_stop, lens_mm);
    return lf;
  }
  lf.default_focus_depth = depth;
  const double diameter_eye = lens_mm / 1000.0 / f_stop;
  lf.default_aperture_diameter = diameter_eye * depth / focus / baseline;
  std::vector<std::string> stated, defaulted;
  for (const char* name : {"focus-distance", "z", "f-stop", "focal-length"})
    (props.count(name) ? stated : defaulted).push_back(name);
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
  };
  p.default_focus = {
      Origin::kConfig,
      fmt::format("config.cfg {}{}: the viewer's eye {:g} m behind the cameras focuses {:g} m "
                  "ahead through f/{:g} of a {:g} mm lens: a plane {:g} m from the cameras and a "
                  "disc aperture {:.4g} camera spacings wide",
                  join(stated),
                  defaulted.empty() ? "" : " (the viewer's defaults for " + join(defaulted) + ")",
                  eye_z, focus, f_stop, lens_mm, depth, *lf.default_aperture_diameter)};
  if (const auto it = props.find("focus-distance");
      it != props.end() && it->second.min - eye_z > 0 && it->second.max > it->second.min) {
    lf.depth_range = std::pair(it->second.min - eye_z, it->second.max - eye_z);
    p.disparity_range = {Origin::kConfig,
                         fmt::format("config.cfg focus-distance range {:g}..{:g} m from the eye",
                                     it->second.min, it->second.max)};
  }
  return lf;
}

}  // namespace drlf
