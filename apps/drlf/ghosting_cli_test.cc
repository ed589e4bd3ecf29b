// End-to-end tests of `drlf ghosting` on the tiny built-in sample: the one-line result and its
// JSON, the picture and the render, a given disparity map, and bad input (one line naming it, a
// non-zero status, no output left behind).

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <regex>

#include "cli_testing.h"
#include "drlf/image/image_io.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

class GhostingCliTest : public testing::CliFixture<GhostingCliTest> {
 protected:
  static void ExpectError(const std::string& args, int status, const std::string& mention) {
    const testing::CommandResult r = Run(args);
    EXPECT_EQ(r.status, status) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << args << "\n" << r.err;
  }
};

constexpr const char* kWide = "--focus-depth 400 --aperture disc --aperture-size 4";

TEST_F(GhostingCliTest, HelpTeachesAndTakesTheViewFlagsOfRender) {
  const testing::CommandResult r = Run("ghosting --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s : {"Examples:", "--disparity-map", "--threshold", "--map", "--json",
                        "--focus-depth", "--aperture-size", "--view", "--renderer", "1/2"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST_F(GhostingCliTest, PrintsTheEnergyAndWritesTheMapBesideTheRender) {
  const testing::CommandResult line = Run(std::string("-q ghosting tiny ") + kWide);
  ASSERT_EQ(line.status, 0) << line.err;
  EXPECT_TRUE(std::regex_search(
      line.out, std::regex("^ghost energy [0-9.]+ over [0-9]+% of the pixels \\(defocus >= 1 px "
                           "per spacing\\)\n$")))
      << line.out;

  const testing::CommandResult r =
      Run(std::string("-q ghosting tiny --json --map g.png -o r.png ") + kWide);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double g = j.at("energy"), fraction = j.at("fraction");
  EXPECT_GE(g, 0.0);
  EXPECT_LE(g, 1.0);
  EXPECT_GT(fraction, 0.1);  // focused far behind the scene: most of it is defocused
  EXPECT_LE(fraction, 1.0);
  EXPECT_NE(line.out.find(fmt::format("{:.4f}", g)), std::string::npos) << line.out;
  EXPECT_EQ(j.at("threshold"), 1.0);
  EXPECT_NE(j.at("scene").get<std::string>().find("depth from focus"), std::string::npos);
  const Image render = ReadImage(Path("r.png"));
  EXPECT_EQ(render.width(), 80);
  EXPECT_EQ(render.height(), 60);
  const Image picture = ReadImage(Path("g.png"));
  EXPECT_GT(picture.width(), 160);  // the render, the map and its legend (at least as tall)
  EXPECT_GE(picture.height(), 60);

  // A higher threshold measures fewer pixels.
  const nlohmann::json high =
      nlohmann::json::parse(Run(std::string("-q ghosting tiny --json --threshold 3 ") + kWide).out);
  EXPECT_LT(high.at("fraction").get<double>(), fraction);
}

TEST_F(GhostingCliTest, TakesADisparityMap) {
  ASSERT_EQ(Run("-q depth tiny -o d.pfm --no-png --planes 16").status, 0);
  const testing::CommandResult r =
      Run(std::string("-q ghosting tiny --json --disparity-map d.pfm ") + kWide);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NE(j.at("scene").get<std::string>().find("d.pfm"), std::string::npos);
  EXPECT_GT(j.at("fraction").get<double>(), 0.1);
}

TEST_F(GhostingCliTest, BadInputIsOneLineAndLeavesNoOutput) {
  const std::string out = " --map bad.png -o bad_render.png " + std::string(kWide);
  ExpectError("ghosting tiny --disparity-map missing.pfm" + out, 1, "--disparity-map");
  Image small(10, 10, 1);
  WriteImage(Path("small.pfm"), small);
  ExpectError("ghosting tiny --disparity-map small.pfm" + out, 1, "--disparity-map small.pfm");
  ExpectError("ghosting tiny --threshold nan" + out, 2, "--threshold");
  ExpectError("ghosting tiny --threshold -1" + out, 2, "--threshold");
  ExpectError("ghosting tiny --map g.txt", 2, "--map");
  ExpectError("ghosting missing_lf" + out, 1, "missing_lf");
  EXPECT_FALSE(fs::exists(Path("bad.png")));
  EXPECT_FALSE(fs::exists(Path("bad_render.png")));
}

}  // namespace
}  // namespace drlf
