// The formats people keep light fields in, each rebuilt from the built-in sample (a 5x5 grid of
// 48x36 views): file names and cfgs written as each format's tools write them. Each test checks
// the grid, spacing and calibration the loader recovers against the sample's truth, and that a
// render of the loaded set equals the render of the sample's own manifest.
//
// Tolerance of the render comparisons: both sides sample the same 8-bit codes (PNG is lossless, the
// HDF5 file holds the codes themselves) at the same pixel positions: with the desired camera
// sharing the data cameras' intrinsics and a plane focused by disparity, the position a data
// camera is sampled at is the desired pixel plus disparity times the camera offset in spacings,
// whatever the focal length or metric scale the format states. What differs is only the rounding
// of the fitted geometry (camera surface, disparity model), about 1e-12 of a pixel, so renders
// agree to float precision; kRenderTolerance (1e-4 in linear light, a third of the step of 3e-4
// between the two darkest 8-bit codes) allows that and nothing more. Measured: every comparison
// below differs by at most 6e-8 (one float ulp near 1), while moving the reference's desired camera
// by 0.05 camera spacings changes the renders by 0.025 to 0.07, and rendering the reference with
// all its cameras instead of a subset's by 0.19 to 0.66: a camera placed off, a wrong grid order, a
// flipped axis or a counted ground-truth file fails by orders of magnitude.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "drlf/focal/focal_surface.h"
#include "drlf/image/image_io.h"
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

constexpr double kRenderTolerance = 1e-4;
constexpr int kN = 5;                           // the sample's grid: 5x5 cameras
constexpr int kW = 48, kH = 36;                 // of 48x36 pixels
constexpr double kLensMm = 30, kSensorMm = 36;  // f = 30 / 36 * 48 = 40 px
constexpr double kFocalPx = kLensMm / kSensorMm * kW;

using testing::Quiet;

// The sample, with a field of view that makes f = lens / sensor x width as the names state it.
const SyntheticLightField& Sample() {
  static const SyntheticLightField s = [] {
    SyntheticOptions o = testing::SampleOptions(kN, kN, kW, kH, 1);
    o.fov_deg = 2.0 * std::atan(0.5 * kSensorMm / kLensMm) * 180.0 / M_PI;
    return MakeSyntheticLightField(o);
  }();
  return s;
}

const Image& View(int r, int c) { return Sample().lf.camera(Sample().lf.CameraAt(r, c)).image; }

// The sample as drlf writes it (the reference every format is compared with), loaded back.
const LightField& Reference() {
  static testing::TempDir tmp;
  static const LightField lf = [] {
    WriteManifestFolder(Sample().lf, tmp.path() / "sample");
    return LoadLightField(tmp.path() / "sample", Quiet());
  }();
  return lf;
}

using testing::LogCapture;

// Renders lf from a desired camera with the intrinsics of data camera (row, col), placed `offset`
// camera spacings from it along s and t, focused on the plane of disparity d (pixels per spacing),
// through a tent aperture `width` spacings wide.
Image RenderNear(const LightField& lf, int row, int col, const Vec2& offset, double d, double width,
                 std::vector<uint8_t> excluded = {}) {
  const int i = lf.CameraAt(row, col);
  EXPECT_GE(i, 0) << "no camera (" << row << ", " << col << ")";
  const DataCamera& ref = lf.camera(std::max(i, 0));
  Mat3 K, R;
  Vec3 t;
  ref.projection.Decompose(&K, &R, &t);
  const Vec3 centre =
      ref.centre() + offset.x() * lf.surface().s_axis() + offset.y() * lf.surface().t_axis();
  const DesiredCamera camera(Projection::FromKRt(K, R, -R * centre), lf.width(), lf.height());
  RenderSettings settings;
  settings.focal = FocalPlane::AtDisparity(lf, d);
  settings.aperture = Aperture(ApertureShape::kTent, width);
  settings.excluded = std::move(excluded);
  return RenderRayTraced(lf, camera, settings).color;
}

double MaxDifference(const Image& a, const Image& b) {
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.height(), b.height());
  double m = 0;
  for (size_t i = 0; i < a.num_values() && i < b.num_values(); ++i)
    m = std::max<double>(m, std::abs(a.data<float>()[i] - b.data<float>()[i]));
  return m;
}

// Mask of the reference's cameras left out: those for which keep(row, col) is false.
template <typename Keep>
std::vector<uint8_t> ExcludeUnless(Keep keep) {
  const LightField& ref = Reference();
  std::vector<uint8_t> e(ref.size(), 0);
  for (size_t i = 0; i < ref.size(); ++i)
    e[i] = !keep(ref.camera(i).grid->row, ref.camera(i).grid->col);
  return e;
}

// Checks that lf renders like the reference. Camera (row, col) of lf is the reference's (row0 +
// k row, col0 + k col): lf holds every k-th camera from there, so its spacing is k of the
// reference's. keep says which reference cameras lf holds.
template <typename Keep>
void ExpectRendersLikeReference(const LightField& lf, int row, int col, int row0, int col0, int k,
                                Keep keep) {
  const Vec2 offset(0.35, 0.2);       // between cameras, so several contribute
  for (double d : {0.6, 1.0, 1.8}) {  // back, middle and front of the scene (f = 40 px)
    const Image mine = RenderNear(lf, row, col, offset, d * k, 2.0);
    const Image truth = RenderNear(Reference(), row0 + k * row, col0 + k * col, offset * k, d,
                                   2.0 * k, ExcludeUnless(keep));
    EXPECT_LT(MaxDifference(mine, truth), kRenderTolerance) << "disparity " << d;
  }
}

// ---------------------------------------------------------------------------------------------
// Stanford archive names with the gantry positions: subsets, crops and holes.

// Writes the sample's cameras for which keep(r, c) as out_RR_CC_<y>_<x>.png, positions in gantry
// units of 3.5 per grid step, y and x falling with the row and column as in the archive.
template <typename Keep>
void WriteStanford(const fs::path& dir, Keep keep) {
  fs::create_directories(dir);
  for (int r = 0; r < kN; ++r)
    for (int c = 0; c < kN; ++c)
      if (keep(r, c))
        WriteImage(dir / fmt::format("out_{:02d}_{:02d}_{:.6f}_{:.6f}.png", r, c, 100.0 - 3.5 * r,
                                     -20.0 - 3.5 * c),
                   View(r, c));
}

TEST(StanfordFormat, EveryOtherRowAndColumnLoadsAsTheSmallerGrid) {
  testing::TempDir tmp;
  auto even = [](int r, int c) { return r % 2 == 0 && c % 2 == 0; };
  WriteStanford(tmp.path(), even);
  const LightField lf = LoadLightField(tmp.path(), Quiet());
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, 3, 3));
  ASSERT_EQ(lf.size(), 9u);
  // One world unit is one step of the names' grid: the cameras are 2 apart, as in the sample.
  EXPECT_NEAR(lf.surface().s_axis().norm(), 2.0, 1e-9);
  EXPECT_NEAR(lf.surface().t_axis().norm(), 2.0, 1e-9);
  for (const auto& cam : lf.cameras()) {
    const Vec3 truth =
        Sample().lf.camera(Sample().lf.CameraAt(2 * cam.grid->row, 2 * cam.grid->col)).centre();
    EXPECT_LT((cam.centre() - truth).norm(), 1e-9) << cam.name;
  }
  EXPECT_EQ(lf.provenance.grid.origin, Origin::kFileNames);
  EXPECT_CONTAINS(lf.provenance.grid.detail, "every 2nd row and column");
  ExpectRendersLikeReference(lf, 1, 1, 0, 0, 2, even);
}

TEST(StanfordFormat, CropLoadsWithItsOffset) {
  testing::TempDir tmp;
  auto top = [](int r, int c) { return r <= 2 && c >= 1; };  // rows 0-2, columns 1-4
  WriteStanford(tmp.path(), top);
  const LightField lf = LoadLightField(tmp.path(), Quiet());
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, 3, 4));
  EXPECT_NEAR(lf.surface().s_axis().norm(), 1.0, 1e-9);
  // Placed column 0 is the names' column 1.
  EXPECT_CONTAINS(fs::path(lf.camera(lf.CameraAt(0, 0)).name).filename().string(), "out_00_01_");
  EXPECT_CONTAINS(lf.provenance.grid.detail, "from the names' row 0, col 1");
  ExpectRendersLikeReference(lf, 1, 1, 0, 1, 1, top);
}

TEST(StanfordFormat, IsolatedHolesAreAbsentCamerasWithAWarning) {
  testing::TempDir tmp;
  auto most = [](int r, int c) { return !(r == 2 && c == 3) && !(r == 0 && c == 0); };
  WriteStanford(tmp.path(), most);
  LogCapture log;
  const LightField lf = LoadLightField(tmp.path(), Quiet());
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, kN, kN));
  EXPECT_EQ(lf.size(), static_cast<size_t>(kN * kN - 2));
  EXPECT_EQ(lf.CameraAt(2, 3), -1);
  EXPECT_EQ(lf.CameraAt(0, 0), -1);
  EXPECT_CONTAINS(log.str(), "(row 0, col 0), (row 2, col 3)");
  EXPECT_CONTAINS(log.str(), tmp.path().string());
  EXPECT_NEAR(lf.surface().s_axis().norm(), 1.0, 1e-9);
  EXPECT_LT((lf.camera(lf.CameraAt(2, 2)).centre() - Vec3::Zero()).norm(), 1e-9);
  ExpectRendersLikeReference(lf, 2, 2, 0, 0, 1, most);
}

// ---------------------------------------------------------------------------------------------
// light-field-renderer (Blender exporter names and config.cfg)

constexpr double kBaselineMm = 25.0;

// Names as blender-exporter.py writes them: j counts rows from the bottom, i columns from the
// right; the name holds -v and u, the offsets along the camera's up and right axes.
void WriteLightFieldRenderer(const fs::path& dir) {
  fs::create_directories(dir);
  for (int r = 0; r < kN; ++r)
    for (int c = 0; c < kN; ++c) {
      const int j = kN - 1 - r, i = kN - 1 - c;
      const double u = ((kN - i) - (kN + 1) / 2.0) * kBaselineMm;
      const double v = (j - (kN - 1) / 2.0) * kBaselineMm;
      WriteImage(dir / fmt::format("Original Camera_{:02d}_{:02d}_{:f}_{:f}_{}_{}.png", j, i, -v, u,
                                   static_cast<int>(kLensMm), static_cast<int>(kSensorMm)),
                 View(r, c));
    }
}

TEST(LightFieldRendererFormat, NamesGiveTheCamerasAndConfigTheDefaultView) {
  testing::TempDir tmp;
  WriteLightFieldRenderer(tmp.path());
  std::ofstream(tmp.path() / "config.cfg")
      << "# [property name] [start value] [min value] [max value]\n"
         "focus-distance 2.7 1.2 10.2\n"
         "f-stop 2 0.4 5.6\n"
         "focal-length 50 10 100\n";
  EXPECT_EQ(DetectFormat(tmp.path()), LightFieldFormat::kLightFieldRenderer);
  const LightField lf = LoadLightField(tmp.path(), Quiet());
  EXPECT_EQ(lf.source_format(), "lfr");
  EXPECT_TRUE(lf.calibrated());
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, kN, kN));
  // Reordered so that row 0 is the top and column 0 the left: the sample's camera (r, c) at
  // (c - 2, r - 2) baselines, in metres.
  const double b = kBaselineMm / 1000.0;
  for (const auto& cam : lf.cameras()) {
    EXPECT_LT((cam.centre() -
               b * Sample().lf.camera(Sample().lf.CameraAt(cam.grid->row, cam.grid->col)).centre())
                  .norm(),
              1e-9)
        << cam.name;
    Mat3 K, R;
    Vec3 t;
    cam.projection.Decompose(&K, &R, &t);
    EXPECT_NEAR(K(0, 0), kFocalPx, 1e-9);
    EXPECT_NEAR(K(1, 1), kFocalPx, 1e-9);
  }
  EXPECT_NEAR(lf.surface().s_axis().norm(), b, 1e-12);
  // Disparity f b / z: alpha = 40 px x 0.025 m.
  EXPECT_NEAR(lf.disparity_model().alpha, kFocalPx * b, 1e-9);
  EXPECT_NEAR(lf.disparity_model().beta, 0.0, 1e-9);
  // The viewer's eye sits 0.2 m behind the cameras (its default z) and focuses 2.7 m ahead: the
  // plane 2.5 m from the cameras. Its f/2 aperture of a 50 mm lens is 25 mm wide at the eye and
  // 25 x 2.5 / 2.7 mm where its cone crosses the cameras: 0.926 baselines.
  ASSERT_TRUE(lf.default_focus_depth);
  EXPECT_NEAR(*lf.default_focus_depth, 2.5, 1e-12);
  ASSERT_TRUE(lf.default_aperture_diameter);
  EXPECT_NEAR(*lf.default_aperture_diameter, 0.025 * 2.5 / 2.7 / b, 1e-12);
  ASSERT_TRUE(lf.depth_range);
  EXPECT_NEAR(lf.depth_range->first, 1.0, 1e-12);
  EXPECT_NEAR(lf.depth_range->second, 10.0, 1e-12);
  EXPECT_EQ(lf.provenance.positions.origin, Origin::kFileNames);
  EXPECT_EQ(lf.provenance.intrinsics.origin, Origin::kFileNames);
  EXPECT_EQ(lf.provenance.default_focus.origin, Origin::kConfig);
  EXPECT_CONTAINS(lf.provenance.grid.detail, "rows from the bottom and columns from the right");
  ExpectRendersLikeReference(lf, 2, 2, 0, 0, 1, [](int, int) { return true; });
}

TEST(LightFieldRendererFormat, BadConfigNamesFileAndLine) {
  testing::TempDir tmp;
  WriteLightFieldRenderer(tmp.path());
  std::ofstream(tmp.path() / "config.cfg") << "f-stop 2 0.4 5.6\nfocus-distance near 1 5\n";
  try {
    LoadLightField(tmp.path(), Quiet());
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "config.cfg:2");
    EXPECT_CONTAINS(e.what(), "focus-distance near 1 5");
  }
  // A misspelt property is warned about, and without a config there is no default view.
  std::ofstream(tmp.path() / "config.cfg", std::ios::trunc) << "focus-distanse 2 1 5\n";
  LogCapture log;
  const LightField lf = LoadLightField(tmp.path(), Quiet());
  EXPECT_CONTAINS(log.str(), "focus-distanse");
  fs::remove(tmp.path() / "config.cfg");
  EXPECT_FALSE(LoadLightField(tmp.path(), Quiet()).default_focus_depth);
}

// ---------------------------------------------------------------------------------------------
// Old HCI archive (2013): numbered views with a cfg, and HDF5 files

TEST(Hci2013Format, NumberedViewsWithCfg) {
  testing::TempDir tmp;
  for (int k = 0; k < kN * kN; ++k)
    WriteImage(tmp.path() / fmt::format("{:04d}.png", k), View(k / kN, k % kN));
  // openlf's "key : value" form, with the sensor size so that the focal length is metric.
  std::ofstream(tmp.path() / "scene.cfg") << "[light field parameter]\n# a comment\n"
                                             "type : 1\ncams_h : 5\ncams_v : 5\nwidth : 48\n"
                                             "baseline_h : 0.02\nbaseline_v : 0.02\n"
                                             "focal_length : 0.030\nsensor_size_h : 0.036\n";
  EXPECT_EQ(DetectFormat(tmp.path()), LightFieldFormat::kHci2013);
  const LightField lf = LoadLightField(tmp.path(), Quiet());
  EXPECT_EQ(lf.source_format(), "hci2013");
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, kN, kN));
  EXPECT_NEAR(lf.surface().s_axis().norm(), 0.02, 1e-12);
  EXPECT_NEAR(lf.disparity_model().alpha, kFocalPx * 0.02, 1e-9);
  EXPECT_NEAR(lf.disparity_model().beta, 0.0, 1e-9);  // no horopter: parallel cameras
  EXPECT_EQ(lf.provenance.baseline.origin, Origin::kConfig);
  ExpectRendersLikeReference(lf, 2, 2, 0, 0, 1, [](int, int) { return true; });

  // The "key = value;" form with a horopter: the views converge there (disparity 0).
  std::ofstream(tmp.path() / "scene.cfg", std::ios::trunc)
      << "cams_h=5;\ncams_v=5;\nbaseline_h=0.02;\nbaseline_v=0.02;\nfocal_length=40.0;\nDH=2.0;\n";
  const LightField converging = LoadLightField(tmp.path(), Quiet());
  EXPECT_NEAR(converging.disparity_model().DisparityFromInverseDistance(1.0 / 2.0), 0.0, 1e-9);
  EXPECT_NEAR(converging.disparity_model().DisparityFromInverseDistance(1.0 / 1.0),
              40.0 * 0.02 * (1.0 - 0.5), 1e-9);
  EXPECT_CONTAINS(converging.provenance.intrinsics.detail, "taken in pixels");

  // A cfg without the baseline, and a missing view.
  std::ofstream(tmp.path() / "scene.cfg", std::ios::trunc)
      << "cams_h=5;\ncams_v=5;\nfocal_length=40;\n";
  try {
    LoadLightField(tmp.path(), Quiet());
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "scene.cfg");
    EXPECT_CONTAINS(e.what(), "baseline_h");
  }
  std::ofstream(tmp.path() / "scene.cfg", std::ios::trunc)
      << "cams_h=5;\ncams_v=5;\nbaseline=0.02;\nfocal_length=40;\n";
  fs::remove(tmp.path() / "0007.png");
  try {
    LoadLightField(tmp.path(), Quiet());
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "missing view 0007");
  }
}

// Writes the sample as an old HCI HDF5 file: /LF of (t, s, y, x, channels) 8-bit codes and the
// root attributes of FORMATS.md.
void WriteHdf5(const fs::path& file, double dH, double focal, double shift, int x_res = kW) {
  const hid_t f = H5Fcreate(file.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hsize_t dims[5] = {kN, kN, kH, kW, 3};
  std::vector<uint8_t> data;
  for (int r = 0; r < kN; ++r)
    for (int c = 0; c < kN; ++c) {
      const Image& v = View(r, c);
      data.insert(data.end(), v.data<uint8_t>(), v.data<uint8_t>() + v.num_values());
    }
  const hid_t space = H5Screate_simple(5, dims, nullptr);
  const hid_t set = H5Dcreate2(f, "LF", H5T_STD_U8LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(set, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(set);
  H5Sclose(space);
  auto attribute = [&](const char* name, double value, bool integer) {
    const hid_t s = H5Screate(H5S_SCALAR);
    const hid_t a =
        H5Acreate2(f, name, integer ? H5T_STD_I32LE : H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT);
    if (integer) {
      const int i = static_cast<int>(value);
      H5Awrite(a, H5T_NATIVE_INT, &i);
    } else {
      H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
    }
    H5Aclose(a);
    H5Sclose(s);
  };
  attribute("dH", dH, false);
  attribute("dV", dH, false);
  attribute("focalLength", focal, false);
  attribute("shift", shift, false);
  attribute("xRes", x_res, true);
  attribute("yRes", kH, true);
  attribute("sRes", kN, true);
  attribute("tRes", kN, true);
  attribute("channels", 3, true);
  H5Fclose(f);
}

TEST(Hci2013Format, Hdf5File) {
  testing::TempDir tmp;
  const fs::path file = tmp.path() / "lf.h5";
  WriteHdf5(file, 0.02, kFocalPx, 0.0);
  EXPECT_EQ(DetectFormat(file), LightFieldFormat::kHci2013);
  const LightField lf = LoadLightField(file, Quiet());
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, kN, kN));
  EXPECT_EQ(lf.width(), kW);
  EXPECT_EQ(lf.height(), kH);
  EXPECT_NEAR(lf.surface().s_axis().norm(), 0.02, 1e-12);
  EXPECT_NEAR(lf.disparity_model().alpha, kFocalPx * 0.02, 1e-9);
  EXPECT_EQ(lf.provenance.intrinsics.origin, Origin::kHdf5);
  ExpectRendersLikeReference(lf, 2, 2, 0, 0, 1, [](int, int) { return true; });

  // d = dH f / Z - shift: with shift 0.5 px, disparity 0 is at Z = 0.02 x 40 / 0.5 = 1.6.
  WriteHdf5(file, 0.02, kFocalPx, 0.5);
  const LightField shifted = LoadLightField(file, Quiet());
  for (double z : {0.8, 1.6, 5.0})
    EXPECT_NEAR(shifted.disparity_model().DisparityFromInverseDistance(1.0 / z),
                0.02 * kFocalPx / z - 0.5, 1e-9);

  // Attributes that contradict the dataset, and a file that is not HDF5.
  WriteHdf5(file, 0.02, kFocalPx, 0.0, kW + 1);
  try {
    LoadLightField(file, Quiet());
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), file.string());
    EXPECT_CONTAINS(e.what(), "xRes");
  }
  std::ofstream(file, std::ios::trunc) << "not hdf5";
  try {
    LoadLightField(file, Quiet());
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "not an HDF5 file");
  }
}

// ---------------------------------------------------------------------------------------------
// HCI benchmark copies without parameters.cfg, and unnamed views of a square count

TEST(HciFormat, WithoutParametersCfg) {
  testing::TempDir tmp;
  for (int k = 0; k < kN * kN; ++k)
    WriteImage(tmp.path() / fmt::format("input_Cam{:03d}.png", k), View(k / kN, k % kN));
  // Ground truth and masks beside the views are not views.
  Image gt(kW, kH, 1, PixelFormat::kF32, ColorEncoding::kLinear);
  WriteImage(tmp.path() / "gt_disp_lowres.pfm", gt);
  WriteImage(tmp.path() / "mask_boundary.png", View(0, 0));
  EXPECT_EQ(DetectFormat(tmp.path()), LightFieldFormat::kHci);
  const LightField lf = LoadLightField(tmp.path(), Quiet());
  EXPECT_EQ(lf.size(), static_cast<size_t>(kN * kN));
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, kN, kN));
  EXPECT_FALSE(lf.calibrated());
  // The benchmark's sign: nearer is larger disparity, disparity 0 at infinity without the cfg.
  EXPECT_GT(lf.disparity_model().alpha, 0);
  EXPECT_NEAR(lf.disparity_model().beta, 0.0, 1e-9);
  ASSERT_FALSE(lf.provenance.notes.empty());
  EXPECT_CONTAINS(lf.provenance.notes[0], "metric scale");
  EXPECT_FALSE(lf.depth_range);
  ExpectRendersLikeReference(lf, 2, 2, 0, 0, 1, [](int, int) { return true; });
}

TEST(GridFormat, SquareCountOfUnnamedViewsIsGuessed) {
  testing::TempDir tmp;
  for (int k = 0; k < kN * kN; ++k)
    WriteImage(tmp.path() / fmt::format("img{}.png", k + 1), View(k / kN, k % kN));
  // None of these is a view.
  WriteImage(tmp.path() / "depth_centre.pfm",
             Image(kW, kH, 1, PixelFormat::kF32, ColorEncoding::kLinear));
  WriteImage(tmp.path() / "scene_disp.png", View(0, 0));
  std::ofstream(tmp.path() / "notes.json") << "{}";
  std::ofstream(tmp.path() / "camera.cfg") << "x = 1\n";
  const LightField lf = LoadLightField(tmp.path(), Quiet());
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, kN, kN));
  EXPECT_EQ(lf.provenance.grid.origin, Origin::kGuessed);
  EXPECT_CONTAINS(lf.provenance.grid.detail, "row-major");
  // img10.png is the tenth view (natural order): row 1, col 4.
  EXPECT_EQ(fs::path(lf.camera(lf.CameraAt(1, 4)).name).filename(), "img10.png");
  ExpectRendersLikeReference(lf, 2, 2, 0, 0, 1, [](int, int) { return true; });

  // A count that is not a square keeps the clear error.
  fs::remove(tmp.path() / "img25.png");
  try {
    LoadLightField(tmp.path(), Quiet());
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "24 views");
    EXPECT_CONTAINS(e.what(), "row and column");
  }
}

}  // namespace
}  // namespace drlf
