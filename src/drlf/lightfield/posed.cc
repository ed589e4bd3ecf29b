// Posed captures (FORMATS.md "Posed captures"): LLFF's poses_bounds.npy, COLMAP sparse models
// (text and binary) and pose lists as JSON (airborne optical sectioning). Their cameras are not
// on a grid: each keeps its own projection, the camera surface is the plane fitted to their
// centres (CameraSurface::Fit without grid indices), and the aperture weights each camera at its
// own (s, t) (thesis Ch. 3).
//
// drlf's camera frame is OpenCV's (x right, y down, z forward; docs/conventions.md), with pixel
// centres at integer coordinates. Each loader turns its format's frame into that one:
// - LLFF's camera-to-world columns are (down, right, backwards), so drlf's (right, down, forward)
//   are (column 1, column 0, -column 2);
// - COLMAP's world-to-camera (R, t) is already OpenCV's; its pixel centres are at half-integers,
//   so the principal point moves by -0.5;
// - a pose list's M3x4 is taken as a world-to-camera matrix in OpenCV's axes. The file says no
//   more; on ../shared/data/aos-conifer-10 this reading aligns every pair of views through a
//   ground plane better than the three other axis readings (OpenGL's diag(1, -1, -1) and the
//   half turns about z and y), at fields of view of 40, 50 and 60 degrees alike, with the ground
//   18 to 24 units below the cameras.

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <xtensor/xarray.hpp>
#include <xtensor/xnpy.hpp>

#include "drlf/lightfield/json_reader.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/lightfield/loaders_internal.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace fs = std::filesystem;

// The camera surface of posed cameras: the least-squares plane through their centres (its normal
// the centres' direction of least spread), or, where the centres lie along a line (a drone's
// flight, a slider), the plane through that line facing the cameras' mean viewing direction.
// Its s axis follows the cameras' mean right (image x) direction and t their down (image y), so
// (s, t) read like a grid's columns and rows; the spacing is the median distance from a camera
// to its nearest neighbour. Warns where the cameras are far from any plane or look away from it.
CameraSurface FitPosedSurface(const std::vector<Mat3>& rotations, const std::vector<Vec3>& centres,
                              const std::string& where) {
  const size_t n = centres.size();
  if (n == 0 || rotations.size() != n)
    ThrowInvalidArgument("FitPosedSurface: {} rotations for {} centres", rotations.size(), n);
  Vec3 mean = Vec3::Zero(), forward = Vec3::Zero(), right = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) {
    mean += centres[i];
    forward += rotations[i].row(2).transpose();
    right += rotations[i].row(0).transpose();
  }
  mean /= static_cast<double>(n);
  forward.normalize();
  Mat3 cov = Mat3::Zero();
  for (const Vec3& c : centres) cov += (c - mean) * (c - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  const Vec3 ev = es.eigenvalues().cwiseMax(0.0);
  Vec3 normal;
  // Along a line: the second spread under a tenth of the first, or under a fifth with the
  // least-spread direction across the views (a line of cameras whose heights wobble).
  const double across = std::abs(es.eigenvectors().col(0).dot(forward));
  if (n < 3 || ev[1] < 0.01 * ev[2] || (ev[1] < 0.04 * ev[2] && across < 0.5)) {
    const Vec3 line = es.eigenvectors().col(2);
    normal = forward - forward.dot(line) * line;
    if (normal.norm() < 1e-6) ThrowInputError("{}: the cameras look along their own line", where);
    normal.normalize();
  } else {
    normal = es.eigenvectors().col(0);
    if (normal.dot(forward) < 0) normal = -normal;
  }
  const double spacing = CameraSurface::MedianSpacing(centres);
  Vec3 s = right - right.dot(normal) * normal;
  if (s.norm() < 1e-6) s = normal.unitOrthogonal();
  s.normalize();
  const Vec3 t = normal.cross(s);
  // How well a plane holds them, and whether they face it.
  double residual = 0, spread = std::sqrt(ev[2] / n);
  for (const Vec3& c : centres) residual += std::pow(normal.dot(c - mean), 2);
  residual = std::sqrt(residual / n);
  double facing = 0;
  for (const Mat3& R : rotations) facing += normal.dot(R.row(2).transpose());
  facing /= static_cast<double>(n);
  if (n >= 3 && residual > 0.25 * spread)
    DRLF_LOG_WARN(
        "{}: the cameras lie {:.3g} units off their fitted plane on average (spread {:.3g}): not "
        "a camera surface (cameras all around an object?); renders through a wide aperture mix "
        "views from very different directions",
        where, residual, spread);
  if (facing < 0.7)
    DRLF_LOG_WARN(
        "{}: the cameras look up to {:.0f} degrees away from the camera surface's normal on "
        "average; a forward-facing capture looks along it",
        where, std::acos(std::clamp(facing, -1.0, 1.0)) * 180 / kPi);
  return CameraSurface(mean, s * spacing, t * spacing);
}

double NearestCamerasAperture(const LightField& lf, int count) {
  Vec3 mean = Vec3::Zero();
  for (const DataCamera& c : lf.cameras()) mean += c.projection.centre();
  mean /= static_cast<double>(lf.size());
  const Vec2 st = lf.surface().st_from_world(mean);
  std::vector<double> d;
  for (const DataCamera& c : lf.cameras()) d.push_back((c.st - st).norm());
  std::sort(d.begin(), d.end());
  const double reach = d[std::min<size_t>(std::max(count, 1), d.size()) - 1];
  return std::max(2.0, 2.1 * reach);
}

namespace {

// A pinhole camera with an optional lens distortion (COLMAP's models), in drlf's pixel frame.
struct CameraModel {
  std::string name = "PINHOLE";
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  // k1, k2 (radial), p1, p2 (tangential): OpenCV's and COLMAP's forward model.
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0;

  bool distorted() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0; }
  Mat3 K() const {
    Mat3 k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
  // The distorted pixel of an ideal (undistorted) one.
  Vec2 Distort(double x, double y) const {
    const double u = (x - cx) / fx, v = (y - cy) / fy;
    const double r2 = u * u + v * v, radial = k1 * r2 + k2 * r2 * r2;
    const double du = u * radial + 2 * p1 * u * v + p2 * (r2 + 2 * u * u);
    const double dv = v * radial + 2 * p2 * u * v + p1 * (r2 + 2 * v * v);
    return Vec2(fx * (u + du) + cx, fy * (v + dv) + cy);
  }
};

// The view resampled to the ideal pinhole of the model (linear light; no weight off the image is
// possible here, so pixels whose distorted position leaves the image are black).
Image Undistort(const Image& view, const CameraModel& m) {
  Image out(view.width(), view.height(), 3);
  ParallelFor(0, view.height(), [&](int64_t y) {
    for (int x = 0; x < view.width(); ++x) {
      const Vec2 d = m.Distort(x, static_cast<double>(y));
      Vec3f rgb = Vec3f::Zero();
      view.Bilerp(d.x(), d.y(), &rgb);
      for (int c = 0; c < 3; ++c) out.at(x, static_cast<int>(y), c) = rgb[c];
    }
  });
  return out;
}

struct PosedView {
  fs::path path;
  CameraModel camera;
  Mat3 R = Mat3::Identity();  // world to camera, drlf's (OpenCV's) frame
  Vec3 t = Vec3::Zero();
};

// FitPosedSurface over the views' poses.
CameraSurface SurfaceOfViews(const std::vector<PosedView>& views, const std::string& where) {
  std::vector<Mat3> rotations;
  std::vector<Vec3> centres;
  for (const PosedView& v : views) {
    rotations.push_back(v.R);
    centres.push_back(-v.R.transpose() * v.t);
  }
  return FitPosedSurface(rotations, centres, where);
}

// Decodes the views, undistorts those whose model says so, and makes the light field: cameras in
// the order given, on FitPosedSurface's surface.
LightField MakePosedLightField(const std::vector<PosedView>& views, const LoadOptions& options,
                               const std::string& format) {
  std::vector<fs::path> paths;
  for (const auto& v : views) paths.push_back(v.path);
  std::vector<Image> images = internal::DecodeViews(paths, options);
  std::vector<DataCamera> cameras(views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    const CameraModel& m = views[i].camera;
    if (m.width > 0 && (images[i].width() != m.width || images[i].height() != m.height))
      ThrowInputError("{}: {}x{} pixels, but its camera says {}x{}", paths[i].string(),
                      images[i].width(), images[i].height(), m.width, m.height);
    if (m.distorted()) images[i] = Undistort(images[i], m);
    DataCamera& c = cameras[i];
    c.image = std::move(images[i]);
    c.projection = Projection::FromKRt(m.K(), views[i].R, views[i].t);
    c.name = paths[i].string();
  }
  LightField lf(std::move(cameras), std::nullopt, SurfaceOfViews(views, format));
  lf.set_calibrated(true);
  lf.default_aperture_diameter = NearestCamerasAperture(lf);
  lf.set_source_format(format);
  return lf;
}

// The scene's depth range from points seen by the cameras: their distances from the camera
// surface, 2nd to 98th percentile of those in front (a few stray points do not stretch it).
std::optional<std::pair<double, double>> DepthRangeOfPoints(const LightField& lf,
                                                            const std::vector<Vec3>& points) {
  std::vector<double> d;
  for (const Vec3& p : points)
    if (const double z = lf.surface().Distance(p); z > 0 && std::isfinite(z)) d.push_back(z);
  if (d.size() < 2) return std::nullopt;
  std::sort(d.begin(), d.end());
  const auto at = [&](double q) { return d[static_cast<size_t>(q * (d.size() - 1))]; };
  const double lo = at(0.02), hi = at(0.98);
  if (!(hi > lo)) return std::nullopt;
  return std::pair(lo, hi);
}

// ---- LLFF

// The images folder LLFF's poses describe: images_K (the views downscaled by K) when given, else
// images/ unless its views are larger than 2048 pixels, then the smallest images_K within it.
fs::path LlffImages(const fs::path& folder, const LoadOptions& options, double full_w,
                    double full_h) {
  std::error_code ec;
  if (options.downscale) {
    const fs::path dir = folder / fmt::format("images_{}", *options.downscale);
    if (!fs::is_directory(dir, ec))
      ThrowInputError("{}: no images_{} folder for the downscale asked for", folder.string(),
                      *options.downscale);
    return dir;
  }
  std::vector<int> factors;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string n = e.path().filename().string();
    int k = 0;
    if (e.is_directory(ec) && n.rfind("images_", 0) == 0 &&
        std::sscanf(n.c_str() + 7, "%d", &k) == 1 && k > 1 && n == fmt::format("images_{}", k))
      factors.push_back(k);
  }
  std::sort(factors.begin(), factors.end());
  const bool full = fs::is_directory(folder / "images", ec);
  if (full && std::max(full_w, full_h) <= 2048) return folder / "images";
  for (int k : factors)
    if (std::max(full_w, full_h) / k <= 2048) return folder / fmt::format("images_{}", k);
  if (!factors.empty()) return folder / fmt::format("images_{}", factors.back());
  if (full) return folder / "images";
  ThrowInputError("{}: poses_bounds.npy but no images/ or images_K/ folder", folder.string());
}

}  // namespace

LightField LoadLlff(const fs::path& folder, const LoadOptions& options) {
  internal::RequireFolder(folder, "LLFF");
  const fs::path npy = folder / "poses_bounds.npy";
  xt::xarray<double> a;
  try {
    a = xt::load_npy<double>(npy.string());
  } catch (const std::exception& e) {
    ThrowInputError("{}: not a readable float64 .npy file ({})", npy.string(), e.what());
  }
  if (a.dimension() != 2 || a.shape(1) != 17 || a.shape(0) == 0)
    ThrowInputError("{}: expected an N x 17 array (a 3x5 pose and near, far bounds per image)",
                    npy.string());
  const size_t n = a.shape(0);
  const double full_h = a(0, 4), full_w = a(0, 9), full_f = a(0, 14);
  if (!(full_h > 0 && full_w > 0 && full_f > 0))
    ThrowInputError("{}: image 0's height, width and focal length ({}, {}, {}) are not positive",
                    npy.string(), full_h, full_w, full_f);
  const fs::path images_dir = LlffImages(folder, options, full_w, full_h);
  std::vector<fs::path> files = internal::ListImageFiles(images_dir);
  // LLFF lists the images in Python's sorted order (bytewise).
  std::sort(files.begin(), files.end(),
            [](const fs::path& x, const fs::path& y) { return x.filename() < y.filename(); });
  if (files.size() != n)
    ThrowInputError("{}: {} poses in poses_bounds.npy but {} images in {}", folder.string(), n,
                    files.size(), images_dir.filename().string());
  const ImageSpecInfo first = ReadImageSpec(files[0]);
  const double scale = first.width / full_w;  // images_K: h, w and f divided by K
  std::vector<PosedView> views(n);
  double near = std::numeric_limits<double>::infinity(), far = 0;
  for (size_t i = 0; i < n; ++i) {
    Mat3 c2w;  // LLFF's columns: down, right, backwards
    Vec3 centre;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) c2w(r, c) = a(i, r * 5 + c);
      centre[r] = a(i, r * 5 + 3);
    }
    Mat3 cam_to_world;  // drlf's columns: right, down, forward
    cam_to_world.col(0) = c2w.col(1);
    cam_to_world.col(1) = c2w.col(0);
    cam_to_world.col(2) = -c2w.col(2);
    if (!cam_to_world.allFinite() || !centre.allFinite() ||
        std::abs(cam_to_world.determinant() - 1) > 1e-3)
      ThrowInputError("{}: row {} is not a rotation and a centre", npy.string(), i);
    PosedView& v = views[i];
    v.path = files[i];
    v.R = cam_to_world.transpose();
    v.t = -v.R * centre;
    const double f = a(i, 14) * scale;
    v.camera.width = first.width;
    v.camera.height = first.height;
    v.camera.fx = v.camera.fy = f;
    v.camera.cx = 0.5 * (first.width - 1);
    v.camera.cy = 0.5 * (first.height - 1);
    if (a(i, 15) > 0) near = std::min(near, a(i, 15));
    far = std::max(far, a(i, 16));
  }
  LightField lf = MakePosedLightField(views, options, "llff");
  if (near < far && std::isfinite(far)) lf.depth_range = std::pair(near, far);
  LightFieldProvenance& p = lf.provenance;
  p.positions = {Origin::kConfig, "poses_bounds.npy: each image's camera centre"};
  p.intrinsics = {Origin::kConfig,
                  fmt::format("poses_bounds.npy hwf: f = {:.6g} px at {:g}x{:g}, scaled by {:.4g} "
                              "to {} ({}x{}); principal point at the centre",
                              full_f, full_w, full_h, scale, images_dir.filename().string(),
                              first.width, first.height)};
  if (lf.depth_range)
    p.disparity_range = {Origin::kConfig,
                         "poses_bounds.npy near and far bounds (nearest near, farthest far)"};
  return lf;
}

// ---- COLMAP

namespace {

int ColmapParamCount(const std::string& model) {
  static const std::map<std::string, int> k = {
      {"SIMPLE_PINHOLE", 3}, {"PINHOLE", 4}, {"SIMPLE_RADIAL", 4}, {"RADIAL", 5}, {"OPENCV", 8}};
  const auto it = k.find(model);
  return it == k.end() ? -1 : it->second;
}

// COLMAP's binary model ids (colmap/sensor/models.h), for names in messages.
std::string ColmapModelName(int id) {
  static const char* kNames[] = {"SIMPLE_PINHOLE",
                                 "PINHOLE",
                                 "SIMPLE_RADIAL",
                                 "RADIAL",
                                 "OPENCV",
                                 "OPENCV_FISHEYE",
                                 "FULL_OPENCV",
                                 "FOV",
                                 "SIMPLE_RADIAL_FISHEYE",
                                 "RADIAL_FISHEYE",
                                 "THIN_PRISM_FISHEYE"};
  return id >= 0 && id < 11 ? kNames[id] : fmt::format("model {}", id);
}
int ColmapModelParamsById(int id) {
  static const int kCounts[] = {3, 4, 4, 5, 8, 8, 12, 5, 4, 5, 12};
  return id >= 0 && id < 11 ? kCounts[id] : -1;
}

CameraModel ColmapCamera(const std::string& model, int width, int height,
                         const std::vector<double>& p, const std::string& where) {
  const int count = ColmapParamCount(model);
  if (count < 0)
    ThrowInputError(
        "{}: camera model {} is not supported (SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL "
        "and OPENCV are; undistort the images with colmap image_undistorter first)",
        where, model);
  if (static_cast<int>(p.size()) != count)
    ThrowInputError("{}: {} takes {} parameters, got {}", where, model, count, p.size());
  if (!(width > 0 && height > 0))
    ThrowInputError("{}: image size {}x{} is not positive", where, width, height);
  CameraModel m;
  m.name = model;
  m.width = width;
  m.height = height;
  const bool two_focals = model == "PINHOLE" || model == "OPENCV";
  m.fx = p[0];
  m.fy = two_focals ? p[1] : p[0];
  const size_t c = two_focals ? 2 : 1;
  m.cx = p[c] - 0.5;  // COLMAP's pixel centres are at half-integers
  m.cy = p[c + 1] - 0.5;
  if (model == "SIMPLE_RADIAL") m.k1 = p[3];
  if (model == "RADIAL") m.k1 = p[3], m.k2 = p[4];
  if (model == "OPENCV") m.k1 = p[4], m.k2 = p[5], m.p1 = p[6], m.p2 = p[7];
  for (double v : p)
    if (!std::isfinite(v)) ThrowInputError("{}: a parameter is not finite", where);
  if (!(m.fx > 0 && m.fy > 0)) ThrowInputError("{}: focal length is not positive", where);
  return m;
}

struct ColmapImage {
  uint32_t camera_id = 0;
  Eigen::Quaterniond q;
  Vec3 t;
  std::string name;
};

struct ColmapModel {
  std::map<uint32_t, CameraModel> cameras;
  std::vector<ColmapImage> images;
  std::vector<Vec3> points;
};

// Text lines without comments ('#') and, where `keep_empty` is false, without empty lines.
std::vector<std::string> DataLines(const fs::path& file, bool keep_empty) {
  std::ifstream in(file);
  if (!in) ThrowInputError("{}: cannot be read", file.string());
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] == '#') continue;
    if (!keep_empty && internal::Trim(line).empty()) continue;
    lines.push_back(line);
  }
  return lines;
}

void ReadColmapText(const fs::path& dir, ColmapModel* model) {
  int n = 0;
  for (const std::string& line : DataLines(dir / "cameras.txt", false)) {
    ++n;
    std::istringstream s(line);
    uint32_t id = 0;
    std::string name;
    int w = 0, h = 0;
    if (!(s >> id >> name >> w >> h))
      ThrowInputError("{}: camera line {} is not 'ID MODEL WIDTH HEIGHT PARAMS...'",
                      (dir / "cameras.txt").string(), n);
    std::vector<double> p;
    for (double v; s >> v;) p.push_back(v);
    model->cameras[id] = ColmapCamera(
        name, w, h, p, fmt::format("{} camera {}", (dir / "cameras.txt").string(), id));
  }
  // images.txt: two lines per image, the second (its 2-D points) possibly empty.
  const std::vector<std::string> lines = DataLines(dir / "images.txt", true);
  for (size_t i = 0; i < lines.size(); ++i) {
    if (internal::Trim(lines[i]).empty()) continue;  // a trailing blank line
    std::istringstream s(lines[i]);
    uint32_t id = 0;
    ColmapImage im;
    double qw, qx, qy, qz;
    if (!(s >> id >> qw >> qx >> qy >> qz >> im.t.x() >> im.t.y() >> im.t.z() >> im.camera_id) ||
        !(s >> std::ws) || !std::getline(s, im.name))
      ThrowInputError("{}: image line '{}' is not 'ID QW QX QY QZ TX TY TZ CAMERA_ID NAME'",
                      (dir / "images.txt").string(), internal::Trim(lines[i]));
    im.name = internal::Trim(im.name);
    im.q = Eigen::Quaterniond(qw, qx, qy, qz);
    model->images.push_back(im);
    ++i;  // its points line
  }
  std::error_code ec;
  if (fs::is_regular_file(dir / "points3D.txt", ec))
    for (const std::string& line : DataLines(dir / "points3D.txt", false)) {
      std::istringstream s(line);
      uint64_t id;
      Vec3 p;
      if (s >> id >> p.x() >> p.y() >> p.z()) model->points.push_back(p);
    }
}

// A little-endian reader of COLMAP's binary files (read_write_model.py's layout).
class BinaryReader {
 public:
  explicit BinaryReader(const fs::path& file) : file_(file), in_(file, std::ios::binary) {
    if (!in_) ThrowInputError("{}: cannot be read", file.string());
  }
  template <typename T>
  T Read() {
    T v;
    if (!in_.read(reinterpret_cast<char*>(&v), sizeof(T)))
      ThrowInputError("{}: truncated (a COLMAP binary model?)", file_.string());
    return v;
  }
  std::string ReadString() {
    std::string s;
    for (char c; (c = Read<char>()) != '\0';) {
      s += c;
      if (s.size() > 4096) ThrowInputError("{}: an image name runs on", file_.string());
    }
    return s;
  }
  void Skip(uint64_t bytes) {
    in_.seekg(static_cast<std::streamoff>(bytes), std::ios::cur);
    if (!in_) ThrowInputError("{}: truncated", file_.string());
  }
  // A count that the rest of the file could hold (each item at least min_bytes).
  uint64_t Count(uint64_t min_bytes) {
    const uint64_t n = Read<uint64_t>();
    const auto here = in_.tellg();
    in_.seekg(0, std::ios::end);
    const auto end = in_.tellg();
    in_.seekg(here);
    if (n > static_cast<uint64_t>(end - here) / std::max<uint64_t>(min_bytes, 1))
      ThrowInputError("{}: a count of {} is more than the file holds", file_.string(), n);
    return n;
  }

 private:
  fs::path file_;
  std::ifstream in_;
};

void ReadColmapBinary(const fs::path& dir, ColmapModel* model) {
  {
    BinaryReader r(dir / "cameras.bin");
    const uint64_t n = r.Count(24);
    for (uint64_t i = 0; i < n; ++i) {
      const uint32_t id = r.Read<uint32_t>();
      const int model_id = r.Read<int32_t>();
      const uint64_t w = r.Read<uint64_t>(), h = r.Read<uint64_t>();
      const int count = ColmapModelParamsById(model_id);
      if (count < 0)
        ThrowInputError("{}: camera {} has an unknown model id {}", (dir / "cameras.bin").string(),
                        id, model_id);
      std::vector<double> p(count);
      for (double& v : p) v = r.Read<double>();
      if (w > 1u << 20 || h > 1u << 20)
        ThrowInputError("{}: camera {} is {}x{} pixels", (dir / "cameras.bin").string(), id, w, h);
      model->cameras[id] =
          ColmapCamera(ColmapModelName(model_id), static_cast<int>(w), static_cast<int>(h), p,
                       fmt::format("{} camera {}", (dir / "cameras.bin").string(), id));
    }
  }
  {
    BinaryReader r(dir / "images.bin");
    const uint64_t n = r.Count(64);
    for (uint64_t i = 0; i < n; ++i) {
      ColmapImage im;
      r.Read<uint32_t>();  // image id
      const double qw = r.Read<double>(), qx = r.Read<double>(), qy = r.Read<double>(),
                   qz = r.Read<double>();
      im.q = Eigen::Quaterniond(qw, qx, qy, qz);
      for (int k = 0; k < 3; ++k) im.t[k] = r.Read<double>();
      im.camera_id = r.Read<uint32_t>();
      im.name = r.ReadString();
      const uint64_t points = r.Count(24);
      r.Skip(points * 24);  // x, y, point3D id
      model->images.push_back(im);
    }
  }
  std::error_code ec;
  if (fs::is_regular_file(dir / "points3D.bin", ec)) {
    BinaryReader r(dir / "points3D.bin");
    const uint64_t n = r.Count(43);
    for (uint64_t i = 0; i < n; ++i) {
      r.Read<uint64_t>();
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = r.Read<double>();
      r.Skip(3 + 8);  // rgb, error
      const uint64_t track = r.Count(8);
      r.Skip(track * 8);
      model->points.push_back(p);
    }
  }
}

// The folder of a COLMAP model: sparse/0, sparse, or the folder itself.
std::optional<fs::path> ColmapModelDir(const fs::path& folder) {
  std::error_code ec;
  for (const fs::path& dir : {folder / "sparse" / "0", folder / "sparse", folder})
    for (const char* ext : {"txt", "bin"})
      if (fs::is_regular_file(dir / fmt::format("cameras.{}", ext), ec) &&
          fs::is_regular_file(dir / fmt::format("images.{}", ext), ec))
        return dir;
  return std::nullopt;
}

}  // namespace

LightField LoadColmap(const fs::path& folder, const LoadOptions& options) {
  internal::RequireFolder(folder, "COLMAP");
  const std::optional<fs::path> dir = ColmapModelDir(folder);
  if (!dir)
    ThrowInputError("{}: no COLMAP model (sparse/0/cameras.txt|bin and images.txt|bin)",
                    folder.string());
  ColmapModel model;
  std::error_code ec;
  const bool text = fs::is_regular_file(*dir / "cameras.txt", ec);
  if (text)
    ReadColmapText(*dir, &model);
  else
    ReadColmapBinary(*dir, &model);
  if (model.images.empty()) ThrowInputError("{}: the model has no images", dir->string());
  // The images: beside the model's folder tree (folder/images), as COLMAP's projects keep them.
  fs::path images_dir = folder / "images";
  if (!fs::is_directory(images_dir, ec)) images_dir = folder;
  std::sort(model.images.begin(), model.images.end(),
            [](const ColmapImage& a, const ColmapImage& b) {
              return internal::NaturalLess(a.name, b.name);
            });
  std::vector<PosedView> views;
  std::set<std::string> models;
  for (const ColmapImage& im : model.images) {
    const auto cam = model.cameras.find(im.camera_id);
    if (cam == model.cameras.end())
      ThrowInputError("{}: image {} names camera {}, which the model does not have", dir->string(),
                      im.name, im.camera_id);
    const double norm = im.q.norm();
    if (!(norm > 0.5 && norm < 2) || !im.t.allFinite())
      ThrowInputError("{}: image {} has no valid rotation and translation", dir->string(), im.name);
    PosedView v;
    v.path = images_dir / im.name;
    if (!fs::is_regular_file(v.path, ec))
      ThrowInputError("{}: missing view {} (named by the COLMAP model)", folder.string(),
                      v.path.string());
    v.camera = cam->second;
    v.R = im.q.normalized().toRotationMatrix();
    v.t = im.t;
    views.push_back(v);
    models.insert(v.camera.name);
  }
  for (const PosedView& v : views)
    if (v.camera.width != views[0].camera.width || v.camera.height != views[0].camera.height)
      ThrowInputError("{}: views of {}x{} and {}x{} pixels; drlf needs views of one size",
                      folder.string(), views[0].camera.width, views[0].camera.height,
                      v.camera.width, v.camera.height);
  LightField lf = MakePosedLightField(views, options, "colmap");
  lf.depth_range = DepthRangeOfPoints(lf, model.points);
  LightFieldProvenance& p = lf.provenance;
  const std::string where = fs::relative(*dir, folder, ec).string();
  const std::string suffix = text ? "txt" : "bin";
  p.positions = {Origin::kConfig, fmt::format("COLMAP {}/images.{}", where, suffix)};
  std::string names;
  for (const auto& m : models) names += (names.empty() ? "" : ", ") + m;
  p.intrinsics = {Origin::kConfig,
                  fmt::format("COLMAP {}/cameras.{} ({}; distorted views resampled to pinholes)",
                              where, suffix, names)};
  if (lf.depth_range)
    p.disparity_range = {Origin::kConfig,
                         fmt::format("COLMAP points3D.{}: 2nd to 98th percentile of {} points' "
                                     "distances from the camera surface",
                                     suffix, model.points.size())};
  return lf;
}

// ---- Pose lists (airborne optical sectioning's poses.json)

namespace {

double JsonNumber(const Json& v, const std::string& where) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = internal::Trim(v.get<std::string>());
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    if (!s.empty() && end == s.c_str() + s.size()) return d;
  }
  ThrowInputError("{}: expected a number, got {}", where, v.dump());
}

// The pose list of a folder: the JSON file given, or the one JSON file in folder/poses/ or folder.
fs::path PoseListFile(const fs::path& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return path;
  for (const fs::path& dir : {path / "poses", path}) {
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (internal::Lower(e.path().extension().string()) == ".json" && e.is_regular_file(ec))
        found.push_back(e.path());
    if (found.size() == 1) return found[0];
    if (found.size() > 1)
      ThrowInputError("{}: several pose lists ({} and {}); give the one to open", dir.string(),
                      found[0].filename().string(), found[1].filename().string());
  }
  ThrowInputError("{}: no pose list (poses/*.json)", path.string());
}

}  // namespace

bool IsPoseList(const fs::path& json_file) {
  std::ifstream in(json_file);
  char head[4096] = {};
  in.read(head, sizeof(head) - 1);
  const std::string s(head);
  return s.find("\"images\"") != std::string::npos && s.find("\"M3x4\"") != std::string::npos;
}

LightField LoadPoseList(const fs::path& path, const LoadOptions& options) {
  const fs::path file = PoseListFile(path);
  const Json doc = ReadJsonFile(file);
  const std::string where = file.string();
  if (!doc.is_object() || !doc.contains("images") || !doc["images"].is_array() ||
      doc["images"].empty())
    ThrowInputError("{}: expected {{\"images\": [{{\"imagefile\": ..., \"M3x4\": ...}}, ...]}}",
                    where);
  if (!options.fov_deg)
    ThrowParameterError("data_cameras.fov_deg",
                        "{} states no field of view: give the cameras' field of view in degrees",
                        where);
  const double fov = *options.fov_deg;
  if (!(fov > 0 && fov < 180))
    ThrowParameterError("data_cameras.fov_deg",
                        "expected a field of view in (0, 180) degrees, got {}", fov);
  // The images: beside the poses' folder (folder/images), else beside the file.
  const fs::path root = file.parent_path().filename() == "poses" ? file.parent_path().parent_path()
                                                                 : file.parent_path();
  std::error_code ec;
  const fs::path images_dir = fs::is_directory(root / "images", ec) ? root / "images" : root;
  std::map<std::string, fs::path> by_stem;
  for (const fs::path& p : internal::ListImageFiles(images_dir)) by_stem[p.stem().string()] = p;
  std::vector<PosedView> views;
  int renamed = 0;
  std::string example;
  for (size_t i = 0; i < doc["images"].size(); ++i) {
    const Json& e = doc["images"][i];
    const std::string at = fmt::format("{} images[{}]", where, i);
    if (!e.is_object() || !e.contains("imagefile") || !e["imagefile"].is_string() ||
        !e.contains("M3x4") || !e["M3x4"].is_array() || e["M3x4"].size() != 3)
      ThrowInputError("{}: expected \"imagefile\" and a 3x4 \"M3x4\"", at);
    const std::string name = e["imagefile"].get<std::string>();
    Mat34 M;
    for (int r = 0; r < 3; ++r) {
      const Json& row = e["M3x4"][r];
      if (!row.is_array() || row.size() != 4)
        ThrowInputError("{}: M3x4 row {} is not 4 numbers", at, r);
      for (int c = 0; c < 4; ++c) M(r, c) = JsonNumber(row[c], fmt::format("{} M3x4", at));
    }
    PosedView v;
    fs::path exact = images_dir / fs::path(name).filename();
    if (fs::is_regular_file(exact, ec)) {
      v.path = exact;
    } else {
      const auto it = by_stem.find(fs::path(name).stem().string());
      if (it == by_stem.end())
        ThrowInputError("{}: missing view {} (nor any image named {}.*)", at, exact.string(),
                        fs::path(name).stem().string());
      v.path = it->second;
      if (renamed++ == 0) example = name + " as " + it->second.filename().string();
    }
    // World to camera in OpenCV's axes (the header's note says how that was checked).
    v.R = M.leftCols<3>();
    v.t = M.col(3);
    if (std::abs(v.R.determinant() - 1) > 1e-3)
      ThrowInputError("{}: M3x4's rotation is not a rotation", at);
    views.push_back(v);
  }
  if (renamed > 0)
    DRLF_LOG_WARN(
        "{}: {} image file(s) named with another extension than on disk, matched by "
        "stem (e.g. {})",
        where, renamed, example);
  const ImageSpecInfo first = ReadImageSpec(views[0].path);
  const double f = 0.5 * first.width / std::tan(0.5 * fov * kPi / 180.0);
  for (PosedView& v : views) {
    v.camera.width = first.width;
    v.camera.height = first.height;
    v.camera.fx = v.camera.fy = f;
    v.camera.cx = 0.5 * (first.width - 1);
    v.camera.cy = 0.5 * (first.height - 1);
  }
  LightField lf = MakePosedLightField(views, options, "poses");
  LightFieldProvenance& p = lf.provenance;
  p.positions = {Origin::kConfig,
                 fmt::format("{} M3x4 (world to camera, OpenCV's axes)", file.filename().string())};
  p.intrinsics = {Origin::kGiven, fmt::format("a {:g} degree field of view across {} pixels: "
                                              "f = {:.6g} px, principal point at the centre",
                                              fov, first.width, f)};
  p.notes.push_back(
      "a pose list states no depth range; the focus range is a guess from the "
      "cameras' spread");
  return lf;
}

}  // namespace drlf
