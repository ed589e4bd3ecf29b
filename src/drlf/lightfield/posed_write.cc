// Writers of posed captures (loaders.h): LLFF's poses_bounds.npy and COLMAP's text model, in
// the conventions the loaders in posed.cc read (FORMATS.md "Posed captures"):
// - LLFF's camera-to-world columns are (down, right, backwards): drlf's (right, down, forward)
//   columns become (column 1, column 0, -column 2); hwf is the views' height, width and focal
//   length in pixels;
// - COLMAP stores world-to-camera (R, t) in OpenCV's axes, as drlf does, with the rotation as a
//   unit quaternion (w, x, y, z) and pixel centres at half-integers (the principal point + 0.5).

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <xtensor/xarray.hpp>
#include <xtensor/xnpy.hpp>

#include "drlf/image/color.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/util/error.h"

namespace drlf {
namespace fs = std::filesystem;
namespace {

struct Pinhole {
  double fx, fy, cx, cy;
  Mat3 R;
  Vec3 t;
};

// Camera i's pinhole and pose; InputError for skew (no pinhole of COLMAP's or LLFF's kind).
Pinhole PinholeOf(const LightField& lf, size_t i) {
  Mat3 K, R;
  Vec3 t;
  lf.camera(i).projection.Decompose(&K, &R, &t);
  if (std::abs(K(0, 1)) > 1e-9 * K(0, 0) || R.determinant() < 0)
    ThrowInputError("{}: the camera is not a pinhole without skew; it has no LLFF or COLMAP form",
                    lf.camera(i).name);
  return {K(0, 0), K(1, 1), K(0, 2), K(1, 2), R, t};
}

void CheckCount(const LightField& lf, size_t n, const char* what) {
  if (n != lf.size())
    ThrowInvalidArgument("posed writer: {} {} for {} cameras", n, what, lf.size());
}

std::ofstream OpenText(const fs::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) ThrowInputError("{}: cannot write file", path.string());
  return out;
}

void CloseText(std::ofstream& out, const fs::path& path) {
  out.close();
  if (!out) ThrowInputError("{}: cannot write file", path.string());
}

}  // namespace

void WriteLlffPoses(const LightField& lf, const fs::path& folder,
                    const std::vector<std::pair<double, double>>& bounds) {
  CheckCount(lf, bounds.size(), "bounds");
  const size_t n = lf.size();
  xt::xarray<double> a = xt::zeros<double>({n, size_t{17}});
  const double w = lf.width(), h = lf.height();
  for (size_t i = 0; i < n; ++i) {
    const Pinhole p = PinholeOf(lf, i);
    if (std::abs(p.fx - p.fy) > 1e-9 * p.fx || std::abs(p.cx - 0.5 * (w - 1)) > 1e-6 ||
        std::abs(p.cy - 0.5 * (h - 1)) > 1e-6)
      ThrowInputError(
          "{}: LLFF's poses need square pixels and the principal point at the image centre",
          lf.camera(i).name);
    const Mat3 c2w = p.R.transpose();  // columns right, down, forward
    const Vec3 centre = -c2w * p.t;
    Mat3 llff;  // columns down, right, backwards
    llff.col(0) = c2w.col(1);
    llff.col(1) = c2w.col(0);
    llff.col(2) = -c2w.col(2);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a(i, r * 5 + c) = llff(r, c);
      a(i, r * 5 + 3) = centre[r];
    }
    a(i, 4) = h;
    a(i, 9) = w;
    a(i, 14) = p.fx;
    a(i, 15) = bounds[i].first;
    a(i, 16) = bounds[i].second;
  }
  try {
    xt::dump_npy((folder / "poses_bounds.npy").string(), a);
  } catch (const std::exception& e) {
    ThrowInputError("{}: cannot write ({})", (folder / "poses_bounds.npy").string(), e.what());
  }
}

void WriteColmapText(const LightField& lf, const fs::path& folder,
                     const std::vector<std::string>& image_names, const std::vector<Vec3>& points,
                     const std::vector<Vec3f>& colours) {
  CheckCount(lf, image_names.size(), "image names");
  if (colours.size() != points.size())
    ThrowInvalidArgument("WriteColmapText: {} colours for {} points", colours.size(),
                         points.size());
  const fs::path dir = folder / "sparse" / "0";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) ThrowInputError("{}: cannot make the folder: {}", dir.string(), ec.message());
  // One camera per distinct intrinsics, in order of first use.
  std::map<std::array<double, 4>, int> camera_ids;
  std::vector<int> camera_of(lf.size());
  std::vector<Pinhole> pinholes;
  for (size_t i = 0; i < lf.size(); ++i) {
    pinholes.push_back(PinholeOf(lf, i));
    const Pinhole& p = pinholes.back();
    const std::array<double, 4> key{p.fx, p.fy, p.cx, p.cy};
    camera_of[i] = camera_ids.emplace(key, static_cast<int>(camera_ids.size()) + 1).first->second;
  }
  const fs::path cameras = dir / "cameras.txt", images = dir / "images.txt",
                 points3d = dir / "points3D.txt";
  std::ofstream out = OpenText(cameras);
  out << "# Camera list with one line of data per camera:\n"
         "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
      << fmt::format("# Number of cameras: {}\n", camera_ids.size());
  for (const auto& [key, id] : camera_ids)
    out << fmt::format("{} PINHOLE {} {} {:.17g} {:.17g} {:.17g} {:.17g}\n", id, lf.width(),
                       lf.height(), key[0], key[1], key[2] + 0.5, key[3] + 0.5);
  CloseText(out, cameras);
  out = OpenText(images);
  out << "# Image list with two lines of data per image:\n"
         "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
         "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
      << fmt::format("# Number of images: {}\n", lf.size());
  for (size_t i = 0; i < lf.size(); ++i) {
    const Pinhole& p = pinholes[i];
    const Eigen::Quaterniond q(p.R);
    out << fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} {}\n\n",
                       i + 1, q.w(), q.x(), q.y(), q.z(), p.t.x(), p.t.y(), p.t.z(), camera_of[i],
                       image_names[i]);
  }
  CloseText(out, images);
  out = OpenText(points3d);
  out << "# 3D point list with one line of data per point:\n"
         "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
      << fmt::format("# Number of points: {}\n", points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& x = points[i];
    int rgb[3];
    for (int c = 0; c < 3; ++c) rgb[c] = EncodeToCode(colours[i][c], ColorEncoding::kSRGB, 255);
    out << fmt::format("{} {:.9g} {:.9g} {:.9g} {} {} {} 0\n", i + 1, x.x(), x.y(), x.z(), rgb[0],
                       rgb[1], rgb[2]);
  }
  CloseText(out, points3d);
}

}  // namespace drlf
