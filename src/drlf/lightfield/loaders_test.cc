#include "drlf/lightfield/loaders.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "drlf/image/image_io.h"
#include "drlf/lightfield/lightfield_testing.h"
#include "drlf/lightfield/loaders_internal.h"
#include "drlf/testing/log_capture.h"
#include "drlf/testing/testing.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {
namespace fs = std::filesystem;

using testing::Quiet;

// The message of the InputError fn throws (a failure if it throws none); it must be one line.
template <typename Fn>
std::string InputErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << "message is not one line: " << m;
    return m;
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

// A deterministic noisy 8-bit sRGB image (noise keeps PNGs large enough to truncate meaningfully).
Image Pattern(int w, int h, int seed) {
  Image im(w, h, 3, PixelFormat::kU8, ColorEncoding::kSRGB);
  uint32_t state = 2654435761u * (seed + 1);
  uint8_t* p = im.data<uint8_t>();
  for (size_t i = 0; i < im.num_values(); ++i) {
    state = state * 1664525u + 1013904223u;
    p[i] = static_cast<uint8_t>(state >> 24);
  }
  return im;
}

void WritePng(const fs::path& path, const Image& im) { WriteImage(path, im); }

std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

using testing::LogCapture;

// Mean absolute linear-RGB difference per channel.
double Diff(const Vec3f& a, const Vec3f& b) { return (a - b).cwiseAbs().sum() / 3.0; }

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Checks that st of every grid camera is (col - c0, row - r0) within tol.
void ExpectUnitGridSt(const LightField& lf, double tol) {
  ASSERT_TRUE(lf.grid());
  const double c0 = 0.5 * (lf.grid()->cols - 1), r0 = 0.5 * (lf.grid()->rows - 1);
  for (const auto& c : lf.cameras()) {
    EXPECT_NEAR(c.st.x(), c.grid->col - c0, tol) << c.name;
    EXPECT_NEAR(c.st.y(), c.grid->row - r0, tol) << c.name;
  }
  // The lattice fitted over all cameras has unit steps along the axes.
  const Vec2 col_step = lf.st_from_grid(1, 0) - lf.st_from_grid(0, 0);
  const Vec2 row_step = lf.st_from_grid(0, 1) - lf.st_from_grid(0, 0);
  EXPECT_NEAR(col_step.x(), 1.0, 1e-6);
  EXPECT_NEAR(col_step.y(), 0.0, 1e-6);
  EXPECT_NEAR(row_step.x(), 0.0, 1e-6);
  EXPECT_NEAR(row_step.y(), 1.0, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Small helpers

TEST(LoaderHelpers, GlobMatch) {
  using internal::GlobMatch;
  EXPECT_TRUE(GlobMatch("lowtoys*.png", "lowtoys001.png"));
  EXPECT_TRUE(GlobMatch("*", ""));
  EXPECT_TRUE(GlobMatch("a?c", "abc"));
  EXPECT_TRUE(GlobMatch("*_01_*.png", "2067_01_09.png"));
  EXPECT_TRUE(GlobMatch("a*b*c", "aXXbYYbZc"));
  EXPECT_FALSE(GlobMatch("a?c", "ac"));
  EXPECT_FALSE(GlobMatch("lowtoys*.png", "lowtoys001.jpg"));
  EXPECT_FALSE(GlobMatch("*.png", "a.png.bak"));
  EXPECT_FALSE(GlobMatch("abc", "abcd"));
  // A '*' in the name is matched by the pattern's '*' as a wildcard (found by fuzzing).
  EXPECT_TRUE(GlobMatch("*", "*x"));
  EXPECT_TRUE(GlobMatch("a*", "a*b"));
}

TEST(LoaderHelpers, NaturalOrder) {
  using internal::NaturalLess;
  EXPECT_TRUE(NaturalLess("view9.png", "view10.png"));
  EXPECT_FALSE(NaturalLess("view10.png", "view9.png"));
  EXPECT_TRUE(NaturalLess("lowtoys001.png", "lowtoys002.png"));
  EXPECT_TRUE(NaturalLess("a2b3", "a2b10"));
  EXPECT_TRUE(NaturalLess("a", "b"));
  EXPECT_TRUE(NaturalLess("a", "a1"));
  // Equal numbers with different zero padding are still ordered (a total order).
  EXPECT_NE(NaturalLess("v01", "v1"), NaturalLess("v1", "v01"));
}

TEST(LoaderHelpers, StanfordAndHciNames) {
  internal::StanfordName n;
  ASSERT_TRUE(internal::ParseStanfordName("out_03_12_-381.909271_1103.376221.jpg", &n));
  EXPECT_EQ(n.row, 3);
  EXPECT_EQ(n.col, 12);
  EXPECT_DOUBLE_EQ(n.y, -381.909271);
  EXPECT_DOUBLE_EQ(n.x, 1103.376221);
  ASSERT_TRUE(internal::ParseStanfordName("out_00_01_-5.5_7_.png", &n));
  EXPECT_DOUBLE_EQ(n.x, 7.0);
  EXPECT_FALSE(internal::ParseStanfordName("out_00_01.png", &n));
  EXPECT_FALSE(internal::ParseStanfordName("out_00_01_1.0_2.0.txt", &n));
  int k = -1;
  ASSERT_TRUE(internal::ParseHciViewName("input_Cam040.png", &k));
  EXPECT_EQ(k, 40);
  EXPECT_FALSE(internal::ParseHciViewName("input_Cam040.jpg", &k));
}

TEST(LoaderHelpers, NonViewImages) {
  using internal::IsNonViewImage;
  for (const char* name :
       {"gt_disp_lowres.pfm", "gt_depth_highres.pfm", "mask_boundary.png", "GT_DEPTH.png",
        "scene_depth01.exr", "object_mask3.png", "disparity.png", "ground_truth.png"})
    EXPECT_TRUE(IsNonViewImage(name)) << name;
  for (const char* name : {"input_Cam040.png", "display_001.png", "lowtoys001.png",
                           "out_00_00_-1.0_2.0.png", "masked_view.png", "0000.png"})
    EXPECT_FALSE(IsNonViewImage(name)) << name;
}

// ---------------------------------------------------------------------------------------------
// Format detection

TEST(DetectFormat, EachFormatAndBadPaths) {
  testing::TempDir tmp;
  const fs::path none = tmp.path() / "does-not-exist";
  EXPECT_CONTAINS(InputErrorOf([&] { DetectFormat(none); }), none.string());
  const fs::path empty = tmp.path() / "empty";
  fs::create_directories(empty);
  std::ofstream(empty / "notes.txt") << "no images here";
  EXPECT_CONTAINS(InputErrorOf([&] { DetectFormat(empty); }), empty.string());
  EXPECT_CONTAINS(InputErrorOf([&] { LoadLightField(empty, Quiet()); }), "no images");

  const Image im = Pattern(4, 3, 0);
  const fs::path grid = tmp.path() / "grid";
  fs::create_directories(grid);
  WritePng(grid / "a1.png", im);
  EXPECT_EQ(DetectFormat(grid), LightFieldFormat::kGrid);

  const fs::path stanford = tmp.path() / "stanford";
  fs::create_directories(stanford);
  WritePng(stanford / "out_00_00_0.0_0.0_.png", im);
  EXPECT_EQ(DetectFormat(stanford), LightFieldFormat::kStanford);

  const fs::path hci = tmp.path() / "hci";
  fs::create_directories(hci);
  WritePng(hci / "input_Cam000.png", im);
  // The names alone make an HCI folder (many copies carry no parameters.cfg).
  EXPECT_EQ(DetectFormat(hci), LightFieldFormat::kHci);
  std::ofstream(hci / "parameters.cfg") << "[intrinsics]\n";
  EXPECT_EQ(DetectFormat(hci), LightFieldFormat::kHci);

  std::ofstream(grid / "lightfield.json") << "{}";
  EXPECT_EQ(DetectFormat(grid), LightFieldFormat::kManifest);
  EXPECT_EQ(DetectFormat(grid / "lightfield.json"), LightFieldFormat::kManifest);
  EXPECT_CONTAINS(InputErrorOf([&] { DetectFormat(grid / "a1.png"); }), "a1.png");

  EXPECT_EQ(ToString(LightFieldFormat::kStanford), "stanford");
  EXPECT_EQ(ToString(LightFieldFormat::kHci), "hci");
  EXPECT_EQ(ToString(LightFieldFormat::kGrid), "grid");
  EXPECT_EQ(ToString(LightFieldFormat::kManifest), "manifest");
}

// ---------------------------------------------------------------------------------------------
// Shared real data sets (skipped when ../shared/data is absent)

const LightField& SharedLightField(const fs::path& dir, LoadOptions options = Quiet()) {
  // Each set is decoded once for all the tests that look at it (2 cores).
  static std::map<std::string, LightField> cache;
  const std::string key = dir.string();
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, LoadLightField(dir, options)).first;
  return it->second;
}

TEST(SharedData, StanfordLegoKnights) {
  DRLF_REQUIRE_SHARED_DATA(dir, "stanford-lego-knights-17x17");
  EXPECT_EQ(DetectFormat(dir), LightFieldFormat::kStanford);
  const LightField& lf = SharedLightField(dir);
  ASSERT_EQ(lf.size(), 289u);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, 17, 17));
  EXPECT_EQ(lf.width(), 256);
  EXPECT_EQ(lf.height(), 256);
  EXPECT_FALSE(lf.calibrated());
  EXPECT_EQ(lf.source_format(), "stanford");
  EXPECT_EQ(lf.CentreCamera(), lf.CameraAt(8, 8));
  // The gantry positions jitter by up to about a fifth of a step around the regular grid.
  ExpectUnitGridSt(lf, 0.3);
  // Centre X grows with the column and Y with the row, although the archive's x and y in the names
  // both decrease.
  const Vec3 c88 = lf.camera(lf.CameraAt(8, 8)).centre();
  EXPECT_GT(lf.camera(lf.CameraAt(8, 16)).centre().x() - c88.x(), 7.5);
  EXPECT_GT(lf.camera(lf.CameraAt(16, 8)).centre().y() - c88.y(), 7.5);
  // Mean neighbour spacing along rows and columns is one unit.
  double sum_s = 0, sum_t = 0;
  for (int r = 0; r < 17; ++r)
    for (int c = 0; c + 1 < 17; ++c) {
      sum_s += lf.camera(lf.CameraAt(r, c + 1)).st.x() - lf.camera(lf.CameraAt(r, c)).st.x();
      sum_t += lf.camera(lf.CameraAt(c + 1, r)).st.y() - lf.camera(lf.CameraAt(c, r)).st.y();
    }
  EXPECT_NEAR(sum_s / (17 * 16), 1.0, 0.01);
  EXPECT_NEAR(sum_t / (17 * 16), 1.0, 0.01);
  // Rectified, shift-only cameras: identity rotation, one intrinsic matrix.
  for (int i : {0, 100, 288}) {
    Mat3 K, R;
    Vec3 t;
    lf.camera(i).projection.Decompose(&K, &R, &t);
    EXPECT_LT((R - Mat3::Identity()).norm(), 1e-9);
    EXPECT_NEAR(K(0, 0), 256.0, 1e-9);
    EXPECT_NEAR(K(0, 2), 127.5, 1e-9);
  }
}

// Best integer shift (dx, dy) with b(x + dx, y + dy) ~ a(x, y), by SAD of linear luminance over the
// middle of the image.
std::pair<int, int> BestShift(const Image& a, const Image& b, int radius) {
  double best = std::numeric_limits<double>::infinity();
  std::pair<int, int> arg{0, 0};
  const int m = radius + a.width() / 4;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      double sad = 0;
      for (int y = m; y < a.height() - m; ++y)
        for (int x = m; x < a.width() - m; ++x)
          sad += std::abs(a.LinearRgbAt(x, y).sum() - b.LinearRgbAt(x + dx, y + dy).sum());
      if (sad < best) {
        best = sad;
        arg = {dx, dy};
      }
    }
  return arg;
}

TEST(SharedData, StanfordNeighboursArePureShifts) {
  DRLF_REQUIRE_SHARED_DATA(dir, "stanford-lego-knights-17x17");
  const LightField& lf = SharedLightField(dir);
  // Views two steps apart along a row differ by a horizontal shift only, along a column by a
  // vertical one: the images are rectified and the camera axes follow the grid.
  const Image& centre = lf.camera(lf.CameraAt(8, 8)).image;
  const auto along_row = BestShift(centre, lf.camera(lf.CameraAt(8, 10)).image, 6);
  const auto along_col = BestShift(centre, lf.camera(lf.CameraAt(10, 8)).image, 6);
  EXPECT_NE(along_row.first, 0);
  EXPECT_EQ(along_row.second, 0);
  EXPECT_EQ(along_col.first, 0);
  EXPECT_NE(along_col.second, 0);
  // The same disparity in both directions (square grid, square pixels).
  EXPECT_EQ(along_row.first, along_col.second);
}

TEST(SharedData, HciBackgammon) {
  DRLF_REQUIRE_SHARED_DATA(dir, "hci-backgammon");
  const HciParameters p = ReadHciParameters(dir / "parameters.cfg");
  EXPECT_EQ(p.num_cams_x, 9);
  EXPECT_EQ(p.num_cams_y, 9);
  EXPECT_EQ(p.width, 512);
  EXPECT_DOUBLE_EQ(p.baseline_mm, 30.0);
  EXPECT_DOUBLE_EQ(p.disp_min, -1.7);
  EXPECT_DOUBLE_EQ(p.disp_max, 0.7);
  EXPECT_NEAR(p.FocalPx(), 100.0 / 35.0 * 512.0, 1e-9);

  EXPECT_EQ(DetectFormat(dir), LightFieldFormat::kHci);
  const LightField& lf = SharedLightField(dir);
  ASSERT_EQ(lf.size(), 81u);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectGrid(lf, 9, 9));
  EXPECT_EQ(lf.width(), 512);
  EXPECT_EQ(lf.height(), 512);
  EXPECT_TRUE(lf.calibrated());
  EXPECT_EQ(lf.source_format(), "hci");
  EXPECT_EQ(lf.CentreCamera(), 40);
  EXPECT_EQ(lf.CameraAt(4, 4), 40);
  EXPECT_EQ(fs::path(lf.camera(40).name).filename(), "input_Cam040.png");
  ExpectUnitGridSt(lf, 1e-9);
  // Metric: neighbouring centres are one baseline (30 mm) apart.
  EXPECT_NEAR((lf.camera(41).centre() - lf.camera(40).centre()).norm(), 0.03, 1e-12);
  EXPECT_NEAR((lf.camera(49).centre() - lf.camera(40).centre()).y(), 0.03, 1e-12);

  // The disparity model against the benchmark toolkit's depth from disparity (FORMATS.md):
  // 1/depth_mm = disp * sensor_mm / beta + 1/focus_mm, beta = baseline_mm * focal_mm * max(W, H).
  const double beta = 30.0 * 100.0 * 512.0, focus_mm = 8300.000190734863;
  for (double d : {-1.7, 0.0, 0.7}) {
    const double depth_m = 1e-3 / (d * 35.0 / beta + 1.0 / focus_mm);
    EXPECT_NEAR(1.0 / lf.disparity_model().InverseDistanceFromDisparity(d), depth_m, 1e-9) << d;
  }
  ASSERT_TRUE(lf.depth_range);
  EXPECT_NEAR(lf.depth_range->first, 1e-3 / (0.7 * 35.0 / beta + 1.0 / focus_mm), 1e-9);
  EXPECT_NEAR(lf.depth_range->second, 1e-3 / (-1.7 * 35.0 / beta + 1.0 / focus_mm), 1e-9);
}

TEST(SharedData, HciDisparityConvention) {
  DRLF_REQUIRE_SHARED_DATA(dir, "hci-backgammon");
  const LightField& lf = SharedLightField(dir);
  ReadOptions ro;
  ro.force_rgb = false;
  // OpenImageIO returns PFM rows top to bottom (the file stores them bottom to top), so the map is
  // indexed like the views; the flipped-map check below fails if that ever changes.
  const Image gt = ReadImage(dir / "gt_disp_lowres.pfm", ro);
  ASSERT_EQ(gt.channels(), 1);
  ASSERT_EQ(gt.width(), 512);
  ASSERT_EQ(gt.height(), 512);
  const DataCamera& centre = lf.camera(lf.CameraAt(4, 4));
  const Image& view0 = centre.image;

  // Strongly textured pixels away from depth edges, with a disparity large enough that the two
  // signs land far apart: the best one of each 32x32 block, so the samples cover the image.
  struct Sample {
    int x = 0, y = 0;
    double score = -1;
  };
  std::vector<Sample> samples;
  const int border = 24, block = 32;
  for (int by = border; by + block <= 512 - border; by += block)
    for (int bx = border; bx + block <= 512 - border; bx += block) {
      Sample best;
      for (int y = by; y < by + block; y += 2)
        for (int x = bx; x < bx + block; x += 2) {
          const float d = gt.at(x, y, 0);
          if (std::abs(d) < 0.5f) continue;
          bool smooth = true;
          for (int v = -3; v <= 3 && smooth; ++v)
            for (int u = -3; u <= 3 && smooth; ++u)
              smooth = std::abs(gt.at(x + u, y + v, 0) - d) < 0.05f;
          if (!smooth) continue;
          const double gx = (view0.LinearRgbAt(x + 1, y) - view0.LinearRgbAt(x - 1, y)).norm();
          const double gy = (view0.LinearRgbAt(x, y + 1) - view0.LinearRgbAt(x, y - 1)).norm();
          if (gx + gy > best.score) best = {x, y, gx + gy};
        }
      if (best.score > 0.05) samples.push_back(best);
    }
  ASSERT_GE(samples.size(), 40u);

  const DisparityModel& dm = lf.disparity_model();
  const std::vector<std::pair<int, int>> views = {{0, 0}, {0, 8}, {8, 0}, {8, 8}, {4, 0}, {2, 6}};
  // Colour errors per (sample, view), compared by their medians since a few samples are occluded
  // in the outer views.
  std::vector<double> err_right, err_wrong;
  for (const auto& [r, c] : views) {
    const DataCamera& view = lf.camera(lf.CameraAt(r, c));
    for (const Sample& s : samples) {
      const double d = gt.at(s.x, s.y, 0);
      const double z = 1.0 / dm.InverseDistanceFromDisparity(d);
      const Vec3 p_world = centre.projection.Unproject(s.x, s.y, z);
      const auto p = view.projection.Project(p_world);
      ASSERT_TRUE(p);
      // The benchmark's convention, analytically.
      ASSERT_NEAR(p->x(), s.x - d * (c - 4), 1e-6)
          << s.x << "," << s.y << " view " << r << "," << c;
      ASSERT_NEAR(p->y(), s.y - d * (r - 4), 1e-6)
          << s.x << "," << s.y << " view " << r << "," << c;
      const Vec3f ref = view0.LinearRgbAt(s.x, s.y);
      Vec3f right, wrong;
      ASSERT_TRUE(view.image.Bilerp(p->x(), p->y(), &right));
      ASSERT_TRUE(view.image.Bilerp(s.x + d * (c - 4), s.y + d * (r - 4), &wrong));
      err_right.push_back(Diff(ref, right));
      err_wrong.push_back(Diff(ref, wrong));
    }
  }
  const double right = Median(err_right), wrong = Median(err_wrong);
  EXPECT_LT(right, 0.4 * wrong) << "right " << right << " wrong sign " << wrong;

  // The map's orientation, over a dense lattice of pixels: used top to bottom it explains the
  // views; used upside down (as the file stores its rows) it does not.
  std::vector<double> err_upright, err_flipped;
  for (const auto& [r, c] : views) {
    const Image& view = lf.camera(lf.CameraAt(r, c)).image;
    for (int y = 30; y < 482; y += 4)
      for (int x = 30; x < 482; x += 4) {
        const Vec3f ref = view0.LinearRgbAt(x, y);
        const double d = gt.at(x, y, 0), df = gt.at(x, 511 - y, 0);
        Vec3f upright, flipped;
        ASSERT_TRUE(view.Bilerp(x - d * (c - 4), y - d * (r - 4), &upright));
        ASSERT_TRUE(view.Bilerp(x - df * (c - 4), y - df * (r - 4), &flipped));
        err_upright.push_back(Diff(ref, upright));
        err_flipped.push_back(Diff(ref, flipped));
      }
  }
  const double upright = Median(err_upright), flipped = Median(err_flipped);
  EXPECT_LT(upright, 0.5 * flipped) << "upright " << upright << " flipped " << flipped;
  EXPECT_LT(upright, 0.01);
}

TEST(SharedData, ToysGrid) {
  DRLF_REQUIRE_SHARED_DATA(dir, "toys-16x16");
  EXPECT_EQ(DetectFormat(dir), LightFieldFormat::kGrid);
  // Names carry no row and column; a given shape must match the count.
  LoadOptions wrong = Quiet();
  wrong.grid = GridShape{16, 15};
  EXPECT_CONTAINS(InputErrorOf([&] { LoadLightField(dir, wrong); }),
                  "expected 240 views for 16x15, found 256 in " + dir.string());

  // Without a shape, the square count of 256 opens as 16x16, and says that it was guessed.
  const LightField& lf = SharedLightField(dir);
  EXPECT_EQ(lf.provenance.grid.origin, Origin::kGuessed);
  ASSERT_EQ(lf.size(), 256u);
  EXPECT_EQ(lf.grid()->rows, 16);
  EXPECT_EQ(lf.grid()->cols, 16);
  EXPECT_EQ(lf.width(), 320);
  EXPECT_EQ(lf.height(), 240);
  EXPECT_FALSE(lf.calibrated());
  EXPECT_EQ(lf.source_format(), "grid");
  EXPECT_EQ(lf.CentreCamera(), lf.CameraAt(7, 7));
  // Row-major in natural order, 16 per row.
  EXPECT_EQ(fs::path(lf.camera(0).name).filename(), "lowtoys001.png");
  EXPECT_EQ(fs::path(lf.camera(lf.CameraAt(1, 0)).name).filename(), "lowtoys017.png");
  EXPECT_EQ(fs::path(lf.camera(lf.CameraAt(15, 15)).name).filename(), "lowtoys256.png");
  ExpectUnitGridSt(lf, 1e-9);
}

TEST(SharedData, ToysPattern) {
  DRLF_REQUIRE_SHARED_DATA(dir, "toys-16x16");
  LoadOptions options = Quiet();
  options.pattern = "lowtoys00?.png";
  options.grid = GridShape{3, 3};
  const LightField lf = LoadGrid(dir, options);
  ASSERT_EQ(lf.size(), 9u);
  EXPECT_EQ(fs::path(lf.camera(8).name).filename(), "lowtoys009.png");
  options.pattern = "nothing*.png";
  EXPECT_CONTAINS(InputErrorOf([&] { LoadGrid(dir, options); }), "nothing*.png");
}

TEST(SharedData, LytroIllumGrid) {
  DRLF_REQUIRE_SHARED_DATA(dir, "lytro-illum-2067-9x9");
  EXPECT_EQ(DetectFormat(dir), LightFieldFormat::kGrid);
  const LightField& lf = SharedLightField(dir);
  ASSERT_EQ(lf.size(), 81u);
  EXPECT_EQ(lf.grid()->rows, 9);
  EXPECT_EQ(lf.grid()->cols, 9);
  EXPECT_EQ(lf.width(), 552);
  EXPECT_EQ(lf.height(), 383);
  EXPECT_FALSE(lf.calibrated());
  EXPECT_EQ(lf.CentreCamera(), lf.CameraAt(4, 4));
  // 1-based names shifted to 0-based.
  EXPECT_EQ(fs::path(lf.camera(lf.CameraAt(0, 0)).name).filename(), "2067_01_01.png");
  EXPECT_EQ(fs::path(lf.camera(lf.CameraAt(2, 7)).name).filename(), "2067_03_08.png");
  ExpectUnitGridSt(lf, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Bad input built from small generated files

TEST(GridLoader, IndexedNamesAndBadInput) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path();
  for (int r = 1; r <= 2; ++r)
    for (int c = 1; c <= 3; ++c)
      WritePng(dir / fmt::format("s_{:02d}_{:02d}.png", r, c), Pattern(8, 6, r * 10 + c));
  const LightField lf = LoadLightField(dir, Quiet());
  ASSERT_EQ(lf.size(), 6u);
  EXPECT_EQ(lf.grid()->rows, 2);
  EXPECT_EQ(lf.grid()->cols, 3);
  EXPECT_EQ(fs::path(lf.camera(lf.CameraAt(1, 2)).name).filename(), "s_02_03.png");
  // A grid option that contradicts the names.
  LoadOptions o = Quiet();
  o.grid = GridShape{3, 2};
  EXPECT_CONTAINS(InputErrorOf([&] { LoadGrid(dir, o); }), "3x2");

  const auto before = Listing(dir);
  fs::remove(dir / "s_02_01.png");
  std::string m = InputErrorOf([&] { LoadLightField(dir, Quiet()); });
  EXPECT_CONTAINS(m, "row 1, col 0");
  EXPECT_CONTAINS(m, dir.string());
  WritePng(dir / "s_02_01.png", Pattern(8, 6, 0));
  WritePng(dir / "s_2_1.png", Pattern(8, 6, 0));
  m = InputErrorOf([&] { LoadLightField(dir, Quiet()); });
  EXPECT_CONTAINS(m, "s_02_01.png");
  EXPECT_CONTAINS(m, "s_2_1.png");
  fs::remove(dir / "s_2_1.png");
  EXPECT_EQ(Listing(dir), before);  // loading writes nothing
}

TEST(GridLoader, CountSizeAndCorruptFiles) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path();
  for (int i = 1; i <= 4; ++i) WritePng(dir / fmt::format("v{}.png", i), Pattern(16, 12, i));
  LoadOptions o = Quiet();
  o.grid = GridShape{2, 2};
  const LightField lf = LoadLightField(dir, o);
  ASSERT_EQ(lf.size(), 4u);
  EXPECT_EQ(lf.camera(3).image.data<uint8_t>()[5], Pattern(16, 12, 4).data<uint8_t>()[5]);
  const auto before = Listing(dir);

  // An extra view, then a missing one.
  WritePng(dir / "v5.png", Pattern(16, 12, 5));
  EXPECT_CONTAINS(InputErrorOf([&] { LoadLightField(dir, o); }),
                  "expected 4 views for 2x2, found 5 in " + dir.string());
  fs::remove(dir / "v5.png");
  fs::rename(dir / "v4.png", dir / "v4.bak");
  EXPECT_CONTAINS(InputErrorOf([&] { LoadLightField(dir, o); }), "found 3 in " + dir.string());
  fs::rename(dir / "v4.bak", dir / "v4.png");

  // Mismatched image sizes name the odd file.
  WritePng(dir / "odd.png", Pattern(15, 12, 7));
  fs::rename(dir / "v3.png", dir / "v3.bak");
  std::string m = InputErrorOf([&] { LoadLightField(dir, o); });
  EXPECT_CONTAINS(m, "odd.png");
  EXPECT_CONTAINS(m, "15x12");
  fs::remove(dir / "odd.png");
  fs::rename(dir / "v3.bak", dir / "v3.png");

  // A truncated PNG.
  const fs::path victim = dir / "v2.png";
  const auto size = fs::file_size(victim);
  fs::resize_file(victim, size / 2);
  EXPECT_CONTAINS(InputErrorOf([&] { LoadLightField(dir, o); }), victim.string());
  EXPECT_EQ(Listing(dir), before);
}

// Writes a rows x cols Stanford folder whose gantry x and y decrease along columns and rows, with
// a step of 2.5 archive units.
void WriteStanford(const fs::path& dir, int rows, int cols) {
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      WritePng(dir / fmt::format("out_{:02d}_{:02d}_{:.6f}_{:.6f}{}.png", r, c, 10.0 - 2.5 * r,
                                 40.0 - 2.5 * c, (r + c) % 2 ? "_" : ""),
               Pattern(8, 6, r * cols + c));
}

TEST(StanfordLoader, PositionsAndBadInput) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path();
  WriteStanford(dir, 2, 3);
  const LightField lf = LoadLightField(dir, Quiet());
  ASSERT_EQ(lf.size(), 6u);
  EXPECT_EQ(lf.grid()->rows, 2);
  EXPECT_EQ(lf.grid()->cols, 3);
  // Centres centred on the grid, one unit per step, X with the column and Y with the row.
  EXPECT_LT((lf.camera(lf.CameraAt(0, 0)).centre() - Vec3(-1, -0.5, 0)).norm(), 1e-9);
  EXPECT_LT((lf.camera(lf.CameraAt(1, 2)).centre() - Vec3(1, 0.5, 0)).norm(), 1e-9);
  ExpectUnitGridSt(lf, 1e-9);
  const auto before = Listing(dir);

  // A missing view is an absent camera, named in a warning with the folder.
  const fs::path gone = dir / "out_01_00_7.500000_40.000000_.png";
  ASSERT_TRUE(fs::exists(gone));
  fs::rename(gone, dir / "moved.bak");
  {
    LogCapture log;
    const LightField holed = LoadLightField(dir, Quiet());
    EXPECT_EQ(holed.size(), 5u);
    EXPECT_EQ(holed.CameraAt(1, 0), -1);
    EXPECT_CONTAINS(log.str(), "(row 1, col 0)");
    EXPECT_CONTAINS(log.str(), dir.string());
  }
  fs::rename(dir / "moved.bak", gone);
  std::string m;

  // A duplicate (row, col).
  WritePng(dir / "out_00_01_10.0_37.5_.png", Pattern(8, 6, 0));
  m = InputErrorOf([&] { LoadLightField(dir, Quiet()); });
  EXPECT_CONTAINS(m, "row 0, col 1");
  EXPECT_CONTAINS(m, "out_00_01_10.0_37.5_.png");
  fs::remove(dir / "out_00_01_10.0_37.5_.png");

  // A view of another size, and a truncated one.
  const fs::path v = dir / "out_00_02_10.000000_35.000000.png";
  ASSERT_TRUE(fs::exists(v));
  WritePng(v.string() + ".png", Pattern(8, 6, 0));  // keeps a copy to restore
  fs::remove(v);
  WritePng(v, Pattern(9, 6, 0));
  EXPECT_CONTAINS(InputErrorOf([&] { LoadLightField(dir, Quiet()); }), v.filename().string());
  fs::remove(v);
  WritePng(v, Pattern(8, 6, 0));
  fs::resize_file(v, fs::file_size(v) / 2);
  EXPECT_CONTAINS(InputErrorOf([&] { LoadStanford(dir, Quiet()); }), v.string());
  fs::remove(v);
  fs::rename(v.string() + ".png", v);
  EXPECT_EQ(Listing(dir), before);
}

TEST(StanfordLoader, LawnmowerRowsAreReordered) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path();
  // Odd rows numbered right to left: their column index runs against the gantry's x.
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      const int named_col = r % 2 ? 3 - c : c;
      WritePng(dir / fmt::format("out_{:02d}_{:02d}_{:.3f}_{:.3f}_.png", r, named_col, -3.0 * r,
                                 -3.0 * c),
               Pattern(8, 6, 0));
    }
  const LightField lf = LoadStanford(dir, Quiet());
  for (const auto& cam : lf.cameras()) {
    EXPECT_NEAR(cam.centre().x(), cam.grid->col - 1.5, 1e-9) << cam.name;
    EXPECT_NEAR(cam.centre().y(), cam.grid->row - 1.0, 1e-9) << cam.name;
  }
}

// A small HCI folder: rows x cols views of w x h and its parameters.cfg.
void WriteHci(const fs::path& dir, int rows, int cols, int w, int h) {
  std::ofstream(dir / "parameters.cfg") << fmt::format(
      "[intrinsics]\nfocal_length_mm = 50.0\nimage_resolution_x_px = {}\nimage_resolution_y_px = "
      "{}\n"
      "sensor_size_mm = 32.0\nfstop = 100.0\n\n[extrinsics]\nnum_cams_x = {}\nnum_cams_y = {}\n"
      "baseline_mm = 20.0\nfocus_distance_m = 4.0\n\n[meta]\nscene = tiny\ndisp_min = -1.0\n"
      "disp_max = 1.0\n",
      w, h, cols, rows);
  for (int k = 0; k < rows * cols; ++k)
    WritePng(dir / fmt::format("input_Cam{:03d}.png", k), Pattern(w, h, k));
}

TEST(HciLoader, SmallSetAndBadInput) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path();
  WriteHci(dir, 3, 3, 16, 8);
  const LightField lf = LoadLightField(dir, Quiet());
  ASSERT_EQ(lf.size(), 9u);
  EXPECT_EQ(lf.CentreCamera(), 4);
  // f = 50 / 32 * 16 = 25 px, b = 0.02 m, focus 4 m: principal point shift f b / focus per step.
  Mat3 K, R;
  Vec3 t;
  lf.camera(lf.CameraAt(0, 2)).projection.Decompose(&K, &R, &t);
  EXPECT_NEAR(K(0, 0), 25.0, 1e-9);
  EXPECT_NEAR(K(0, 2), 7.5 + 25.0 * 0.02 / 4.0, 1e-9);
  EXPECT_NEAR(K(1, 2), 3.5 - 25.0 * 0.02 / 4.0, 1e-9);
  EXPECT_LT((lf.camera(lf.CameraAt(0, 2)).centre() - Vec3(0.02, -0.02, 0)).norm(), 1e-12);
  // Points at the focus distance have disparity 0.
  EXPECT_NEAR(lf.disparity_model().DisparityFromInverseDistance(1.0 / 4.0), 0.0, 1e-9);
  const auto before = Listing(dir);

  // Missing views are absent cameras (a subset such as the 33-view star), named in a warning as
  // Stanford folders' holes are; the others keep their cells and projections.
  fs::rename(dir / "input_Cam004.png", dir / "a.bak");
  fs::rename(dir / "input_Cam007.png", dir / "b.bak");
  {
    LogCapture log;
    const LightField holes = LoadLightField(dir, Quiet());
    EXPECT_EQ(holes.size(), 7u);
    EXPECT_EQ(holes.CameraAt(1, 1), -1);
    EXPECT_EQ(holes.CameraAt(2, 1), -1);
    const int i = holes.CameraAt(0, 2);
    ASSERT_GE(i, 0);
    EXPECT_LT((holes.camera(i).centre() - Vec3(0.02, -0.02, 0)).norm(), 1e-12);
    EXPECT_CONTAINS(log.str(), "no view for 2 of the 3x3 grid's cells");
    EXPECT_CONTAINS(log.str(), "(row 1, col 1), (row 2, col 1)");
  }
  fs::rename(dir / "a.bak", dir / "input_Cam004.png");
  fs::rename(dir / "b.bak", dir / "input_Cam007.png");

  // A corrupt view.
  std::ofstream(dir / "input_Cam005.png", std::ios::trunc) << "not a png";
  EXPECT_CONTAINS(InputErrorOf([&] { LoadHci(dir, Quiet()); }), "input_Cam005.png");
  WritePng(dir / "input_Cam005.png.png", Pattern(16, 8, 5));
  fs::rename(dir / "input_Cam005.png.png", dir / "input_Cam005.png");

  // Malformed parameters.cfg: a missing key and a value that is not a number.
  {
    std::ifstream in(dir / "parameters.cfg");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string cfg = ss.str();
    std::string no_baseline = cfg;
    no_baseline.replace(no_baseline.find("baseline_mm = 20.0"), 18, "");
    std::ofstream(dir / "parameters.cfg", std::ios::trunc) << no_baseline;
    std::string m = InputErrorOf([&] { LoadHci(dir, Quiet()); });
    EXPECT_CONTAINS(m, "parameters.cfg");
    EXPECT_CONTAINS(m, "baseline_mm");
    std::string bad_number = cfg;
    bad_number.replace(bad_number.find("4.0"), 3, "four");
    std::ofstream(dir / "parameters.cfg", std::ios::trunc) << bad_number;
    m = InputErrorOf([&] { ReadHciParameters(dir / "parameters.cfg"); });
    EXPECT_CONTAINS(m, "focus_distance_m");
    EXPECT_CONTAINS(m, "four");
    std::ofstream(dir / "parameters.cfg", std::ios::trunc) << cfg;
  }
  EXPECT_EQ(Listing(dir), before);
}

// ---------------------------------------------------------------------------------------------
// Manifest

// An in-memory 2-row x 3-column light field of 8x6 views with rotated, distinct cameras.
LightField SmallLightField(PixelFormat format, ColorEncoding encoding, bool grid = true) {
  std::vector<DataCamera> cameras;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) {
      DataCamera cam;
      const Image codes = Pattern(8, 6, r * 3 + c);
      cam.image = Image(8, 6, 3, format, encoding);
      for (size_t i = 0; i < codes.num_values(); ++i) {
        const uint8_t v = codes.data<uint8_t>()[i];
        if (format == PixelFormat::kU8) cam.image.data<uint8_t>()[i] = v;
        if (format == PixelFormat::kU16)
          cam.image.data<uint16_t>()[i] = static_cast<uint16_t>(v * 257 + 3);
        if (format == PixelFormat::kF32) cam.image.data<float>()[i] = v / 255.0f;
      }
      if (grid) cam.grid = GridIndex{r, c};
      const Vec3 eye(0.1 * c + 0.01 * r, 0.1 * r, 0.003 * c);
      Mat3 K;
      K << 9.5, 0.01, 3.6, 0, 9.4, 2.4, 0, 0, 1;
      const Mat3 R = CameraRotationLookAt(eye, Vec3(0.1, 0.05, 5.0), Vec3(0, -1, 0));
      cam.projection = Projection::FromKRt(K, R, -R * eye);
      cam.name = fmt::format("mem_{}_{}", r, c);
      cameras.push_back(std::move(cam));
    }
  LightField lf(std::move(cameras), grid ? std::optional(GridShape{2, 3}) : std::nullopt);
  lf.set_calibrated(false);
  lf.depth_range = std::pair(2.0, 9.0);
  return lf;
}

void ExpectSameGeometry(const LightField& a, const LightField& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.grid().has_value(), b.grid().has_value());
  if (a.grid() && b.grid()) {
    EXPECT_EQ(a.grid()->rows, b.grid()->rows);
    EXPECT_EQ(a.grid()->cols, b.grid()->cols);
  }
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.camera(i).pixel_from_world(), b.camera(i).pixel_from_world()) << i;
    EXPECT_LT((a.camera(i).st - b.camera(i).st).norm(), 1e-12) << i;
    EXPECT_EQ(a.camera(i).grid.has_value(), b.camera(i).grid.has_value());
    if (a.camera(i).grid && b.camera(i).grid) {
      EXPECT_EQ(*a.camera(i).grid, *b.camera(i).grid) << i;
    }
  }
}

TEST(Manifest, RoundTripEightBitGrid) {
  testing::TempDir tmp;
  const LightField lf = SmallLightField(PixelFormat::kU8, ColorEncoding::kSRGB);
  const fs::path out = tmp.path() / "out";
  WriteManifestFolder(lf, out);
  // Exactly the manifest and the views, and no temporary sibling left over.
  EXPECT_EQ(Listing(tmp.path()),
            (std::vector<std::string>{"out", "out/lightfield.json", "out/views",
                                      "out/views/view_00_00.png", "out/views/view_00_01.png",
                                      "out/views/view_00_02.png", "out/views/view_01_00.png",
                                      "out/views/view_01_01.png", "out/views/view_01_02.png"}));
  EXPECT_EQ(DetectFormat(out), LightFieldFormat::kManifest);
  const LightField back = LoadLightField(out, Quiet());
  ExpectSameGeometry(lf, back);
  EXPECT_FALSE(back.calibrated());
  EXPECT_EQ(back.source_format(), "manifest");
  ASSERT_TRUE(back.depth_range);
  EXPECT_EQ(back.depth_range->first, 2.0);
  EXPECT_EQ(back.depth_range->second, 9.0);
  EXPECT_FALSE(back.default_focus_depth);
  EXPECT_FALSE(back.default_aperture_diameter);
  // A set's default view (a light-field-renderer folder's) survives the round trip.
  LightField with_view = lf;
  with_view.default_focus_depth = 6.25;
  with_view.default_aperture_diameter = 3.5;
  WriteManifestFolder(with_view, tmp.path() / "view");
  const LightField view_back = LoadLightField(tmp.path() / "view", Quiet());
  EXPECT_EQ(view_back.default_focus_depth, 6.25);
  EXPECT_EQ(view_back.default_aperture_diameter, 3.5);
  EXPECT_EQ(view_back.provenance.default_focus.origin, Origin::kManifest);
  for (size_t i = 0; i < lf.size(); ++i) {
    const Image& a = lf.camera(i).image;
    const Image& b = back.camera(i).image;
    ASSERT_EQ(b.format(), PixelFormat::kU8);
    ASSERT_EQ(b.encoding(), ColorEncoding::kSRGB);
    EXPECT_TRUE(
        std::equal(a.data<uint8_t>(), a.data<uint8_t>() + a.num_values(), b.data<uint8_t>()))
        << i;
  }
}

TEST(Manifest, RoundTripSixteenBitFloatAndLinear) {
  testing::TempDir tmp;
  {
    const LightField lf = SmallLightField(PixelFormat::kU16, ColorEncoding::kSRGB, /*grid=*/false);
    WriteManifestFolder(lf, tmp.path() / "u16");
    EXPECT_TRUE(fs::exists(tmp.path() / "u16" / "views" / "view_005.png"));
    const LightField back = LoadManifest(tmp.path() / "u16" / "lightfield.json", Quiet());
    ExpectSameGeometry(lf, back);
    const Image& a = lf.camera(5).image;
    const Image& b = back.camera(5).image;
    ASSERT_EQ(b.format(), PixelFormat::kU16);
    EXPECT_TRUE(
        std::equal(a.data<uint16_t>(), a.data<uint16_t>() + a.num_values(), b.data<uint16_t>()));
  }
  {
    const LightField lf = SmallLightField(PixelFormat::kF32, ColorEncoding::kLinear);
    WriteManifestFolder(lf, tmp.path() / "f32");
    const LightField back = LoadManifest(tmp.path() / "f32", Quiet());
    ExpectSameGeometry(lf, back);
    ASSERT_EQ(back.camera(0).image.format(), PixelFormat::kU16);
    for (size_t i = 0; i < lf.size(); ++i)
      for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 8; ++x)
          EXPECT_NEAR(back.camera(i).image.LinearAt(x, y, 1), lf.camera(i).image.LinearAt(x, y, 1),
                      1e-4);
  }
  {
    // Linear-coded 8-bit views keep their codes: color "linear".
    const LightField lf = SmallLightField(PixelFormat::kU8, ColorEncoding::kLinear);
    WriteManifestFolder(lf, tmp.path() / "lin");
    std::ifstream in(tmp.path() / "lin" / "lightfield.json");
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_CONTAINS(ss.str(), "\"color\": \"linear\"");
    const LightField back = LoadManifest(tmp.path() / "lin", Quiet());
    const Image& a = lf.camera(2).image;
    const Image& b = back.camera(2).image;
    ASSERT_EQ(b.encoding(), ColorEncoding::kLinear);
    EXPECT_TRUE(
        std::equal(a.data<uint8_t>(), a.data<uint8_t>() + a.num_values(), b.data<uint8_t>()));
  }
}

TEST(Manifest, OverwriteRefusal) {
  testing::TempDir tmp;
  const LightField lf = SmallLightField(PixelFormat::kU8, ColorEncoding::kSRGB);
  const fs::path out = tmp.path() / "out";
  WriteManifestFolder(lf, out);
  const auto written = Listing(tmp.path());
  // The library names the output; the CLI adds how to overwrite it.
  EXPECT_EQ(InputErrorOf([&] { WriteManifestFolder(lf, out); }), out.string() + ": already exists");
  EXPECT_THROW(WriteManifestFolder(lf, out), OutputExistsError);
  EXPECT_EQ(Listing(tmp.path()), written);
  // With overwrite the folder is replaced (here by a set without grid: other view names).
  WriteManifestFolder(SmallLightField(PixelFormat::kU8, ColorEncoding::kSRGB, false), out, true);
  EXPECT_TRUE(fs::exists(out / "views" / "view_000.png"));
  EXPECT_FALSE(fs::exists(out / "views" / "view_00_00.png"));
  EXPECT_EQ(Listing(tmp.path()).size(), written.size());  // no temporary or old folder left

  // A non-empty folder that is not a drlf light field is never replaced, even with overwrite.
  const fs::path other = tmp.path() / "photos";
  fs::create_directories(other);
  std::ofstream(other / "keep.txt") << "mine";
  EXPECT_CONTAINS(InputErrorOf([&] { WriteManifestFolder(lf, other, true); }), other.string());
  EXPECT_TRUE(fs::exists(other / "keep.txt"));
  // An empty folder is fine; a missing parent is an error that creates nothing.
  fs::create_directories(tmp.path() / "empty");
  WriteManifestFolder(lf, tmp.path() / "empty");
  EXPECT_TRUE(fs::exists(tmp.path() / "empty" / "lightfield.json"));
  const auto all = Listing(tmp.path());
  EXPECT_CONTAINS(InputErrorOf([&] { WriteManifestFolder(lf, tmp.path() / "no" / "such"); }),
                  "does not exist");
  EXPECT_EQ(Listing(tmp.path()), all);
}

// A folder with two 8x6 views and a manifest text made by the caller.
class ManifestInput : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(tmp_.path() / "lf");
    WritePng(tmp_.path() / "lf" / "a.png", Pattern(8, 6, 1));
    WritePng(tmp_.path() / "lf" / "b.png", Pattern(8, 6, 2));
  }
  fs::path Write(const std::string& text) {
    const fs::path f = tmp_.path() / "lightfield.json";
    std::ofstream(f, std::ios::trunc) << text;
    return f;
  }
  // Loads the manifest and returns the InputError message.
  std::string Error(const std::string& text) {
    const fs::path f = Write(text);
    return InputErrorOf([&] { LoadManifest(f, Quiet()); });
  }
  static std::string Camera(const std::string& image, const std::string& extra,
                            const std::string& p = kP) {
    return "{\"image\": \"lf/" + image + "\"" + extra + ", \"P\": " + p + "}";
  }
  static std::string Doc(const std::string& cameras, const std::string& extra = "") {
    return "{\"drlf_lightfield\": 1, \"color\": \"srgb\"" + extra + ", \"cameras\": [" + cameras +
           "]}";
  }
  static inline const std::string kP = "[[8,0,3.5,0],[0,8,2.5,0],[0,0,1,0]]";
  static inline const std::string kP2 = "[[8,0,3.5,-8],[0,8,2.5,0],[0,0,1,0]]";
  testing::TempDir tmp_;
};

TEST_F(ManifestInput, KRtEqualsP) {
  // Camera b at centre (1, 0.5, 2) rotated 0.1 rad about y: t = -R c.
  const Mat3 R = Eigen::AngleAxisd(0.1, Vec3::UnitY()).toRotationMatrix();
  const Vec3 t = -R * Vec3(1, 0.5, 2);
  Mat3 K;
  K << 8, 0, 3.5, 0, 8, 2.5, 0, 0, 1;
  Mat34 P;
  P << K * R, K * t;
  auto mat = [](const auto& m) {
    std::string s = "[";
    for (int r = 0; r < m.rows(); ++r) {
      s += r ? ",[" : "[";
      for (int c = 0; c < m.cols(); ++c) s += fmt::format("{}{:.17g}", c ? "," : "", m(r, c));
      s += "]";
    }
    return s + "]";
  };
  const std::string krt = fmt::format(
      "{{\"image\": \"lf/b.png\", \"K\": {}, \"R\": {}, \"t\": [{:.17g},{:.17g},{:.17g}]}}", mat(K),
      mat(R), t.x(), t.y(), t.z());
  const LightField a = LoadManifest(Write(Doc(Camera("a.png", "") + "," + krt)), Quiet());
  const LightField b =
      LoadManifest(Write(Doc(Camera("a.png", "") + "," + Camera("b.png", "", mat(P)))), Quiet());
  ASSERT_EQ(a.size(), 2u);
  EXPECT_LT((a.camera(1).pixel_from_world() - b.camera(1).pixel_from_world()).norm(), 1e-12);
  EXPECT_LT((a.camera(1).centre() - Vec3(1, 0.5, 2)).norm(), 1e-12);
  EXPECT_FALSE(a.grid());
  EXPECT_TRUE(a.calibrated());
}

TEST_F(ManifestInput, GridAndSurface) {
  const std::string cams = Camera("b.png", ", \"row\": 0, \"col\": 1", kP2) + "," +
                           Camera("a.png", ", \"row\": 0, \"col\": 0");
  const LightField lf =
      LoadManifest(Write(Doc(cams,
                             ", \"grid\": {\"rows\": 1, \"cols\": 2}, \"camera_surface\": "
                             "{\"origin\": [0,0,0], \"s_axis\": [2,0,0], \"t_axis\": [0,2,0]}")),
                   Quiet());
  ASSERT_EQ(lf.size(), 2u);
  // Stored row-major whatever the order in the file; st from the given surface.
  EXPECT_EQ(lf.CameraAt(0, 0), 0);
  EXPECT_EQ(fs::path(lf.camera(0).name).filename(), "a.png");
  EXPECT_NEAR(lf.camera(1).st.x(), 0.5, 1e-12);
}

TEST_F(ManifestInput, BadInputNamesFileAndField) {
  const std::string good = Camera("a.png", "") + "," + Camera("b.png", "", kP2);
  ASSERT_EQ(LoadManifest(Write(Doc(good)), Quiet()).size(), 2u);

  std::string m = Error("{\"drlf_lightfield\": 1,\n \"cameras\": [}");
  EXPECT_CONTAINS(m, "lightfield.json: invalid JSON");
  EXPECT_CONTAINS(m, "line 2");
  m = Error(Doc(Camera("a.png", "", "[[8,0,3.5],[0,8,2.5],[0,0,1]]")));
  EXPECT_CONTAINS(m, "lightfield.json: cameras[0].P: expected 3x4, got 3x3");
  m = Error(Doc(Camera("a.png", "", "[[8,0,3.5,0],[0,8,NaN,0],[0,0,1,0]]")));
  EXPECT_CONTAINS(m, "lightfield.json: invalid JSON");  // NaN is not JSON
  m = Error(Doc(Camera("a.png", "", "[[8,0,3.5,0],[0,8,1e999,0],[0,0,1,0]]")));
  EXPECT_CONTAINS(m, "lightfield.json: invalid JSON: number overflow parsing '1e999'");
  m = Error(Doc(Camera("a.png", "", "[[8,0,3.5,0],[0,8,null,0],[0,0,1,0]]")));
  EXPECT_CONTAINS(m, "cameras[0].P[1][2]: expected a number");
  m = Error(Doc(Camera("a.png", "", "[[8,0,3.5,0],[16,0,7,0],[0,0,1,0]]")));
  EXPECT_CONTAINS(m, "cameras[0].P: singular");
  m = Error(Doc(good + "," + Camera("missing.png", "")));
  EXPECT_CONTAINS(m, "lightfield.json: cameras[2].image: no such file");
  EXPECT_CONTAINS(m, "missing.png");
  m = Error("{\"drlf_lightfield\": 1, \"color\": \"adobe\", \"cameras\": [" + good + "]}");
  EXPECT_CONTAINS(m, "lightfield.json: color: expected \"srgb\" or \"linear\", got \"adobe\"");
  m = Error(Doc(good, ", \"default_focus_depth\": 0"));
  EXPECT_CONTAINS(m, "lightfield.json: default_focus_depth: expected a non-zero finite depth");
  m = Error(Doc(good, ", \"default_aperture_diameter\": -2"));
  EXPECT_CONTAINS(m, "lightfield.json: default_aperture_diameter: expected a diameter");
  m = Error("{\"cameras\": [" + good + "]}");
  EXPECT_CONTAINS(m, "lightfield.json: drlf_lightfield: missing");
  m = Error("{\"drlf_lightfield\": 7, \"cameras\": [" + good + "]}");
  EXPECT_CONTAINS(m, "drlf_lightfield: unsupported version 7");
  m = Error(Doc(Camera("a.png", ", \"row\": 0, \"col\": 0") + "," +
                    Camera("b.png", ", \"row\": 0, \"col\": 0", kP2),
                ", \"grid\": {\"rows\": 1, \"cols\": 2}"));
  EXPECT_CONTAINS(m, "lightfield.json: cameras[1]: duplicate grid index (row 0, col 0)");
  m = Error(Doc(Camera("a.png", ", \"row\": 0, \"col\": 0") + "," + Camera("b.png", "", kP2),
                ", \"grid\": {\"rows\": 1, \"cols\": 2}"));
  EXPECT_CONTAINS(m, "lightfield.json: cameras[1]: row and col are required");
  m = Error(
      Doc(Camera("a.png", ", \"row\": 0, \"col\": 5"), ", \"grid\": {\"rows\": 1, \"cols\": 2}"));
  EXPECT_CONTAINS(m, "cameras[0]: grid index (row 0, col 5) outside the 1x2 grid");
  m = Error(Doc(Camera("a.png", ", \"row\": -1, \"col\": 0")));
  EXPECT_CONTAINS(m, "cameras[0].row");
  m = Error(Doc("{\"image\": \"lf/a.png\", \"K\": [[1,0,0],[0,1,0],[0,0,1]]}"));
  EXPECT_CONTAINS(m, "cameras[0].R: missing");
  m = Error(Doc("{\"image\": \"lf/a.png\"}"));
  EXPECT_CONTAINS(m, "cameras[0]: missing P");
  m = Error(
      Doc(good,
          ", \"camera_surface\": {\"origin\": [0,0,0], \"s_axis\": [1,0,0], \"t_axis\": [2,0,0]}"));
  EXPECT_CONTAINS(m, "lightfield.json: camera_surface");
  m = Error(Doc(""));
  EXPECT_CONTAINS(m, "lightfield.json: cameras: empty");
  m = Error("[1, 2]");
  EXPECT_CONTAINS(m, "lightfield.json");
  // An image of another size names both views.
  WritePng(tmp_.path() / "lf" / "c.png", Pattern(7, 6, 3));
  m = Error(Doc(good + "," + Camera("c.png", "")));
  EXPECT_CONTAINS(m, "c.png");
}

TEST_F(ManifestInput, UnknownKeysAreWarnedAbout) {
  LogCapture log;
  const std::string cams =
      Camera("a.png", ", \"focus\": 3") + "," + Camera("b.png", ", \"focus\": 4", kP2);
  const LightField lf = LoadManifest(Write(Doc(cams, ", \"colour\": \"srgb\"")), Quiet());
  EXPECT_EQ(lf.size(), 2u);
  const std::string out = log.str();
  EXPECT_CONTAINS(out, "unknown key 'colour'");
  EXPECT_CONTAINS(out, "cameras[0].focus: unknown key");
  EXPECT_CONTAINS(out, "also in 1 more cameras");
}

}  // namespace
}  // namespace drlf
