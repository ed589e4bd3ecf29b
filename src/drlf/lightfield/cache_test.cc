#include "drlf/lightfield/cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

#include "drlf/lightfield/loaders.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

// A 3x4 shift-only grid of 9x7 random views of the given format and channel count.
LightField MakeGrid(PixelFormat format, int channels) {
  const GridShape grid{3, 4};
  std::mt19937 rng(7);
  std::vector<DataCamera> cams;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      DataCamera cam;
      cam.image = Image(9, 7, channels, format, ColorEncoding::kSRGB);
      auto* p = static_cast<uint8_t*>(cam.image.raw());
      for (size_t i = 0; i < cam.image.size_bytes(); ++i) p[i] = static_cast<uint8_t>(rng());
      cam.grid = GridIndex{r, c};
      cam.projection = ShiftOnlyProjection(r, c, grid, 9, 7);
      cam.name = "view " + std::to_string(r) + "," + std::to_string(c);
      cams.push_back(std::move(cam));
    }
  LightField lf(std::move(cams), grid);
  lf.set_calibrated(false);
  lf.set_source_format("grid");
  lf.depth_range = std::pair{2.0, 30.0};
  lf.default_focus_depth = 7.5;
  lf.default_aperture_diameter = 3.25;
  lf.provenance.grid = {Origin::kGuessed, "12 views taken as a 3x4 grid"};
  lf.provenance.baseline = {Origin::kConfig, "config.cfg"};
  lf.provenance.notes = {"the metric scale is unknown"};
  return lf;
}

void ExpectSameLightField(const LightField& a, const LightField& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_TRUE(a.grid() && b.grid());
  EXPECT_EQ(a.grid()->rows, b.grid()->rows);
  EXPECT_EQ(a.grid()->cols, b.grid()->cols);
  EXPECT_EQ(a.calibrated(), b.calibrated());
  EXPECT_EQ(a.source_format(), b.source_format());
  EXPECT_EQ(a.depth_range, b.depth_range);
  EXPECT_EQ(a.default_focus_depth, b.default_focus_depth);
  EXPECT_EQ(a.default_aperture_diameter, b.default_aperture_diameter);
  EXPECT_EQ(a.provenance.grid.origin, b.provenance.grid.origin);
  EXPECT_EQ(a.provenance.grid.detail, b.provenance.grid.detail);
  EXPECT_EQ(a.provenance.baseline.origin, b.provenance.baseline.origin);
  EXPECT_EQ(a.provenance.positions.origin, b.provenance.positions.origin);
  EXPECT_EQ(a.provenance.notes, b.provenance.notes);
  EXPECT_EQ(a.CentreCamera(), b.CentreCamera());
  EXPECT_TRUE(a.surface().normal().isApprox(b.surface().normal()));
  for (size_t i = 0; i < a.size(); ++i) {
    const DataCamera &x = a.camera(i), &y = b.camera(i);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.grid, y.grid);
    EXPECT_EQ(x.pixel_from_world(), y.pixel_from_world());
    EXPECT_EQ(x.st, y.st);
    EXPECT_EQ(x.image.format(), y.image.format());
    EXPECT_EQ(x.image.encoding(), y.image.encoding());
    ASSERT_EQ(x.image.size_bytes(), y.image.size_bytes());
    EXPECT_EQ(0, std::memcmp(x.image.raw(), y.image.raw(), x.image.size_bytes()));
    EXPECT_EQ(x.image.LinearAt(3, 2, 1), y.image.LinearAt(3, 2, 1));
  }
}

TEST(Cache, RoundTripIsExactAndMapsTheViews) {
  testing::TempDir tmp;
  for (const auto& [format, channels] :
       {std::pair{PixelFormat::kU8, 3}, std::pair{PixelFormat::kU16, 1}}) {
    const LightField lf = MakeGrid(format, channels);
    const auto path = tmp.path() / ("set" + ToString(format) + kCacheExtension);
    WriteLightFieldCache(lf, path);
    ASSERT_TRUE(IsLightFieldCache(path));
    const LightField back = OpenLightFieldCache(path);
    ExpectSameLightField(lf, back);
    EXPECT_TRUE(back.camera(0).image.is_view());
    // A copy owns its pixels; writes to a mapped view never reach the file.
    Image copy = back.camera(1).image;
    EXPECT_FALSE(copy.is_view());
    EXPECT_NE(copy.raw(), back.camera(1).image.raw());
    LightField again = OpenLightFieldCache(path);
    static_cast<uint8_t*>(again.mutable_cameras()[0].image.raw())[0] ^= 0xFF;
    ExpectSameLightField(lf, OpenLightFieldCache(path));
  }
}

TEST(Cache, LoaderOpensACacheFileOrOneBesideTheManifest) {
  testing::TempDir tmp;
  const LightField lf = MakeGrid(PixelFormat::kU8, 3);
  const auto file = tmp.path() / "a.drlfcache";
  WriteLightFieldCache(lf, file);
  LoadOptions o;
  o.show_progress = false;
  const LightField a = LoadLightField(file, o);
  EXPECT_TRUE(a.camera(0).image.is_view());
  ExpectSameLightField(lf, a);
  const auto dir = tmp.path() / "folder";
  WriteManifestFolder(lf, dir);
  EXPECT_FALSE(LoadLightField(dir, o).camera(0).image.is_view());  // decoded PNGs
  WriteLightFieldCache(lf, dir / kCacheFileName);
  const LightField b = LoadLightField(dir, o);
  EXPECT_TRUE(b.camera(0).image.is_view());
  ExpectSameLightField(lf, b);
}

TEST(Cache, RefusesToOverwriteAndRejectsBadFiles) {
  testing::TempDir tmp;
  const LightField lf = MakeGrid(PixelFormat::kU8, 3);
  const auto path = tmp.path() / "x.drlfcache";
  WriteLightFieldCache(lf, path);
  EXPECT_THROW(WriteLightFieldCache(lf, path), OutputExistsError);
  WriteLightFieldCache(lf, path, /*overwrite=*/true);
  EXPECT_THROW(OpenLightFieldCache(tmp.path() / "missing.drlfcache"), InputError);
  // Truncated: the last view lies past the end.
  const auto cut = tmp.path() / "cut.drlfcache";
  std::filesystem::copy_file(path, cut);
  std::filesystem::resize_file(cut, std::filesystem::file_size(path) - 10);
  EXPECT_THROW(OpenLightFieldCache(cut), InputError);
  // Not a cache.
  const auto junk = tmp.path() / "junk.drlfcache";
  std::ofstream(junk) << "this is not a light field cache at all, just some text";
  EXPECT_FALSE(IsLightFieldCache(junk));
  EXPECT_THROW(OpenLightFieldCache(junk), InputError);
  // A damaged header.
  const auto bad = tmp.path() / "bad.drlfcache";
  std::filesystem::copy_file(path, bad);
  {
    std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(41);
    f.write("\x01\x02", 2);
  }
  EXPECT_THROW(OpenLightFieldCache(bad), InputError);
  // No temporary files are left behind.
  for (const auto& e : std::filesystem::directory_iterator(tmp.path()))
    EXPECT_EQ(e.path().filename().string().find("drlf-tmp"), std::string::npos);
}

}  // namespace
}  // namespace drlf

namespace drlf {

// Two writers of the same cache at once (two threads here; processes behave the same, each with
// its own temporary file): every reader in between and the file after see one whole cache, one
// writer's or the other's, never a mix, and no temporary file is left.
TEST(Cache, ConcurrentWritersNeverLeaveAMixedOrPartialFile) {
  testing::TempDir tmp;
  const LightField a = MakeGrid(PixelFormat::kU8, 3), b = MakeGrid(PixelFormat::kU8, 4);
  ASSERT_NE(a.camera(0).image.channels(), b.camera(0).image.channels());
  const auto path = tmp.path() / "same.drlfcache";
  WriteLightFieldCache(a, path);
  std::atomic<bool> done{false};
  auto writer = [&](const LightField& lf) {
    for (int k = 0; k < 20; ++k) WriteLightFieldCache(lf, path, /*overwrite=*/true);
  };
  int opened = 0;
  std::thread reader([&] {
    while (!done) {
      const LightField r = OpenLightFieldCache(path);  // throws (fails the test) on a partial file
      const bool is_a = r.camera(0).image.channels() == 3;
      ExpectSameLightField(r, is_a ? a : b);
      ++opened;
    }
  });
  std::thread wa(writer, std::cref(a)), wb(writer, std::cref(b));
  wa.join();
  wb.join();
  done = true;
  reader.join();
  EXPECT_GT(opened, 0);
  const LightField last = OpenLightFieldCache(path);
  EXPECT_EQ(last.size(), a.size());
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(tmp.path()))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1) << "temporary files left behind";
}

}  // namespace drlf
