// The old HCI light field archive (Wanner, Meister, Goldluecke 2013; FORMATS.md), in its two
// forms: a folder of numbered views (0000.png, 0001.png, ..., row-major) with a cfg giving
// cams_h, cams_v, the baseline and the focal length, and the HDF5 files (/LF holding the views,
// root attributes dH, dV, focalLength, shift, xRes, yRes, sRes, tRes, channels), read with the
// HDF5 C library.
//
// Both are rendered views on a regular grid, cameras parallel, converging (through shifted
// principal points) on the distance of zero disparity: the cfg's horopter (DH), or dH f / shift
// in the HDF5 files, whose disparity is d = dH f / Z - shift. Row 0 is taken as the top row and
// column 0 as the left one, as in the later HCI benchmark by the same group, so the disparity
// keeps the benchmark's sign.

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>

#include "drlf/lightfield/loaders.h"
#include "drlf/lightfield/loaders_internal.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

using internal::Trim;

// The grid geometry both forms share.
struct GridGeometry {
  int rows = 0, cols = 0;
  double baseline_h = 0, baseline_v = 0;  // world units between neighbouring cameras
  double focal_px = 0;
  double shift_h = 0, shift_v = 0;  // principal-point shift per column / row, pixels
};

std::vector<DataCamera> MakeCameras(const GridGeometry& g, std::vector<Image> images,
                                    const std::vector<std::string>& names) {
  const int width = images[0].width(), height = images[0].height();
  const double c0 = 0.5 * (g.cols - 1), r0 = 0.5 * (g.rows - 1);
  std::vector<DataCamera> cameras(images.size());
  for (size_t k = 0; k < images.size(); ++k) {
    const int r = static_cast<int>(k) / g.cols, c = static_cast<int>(k) % g.cols;
    const double dc = c - c0, dr = r - r0;
    Mat3 K;
    K << g.focal_px, 0, 0.5 * (width - 1) + g.shift_h * dc, 0, g.focal_px,
        0.5 * (height - 1) + g.shift_v * dr, 0, 0, 1;
    const Vec3 centre(g.baseline_h * dc, g.baseline_v * dr, 0.0);
    cameras[k] = internal::GridCamera(std::move(images[k]), {r, c}, K, centre, names[k]);
  }
  return cameras;
}

// ---- The folder form.

LightField LoadHci2013Folder(const fs::path& folder, const LoadOptions& options) {
  std::vector<fs::path> cfgs;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string ext = internal::Lower(entry.path().extension().string());
    if (ext != ".cfg" || !entry.is_regular_file(ec)) continue;
    std::ifstream in(entry.path());
    std::string line;
    bool has = false;
    while (!has && std::getline(in, line)) has = line.find("cams_h") != std::string::npos;
    if (has) cfgs.push_back(entry.path());
  }
  if (cfgs.empty())
    ThrowInputError("{}: no cfg with cams_h and cams_v (old HCI light field folder)",
                    folder.string());
  std::sort(cfgs.begin(), cfgs.end());
  if (cfgs.size() > 1)
    DRLF_LOG_WARN("{}: {} cfg files describe the views; using {}", folder.string(), cfgs.size(),
                  cfgs[0].filename().string());
  const fs::path cfg = cfgs[0];
  const Hci2013Parameters params = ReadHci2013Parameters(cfg);
  const int n = params.cams_h * params.cams_v;

  static const std::regex kNumber(R"(\d{1,9})");
  std::map<int, fs::path> numbered;
  int others = 0;
  for (const auto& p : internal::ListImageFiles(folder)) {
    if (!std::regex_match(p.stem().string(), kNumber)) {
      ++others;
      continue;
    }
    const int k = std::stoi(p.stem().string());
    if (numbered.count(k))
      ThrowInputError("{}: {} and {} are both view {}", folder.string(),
                      numbered[k].filename().string(), p.filename().string(), k);
    numbered[k] = p;
  }
  if (others > 0)
    DRLF_LOG_WARN("{}: ignoring {} image(s) not named by a view number", folder.string(), others);
  // Numbering from 0 (0000.png) or from 1.
  const int base = !numbered.empty() && numbered.begin()->first == 1 ? 1 : 0;
  std::vector<fs::path> paths;
  for (int k = 0; k < n; ++k) {
    const auto it = numbered.find(k + base);
    if (it == numbered.end())
      ThrowInputError("{}: missing view {:04d} ({} x {} views in {})", folder.string(), k + base,
                      params.cams_h, params.cams_v, cfg.filename().string());
    paths.push_back(it->second);
  }
  if (static_cast<int>(numbered.size()) > n)
    DRLF_LOG_WARN("{}: ignoring {} numbered view(s) beyond the {} x {} of {}", folder.string(),
                  numbered.size() - n, params.cams_h, params.cams_v, cfg.filename().string());

  std::vector<Image> images = internal::DecodeViews(paths, options);
  const int width = images[0].width();
  GridGeometry g;
  g.rows = params.cams_v;
  g.cols = params.cams_h;
  g.baseline_h = params.baseline_h;
  g.baseline_v = params.baseline_v;
  g.focal_px = params.sensor_size_h ? params.focal_length / *params.sensor_size_h * width
                                    : params.focal_length;
  if (params.horopter) {
    g.shift_h = g.focal_px * g.baseline_h / *params.horopter;
    g.shift_v = g.focal_px * g.baseline_v / *params.horopter;
  }
  std::vector<std::string> names;
  for (const auto& p : paths) names.push_back(p.string());
  LightField lf(MakeCameras(g, std::move(images), names), GridShape{g.rows, g.cols});
  lf.set_calibrated(true);
  lf.set_source_format("hci2013");
  LightFieldProvenance& prov = lf.provenance;
  const std::string file = cfg.filename().string();
  prov.grid = {Origin::kConfig,
               fmt::format("{} cams_v x cams_h = {} x {}; views numbered row-major from {:04d}",
                           file, g.rows, g.cols, base)};
  prov.positions = {Origin::kConfig, file + " baselines, on a regular grid"};
  prov.intrinsics = {
      Origin::kConfig,
      params.sensor_size_h
          ? fmt::format("{} focal_length / sensor_size_h x width = {:.6g} px", file, g.focal_px)
          : fmt::format("{} focal_length = {:g}, taken in pixels (no sensor_size_h)", file,
                        params.focal_length)};
  prov.baseline = {Origin::kConfig, fmt::format("{} baseline {:g} x {:g} m", file,
                                                params.baseline_h, params.baseline_v)};
  prov.notes.push_back(
      params.horopter
          ? fmt::format("disparity 0 at the horopter, {:g} m ({})", *params.horopter, file)
          : "no horopter (DH) in the cfg: cameras parallel, disparity 0 at infinity");
  prov.notes.push_back("row 0 taken as the top row, column 0 as the left (the HCI convention)");
  return lf;
}

// ---- The HDF5 form.

// Silences the HDF5 library's own error printing while alive, so failures surface as one
// InputError instead of a stack dump on stderr.
class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// An HDF5 handle closed by the given function.
class H5Handle {
 public:
  H5Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5Handle() {
    if (id_ >= 0) close_(id_);
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// A numeric root attribute (its first element), nullopt when absent.
std::optional<double> ReadAttribute(hid_t file, const char* name, const fs::path& path) {
  if (H5Aexists(file, name) <= 0) return std::nullopt;
  H5Handle attr(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) ThrowInputError("{}: cannot open attribute {}", path.string(), name);
  H5Handle space(H5Aget_space(attr.get()), H5Sclose);
  H5Handle type(H5Aget_type(attr.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if ((cls != H5T_INTEGER && cls != H5T_FLOAT) || count < 1)
    ThrowInputError("{}: attribute {}: expected a number", path.string(), name);
  std::vector<double> values(static_cast<size_t>(count));
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, values.data()) < 0)
    ThrowInputError("{}: cannot read attribute {}", path.string(), name);
  if (!std::isfinite(values[0]))
    ThrowInputError("{}: attribute {}: expected a finite number, got {}", path.string(), name,
                    values[0]);
  return values[0];
}

LightField LoadHci2013File(const fs::path& path, const LoadOptions& options) {
  const QuietHdf5 quiet;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) ThrowInputError("{}: no such file", path.string());
  if (H5Fis_hdf5(path.string().c_str()) <= 0)
    ThrowInputError("{}: not an HDF5 file", path.string());
  H5Handle file(H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) ThrowInputError("{}: cannot open as HDF5", path.string());
  if (H5Lexists(file.get(), "LF", H5P_DEFAULT) <= 0)
    ThrowInputError("{}: no dataset /LF (the views of an old HCI light field)", path.string());
  H5Handle data(H5Dopen2(file.get(), "LF", H5P_DEFAULT), H5Dclose);
  if (!data.ok()) ThrowInputError("{}: cannot open dataset /LF", path.string());
  H5Handle space(H5Dget_space(data.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank != 4 && rank != 5)
    ThrowInputError("{}: /LF: expected 4 or 5 dimensions (t, s, y, x[, channels]), got {}",
                    path.string(), rank);
  hsize_t dims[5] = {0, 0, 0, 0, 1};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  const int t_res = static_cast<int>(dims[0]), s_res = static_cast<int>(dims[1]);
  const int height = static_cast<int>(dims[2]), width = static_cast<int>(dims[3]);
  const int channels = static_cast<int>(dims[4]);
  if (dims[0] == 0 || dims[1] == 0 || dims[2] == 0 || dims[3] == 0 || dims[0] > 4096 ||
      dims[1] > 4096 || dims[2] > 65536 || dims[3] > 65536 || channels < 1 || channels > 4)
    ThrowInputError("{}: /LF: implausible dimensions {} x {} x {} x {} x {}", path.string(),
                    dims[0], dims[1], dims[2], dims[3], dims[4]);
  // The attributes, checked against the dataset where they are given.
  const struct {
    const char* name;
    int value;
  } checks[] = {
      {"tRes", t_res}, {"sRes", s_res}, {"yRes", height}, {"xRes", width}, {"channels", channels}};
  for (const auto& c : checks)
    if (const auto a = ReadAttribute(file.get(), c.name, path); a && *a != c.value)
      ThrowInputError("{}: attribute {} = {:g}, but /LF has {}", path.string(), c.name, *a,
                      c.value);
  const auto dH = ReadAttribute(file.get(), "dH", path);
  const auto focal = ReadAttribute(file.get(), "focalLength", path);
  if (!dH || !(*dH > 0))
    ThrowInputError("{}: attribute dH (the baseline): expected a positive number", path.string());
  if (!focal || !(*focal > 0))
    ThrowInputError("{}: attribute focalLength: expected a positive number of pixels",
                    path.string());
  const double dV = ReadAttribute(file.get(), "dV", path).value_or(*dH);
  if (!(dV > 0)) ThrowInputError("{}: attribute dV: expected a positive number", path.string());
  const double shift = ReadAttribute(file.get(), "shift", path).value_or(0.0);

  H5Handle type(H5Dget_type(data.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  const size_t type_size = H5Tget_size(type.get());
  PixelFormat format;
  hid_t memory_type;
  if (cls == H5T_INTEGER && type_size == 1) {
    format = PixelFormat::kU8;
    memory_type = H5T_NATIVE_UCHAR;
  } else if (cls == H5T_INTEGER && type_size == 2) {
    format = PixelFormat::kU16;
    memory_type = H5T_NATIVE_USHORT;
  } else if (cls == H5T_FLOAT) {
    format = PixelFormat::kF32;
    memory_type = H5T_NATIVE_FLOAT;
  } else {
    ThrowInputError("{}: /LF: expected 8- or 16-bit integers or floats", path.string());
  }
  const size_t view_values = static_cast<size_t>(width) * height * channels;
  const size_t views = static_cast<size_t>(t_res) * s_res;
  const size_t value_bytes = format == PixelFormat::kU8 ? 1 : format == PixelFormat::kU16 ? 2 : 4;
  if (views * view_values * value_bytes > (size_t{32} << 30))
    ThrowInputError("{}: /LF holds {:.1f} GB, more than drlf loads at once", path.string(),
                    views * view_values * value_bytes / 1e9);
  std::vector<uint8_t> buffer(views * view_values * value_bytes);
  if (H5Dread(data.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0)
    ThrowInputError("{}: cannot read /LF (truncated or corrupt?)", path.string());

  // Integer views are sRGB codes like any 8- or 16-bit image; float views are taken as linear.
  const ColorEncoding encoding =
      format == PixelFormat::kF32 ? ColorEncoding::kLinear : ColorEncoding::kSRGB;
  std::vector<Image> images;
  std::vector<std::string> names;
  for (size_t k = 0; k < views; ++k) {
    Image im(width, height, channels, format, encoding);
    std::memcpy(im.raw(), buffer.data() + k * view_values * value_bytes, view_values * value_bytes);
    images.push_back(std::move(im));
    names.push_back(fmt::format("{}:/LF[{}][{}]", path.string(), k / s_res, k % s_res));
  }
  if (options.show_progress) DRLF_LOG_DEBUG("read {} views from {}", views, path.string());

  GridGeometry g;
  g.rows = t_res;
  g.cols = s_res;
  g.baseline_h = *dH;
  g.baseline_v = dV;
  g.focal_px = *focal;
  // d = dH f / Z - shift: the principal point moves by shift pixels per column (and dV / dH times
  // that per row), so the views converge where dH f / Z = shift.
  g.shift_h = shift;
  g.shift_v = shift * dV / *dH;
  LightField lf(MakeCameras(g, std::move(images), names), GridShape{g.rows, g.cols});
  lf.set_calibrated(true);
  lf.set_source_format("hci2013");
  LightFieldProvenance& prov = lf.provenance;
  prov.grid = {Origin::kHdf5, fmt::format("/LF dimensions tRes x sRes = {} x {}", g.rows, g.cols)};
  prov.positions = {Origin::kHdf5, "dH, dV on a regular grid"};
  prov.intrinsics = {Origin::kHdf5, fmt::format("focalLength = {:g} px", *focal)};
  prov.baseline = {Origin::kHdf5, fmt::format("dH = {:g}, dV = {:g} (world units)", *dH, dV)};
  prov.notes.push_back(
      shift != 0 ? fmt::format("disparity d = dH f / Z - shift, shift = {:g}: d = 0 at Z = {:g}",
                               shift, *dH * *focal / shift)
                 : "shift = 0: cameras parallel, disparity 0 at infinity");
  prov.notes.push_back("row 0 taken as the top row, column 0 as the left (the HCI convention)");
  return lf;
}

}  // namespace

Hci2013Parameters ReadHci2013Parameters(const fs::path& cfg) {
  std::ifstream in(cfg);
  if (!in) ThrowInputError("{}: cannot open", cfg.string());
  struct Value {
    std::string text;
    int line;
  };
  std::map<std::string, Value> values;
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const size_t hash = raw.find('#');
    std::string s = Trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (s.empty() || s.front() == '[') continue;
    const size_t sep = s.find_first_of(":=");
    if (sep == std::string::npos || Trim(s.substr(0, sep)).empty())
      ThrowInputError("{}:{}: expected 'key : value' or 'key = value;', got '{}'", cfg.string(),
                      line, s);
    std::string key = internal::Lower(Trim(s.substr(0, sep)));
    std::string value = Trim(s.substr(sep + 1));
    if (!value.empty() && value.back() == ';') value = Trim(value.substr(0, value.size() - 1));
    values[key] = {value, line};
  }
  auto number = [&](const std::string& key) -> std::optional<double> {
    const auto it = values.find(key);
    if (it == values.end()) return std::nullopt;
    char* end = nullptr;
    const double d = std::strtod(it->second.text.c_str(), &end);
    if (it->second.text.empty() || *end != '\0' || !std::isfinite(d) || !(d > 0))
      ThrowInputError("{}:{}: {}: expected a positive number, got '{}'", cfg.string(),
                      it->second.line, key, it->second.text);
    return d;
  };
  auto required = [&](std::initializer_list<const char*> keys) {
    for (const char* k : keys)
      if (auto d = number(k)) return *d;
    ThrowInputError("{}: {}: missing", cfg.string(), *keys.begin());
  };
  auto count = [&](const char* key) {
    const double d = required({key});
    if (d != std::floor(d) || d > 4096)
      ThrowInputError("{}: {}: expected a whole number of cameras, got {:g}", cfg.string(), key, d);
    return static_cast<int>(d);
  };
  Hci2013Parameters p;
  p.cams_h = count("cams_h");
  p.cams_v = count("cams_v");
  p.baseline_h = required({"baseline_h", "baseline"});
  p.baseline_v = number("baseline_v").value_or(number("baseline").value_or(p.baseline_h));
  p.focal_length = required({"focal_length"});
  p.sensor_size_h = number("sensor_size_h");
  p.horopter = number("dh");
  if (!p.horopter) p.horopter = number("horopter");
  return p;
}

LightField LoadHci2013(const fs::path& path, const LoadOptions& options) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return LoadHci2013Folder(path, options);
  return LoadHci2013File(path, options);
}

}  // namespace drlf
