// Posed captures (LLFF, COLMAP text and binary, pose lists): files written here as each format's
// tools write them (FORMATS.md: LLFF's axes down, right, backwards; COLMAP's world-to-camera
// quaternions and half-integer pixel centres; the pose list's world-to-camera matrices),
// from cameras off any grid: jittered centres, each turned by a few degrees. The loaders must give
// back each camera's projection (every world point to the same pixel, to 1e-6 pixels), the depth
// range the files state, and a renderable light field; distorted COLMAP views must come back
// undistorted; bad files are refused naming them.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <xtensor/xarray.hpp>
#include <xtensor/xnpy.hpp>

#include "drlf/focal/focal_surface.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/json_reader.h"
#include "drlf/lightfield/lightfield_testing.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/render/desired_camera.h"
#include "drlf/render/render.h"
#include "drlf/synth/synth_testing.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/log_capture.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {
namespace fs = std::filesystem;

constexpr int kViews = 7, kW = 48, kH = 36;
constexpr double kF = 40;  // pixels

struct Posed {
  std::vector<Mat3> R;  // world to camera (OpenCV's frame)
  std::vector<Vec3> t;
  std::vector<Image> images;
  Mat3 K;
};

// Seven cameras about 1 unit apart on a wobbly plane, each turned by up to 4 degrees, looking
// towards +z at the sample's scene; their views are the scene rendered from them (exact).
const Posed& Truth() {
  static const Posed p = [] {
    const SyntheticLightField s = testing::MakeSample(2, 2, kW, kH, 1);
    Posed out;
    out.K << kF, 0, 0.5 * (kW - 1), 0, kF, 0.5 * (kH - 1), 0, 0, 1;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < kViews; ++i) {
      const Vec3 centre(1.0 * (i % 4) - 1.5 + 0.3 * u(rng), 1.0 * (i / 4) - 0.5 + 0.3 * u(rng),
                        0.1 * u(rng));
      const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
      const Mat3 cam_to_world = Eigen::AngleAxisd(Radians(4 * u(rng)), axis).toRotationMatrix();
      out.R.push_back(cam_to_world.transpose());
      out.t.push_back(-cam_to_world.transpose() * centre);
      const Projection P = Projection::FromKRt(out.K, out.R.back(), out.t.back());
      out.images.push_back(s.scene.RenderView(P, kW, kH, 1));
    }
    return out;
  }();
  return p;
}

std::string ImageName(int i) { return fmt::format("img_{:03d}.png", i); }

void WriteImages(const fs::path& dir, const std::string& ext = ".png") {
  fs::create_directories(dir);
  for (int i = 0; i < kViews; ++i)
    WriteImage(dir / fs::path(ImageName(i)).replace_extension(ext), Truth().images[i]);
}

// Every camera of lf projects random world points in front of it where the truth's camera i
// does.
void ExpectTheTruthsCameras(const LightField& lf) {
  ASSERT_EQ(lf.size(), static_cast<size_t>(kViews));
  EXPECT_FALSE(lf.grid());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3), z(5, 60);
  for (int i = 0; i < kViews; ++i) {
    const Projection truth = Projection::FromKRt(Truth().K, Truth().R[i], Truth().t[i]);
    const Projection& mine = lf.camera(i).projection;
    EXPECT_LT((mine.centre() - truth.centre()).norm(), 1e-9) << i;
    for (int k = 0; k < 20; ++k) {
      const Vec3 p(u(rng), u(rng), z(rng));
      const Vec2 a = *mine.Project(p), b = *truth.Project(p);
      EXPECT_LT((a - b).norm(), 1e-6) << "camera " << i << " point " << p.transpose();
    }
    EXPECT_EQ(lf.camera(i).image.width(), kW);
  }
}

// A render of lf from between its cameras, focused at depth 20: finite, and the same picture as
// the truth's cameras give.
void ExpectRenders(const LightField& lf) {
  // The truth's projections with lf's own views (the same 8-bit codes): only the geometry differs.
  std::vector<DataCamera> cams;
  for (int i = 0; i < kViews; ++i) {
    DataCamera c;
    c.image = lf.camera(i).image;
    c.projection = Projection::FromKRt(Truth().K, Truth().R[i], Truth().t[i]);
    cams.push_back(std::move(c));
  }
  const LightField truth(std::move(cams), std::nullopt, lf.surface());
  const DesiredCamera camera(
      Projection::FromKRt(Truth().K, Mat3::Identity(), -Vec3(0.2, 0.1, -0.5)), kW, kH);
  RenderSettings settings;
  settings.focal = FocalPlane::ParallelToSurface(lf.surface(), 20);
  settings.aperture = Aperture(ApertureShape::kGaussian, 3);
  const Image a = RenderRayTraced(lf, camera, settings).color;
  RenderSettings same = settings;
  same.focal = FocalPlane::ParallelToSurface(truth.surface(), 20);
  const Image b = RenderRayTraced(truth, camera, same).color;
  double worst = 0;
  for (size_t k = 0; k < a.num_values(); ++k) {
    ASSERT_TRUE(std::isfinite(a.data<float>()[k]));
    worst = std::max<double>(worst, std::abs(a.data<float>()[k] - b.data<float>()[k]));
  }
  // Both sample 8-bit codes of the same views at the same positions.
  EXPECT_LT(worst, 1e-4);
}

// ---- LLFF

void WriteLlff(const fs::path& dir, const std::string& images = "images", double scale = 1) {
  xt::xarray<double> a = xt::zeros<double>({static_cast<size_t>(kViews), size_t{17}});
  for (int i = 0; i < kViews; ++i) {
    const Mat3 c2w = Truth().R[i].transpose();  // columns right, down, forward
    const Vec3 centre = -c2w * Truth().t[i];
    Mat3 llff;  // columns down, right, backwards
    llff.col(0) = c2w.col(1);
    llff.col(1) = c2w.col(0);
    llff.col(2) = -c2w.col(2);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a(i, r * 5 + c) = llff(r, c);
      a(i, r * 5 + 3) = centre[r];
    }
    // hwf of the full-size images (the folder used may be downscaled by 1 / scale).
    a(i, 4) = kH / scale;
    a(i, 9) = kW / scale;
    a(i, 14) = kF / scale;
    a(i, 15) = 8 + i;  // near
    a(i, 16) = 50;     // far
  }
  fs::create_directories(dir);
  xt::dump_npy((dir / "poses_bounds.npy").string(), a);
  WriteImages(dir / images);
}

TEST(PosedLoaders, LlffGivesBackEveryCameraAndItsBounds) {
  testing::TempDir tmp;
  WriteLlff(tmp.path() / "llff");
  const LightField lf = LoadLightField(tmp.path() / "llff", testing::Quiet());
  EXPECT_EQ(lf.source_format(), "llff");
  ExpectTheTruthsCameras(lf);
  ASSERT_TRUE(lf.depth_range);
  EXPECT_EQ(lf.depth_range->first, 8);
  EXPECT_EQ(lf.depth_range->second, 50);
  EXPECT_EQ(lf.provenance.positions.origin, Origin::kConfig);
  ExpectRenders(lf);
}

TEST(PosedLoaders, LlffScalesTheIntrinsicsToTheFolderUsed) {
  // The poses state the full-size images (4x these); images_4 holds the views.
  testing::TempDir tmp;
  WriteLlff(tmp.path() / "llff", "images_4", 0.25);
  const LightField lf = LoadLightField(tmp.path() / "llff", testing::Quiet());
  ExpectTheTruthsCameras(lf);
  EXPECT_NE(lf.provenance.intrinsics.detail.find("images_4"), std::string::npos)
      << lf.provenance.intrinsics.detail;
  LoadOptions o = testing::Quiet();
  o.downscale = 8;
  EXPECT_THROW(LoadLightField(tmp.path() / "llff", o), InputError);
}

TEST(PosedLoaders, LlffRefusesACountMismatchAndABadArray) {
  testing::TempDir tmp;
  WriteLlff(tmp.path() / "llff");
  fs::remove(tmp.path() / "llff" / "images" / ImageName(3));
  try {
    LoadLightField(tmp.path() / "llff", testing::Quiet());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("7 poses in poses_bounds.npy but 6 images"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(tmp.path() / "llff" / "poses_bounds.npy") << "not numpy";
  try {
    LoadLightField(tmp.path() / "llff", testing::Quiet());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poses_bounds.npy"), std::string::npos) << e.what();
  }
}

// ---- COLMAP

Eigen::Quaterniond Quaternion(const Mat3& R) { return Eigen::Quaterniond(R).normalized(); }

// cameras, images and points3D as COLMAP's model_converter writes them as text. model: "PINHOLE"
// or "SIMPLE_RADIAL" (with k).
void WriteColmapText(const fs::path& dir, const std::string& model = "PINHOLE", double k = 0) {
  const fs::path sparse = dir / "sparse" / "0";
  fs::create_directories(sparse);
  const Mat3& K = Truth().K;
  {
    std::ofstream c(sparse / "cameras.txt");
    c << "# Camera list with one line of data per camera:\n#   CAMERA_ID, MODEL, WIDTH, HEIGHT, "
         "PARAMS[]\n# Number of cameras: 1\n";
    if (model == "PINHOLE")
      c << fmt::format("1 PINHOLE {} {} {:.17g} {:.17g} {:.17g} {:.17g}\n", kW, kH, K(0, 0),
                       K(1, 1), K(0, 2) + 0.5, K(1, 2) + 0.5);
    else
      c << fmt::format("1 {} {} {} {:.17g} {:.17g} {:.17g} {:.17g}\n", model, kW, kH, K(0, 0),
                       K(0, 2) + 0.5, K(1, 2) + 0.5, k);
  }
  {
    std::ofstream im(sparse / "images.txt");
    im << "# Image list with two lines of data per image:\n";
    // COLMAP orders them by id, not by name: written backwards here.
    for (int i = kViews - 1; i >= 0; --i) {
      const Eigen::Quaterniond q = Quaternion(Truth().R[i]);
      const Vec3& t = Truth().t[i];
      im << fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} 1 {}\n",
                        kViews - i, q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z(), ImageName(i));
      im << (i % 2 ? "10.5 20.5 -1 30.5 5.5 3\n" : "\n");  // the points line, empty or not
    }
  }
  std::ofstream pts(sparse / "points3D.txt");
  pts << "# 3D point list\n";
  for (int k2 = 0; k2 <= 100; ++k2)
    pts << fmt::format("{} 0.1 -0.2 {} 128 128 128 0.5 1 0\n", k2 + 1, 10 + 0.3 * k2);
}

template <typename T>
void Put(std::ofstream& out, T v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

// The same model in COLMAP's binary layout (read_write_model.py).
void WriteColmapBinary(const fs::path& dir) {
  const fs::path sparse = dir / "sparse" / "0";
  fs::create_directories(sparse);
  const Mat3& K = Truth().K;
  {
    std::ofstream c(sparse / "cameras.bin", std::ios::binary);
    Put<uint64_t>(c, 1);
    Put<uint32_t>(c, 1);
    Put<int32_t>(c, 1);  // PINHOLE
    Put<uint64_t>(c, kW);
    Put<uint64_t>(c, kH);
    for (double v : {K(0, 0), K(1, 1), K(0, 2) + 0.5, K(1, 2) + 0.5}) Put<double>(c, v);
  }
  {
    std::ofstream im(sparse / "images.bin", std::ios::binary);
    Put<uint64_t>(im, kViews);
    for (int i = 0; i < kViews; ++i) {
      Put<uint32_t>(im, i + 1);
      const Eigen::Quaterniond q = Quaternion(Truth().R[i]);
      for (double v : {q.w(), q.x(), q.y(), q.z()}) Put<double>(im, v);
      for (int k = 0; k < 3; ++k) Put<double>(im, Truth().t[i][k]);
      Put<uint32_t>(im, 1);
      const std::string name = ImageName(i);
      im.write(name.c_str(), static_cast<std::streamsize>(name.size() + 1));
      Put<uint64_t>(im, 1);  // one 2-D point
      Put<double>(im, 3.5);
      Put<double>(im, 4.5);
      Put<uint64_t>(im, 1);
    }
  }
  std::ofstream pts(sparse / "points3D.bin", std::ios::binary);
  Put<uint64_t>(pts, 101);
  for (int k = 0; k <= 100; ++k) {
    Put<uint64_t>(pts, k + 1);
    for (double v : {0.1, -0.2, 10 + 0.3 * k}) Put<double>(pts, v);
    for (int c = 0; c < 3; ++c) Put<uint8_t>(pts, 128);
    Put<double>(pts, 0.5);
    Put<uint64_t>(pts, 1);
    Put<uint32_t>(pts, 1);
    Put<uint32_t>(pts, 0);
  }
}

void ExpectColmapDepthRange(const LightField& lf) {
  // The points' distances from the fitted surface, 2nd to 98th percentile: about 10.6 and 39.4
  // (the surface is within 0.2 of z = 0 and nearly parallel to it).
  ASSERT_TRUE(lf.depth_range);
  EXPECT_NEAR(lf.depth_range->first, 10.6, 0.5);
  EXPECT_NEAR(lf.depth_range->second, 39.4, 0.5);
}

TEST(PosedLoaders, ColmapTextGivesBackEveryCameraInNameOrder) {
  testing::TempDir tmp;
  WriteColmapText(tmp.path() / "colmap");
  WriteImages(tmp.path() / "colmap" / "images");
  const LightField lf = LoadLightField(tmp.path() / "colmap", testing::Quiet());
  EXPECT_EQ(lf.source_format(), "colmap");
  ExpectTheTruthsCameras(lf);
  ExpectColmapDepthRange(lf);
  ExpectRenders(lf);
}

TEST(PosedLoaders, ColmapBinaryGivesBackEveryCamera) {
  testing::TempDir tmp;
  WriteColmapBinary(tmp.path() / "colmap");
  WriteImages(tmp.path() / "colmap" / "images");
  const LightField lf = LoadLightField(tmp.path() / "colmap", testing::Quiet());
  ExpectTheTruthsCameras(lf);
  ExpectColmapDepthRange(lf);
}

TEST(PosedLoaders, ColmapSimpleRadialViewsComeBackUndistorted) {
  // Views distorted as a SIMPLE_RADIAL camera with k = 0.3 sees them (each distorted pixel q
  // holds the ideal view at p with Distort(p) = q): the loader's pinhole views must match the
  // ideal ones away from the edges, far better than the distorted views do.
  constexpr double k = 0.3;
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "colmap";
  WriteColmapText(dir, "SIMPLE_RADIAL", k);
  fs::create_directories(dir / "images");
  const Mat3& K = Truth().K;
  const auto ideal_of = [&](double qx, double qy) {
    // Invert q = p (1 + k r^2) in normalised coordinates by fixed-point iteration.
    const double ux = (qx - K(0, 2)) / kF, uy = (qy - K(1, 2)) / kF;
    double px = ux, py = uy;
    for (int it = 0; it < 50; ++it) {
      const double s = 1 + k * (px * px + py * py);
      px = ux / s;
      py = uy / s;
    }
    return Vec2(px * kF + K(0, 2), py * kF + K(1, 2));
  };
  // The ideal views: smooth patterns, evaluated exactly wherever the distortion asks.
  const auto pattern = [](int i, int c, double x, double y) {
    return 0.5 + 0.4 * std::sin(0.31 * x + 0.7 * c + i) * std::cos(0.27 * y - 0.4 * c);
  };
  std::vector<Image> distorted;
  for (int i = 0; i < kViews; ++i) {
    Image d(kW, kH, 3);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const Vec2 p = ideal_of(x, y);
        for (int c = 0; c < 3; ++c) d.at(x, y, c) = static_cast<float>(pattern(i, c, p.x(), p.y()));
      }
    WriteImage(dir / "images" / fs::path(ImageName(i)).replace_extension(".exr"), d);
    distorted.push_back(std::move(d));
  }
  // The images' names in the model say .png: rewrite them to the .exr written.
  {
    std::ifstream in(dir / "sparse" / "0" / "images.txt");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (size_t at; (at = text.find(".png")) != std::string::npos;) text.replace(at, 4, ".exr");
    std::ofstream(dir / "sparse" / "0" / "images.txt") << text;
  }
  const LightField lf = LoadLightField(dir, testing::Quiet());
  ExpectTheTruthsCameras(lf);
  double err_loaded = 0, err_distorted = 0;
  int n = 0;
  for (int i = 0; i < kViews; ++i) {
    const Image loaded = lf.camera(i).image.ToLinearFloat();
    for (int y = 4; y < kH - 4; ++y)
      for (int x = 4; x < kW - 4; ++x)
        for (int c = 0; c < 3; ++c) {
          err_loaded += std::pow(loaded.at(x, y, c) - pattern(i, c, x, y), 2);
          err_distorted += std::pow(distorted[i].at(x, y, c) - pattern(i, c, x, y), 2);
          ++n;
        }
  }
  const double psnr_loaded = 10 * std::log10(n / err_loaded);
  const double psnr_distorted = 10 * std::log10(n / err_distorted);
  std::printf("undistorted views: %.1f dB against the ideal ones (distorted: %.1f dB)\n",
              psnr_loaded, psnr_distorted);
  EXPECT_GT(psnr_loaded, 40);
  EXPECT_GT(psnr_loaded, psnr_distorted + 15);
}

TEST(PosedLoaders, ColmapRefusesModelsItCannotUndistortAndMissingViews) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "colmap";
  WriteColmapText(dir, "FULL_OPENCV");
  WriteImages(dir / "images");
  try {
    LoadLightField(dir, testing::Quiet());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera model FULL_OPENCV is not supported"),
              std::string::npos)
        << e.what();
  }
  WriteColmapText(dir);
  fs::remove(dir / "images" / ImageName(2));
  try {
    LoadLightField(dir, testing::Quiet());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing view"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(ImageName(2)), std::string::npos) << e.what();
  }
  // A truncated binary model.
  const fs::path bin = tmp.path() / "bin";
  WriteColmapBinary(bin);
  WriteImages(bin / "images");
  fs::resize_file(bin / "sparse" / "0" / "images.bin", 100);
  EXPECT_THROW(LoadLightField(bin, testing::Quiet()), InputError);
}

// ---- Pose lists

void WritePoseList(const fs::path& dir) {
  Json images = Json::array();
  for (int i = 0; i < kViews; ++i) {
    // World to camera, in OpenCV's axes (as the aos sample's files are read; posed.cc).
    const Mat3& R = Truth().R[i];
    const Vec3& t = Truth().t[i];
    Json m = Json::array();
    for (int r = 0; r < 3; ++r) {
      Json row = Json::array();
      for (int c = 0; c < 4; ++c) {
        const double v = c < 3 ? R(r, c) : t[r];
        if (i % 2)
          row.push_back(fmt::format("{:.17g}", v));  // numbers written as strings
        else
          row.push_back(v);
      }
      m.push_back(row);
    }
    // The list names .tiff files; .png ones are on disk.
    images.push_back(
        {{"imagefile", fs::path(ImageName(i)).replace_extension(".tiff").string()}, {"M3x4", m}});
  }
  fs::create_directories(dir / "poses");
  std::ofstream(dir / "poses" / "poses.json") << Json{{"images", images}}.dump(1);
  WriteImages(dir / "images");
}

TEST(PosedLoaders, APoseListWithItsFieldOfViewGivesBackEveryCamera) {
  testing::TempDir tmp;
  WritePoseList(tmp.path() / "flight");
  LoadOptions o = testing::Quiet();
  o.fov_deg = 2 * std::atan(0.5 * kW / kF) * 180 / kPi;
  testing::LogCapture log;
  const LightField lf = LoadLightField(tmp.path() / "flight", o);
  EXPECT_EQ(lf.source_format(), "poses");
  ExpectTheTruthsCameras(lf);
  EXPECT_NE(log.str().find("matched by stem"), std::string::npos) << log.str();
  ExpectRenders(lf);
  // The file itself opens the same.
  EXPECT_EQ(LoadLightField(tmp.path() / "flight" / "poses" / "poses.json", o).size(),
            static_cast<size_t>(kViews));
  // Without the field of view: a ParameterError naming it.
  try {
    LoadLightField(tmp.path() / "flight", testing::Quiet());
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "data_cameras.fov_deg");
  }
  o.fov_deg = 180;
  EXPECT_THROW(LoadLightField(tmp.path() / "flight", o), ParameterError);
}

TEST(PosedLoaders, TheDroneSampleOpensAsALineOfCamerasFacingTheGround) {
  // ../shared/data/aos-conifer-10: two drones' ten views in a line about 1.2 units apart, looking
  // down; its pose list states no field of view (the project's notebooks use 50 degrees).
  DRLF_REQUIRE_SHARED_DATA(dir, "aos-conifer-10");
  LoadOptions o = testing::Quiet();
  o.fov_deg = 50;
  testing::LogCapture log;
  const LightField lf = LoadLightField(dir, o);
  EXPECT_EQ(lf.source_format(), "poses");
  EXPECT_EQ(lf.size(), 10u);
  EXPECT_FALSE(lf.grid());
  EXPECT_EQ(lf.width(), 1024);
  // The surface holds the line and faces the views: its normal is within a few degrees of every
  // camera's viewing direction, and the spacing is the cameras' (about 1.2).
  for (const DataCamera& c : lf.cameras())
    EXPECT_GT(lf.surface().normal().dot(c.projection.forward()), std::cos(Radians(12))) << c.name;
  EXPECT_NEAR(lf.surface().s_axis().norm(), 1.2, 0.1);
  // (s, t) run along the line: the cameras' t stays within a tenth of a spacing of the line.
  for (const DataCamera& c : lf.cameras()) EXPECT_LT(std::abs(c.st.y()), 0.15) << c.name;
  EXPECT_EQ(log.str().find("away from the camera surface"), std::string::npos) << log.str();
  // The views named .JPG are on disk as named: no renaming.
  EXPECT_EQ(log.str().find("matched by stem"), std::string::npos) << log.str();
}

}  // namespace
}  // namespace drlf
