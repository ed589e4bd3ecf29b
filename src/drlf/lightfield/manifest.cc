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

// The top-level object of lightfield.json, with its version checked and unknown keys reported.
json ReadManifestObject(const fs::path& json_file, const ManifestReader& in) {
  json j = ReadJsonFile(json_file);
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
  return j;
}

// "color": how the view files are encoded.
ReadOptions ReadColor(const json& j, const ManifestReader& in) {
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
  return read_options;
}

// What the manifest states about the light field as a whole, besides its cameras.
struct ManifestHeader {
  ReadOptions read_options;
  std::optional<GridShape> grid;
  std::optional<CameraSurface> surface;
  bool calibrated = true;
  // The view the set asks to be shown first (LightField::default_focus_depth and
  // default_aperture_diameter), as a converted light-field-renderer folder or cache states it.
  std::optional<double> default_focus_depth, default_aperture_diameter;
  std::optional<std::pair<double, double>> depth_range;
};

std::optional<GridShape> ReadGrid(const json& j, const ManifestReader& in) {
  if (!j.contains("grid")) return std::nullopt;
  const json& g = j["grid"];
  in.RequireObject(g, "grid");
  const GridShape grid{in.Integer(in.Member(g, "rows", "grid"), "grid.rows", 1),
                       in.Integer(in.Member(g, "cols", "grid"), "grid.cols", 1)};
  in.WarnUnknownKeys(g, "grid", {"rows", "cols"});
  return grid;
}

std::optional<CameraSurface> ReadSurface(const json& j, const ManifestReader& in) {
  if (!j.contains("camera_surface")) return std::nullopt;
  const json& s = j["camera_surface"];
  in.RequireObject(s, "camera_surface");
  const Vec3 origin = in.Vector3(in.Member(s, "origin", "camera_surface"), "camera_surface.origin");
  const Vec3 s_axis = in.Vector3(in.Member(s, "s_axis", "camera_surface"), "camera_surface.s_axis");
  const Vec3 t_axis = in.Vector3(in.Member(s, "t_axis", "camera_surface"), "camera_surface.t_axis");
  std::optional<CameraSurface> surface;
  try {
    surface = CameraSurface(origin, s_axis, t_axis);
  } catch (const std::invalid_argument&) {
    in.Fail("camera_surface", "s_axis and t_axis are zero or parallel");
  }
  in.WarnUnknownKeys(s, "camera_surface", {"origin", "s_axis", "t_axis"});
  return surface;
}

// "calibrated", "default_focus_depth", "default_aperture_diameter" and "depth_range".
void ReadSceneFields(const json& j, const ManifestReader& in, ManifestHeader* h) {
  if (j.contains("calibrated")) {
    if (!j["calibrated"].is_boolean())
      in.Fail("calibrated", fmt::format("expected true or false, got {}", Shape(j["calibrated"])));
    h->calibrated = j["calibrated"].get<bool>();
  }
  if (j.contains("default_focus_depth")) {
    const double z = in.Number(j["default_focus_depth"], "default_focus_depth");
    if (!(std::isfinite(z) && z != 0))
      in.Fail("default_focus_depth", fmt::format("expected a non-zero finite depth, got {}", z));
    h->default_focus_depth = z;
  }
  if (j.contains("default_aperture_diameter")) {
    const double d = in.Number(j["default_aperture_diameter"], "default_aperture_diameter");
    if (!(d > 0 && d <= 1000))
      in.Fail("default_aperture_diameter",
              fmt::format("expected a diameter in (0, 1000] camera spacings, got {}", d));
    h->default_aperture_diameter = d;
  }
  if (j.contains("depth_range")) {
    const json& d = j["depth_range"];
    if (!d.is_array() || d.size() != 2)
      in.Fail("depth_range", fmt::format("expected [near, far], got {}", Shape(d)));
    const double near = in.Number(d[0], "depth_range[0]"), far = in.Number(d[1], "depth_range[1]");
    if (!(near > 0 && far >= near))
      in.Fail("depth_range", fmt::format("expected 0 < near <= far, got [{}, {}]", near, far));
    h->depth_range = std::pair(near, far);
  }
}

ManifestHeader ReadHeader(const json& j, const ManifestReader& in) {
  ManifestHeader h;
  h.read_options = ReadColor(j, in);
  h.grid = ReadGrid(j, in);
  h.surface = ReadSurface(j, in);
  ReadSceneFields(j, in, &h);
  return h;
}

// The cameras of the manifest, not yet decoded, with the files of their views.
struct ManifestCameras {
  std::vector<DataCamera> cameras;
  std::vector<fs::path> paths;
  int with_index = 0;  // how many state (row, col)
};

// cameras[i]: its view file (which must exist), name, grid index and projection.
void ReadCamera(const json& c, size_t i, const fs::path& base, const ManifestReader& in,
                ManifestCameras* out) {
  const std::string where = fmt::format("cameras[{}]", i);
  DataCamera& camera = out->cameras[i];
  fs::path& path = out->paths[i];
  std::error_code ec;
  const json& image = in.Member(c, "image", where);
  if (!image.is_string() || image.get<std::string>().empty())
    in.Fail(where + ".image", fmt::format("expected a file name, got {}", image.dump()));
  path = base / fs::path(image.get<std::string>());
  if (!fs::is_regular_file(path, ec))
    in.Fail(where + ".image", fmt::format("no such file {}", path.string()));
  camera.name = path.string();
  if (c.contains("name")) {
    if (!c["name"].is_string()) in.Fail(where + ".name", "expected a string");
    camera.name = c["name"].get<std::string>();
  }

  const bool has_row = c.contains("row"), has_col = c.contains("col");
  if (has_row != has_col)
    in.Fail(where, has_row ? "row given without col" : "col given without row");
  if (has_row) {
    camera.grid =
        GridIndex{in.Integer(c["row"], where + ".row", 0), in.Integer(c["col"], where + ".col", 0)};
    ++out->with_index;
  }

  camera.projection = in.ReadProjection(c, where);
}

ManifestCameras ReadCameras(const json& j, const fs::path& base, const ManifestReader& in) {
  const json& cams = in.Member(j, "cameras", "");
  if (!cams.is_array()) in.Fail("cameras", fmt::format("expected an array, got {}", Shape(cams)));
  if (cams.empty()) in.Fail("cameras", "empty: a light field needs at least one view");

  ManifestCameras out;
  out.cameras.resize(cams.size());
  out.paths.resize(cams.size());
  std::map<std::string, std::pair<size_t, int>> unknown;  // key -> (first camera, count)
  for (size_t i = 0; i < cams.size(); ++i) {
    const json& c = cams[i];
    in.RequireObject(c, fmt::format("cameras[{}]", i));
    for (const auto& [key, value] : c.items())
      if (!Known(key, {"image", "row", "col", "P", "K", "R", "t", "name"})) {
        auto [it, inserted] = unknown.try_emplace(key, i, 0);
        ++it->second.second;
      }
    ReadCamera(c, i, base, in, &out);
  }
  for (const auto& [key, first] : unknown)
    DRLF_LOG_WARN("{}: cameras[{}].{}: unknown key (ignored){}", in.file(), first.first, key,
                  first.second > 1 ? fmt::format(", also in {} more cameras", first.second - 1)
                                   : std::string());
  return out;
}

// Grid indices: checked here, before decoding, so the message names the JSON path. Infers the grid
// shape when every camera has (row, col) and none was given; puts grid cameras in row-major order,
// as LightField stores them.
void ArrangeGrid(const ManifestReader& in, std::optional<GridShape>* grid, ManifestCameras* m) {
  std::vector<DataCamera>& cameras = m->cameras;
  if (!*grid && m->with_index == static_cast<int>(cameras.size())) {
    // Every camera has (row, col) but no grid shape was given: the indices define it.
    GridShape g{0, 0};
    for (const auto& c : cameras) {
      g.rows = std::max(g.rows, c.grid->row + 1);
      g.cols = std::max(g.cols, c.grid->col + 1);
    }
    *grid = g;
  } else if (!*grid && m->with_index > 0) {
    for (size_t i = 0; i < cameras.size(); ++i)
      if (!cameras[i].grid)
        in.Fail(fmt::format("cameras[{}]", i), "row and col missing, but other cameras have them");
  }
  if (!*grid) return;
  const GridShape& shape = **grid;
  std::vector<int> slot(static_cast<size_t>(shape.rows) * shape.cols, -1);
  for (size_t i = 0; i < cameras.size(); ++i) {
    const std::string where = fmt::format("cameras[{}]", i);
    const auto& g = cameras[i].grid;
    if (!g) in.Fail(where, "row and col are required when grid is given");
    if (g->row >= shape.rows || g->col >= shape.cols)
      in.Fail(where, fmt::format("grid index (row {}, col {}) outside the {}x{} grid", g->row,
                                 g->col, shape.rows, shape.cols));
    int& s = slot[static_cast<size_t>(g->row) * shape.cols + g->col];
    if (s >= 0)
      in.Fail(where, fmt::format("duplicate grid index (row {}, col {}): cameras[{}] has it too",
                                 g->row, g->col, s));
    s = static_cast<int>(i);
  }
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
    sorted_paths.push_back(m->paths[i]);
  }
  cameras = std::move(sorted);
  m->paths = std::move(sorted_paths);
}

}  // namespace

LightField LoadManifest(const fs::path& path, const LoadOptions& options) {
  std::error_code ec;
  const fs::path json_file = fs::is_directory(path, ec) ? path / "lightfield.json" : path;
  if (!fs::is_regular_file(json_file, ec)) ThrowInputError("{}: no such file", json_file.string());
  const ManifestReader in(json_file.string());
  const json j = ReadManifestObject(json_file, in);
  ManifestHeader h = ReadHeader(j, in);
  ManifestCameras m = ReadCameras(j, json_file.parent_path(), in);
  ArrangeGrid(in, &h.grid, &m);

  std::vector<Image> images = internal::DecodeViews(m.paths, options, h.read_options);
  for (size_t i = 0; i < m.cameras.size(); ++i) m.cameras[i].image = std::move(images[i]);
  LightField lf(std::move(m.cameras), h.grid, h.surface);
  lf.set_calibrated(h.calibrated);
  lf.set_source_format("manifest");
  lf.depth_range = h.depth_range;
  lf.default_focus_depth = h.default_focus_depth;
  lf.default_aperture_diameter = h.default_aperture_diameter;
  if (h.default_focus_depth || h.default_aperture_diameter)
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
