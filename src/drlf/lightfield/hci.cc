// The HCI 4D Light Field Benchmark (Honauer et al. 2016): input_Cam000.png.. plus parameters.cfg
// (FORMATS.md). Cameras are metric, in the centre camera's frame (x right, y down, z forward,
// metres), and converge on the focus distance through shifted principal points.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>

#include "drlf/lightfield/loaders.h"
#include "drlf/lightfield/loaders_internal.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

using internal::Trim;

struct IniValue {
  std::string text;
  int line = 0;
};
// section -> key -> value; section and key names lower-case.
using Ini = std::map<std::string, std::map<std::string, IniValue>>;

Ini ParseIni(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) ThrowInputError("{}: no such file", file.string());
  std::ifstream in(file);
  if (!in) ThrowInputError("{}: cannot open", file.string());
  Ini ini;
  std::string section;
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string s = Trim(raw);
    if (s.empty() || s[0] == '#' || s[0] == ';') continue;
    if (s.front() == '[') {
      if (s.back() != ']')
        ThrowInputError("{}:{}: expected '[section]', got '{}'", file.string(), line, s);
      section = internal::Lower(Trim(s.substr(1, s.size() - 2)));
      continue;
    }
    const size_t eq = s.find('=');
    if (eq == std::string::npos || Trim(s.substr(0, eq)).empty())
      ThrowInputError("{}:{}: expected 'key = value', got '{}'", file.string(), line, s);
    ini[section][internal::Lower(Trim(s.substr(0, eq)))] = {Trim(s.substr(eq + 1)), line};
  }
  if (in.bad()) ThrowInputError("{}: read error", file.string());
  return ini;
}

class IniReader {
 public:
  IniReader(const fs::path& file, Ini ini) : file_(file.string()), ini_(std::move(ini)) {}

  // The value of [section] key as a finite number; nullopt when absent and not required.
  std::optional<double> Number(const std::string& section, const std::string& key,
                               bool required) const {
    const auto s = ini_.find(section);
    if (s == ini_.end() || s->second.count(key) == 0) {
      if (required) ThrowInputError("{}: [{}] {}: missing", file_, section, key);
      return std::nullopt;
    }
    const IniValue& v = s->second.at(key);
    errno = 0;
    char* end = nullptr;
    const double d = std::strtod(v.text.c_str(), &end);
    if (v.text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(d))
      ThrowInputError("{}:{}: [{}] {}: expected a number, got '{}'", file_, v.line, section, key,
                      v.text);
    return d;
  }
  double Positive(const std::string& section, const std::string& key) const {
    const double d = *Number(section, key, true);
    if (!(d > 0))
      ThrowInputError("{}: [{}] {}: expected a positive number, got {}", file_, section, key, d);
    return d;
  }
  int PositiveInt(const std::string& section, const std::string& key) const {
    const double d = Positive(section, key);
    if (d != std::floor(d) || d > std::numeric_limits<int>::max())
      ThrowInputError("{}: [{}] {}: expected a positive integer, got {}", file_, section, key, d);
    return static_cast<int>(d);
  }

 private:
  std::string file_;
  Ini ini_;
};

}  // namespace

double HciParameters::FocalPx() const {
  return focal_length_mm / sensor_size_mm * std::max(width, height);
}

HciParameters ReadHciParameters(const fs::path& cfg) {
  const IniReader ini(cfg, ParseIni(cfg));
  HciParameters p;
  p.focal_length_mm = ini.Positive("intrinsics", "focal_length_mm");
  p.sensor_size_mm = ini.Positive("intrinsics", "sensor_size_mm");
  p.width = ini.PositiveInt("intrinsics", "image_resolution_x_px");
  p.height = ini.PositiveInt("intrinsics", "image_resolution_y_px");
  p.num_cams_x = ini.PositiveInt("extrinsics", "num_cams_x");
  p.num_cams_y = ini.PositiveInt("extrinsics", "num_cams_y");
  p.baseline_mm = ini.Positive("extrinsics", "baseline_mm");
  p.focus_distance_m = ini.Positive("extrinsics", "focus_distance_m");
  // The disparity range is metadata: without it the light field just has no depth range.
  p.disp_min = ini.Number("meta", "disp_min", false).value_or(0.0);
  p.disp_max = ini.Number("meta", "disp_max", false).value_or(0.0);
  return p;
}

namespace {

// The views input_Cam000..(rows x cols - 1) that are there, row-major, and their grid indices.
// A subset of the grid (the 33-view star that depth networks take as input, a cross) opens with
// the other cameras absent, as Stanford folders with holes do, with the same warning.
void PresentViews(const fs::path& folder, int rows, int cols, std::vector<fs::path>* paths,
                  std::vector<GridIndex>* index) {
  internal::GridPlacement placement;
  placement.grid = GridShape{rows, cols};
  std::error_code ec;
  for (int k = 0; k < rows * cols; ++k) {
    const fs::path path = folder / fmt::format("input_Cam{:03d}.png", k);
    if (fs::is_regular_file(path, ec)) {
      paths->push_back(path);
      index->push_back({k / cols, k % cols});
    } else {
      placement.holes.push_back({k / cols, k % cols});
    }
  }
  if (paths->empty())
    ThrowInputError("{}: none of the {}x{} views input_CamNNN.png is there", folder.string(), rows,
                    cols);
  // Only the last views missing is a count that does not match the grid, not a subset of it.
  const int present = static_cast<int>(paths->size());
  if (present < rows * cols &&
      paths->back().filename() == fmt::format("input_Cam{:03d}.png", present - 1))
    ThrowInputError(
        "{}: {}x{} views expected but only input_Cam000..{:03d}.png are there: the grid does not "
        "match the views (missing view input_Cam{:03d}.png)",
        folder.string(), cols, rows, present - 1, present);
  internal::WarnAboutHoles(placement, folder);
}

// Many copies of the benchmark carry only the views and the ground truth. The views are then a
// square grid, row-major, with the benchmark's disparity sign; without the cfg the cameras are
// shift-only, so disparity 0 is at infinity instead of the (unknown) focus distance and depths
// have no metric scale.
LightField LoadHciWithoutParameters(const fs::path& folder, const LoadOptions& options) {
  int count = 0;
  for (const auto& p : internal::ListImageFiles(folder)) {
    int k = 0;
    if (internal::ParseHciViewName(p, &k)) count = std::max(count, k + 1);
  }
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(count))));
  if (count == 0 || side * side != count)
    ThrowInputError(
        "{}: no parameters.cfg, and the views input_Cam000.png..input_Cam{:03d}.png are not a "
        "square grid (expected 81 for the benchmark's 9x9)",
        folder.string(), std::max(count - 1, 0));
  std::vector<fs::path> paths;
  std::vector<GridIndex> index;
  PresentViews(folder, side, side, &paths, &index);
  std::vector<Image> images = internal::DecodeViews(paths, options);
  const int width = images[0].width(), height = images[0].height();
  const GridShape grid{side, side};
  std::vector<DataCamera> cameras(paths.size());
  for (size_t k = 0; k < paths.size(); ++k) {
    cameras[k].image = std::move(images[k]);
    cameras[k].grid = index[k];
    cameras[k].projection = ShiftOnlyProjection(index[k].row, index[k].col, grid, width, height);
    cameras[k].name = paths[k].string();
  }
  LightField lf(std::move(cameras), grid);
  lf.set_calibrated(false);
  lf.set_source_format("hci");
  LightFieldProvenance& p = lf.provenance;
  p.grid = {Origin::kFileNames,
            fmt::format("input_CamNNN: view k at row k / {0}, col k % {0} (the benchmark's order)",
                        side)};
  p.positions = {Origin::kGuessed, "a unit grid (no parameters.cfg)"};
  p.intrinsics = {Origin::kGuessed, fmt::format("shift-only, f = max(width, height) = {} px",
                                                std::max(width, height))};
  p.notes.push_back(
      "no parameters.cfg: disparities keep the benchmark's sign (gt_disp_*.pfm applies as a "
      "disparity map), but the metric scale and the focus distance are unknown");
  DRLF_LOG_INFO(
      "{}: no parameters.cfg; {}x{} HCI views with the benchmark's disparity sign, "
      "metric scale unknown",
      folder.string(), side, side);
  return lf;
}

}  // namespace

LightField LoadHci(const fs::path& folder, const LoadOptions& options) {
  internal::RequireFolder(folder, "HCI benchmark");
  std::error_code ec_cfg;
  if (!fs::exists(folder / "parameters.cfg", ec_cfg))
    return LoadHciWithoutParameters(folder, options);
  HciParameters params = ReadHciParameters(folder / "parameters.cfg");
  const int nx = params.num_cams_x, ny = params.num_cams_y;
  const int n = nx * ny;
  std::vector<fs::path> paths;
  std::vector<GridIndex> index;
  PresentViews(folder, ny, nx, &paths, &index);
  int extra = 0;
  for (const auto& p : internal::ListImageFiles(folder)) {
    int k = 0;
    if (internal::ParseHciViewName(p, &k) && k >= n) ++extra;
  }
  if (extra > 0)
    DRLF_LOG_WARN("{}: ignoring {} input_Cam*.png beyond the {}x{} views of parameters.cfg",
                  folder.string(), extra, nx, ny);

  std::vector<Image> images = internal::DecodeViews(paths, options);
  const int width = images[0].width(), height = images[0].height();
  if (width != params.width || height != params.height) {
    // Resized copies of the benchmark keep the sensor, so the focal length in pixels scales with
    // the image.
    DRLF_LOG_WARN("{}: views are {}x{} but parameters.cfg says {}x{}; using the image size",
                  folder.string(), width, height, params.width, params.height);
    params.width = width;
    params.height = height;
  }

  // Metric cameras in the centre camera's frame. The principal point shifts by f b (c - c0) / focus
  // so that the views converge at the focus distance: a point at depth z then appears shifted by
  // -d (c - c0) with d = f b (1/z - 1/focus), the benchmark's disparity convention.
  const double f = params.FocalPx();
  const double b = params.baseline_mm / 1000.0;
  const double focus = params.focus_distance_m;
  const double c0 = 0.5 * (nx - 1), r0 = 0.5 * (ny - 1);
  std::vector<DataCamera> cameras(paths.size());
  for (size_t k = 0; k < paths.size(); ++k) {
    const int r = index[k].row, c = index[k].col;
    const double dc = c - c0, dr = r - r0;
    Mat3 K;
    K << f, 0, 0.5 * (width - 1) + f * b * dc / focus, 0, f,
        0.5 * (height - 1) + f * b * dr / focus, 0, 0, 1;
    const Vec3 centre(b * dc, b * dr, 0.0);
    cameras[k] = internal::GridCamera(std::move(images[k]), {r, c}, K, centre, paths[k].string());
  }
  LightField lf(std::move(cameras), GridShape{ny, nx});
  lf.set_calibrated(true);
  lf.set_source_format("hci");
  LightFieldProvenance& prov = lf.provenance;
  prov.grid = {Origin::kConfig, "parameters.cfg num_cams_x, num_cams_y; input_CamNNN row-major"};
  prov.positions = {Origin::kConfig, "parameters.cfg baseline_mm, on a regular grid"};
  prov.intrinsics = {Origin::kConfig, "parameters.cfg focal_length_mm, sensor_size_mm"};
  prov.baseline = {Origin::kConfig,
                   fmt::format("parameters.cfg baseline_mm = {:g}", params.baseline_mm)};

  if (params.disp_max > params.disp_min) {
    // Larger disparity is nearer; a plane at q <= 0 lies at or beyond infinity.
    const DisparityModel& dm = lf.disparity_model();
    const double q_near = dm.InverseDistanceFromDisparity(params.disp_max);
    const double q_far = dm.InverseDistanceFromDisparity(params.disp_min);
    const double inf = std::numeric_limits<double>::infinity();
    if (q_near > 0) lf.depth_range = std::pair(1.0 / q_near, q_far > 0 ? 1.0 / q_far : inf);
    prov.disparity_range = {Origin::kConfig, fmt::format("parameters.cfg disp_min, disp_max = "
                                                         "{:g}, {:g}",
                                                         params.disp_min, params.disp_max)};
  }
  return lf;
}

}  // namespace drlf
