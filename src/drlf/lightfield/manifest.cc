// drlf's own light field folder: lightfield.json naming each view with its projection.
//
//   {"drlf_lightfield": 1, "color": "srgb",
//    "grid": {"rows": 16, "cols": 16},                                 (optional)
//    "camera_surface": {"origin": [..], "s_axis": [..], "t_axis": [..]}, (optional: fitted)
//    "calibrated": true,                                               (optional, default true)
//    "depth_range": [near, far],                                       (optional)
//    "default_focus_depth": z, "default_aperture_diameter": d,         (optional: the view to
//                                                                       show first)
//    "cameras": [{"image": "views/view_00_00.png", "row": 0, "col": 0,
//                 "P": [[..4..], [..4..], [..4..]]}                    (or "K", "R", "t")]}

#include <Eigen/LU>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "drlf/image/image_io.h"
#include "drlf/lightfield/json_reader.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/lightfield/loaders_internal.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"
#include "drlf/util/staged_folder.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

using json = nlohmann::json;
constexpr int kManifestVersion = 1;

// Reads typed values out of the manifest; every failure names the file and the JSON path.
using ManifestReader = JsonReader;
std::string Shape(const json& v) { return JsonShape(v); }

bool Known(const std::string& key, std::initializer_list<const char*> known) {
  return std::any_of(known.begin(), known.end(), [&](const char* k) { return key == k; });
}

}  // namespace

LightField LoadManifest(const fs::path& path, const LoadOptions& options) {
  std::error_code ec;
  const fs::path json_file = fs::is_directory(path, ec) ? path / "lightfield.json" : path;
  if (!fs::is_regular_file(json_file, ec)) ThrowInputError("{}: no such file", json_file.string());
  const ManifestReader in(json_file.string());
  const fs::path base = json_file.parent_path();

  const json j = ReadJsonFile(json_file);
  if (!j.is_object())
    ThrowInputError("{}: expected a JSON object at the top level, got {}", in.file(), Shape(j));
  if (!j.contains("drlf_lightfield"))
    in.Fail("drlf_lightfield", "missing (is this a drlf lightfield.json?)");
  const json& version = j["drlf_lightfield"];
  if (!version.is_number_integer() || version.get<int64_t>() != kManifestVersion)
    in.Fail("drlf_lightfield", fmt::format("unsupported version {} (this drlf reads version {})",
                                           version.dump(), kManifestVersion));
  for (const auto& [key, value] : j.items())
    if (!Known(key, {"drlf_lightfield", "color", "grid", "camera_surface", "cameras", "calibrated",
                     "depth_range", "default_focus_depth", "default_aperture_diameter"}))
      DRLF_LOG_WARN("{}: unknown key '{}' (ignored)", in.file(), key);

  ReadOptions read_options;
  if (j.contains("color")) {
    const json& c = j["color"];
    std::string s = c.is_string() ? c.get<std::string>() : "";
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char ch) { return std::tolower(ch); });
    if (s == "srgb")
      read_options.encoding = ColorEncoding::kSRGB;
    else if (s == "linear")
      read_options.encoding = ColorEncoding::kLinear;
    else
      in.Fail("color", fmt::format("expected \"srgb\" or \"linear\", got {}", c.dump()));
  }

  std::optional<GridShape> grid;
  if (j.contains("grid")) {
    const json& g = j["grid"];
    in.RequireObject(g, "grid");
    grid = GridShape{in.Integer(in.Member(g, "rows", "grid"), "grid.rows", 1),
                     in.Integer(in.Member(g, "cols", "grid"), "grid.cols", 1)};
    for (const auto& [key, value] : g.items())
      if (!Known(key, {"rows", "cols"}))
        DRLF_LOG_WARN("{}: grid.{}: unknown key (ignored)", in.file(), key);
  }

  std::optional<CameraSurface> surface;
  if (j.contains("camera_surface")) {
    const json& s = j["camera_surface"];
    in.RequireObject(s, "camera_surface");
    const Vec3 origin =
        in.Vector3(in.Member(s, "origin", "camera_surface"), "camera_surface.origin");
    const Vec3 s_axis =
        in.Vector3(in.Member(s, "s_axis", "camera_surface"), "camera_surface.s_axis");
    const Vec3 t_axis =
        in.Vector3(in.Member(s, "t_axis", "camera_surface"), "camera_surface.t_axis");
    try {
      surface = CameraSurface(origin, s_axis, t_axis);
    } catch (const std::invalid_argument&) {
      in.Fail("camera_surface", "s_axis and t_axis are zero or parallel");
    }
    for (const auto& [key, value] : s.items())
      if (!Known(key, {"origin", "s_axis", "t_axis"}))
        DRLF_LOG_WARN("{}: camera_surface.{}: unknown key (ignored)", in.file(), key);
  }

  bool calibrated = true;
  if (j.contains("calibrated")) {
    if (!j["calibrated"].is_boolean())
      in.Fail("calibrated", fmt::format("expected true or false, got {}", Shape(j["calibrated"])));
    calibrated = j["calibrated"].get<bool>();
  }
  // The view the set asks to be shown first (LightField::default_focus_depth and
  // default_aperture_diameter), as a converted light-field-renderer folder or cache states it.
  std::optional<double> default_focus_depth, default_aperture_diameter;
  if (j.contains("default_focus_depth")) {
    const double z = in.Number(j["default_focus_depth"], "default_focus_depth");
    if (!(std::isfinite(z) && z != 0))
      in.Fail("default_focus_depth", fmt::format("expected a non-zero finite depth, got {}", z));
    default_focus_depth = z;
  }
  if (j.contains("default_aperture_diameter")) {
    const double d = in.Number(j["default_aperture_diameter"], "default_aperture_diameter");
    if (!(d > 0 && d <= 1000))
      in.Fail("default_aperture_diameter",
              fmt::format("expected a diameter in (0, 1000] camera spacings, got {}", d));
    default_aperture_diameter = d;
  }
  std::optional<std::pair<double, double>> depth_range;
  if (j.contains("depth_range")) {
    const json& d = j["depth_range"];
    if (!d.is_array() || d.size() != 2)
      in.Fail("depth_range", fmt::format("expected [near, far], got {}", Shape(d)));
    const double near = in.Number(d[0], "depth_range[0]"), far = in.Number(d[1], "depth_range[1]");
    if (!(near > 0 && far >= near))
      in.Fail("depth_range", fmt::format("expected 0 < near <= far, got [{}, {}]", near, far));
    depth_range = std::pair(near, far);
  }

  const json& cams = in.Member(j, "cameras", "");
  if (!cams.is_array()) in.Fail("cameras", fmt::format("expected an array, got {}", Shape(cams)));
  if (cams.empty()) in.Fail("cameras", "empty: a light field needs at least one view");

  std::vector<DataCamera> cameras(cams.size());
  std::vector<fs::path> paths(cams.size());
  std::map<std::string, std::pair<size_t, int>> unknown;  // key -> (first camera, count)
  int with_index = 0;
  for (size_t i = 0; i < cams.size(); ++i) {
    const std::string where = fmt::format("cameras[{}]", i);
    const json& c = cams[i];
    in.RequireObject(c, where);
    for (const auto& [key, value] : c.items())
      if (!Known(key, {"image", "row", "col", "P", "K", "R", "t", "name"})) {
        auto [it, inserted] = unknown.try_emplace(key, i, 0);
        ++it->second.second;
      }

    const json& image = in.Member(c, "image", where);
    if (!image.is_string() || image.get<std::string>().empty())
      in.Fail(where + ".image", fmt::format("expected a file name, got {}", image.dump()));
    paths[i] = base / fs::path(image.get<std::string>());
    if (!fs::is_regular_file(paths[i], ec))
      in.Fail(where + ".image", fmt::format("no such file {}", paths[i].string()));
    cameras[i].name = paths[i].string();
    if (c.contains("name")) {
      if (!c["name"].is_string()) in.Fail(where + ".name", "expected a string");
      cameras[i].name = c["name"].get<std::string>();
    }

    const bool has_row = c.contains("row"), has_col = c.contains("col");
    if (has_row != has_col)
      in.Fail(where, has_row ? "row given without col" : "col given without row");
    if (has_row) {
      cameras[i].grid = GridIndex{in.Integer(c["row"], where + ".row", 0),
                                  in.Integer(c["col"], where + ".col", 0)};
      ++with_index;
    }

    cameras[i].projection = in.ReadProjection(c, where);
  }
  for (const auto& [key, first] : unknown)
    DRLF_LOG_WARN("{}: cameras[{}].{}: unknown key (ignored){}", in.file(), first.first, key,
                  first.second > 1 ? fmt::format(", also in {} more cameras", first.second - 1)
                                   : std::string());

  // Grid indices: checked here, before decoding, so the message names the JSON path.
  if (!grid && with_index == static_cast<int>(cams.size())) {
    // Every camera has (row, col) but no grid shape was given: the indices define it.
    GridShape g{0, 0};
    for (const auto& c : cameras) {
      g.rows = std::max(g.rows, c.grid->row + 1);
      g.cols = std::max(g.cols, c.grid->col + 1);
    }
    grid = g;
  } else if (!grid && with_index > 0) {
    for (size_t i = 0; i < cameras.size(); ++i)
      if (!cameras[i].grid)
        in.Fail(fmt::format("cameras[{}]", i), "row and col missing, but other cameras have them");
  }
  if (grid) {
    std::vector<int> slot(static_cast<size_t>(grid->rows) * grid->cols, -1);
    for (size_t i = 0; i < cameras.size(); ++i) {
      const std::string where = fmt::format("cameras[{}]", i);
      const auto& g = cameras[i].grid;
      if (!g) in.Fail(where, "row and col are required when grid is given");
      if (g->row >= grid->rows || g->col >= grid->cols)
        in.Fail(where, fmt::format("grid index (row {}, col {}) outside the {}x{} grid", g->row,
                                   g->col, grid->rows, grid->cols));
      int& s = slot[static_cast<size_t>(g->row) * grid->cols + g->col];
      if (s >= 0)
        in.Fail(where, fmt::format("duplicate grid index (row {}, col {}): cameras[{}] has it too",
                                   g->row, g->col, s));
      s = static_cast<int>(i);
    }
    // LightField stores grid cameras row-major.
    std::vector<size_t> order(cameras.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return std::pair(cameras[a].grid->row, cameras[a].grid->col) <
             std::pair(cameras[b].grid->row, cameras[b].grid->col);
    });
    std::vector<DataCamera> sorted;
    std::vector<fs::path> sorted_paths;
    for (size_t i : order) {
      sorted.push_back(std::move(cameras[i]));
      sorted_paths.push_back(paths[i]);
    }
    cameras = std::move(sorted);
    paths = std::move(sorted_paths);
  }

  std::vector<Image> images = internal::DecodeViews(paths, options, read_options);
  for (size_t i = 0; i < cameras.size(); ++i) cameras[i].image = std::move(images[i]);
  LightField lf(std::move(cameras), grid, surface);
  lf.set_calibrated(calibrated);
  lf.set_source_format("manifest");
  lf.depth_range = depth_range;
  lf.default_focus_depth = default_focus_depth;
  lf.default_aperture_diameter = default_aperture_diameter;
  if (default_focus_depth || default_aperture_diameter)
    lf.provenance.default_focus = {Origin::kManifest,
                                   "lightfield.json default_focus_depth, "
                                   "default_aperture_diameter"};
  return lf;
}

namespace {

json ToJson(const Vec3& v) { return JsonFromVec3(v); }
json ToJson(const Mat34& P) { return JsonFromMat34(P); }

// Where a view goes inside the folder: views/view_RR_CC.png for grid sets, views/view_NNN.png
// otherwise.
std::string ViewFile(const LightField& lf, size_t i) {
  const auto& g = lf.camera(i).grid;
  if (lf.grid() && g) return fmt::format("views/view_{:02d}_{:02d}.png", g->row, g->col);
  return fmt::format("views/view_{:03d}.png", i);
}

}  // namespace

void WriteManifestFolder(const LightField& lf, const fs::path& dir_in, bool overwrite) {
  if (lf.size() == 0) ThrowInvalidArgument("WriteManifestFolder: empty light field");
  // Written whole into a staging folder, then moved into place; an existing folder is only
  // replaced when asked to and when it is a drlf light field folder.
  StagedFolder staged(dir_in, {overwrite, "lightfield.json"});
  const fs::path& tmp = staged.path();
  std::error_code ec;
  // Integer views keep their codes: 8-bit stays 8-bit, all else becomes 16-bit. When every view
  // is integer and linear-coded the codes are written as they are (color "linear"); otherwise
  // sRGB, which keeps 8-bit sRGB codes exact and gives float views 16-bit sRGB precision.
  const bool linear =
      std::all_of(lf.cameras().begin(), lf.cameras().end(), [](const DataCamera& c) {
        return c.image.format() != PixelFormat::kF32 &&
               c.image.encoding() == ColorEncoding::kLinear;
      });
  const ColorEncoding encoding = linear ? ColorEncoding::kLinear : ColorEncoding::kSRGB;

  fs::create_directories(tmp / "views", ec);
  if (ec) ThrowInputError("{}: cannot create {}: {}", dir_in.string(), tmp.string(), ec.message());
  {
    std::mutex mutex;
    std::exception_ptr first_error;
    int64_t first_index = std::numeric_limits<int64_t>::max();
    std::atomic<int> clipped{0};
    ParallelFor(0, static_cast<int64_t>(lf.size()), [&](int64_t i) {
      try {
        const Image& im = lf.camera(i).image;
        WriteOptions wo;
        wo.encoding = encoding;
        wo.bits = im.format() == PixelFormat::kU8 && im.encoding() == encoding ? 8 : 16;
        if (im.format() == PixelFormat::kF32) {
          const float* v = im.data<float>();
          const bool over = std::any_of(v, v + im.num_values(), [&](float x) {
            return (im.encoding() == ColorEncoding::kSRGB ? SrgbToLinear(x) : x) > 1.0f;
          });
          if (over) ++clipped;
        }
        WriteImage(tmp / ViewFile(lf, i), im, wo);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (i < first_index) {
          first_index = i;
          first_error = std::current_exception();
        }
      }
    });
    if (first_error) std::rethrow_exception(first_error);
    if (clipped > 0)
      DRLF_LOG_WARN("{}: {} float view(s) have values above 1, clipped in the 16-bit PNG",
                    dir_in.string(), clipped.load());

    // One camera per line: readable and diffable even for hundreds of views.
    using ojson = nlohmann::ordered_json;
    std::string text = "{\n";
    text += fmt::format("  \"drlf_lightfield\": {},\n", kManifestVersion);
    text += fmt::format("  \"color\": \"{}\",\n", linear ? "linear" : "srgb");
    text += fmt::format("  \"calibrated\": {},\n", lf.calibrated() ? "true" : "false");
    if (lf.grid())
      text += fmt::format("  \"grid\": {{\"rows\": {}, \"cols\": {}}},\n", lf.grid()->rows,
                          lf.grid()->cols);
    ojson surface;
    surface["origin"] = ToJson(lf.surface().origin());
    surface["s_axis"] = ToJson(lf.surface().s_axis());
    surface["t_axis"] = ToJson(lf.surface().t_axis());
    text += fmt::format("  \"camera_surface\": {},\n", surface.dump());
    if (lf.depth_range && std::isfinite(lf.depth_range->first) &&
        std::isfinite(lf.depth_range->second))
      text += fmt::format("  \"depth_range\": {},\n",
                          json::array({lf.depth_range->first, lf.depth_range->second}).dump());
    if (lf.default_focus_depth && std::isfinite(*lf.default_focus_depth))
      text += fmt::format("  \"default_focus_depth\": {},\n", json(*lf.default_focus_depth).dump());
    if (lf.default_aperture_diameter)
      text += fmt::format("  \"default_aperture_diameter\": {},\n",
                          json(*lf.default_aperture_diameter).dump());
    text += "  \"cameras\": [\n";
    for (size_t i = 0; i < lf.size(); ++i) {
      const DataCamera& c = lf.camera(i);
      ojson cam;
      cam["image"] = ViewFile(lf, i);
      if (lf.grid() && c.grid) {
        cam["row"] = c.grid->row;
        cam["col"] = c.grid->col;
      }
      cam["P"] = ToJson(c.pixel_from_world());
      text += "    " + cam.dump() + (i + 1 < lf.size() ? ",\n" : "\n");
    }
    text += "  ]\n}\n";
    {
      std::ofstream out(tmp / "lightfield.json", std::ios::binary);
      out << text;
      out.close();
      if (!out) ThrowInputError("{}: cannot write lightfield.json", dir_in.string());
    }

    staged.Commit();
  }
}

}  // namespace drlf
