// End-to-end tests of the focus subcommands (scores, depth, evaluate-depth, autofocus, radiance)
// and of `drlf render --focus-planes`, on a tiny built-in sample: outputs, exit statuses, one-line
// errors, and no partial output after a failure.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_testing.h"
#include "drlf/image/image_io.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

// The suite's folder holds `tiny` (cli_testing.h).
class FocusCliTest : public testing::CliFixture<FocusCliTest> {
 protected:
  using Output = testing::CommandResult;

  static fs::path At(const std::string& name) { return Path(name); }

  static std::string Slurp(const fs::path& p) { return testing::ReadTextFile(p); }

  // Runs the drlf binary with args in the suite's folder.
  static Output Drlf(const std::string& args) { return Run(args); }

  // A failure: the status, one line on stderr that names `mention`.
  static void ExpectError(const std::string& args, int status, const std::string& mention) {
    const Output r = Drlf(args);
    EXPECT_EQ(r.status, status) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << args << "\n" << r.err;
  }
};

TEST_F(FocusCliTest, HelpTeachesByExample) {
  for (const char* cmd : {"scores --help", "depth --help", "evaluate-depth --help",
                          "autofocus --help", "radiance --help"}) {
    const Output r = Drlf(cmd);
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("Examples:"), std::string::npos) << cmd;
  }
  EXPECT_NE(Drlf("render --help").out.find("--focus-planes"), std::string::npos);
}

TEST_F(FocusCliTest, DepthWritesPfmAndPictureAndEvaluates) {
  const Output r = Drlf("-q depth tiny -o d.pfm --planes 24");
  ASSERT_EQ(r.status, 0) << r.err;
  const Image d = ReadImage(At("d.pfm"));
  EXPECT_EQ(d.width(), 80);
  EXPECT_EQ(d.height(), 60);
  EXPECT_TRUE(fs::exists(At("d.png")));
  // A map against itself: no bad pixels, no error.
  const Output e = Drlf("-q evaluate-depth d.pfm d.pfm --border 5");
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_NE(e.out.find("BadPix(0.07) 0.00%  MSE*100 0.000"), std::string::npos) << e.out;
  // The error picture by default beside the map: no pixel is bad, so none is magenta.
  const Image pic = ReadImage(At("d_error.png"));
  EXPECT_GE(pic.width(), 80);
  int magenta = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x)
      magenta += pic.LinearAt(x, y, 0) > 0.99f && pic.LinearAt(x, y, 1) < 0.01f &&
                 pic.LinearAt(x, y, 2) > 0.99f;
  EXPECT_EQ(magenta, 0);
  // A map with a 10x10 block off by 1 px: those 100 pixels are bad and magenta.
  Image off = d;
  for (int y = 20; y < 30; ++y)
    for (int x = 30; x < 40; ++x) off.at(x, y, 0) += 1.0f;
  WriteImage(At("off.pfm"), off);
  const Output o = Drlf("-q evaluate-depth off.pfm d.pfm --border 5");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find(fmt::format("BadPix(0.07) {:.2f}%", 100.0 * 100 / (70 * 50))),
            std::string::npos)
      << o.out;
  const Image opic = ReadImage(At("off_error.png"));
  magenta = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x)
      magenta += opic.LinearAt(x, y, 0) > 0.99f && opic.LinearAt(x, y, 1) < 0.01f &&
                 opic.LinearAt(x, y, 2) > 0.99f;
  EXPECT_EQ(magenta, 100);
  ASSERT_EQ(Drlf("-q depth tiny -o z.pfm --as depth --no-png --planes 8").status, 0);
  ASSERT_EQ(Drlf("-q depth tiny -o f.pfm --no-png --planes 8 --focus-cue 0.3").status, 0);
  EXPECT_TRUE(fs::exists(At("f.pfm")));
  EXPECT_FALSE(fs::exists(At("z.png")));
  // Not overwritten without --force.
  ExpectError("-q depth tiny -o d.pfm --planes 8", 1, "d.pfm");
}

TEST_F(FocusCliTest, DepthRejectsBadInput) {
  ExpectError("-q depth tiny -o d2.png", 2, "-o");
  ExpectError("-q depth missing -o d2.pfm", 1, "missing");
  ExpectError("-q depth tiny -o d2.pfm --planes 2", 2, "--planes");
  ExpectError("-q depth tiny -o d2.pfm --range=1:1", 2, "--range");
  ExpectError("-q depth tiny -o d2.pfm --cost median", 2, "--cost");
  ExpectError("-q depth tiny -o d2.pfm --keep 1.5", 2, "--keep");
  ExpectError("-q depth tiny -o d2.pfm --view 9,9", 1, "--view");
  ExpectError("-q depth tiny -o d2.pfm --focus-cue 1.5", 2, "--focus-cue");
  ExpectError("-q depth tiny -o d2.pfm --focus-cue nan", 2, "--focus-cue");
  ExpectError("-q depth tiny -o d2.pfm --focus-cue 0.5 --method wta", 2, "--focus-cue");
  ExpectError("-q depth tiny -o d2.pfm --focus-radius 100", 2, "--focus-radius");
  ExpectError("-q depth tiny -o d2.pfm --deviation-window 9", 2, "--deviation-window");
  ExpectError("-q depth tiny -o d2.pfm --deviation-window -1", 2, "--deviation-window");
  ExpectError("-q depth tiny -o d2.pfm --median-keep nan", 2, "--median-keep");
  ExpectError("-q depth tiny -o d2.pfm --median-keep -2", 2, "--median-keep");
  EXPECT_FALSE(fs::exists(At("d2.pfm")));
  EXPECT_FALSE(fs::exists(At("d2.png")));
  ExpectError("-q evaluate-depth nothere.pfm nothere.pfm", 1, "nothere.pfm");
}

TEST_F(FocusCliTest, MultiFocalRender) {
  const Output r = Drlf(
      "-q render tiny -o mf.png --focus-planes 14:120:8 --squash-to 2 --n-best 2 "
      "--shrink-aperture --aperture-size 3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadImage(At("mf.png")).width(), 80);
  ASSERT_EQ(Drlf("-q render tiny -o mfd.png --focus-planes 20:3:6 --focus-planes-disparity").status,
            0);
  ExpectError("-q render tiny -o bad.png --focus-planes 14:120:8 --squash-to 9", 2, "--squash-to");
  ExpectError("-q render tiny -o bad.png --squash-to 2", 2, "--focus-planes");
  ExpectError("-q render tiny -o bad.png --focus-planes 14:120", 2, "--focus-planes");
  ExpectError("-q render tiny -o bad.png --focus-planes 14:120:8 --focus-depth 40", 2,
              "--focus-planes");
  ExpectError("-q render tiny -o bad.png --focus-planes 14:120:8 --squash-function median", 2,
              "--squash-function");
  EXPECT_FALSE(fs::exists(At("bad.png")));
}

TEST_F(FocusCliTest, ScoresFolder) {
  const Output r = Drlf("-q scores tiny -o sc --planes 14:120:8 --squash-to 4");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(Slurp(At("sc") / "scores.json"));
  ASSERT_EQ(j["planes"].size(), 4u);
  EXPECT_EQ(j["squashed_from"], 8);
  for (const auto& p : j["planes"]) {
    EXPECT_TRUE(fs::exists(At("sc") / p["texture"].get<std::string>()));
    EXPECT_TRUE(fs::exists(At("sc") / p["picture"].get<std::string>()));
  }
  EXPECT_TRUE(fs::exists(At("sc") / "best_plane.png"));
  ExpectError("-q scores tiny -o sc --planes 14:120:8", 1, "sc");  // exists, no --force
  ExpectError("-q scores tiny -o sc2 --planes 14:120:4 --squash-to 5", 2, "--squash-to");
  EXPECT_FALSE(fs::exists(At("sc2")));
}

TEST_F(FocusCliTest, AutofocusAndClickToFocus) {
  const Output a = Drlf("-q autofocus tiny --planes 14:120:8 --region 20,15,30,20");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_NE(a.out.find("auto-focus: depth"), std::string::npos) << a.out;
  const Output c = Drlf("-q autofocus tiny --planes 14:120:8 --pixel 40,30");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("point ("), std::string::npos) << c.out;
  ExpectError("-q autofocus tiny --region 1,2,3", 2, "--region");
  ExpectError("-q autofocus tiny --pixel 500,30", 1, "--pixel");
  // The ranges of its schema rows (Schema::kAutofocus), in the flag's terms: the same message as
  // Python's (python/tests/test_errors.py).
  ExpectError("-q autofocus tiny --n-best 0", 2, "--n-best: expected 1..4096 planes, got 0");
  ExpectError("-q autofocus tiny --n-best 2.5", 2, "--n-best: expected 1..4096 planes, got 2.5");
}

TEST_F(FocusCliTest, RadianceColumn) {
  const Output r = Drlf("-q radiance tiny --pixel 40,30 -o col.png --depths 20:110:3 --cell 8");
  ASSERT_EQ(r.status, 0) << r.err;
  const Image col = ReadImage(At("col.png"));
  EXPECT_GE(col.height(), 3 * 32);  // three rows of 4x4 cells of 8 px (cube at least 96 px)
  EXPECT_NE(r.out.find("smoothest radiance image"), std::string::npos);
  ExpectError("-q radiance tiny --pixel 40 -o col2.png", 2, "--pixel");
  EXPECT_FALSE(fs::exists(At("col2.png")));
}

}  // namespace
}  // namespace drlf

namespace drlf {
namespace {

// Virtual cameras and the occlusion test from the command line (docs/sampling.md): the tiny
// sample has its depth/ folder, so `auto` uses the given maps; the render differs from the exact
// one where the near focus defocuses the back wall, and bad values get one line each.
TEST_F(FocusCliTest, VirtualCamerasRenderAndRefuseBadInput) {
  const std::string base =
      "-q --force render tiny --focus-depth 15 --aperture disc --aperture-size 3";
  ASSERT_EQ(Drlf(base + " -o exact.exr").status, 0);
  const Output r = Drlf(
      "--force render tiny --focus-depth 15 --aperture disc --aperture-size 3 "
      "--virtual-cameras 4 --camera-depth given -o vc.exr");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("4 virtual cameras per spacing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("depth maps from"), std::string::npos) << r.err;
  const Image a = ReadImage(At("exact.exr")), b = ReadImage(At("vc.exr"));
  ASSERT_EQ(a.width(), b.width());
  double diff = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) diff += std::abs(a.at(x, y, 0) - b.at(x, y, 0));
  EXPECT_GT(diff / (a.width() * a.height()), 1e-4);  // the ghosts are gone: another picture
  // The view file keeps the sampling, and renders the same picture again.
  ASSERT_EQ(Drlf(base + " --virtual-cameras 4 -o vc2.exr --save-view vc.json").status, 0);
  EXPECT_NE(Slurp(At("vc.json")).find("\"virtual_cameras\": \"4\""), std::string::npos);
  ExpectError(base + " --virtual-cameras 9 -o bad.png", 2, "--virtual-cameras");
  ExpectError(base + " --max-copy-px nan -o bad.png", 2, "--max-copy-px");
  ExpectError(base + " --occlusion-tolerance 0 -o bad.png", 2, "--occlusion-tolerance");
  EXPECT_FALSE(fs::exists(At("bad.png")));
}

}  // namespace
}  // namespace drlf
