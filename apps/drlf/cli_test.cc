// End-to-end tests of the drlf binary: run it on a tiny synthetic light field and check outputs,
// exit statuses, the one-line error messages and that failures leave no files behind.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "drlf/image/image_io.h"
#include "drlf/render/gl/gl_context.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;

using testing::ReadTextFile;

int CountLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

class CliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    const Result r = Run("-q synth -o tiny --rows 4 --cols 4 --size 80x60 --supersample 1");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  static fs::path Path(const std::string& name) { return dir_->path() / name; }

  // Runs drlf with args (a shell word list) in the temporary folder, without stdin.
  static Result Run(const std::string& args) {
    return testing::RunCommand(dir_->path(), DRLF_CLI_BINARY, args);
  }

  // The sample's 16 views as shot1.png ... shot16.png in a folder: a plain grid, no calibration.
  static void PlainGrid(const std::string& name) {
    const fs::path dir = Path(name);
    fs::create_directories(dir);
    for (int k = 0; k < 16; ++k)
      fs::copy_file(Path(fmt::format("tiny/views/view_{:02d}_{:02d}.png", k / 4, k % 4)),
                    dir / fmt::format("shot{}.png", k + 1));
  }

  // Nothing with a temporary name is left in the folder after a failure.
  static void ExpectNoTemporaries() {
    for (const auto& e : fs::directory_iterator(dir_->path())) {
      const std::string name = e.path().filename().string();
      EXPECT_TRUE(name.find(".tmp-") == std::string::npos &&
                  name.find("drlf-tmp") == std::string::npos &&
                  name.find(".old-") == std::string::npos)
          << "left behind: " << name;
    }
  }

  static testing::TempDir* dir_;
};

testing::TempDir* CliTest::dir_ = nullptr;

TEST_F(CliTest, HelpTeachesByExample) {
  for (const char* cmd : {"--help", "info --help", "render --help", "sweep --help",
                          "convert --help", "synth --help"}) {
    const Result r = Run(cmd);
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("Examples:"), std::string::npos) << cmd << "\n" << r.out;
  }
}

TEST_F(CliTest, InfoDescribesTheSample) {
  const Result r = Run("info tiny");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("4 x 4 grid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("80 x 60"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("focus range"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("memory"), std::string::npos) << r.out;
}

TEST_F(CliTest, InfoJson) {
  const Result r = Run("info tiny --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cameras"], 16);
  EXPECT_EQ(j["width"], 80);
  EXPECT_EQ(j["height"], 60);
  EXPECT_EQ(j["grid"]["rows"], 4);
  EXPECT_EQ(j["grid"]["cols"], 4);
  EXPECT_TRUE(j["calibrated"].get<bool>());
  EXPECT_NEAR(j["camera_spacing"]["s"].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(j["focus_range"]["disparities"].size(), 2u);
}

// The sample's views under light-field-renderer names (rows counted from the bottom, columns from
// the right, 25 mm apart) with a config.cfg: info says where each quantity came from, and render
// without a focus flag focuses where the config does.
TEST_F(CliTest, LightFieldRendererFolderStatesItsCalibrationAndDefaultView) {
  const fs::path dir = Path("lfr");
  fs::create_directories(dir);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const int j = 3 - r, i = 3 - c;
      const double u = ((4 - i) - 2.5) * 25.0, v = (j - 1.5) * 25.0;
      fs::copy_file(
          Path(fmt::format("tiny/views/view_{:02d}_{:02d}.png", r, c)),
          dir / fmt::format("Original Camera_{:02d}_{:02d}_{:f}_{:f}_30_36.png", j, i, -v, u));
    }
  std::ofstream(dir / "config.cfg") << "focus-distance 2.7 1.2 10.2\nf-stop 2 0.4 5.6\n";
  Result r = Run("info lfr");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("format           lfr"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("where from       grid          file names"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("focal length  file names: the names' lens 30 mm, sensor width 36 mm"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("default focus    depth 2.5"), std::string::npos) << r.out;
  r = Run("info lfr --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["provenance"]["grid"]["origin"], "file names");
  EXPECT_EQ(j["provenance"]["default_focus"]["origin"], "config file");
  EXPECT_NEAR(j["camera_spacing"]["s"].get<double>(), 0.025, 1e-9);
  EXPECT_NEAR(j["focus_range"]["default_depth"].get<double>(), 2.5, 1e-9);
  // The viewer's f/2 of a 50 mm lens (its default) at 2.7 m, seen from 0.2 m behind the cameras.
  const double aperture = 0.025 * 2.5 / 2.7 / 0.025;
  EXPECT_NEAR(j["focus_range"]["default_aperture_diameter"].get<double>(), aperture, 1e-9);

  r = Run("render lfr -o lfr_default.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("the data set's default focus"), std::string::npos) << r.err;
  r = Run("render lfr -o lfr_explicit.png --focus-depth 2.5");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(testing::MaxCodeDifference(Path("lfr_default.png"), Path("lfr_explicit.png")), 0);

  // The config's aperture is the default too: at f/0.5 the disc is 4x wider, 3.7 camera spacings.
  std::ofstream(dir / "config.cfg", std::ios::trunc)
      << "focus-distance 2.7 1.2 10.2\nf-stop 0.5 0.4 5.6\n";
  const double wide = 0.1 * 2.5 / 2.7 / 0.025;
  r = Run("render lfr -o lfr_wide.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("the data set's default, a disc of 3.704"), std::string::npos) << r.err;
  r = Run(
      fmt::format("-q render lfr -o lfr_disc.png --aperture disc --aperture-size {:.17g}", wide));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LE(testing::MaxCodeDifference(Path("lfr_wide.png"), Path("lfr_disc.png")), 1);
  r = Run("-q render lfr -o lfr_tent.png --aperture tent --aperture-size 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(testing::MaxCodeDifference(Path("lfr_wide.png"), Path("lfr_tent.png")), 10);
}

TEST_F(CliTest, SquareCountOfUnnamedViewsWarnsHowToOverride) {
  PlainGrid("square");
  const Result r = Run("info square");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("4 x 4 grid"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("taken as a 4x4 grid, row-major"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("give --grid ROWSxCOLS to override"), std::string::npos) << r.err;
}

// A plain grid of views states no calibration: info speaks in disparity (pixels per camera
// spacing) and prints no depth, in text and in JSON; the sample, calibrated, prints depths.
TEST_F(CliTest, InfoOnAShiftOnlySetPrintsNoDepth) {
  PlainGrid("plain_grid");
  Result r = Run("info plain_grid --grid 4x4");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("focus range      disparities"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pixels per camera spacing"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the depth of a disparity is unknown"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("depths "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("(depth "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("behind the camera surface"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("= d"), std::string::npos) << r.out;
  r = Run("info plain_grid --grid 4x4 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["calibrated"].get<bool>());
  EXPECT_FALSE(j["disparity_model"]["depth_known"].get<bool>());
  EXPECT_TRUE(j["focus_range"]["depths"][0].is_null()) << j.dump(2);
  EXPECT_TRUE(j["focus_range"]["depths"][1].is_null()) << j.dump(2);
  EXPECT_TRUE(j["focus_range"]["default_depth"].is_null()) << j.dump(2);
  EXPECT_TRUE(j["focus_range"]["default_disparity"].is_number());
  // drlf autofocus on it: the sweep's table and result in disparity, no depth.
  r = Run("-q autofocus plain_grid --grid 4x4");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("auto-focus: disparity"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("depth unknown: no calibration"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("behind the camera surface"), std::string::npos) << r.out;
  r = Run("info tiny --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["disparity_model"]["depth_known"].get<bool>());
  EXPECT_TRUE(j["focus_range"]["depths"][0].is_number()) << j.dump(2);
  EXPECT_TRUE(j["focus_range"]["default_depth"].is_number()) << j.dump(2);
}

TEST_F(CliTest, RenderWritesPngOfTheRightSize) {
  const Result r = Run("render tiny -o plain.png --focus-depth 40");
  ASSERT_EQ(r.status, 0) << r.err;
  const ImageSpecInfo spec = ReadImageSpec(Path("plain.png"));
  EXPECT_EQ(spec.width, 80);
  EXPECT_EQ(spec.height, 60);
  EXPECT_NE(r.err.find("rendered 80x60 in"), std::string::npos) << r.err;
}

TEST_F(CliTest, RenderWithSizeApertureAndWeights) {
  const Result r = Run(
      "-q render tiny -o small.exr --size 40x30 --aperture disc --aperture-size 3 --vignetting raw "
      "--position 1.5,1.5,0 --weights small_w.pfm");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "-q prints nothing on success: " << r.err;
  const ImageSpecInfo c = ReadImageSpec(Path("small.exr"));
  EXPECT_EQ(c.width, 40);
  EXPECT_EQ(c.height, 30);
  const ImageSpecInfo w = ReadImageSpec(Path("small_w.pfm"));
  EXPECT_EQ(w.width, 40);
  EXPECT_EQ(w.channels, 1);
}

TEST_F(CliTest, RenderFocusVariants) {
  for (const char* focus :
       {"--focus-disparity 2", "--focus-plane 0,0,30 0,0.3,1",
        "--focus-points 0,0,20 1,0,20 0,1,30", "--focus-depth inf", "--camera-of 1,2 --exclude 1,2",
        "--look-at 0,0,50 --position 0,0,-5"}) {
    const fs::path out = Path("variant.png");
    fs::remove(out);
    const Result r = Run(std::string("-q render tiny -o variant.png ") + focus);
    EXPECT_EQ(r.status, 0) << focus << ": " << r.err;
    EXPECT_TRUE(fs::exists(out)) << focus;
  }
}

TEST_F(CliTest, RenderOnAGroundTruthDepthMap) {
  const fs::path depth = Path("tiny/depth/depth_01_02.pfm");
  ASSERT_TRUE(fs::exists(depth)) << "drlf synth writes depth/depth_RR_CC.pfm";
  const Result r =
      Run("-q render tiny -o dm.png --camera-of 1,2 --focus-depthmap tiny/depth/depth_01_02.pfm");
  EXPECT_EQ(r.status, 0) << r.err;
  const Result r2 = Run(
      "-q render tiny -o dm2.png --focus-depthmap tiny/depth/depth_01_02.pfm --depthmap-camera 1,2 "
      "--aperture-size 3");
  EXPECT_EQ(r2.status, 0) << r2.err;
  // A map of the wrong size names the file and both sizes.
  const Result bad =
      Run("render tiny -o dm3.png --size 40x30 --focus-depthmap tiny/depth/depth_01_02.pfm");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("depth_01_02.pfm"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("40x30"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(Path("dm3.png")));
}

struct BadCase {
  const char* args;     // after "render"
  const char* mention;  // the message names this
  int status;           // 2: command line not understood, 1: bad input
};

// Every bad flag value or input: exit status != 0, one line "drlf: error: ..." naming the input,
// and no output file (nor a temporary one) left behind. One test, so the sample is made once.
TEST_F(CliTest, BadInputGivesOneLineErrorAndNoOutput) {
  const BadCase cases[] = {
      {"tiny -o bad.png --aperture-size nan", "--aperture-size", 2},
      {"tiny -o bad.png --aperture-size inf", "--aperture-size", 2},
      {"tiny -o bad.png --aperture-size -3", "--aperture-size", 2},
      {"tiny -o bad.png --aperture-size 0", "--aperture-size", 2},
      {"tiny -o bad.png --aperture-size 1e9", "--aperture-size", 2},
      {"tiny -o bad.png --size -80x60", "--size", 2},
      {"tiny -o bad.png --size 0x60", "--size", 2},
      {"tiny -o bad.png --fov 200", "--fov", 2},
      {"tiny -o bad.png --focal-length nan", "--focal-length", 2},
      {"tiny -o bad.png --focus-depth nan", "--focus-depth", 2},
      {"tiny -o bad.png --focus-depth 0", "--focus-depth", 2},
      {"tiny -o bad.png --position 1,nan,0", "--position", 2},
      {"tiny -o bad.png --focus-points 0,0,1 0,0,2 0,0,3", "collinear", 2},
      {"tiny -o bad.png --focus-depth 10 --focus-disparity 2", "exclude", 2},
      {"tiny -o bad.png --bits 12", "--bits", 2},
      {"tiny -o bad.png --vignetting sometimes", "--vignetting", 2},
      {"tiny -o bad.png --threads -1", "--threads", 2},
      {"tiny -o bad.png --no-such-flag", "no-such-flag", 2},
      {"tiny -o bad.xyz", "bad.xyz", 2},
      {"tiny", "--output", 2},
      {"tiny -o bad.png --aperture no_such_filter.png", "no_such_filter.png", 1},
      {"no_such_lightfield -o bad.png", "no_such_lightfield", 1},
      {"tiny -o bad.png --exclude 9,9", "--exclude: 9,9", 1},
      {"tiny -o bad.png --camera-of 4,0", "--camera-of", 1},
      {"tiny -o bad.png --camera no_such_camera.json", "no_such_camera.json", 1},
      {"tiny -o bad.png --focus-depthmap no_such_map.pfm", "no_such_map.pfm", 1},
      {"tiny -o no_such_folder/bad.png", "no_such_folder", 1},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.args);
    fs::remove(Path("bad.png"));
    const Result r = Run(std::string("render ") + c.args);
    EXPECT_EQ(r.status, c.status) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("drlf: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.mention), std::string::npos)
        << "expected '" << c.mention << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(Path("bad.png")));
    EXPECT_FALSE(fs::exists(Path("bad.xyz")));
    ExpectNoTemporaries();
  }
}

TEST_F(CliTest, CameraFile) {
  {
    std::ofstream f(Path("cam.json"));
    f << R"({"P": [[80, 0, 39.5, 0], [0, 80, 29.5, 0], [0, 0, 1, 0]], "width": 80, "height": 60})";
  }
  const Result r = Run("-q render tiny -o cam.png --camera cam.json");
  EXPECT_EQ(r.status, 0) << r.err;
  {
    std::ofstream f(Path("badcam.json"));
    f << R"({"P": [[80, 0, 39.5], [0, 80, 29.5], [0, 0, 1]], "width": 80, "height": 60})";
  }
  {
    std::ofstream f(Path("krt.json"));
    f << R"({"K": [[80, 0, 39.5], [0, 80, 29.5], [0, 0, 1]], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
             "t": [0.5, 0, 3], "width": 40, "height": 30})";
  }
  const Result krt = Run("-q render tiny -o krt.png --camera krt.json");
  EXPECT_EQ(krt.status, 0) << krt.err;
  EXPECT_EQ(ReadImageSpec(Path("krt.png")).width, 40);
  const Result bad = Run("render tiny -o badcam.png --camera badcam.json");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("badcam.json: P: expected 3x4"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(Path("badcam.png")));
}

TEST_F(CliTest, ExistingOutputNeedsForce) {
  ASSERT_EQ(Run("-q render tiny -o exists.png").status, 0);
  const auto before = fs::last_write_time(Path("exists.png"));
  const auto size = fs::file_size(Path("exists.png"));
  const Result r = Run("render tiny -o exists.png --aperture-size 3");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("exists.png: already exists"), std::string::npos) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_EQ(fs::last_write_time(Path("exists.png")), before);
  EXPECT_EQ(fs::file_size(Path("exists.png")), size);
  // --force works before or after the subcommand.
  EXPECT_EQ(Run("-q render tiny -o exists.png --aperture-size 3 --force").status, 0);
  EXPECT_EQ(Run("-q --force render tiny -o exists.png").status, 0);
}

TEST_F(CliTest, SweepWritesFramesAndIndex) {
  const Result r = Run("-q sweep tiny -o stack --depths 10:100:3 --no-movie");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"frame_000.png", "frame_001.png", "frame_002.png", "sweep.json"})
    EXPECT_TRUE(fs::exists(Path("stack") / f)) << f;
  const auto j = nlohmann::json::parse(ReadTextFile(Path("stack/sweep.json")));
  ASSERT_EQ(j["frames"].size(), 3u);
  EXPECT_NEAR(j["frames"][0]["depth"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(j["frames"][2]["depth"].get<double>(), 100.0, 1e-9);
  // Uniform in inverse depth: the middle frame is at 1 / mean(1/10, 1/100).
  EXPECT_NEAR(j["frames"][1]["depth"].get<double>(), 2.0 / (0.1 + 0.01), 1e-9);

  // An existing folder is left alone without --force, and nothing is left behind.
  const Result again = Run("sweep tiny -o stack --depths 10:100:2 --no-movie");
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("stack: already exists"), std::string::npos) << again.err;
  EXPECT_TRUE(fs::exists(Path("stack/frame_002.png")));
  ExpectNoTemporaries();
  const Result forced = Run("-q sweep tiny -o stack --disparities 4:1:2 --no-movie --force");
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_FALSE(fs::exists(Path("stack/frame_002.png")));
  ExpectNoTemporaries();
}

TEST_F(CliTest, SweepBadRange) {
  for (const char* range : {"--depths 10:5", "--depths -1:10:3", "--depths 1:nan:3",
                            "--depths 1:10:0", "--disparities 1:2:x"}) {
    const Result r = Run(std::string("sweep tiny -o badstack --no-movie ") + range);
    EXPECT_EQ(r.status, 2) << range << ": " << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(Path("badstack"))) << range;
  }
  ExpectNoTemporaries();
}

TEST_F(CliTest, SweepMakesMoviesWithFfmpeg) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0)
    DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_TOOLS", "ffmpeg is not installed");
  const Result r = Run("-q sweep tiny -o movie --disparities 6:0:4 --size 40x30");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(Path("movie/sweep.gif")));
  EXPECT_TRUE(fs::exists(Path("movie/sweep.mp4")));
}

TEST_F(CliTest, ConvertRoundTrip) {
  const Result r = Run("-q convert tiny -o converted");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(Path("converted/lightfield.json")));
  const Result info = Run("info converted --json");
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["cameras"], 16);
  const Result again = Run("convert tiny -o converted");
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("converted"), std::string::npos);
}

TEST_F(CliTest, SynthValidatesAndListsObjects) {
  const Result list = Run("synth --list-objects");
  ASSERT_EQ(list.status, 0) << list.err;
  EXPECT_NE(list.out.find("tilted panel"), std::string::npos) << list.out;
  const Result bad = Run("synth -o nope --rows 0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--rows"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(Path("nope")));
  const Result missing = Run("synth");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("-o"), std::string::npos) << missing.err;
}

// ---- Fast renderers, drlf bench and the cache (docs/performance.md).

using testing::MaxCodeDifference;

TEST_F(CliTest, RendererFlagPicksAnEquivalentRenderer) {
  for (const char* r : {"raytrace", "coherent"}) {
    const Result res =
        Run(std::string("-q render tiny -o r_") + r +
            ".png --focus-depth 40 --aperture disc --aperture-size 3 --renderer " + r);
    ASSERT_EQ(res.status, 0) << res.err;
  }
  // The coherent renderer matches the reference to float precision: at most one code of 255.
  EXPECT_LE(MaxCodeDifference(Path("r_raytrace.png"), Path("r_coherent.png")), 1);
  const Result bad = Run("render tiny -o r_bad.png --renderer fast");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(CountLines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("--renderer"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(Path("r_bad.png")));
}

TEST_F(CliTest, BenchPrintsOneJsonLinePerConfiguration) {
  const Result r = Run("bench tiny --frames 1 -q");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::set<std::string> configs;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);  // throws (fails) on a malformed line
    const std::string config = j.at("config").get<std::string>();
    configs.insert(config.substr(0, config.find(':')));
    if (j.contains("ms_per_frame")) {
      EXPECT_EQ(j.at("renderer"), "coherent");
      EXPECT_GT(j.at("ms_per_frame").get<double>(), 0.0);
      EXPECT_EQ(j.at("frames"), 1);
    }
  }
  // (The 4x4 grid has only boxes 1 and 3: too few points for the "fit" line, which needs 3.)
  for (const char* c : {"open", "shift-full", "shift-disc13", "general-tent5", "shift-box1",
                        "shift-box3", "memory"})
    EXPECT_TRUE(configs.count(c)) << "missing " << c << " in\n" << r.out;

  const Result one =
      Run("bench tiny --frames 2 -q --renderer raytrace --focus-depth 40 --aperture disc "
          "--aperture-size 3");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("\"config\":\"custom"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("\"renderer\":\"raytrace\""), std::string::npos) << one.out;
  EXPECT_EQ(one.out.find("shift-full"), std::string::npos) << one.out;
  EXPECT_EQ(Run("bench tiny --frames 0").status, 2);
  EXPECT_EQ(Run("bench no-such-folder").status, 1);
}

TEST_F(CliTest, ConvertCacheReopensToTheSameRender) {
  ASSERT_EQ(Run("-q convert tiny -o tinyc --cache").status, 0);
  EXPECT_TRUE(fs::exists(Path("tinyc/lightfield.drlfcache")));
  ASSERT_EQ(Run("-q convert tiny -o tiny.drlfcache").status, 0);
  const Result again = Run("convert tiny -o tiny.drlfcache");
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("already exists"), std::string::npos) << again.err;
  ASSERT_EQ(Run("-q render tiny -o c_png.png --focus-depth 30 --aperture-size 3").status, 0);
  ASSERT_EQ(Run("-q render tiny.drlfcache -o c_file.png --focus-depth 30 --aperture-size 3").status,
            0);
  ASSERT_EQ(Run("-q render tinyc -o c_dir.png --focus-depth 30 --aperture-size 3").status, 0);
  EXPECT_EQ(MaxCodeDifference(Path("c_png.png"), Path("c_file.png")), 0);
  EXPECT_EQ(MaxCodeDifference(Path("c_png.png"), Path("c_dir.png")), 0);
  std::ofstream(Path("broken.drlfcache")) << "DRLFCACHE";
  const Result broken = Run("info broken.drlfcache");
  EXPECT_NE(broken.status, 0);
  EXPECT_EQ(CountLines(broken.err), 1) << broken.err;
}

// ---- The OpenGL renderer (--renderer gl and gl-accum, docs/gl.md).

// Why this machine cannot make a headless OpenGL context, or "" when it can (asked once).
const std::string& GlProbe() {
  static const std::string why = [] {
    try {
      GlContext::CreateHeadless();
      return std::string();
    } catch (const GlError& e) {
      return std::string(e.what());
    }
  }();
  return why;
}

#define DRLF_REQUIRE_GL_CLI() \
  if (!GlProbe().empty())     \
  DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_GL", "no OpenGL through EGL here: " << GlProbe())

TEST_F(CliTest, GlRenderMatchesTheRayTracerWithinOneCode) {
  DRLF_REQUIRE_GL_CLI();
  // On the camera plane with a disc (single pass), the general case (behind C, rotated, tent,
  // raw vignetting) with the accumulation method, and a depth map (the single pass's per-ray
  // inputs, whichever method is named).
  const std::pair<const char*, const char*> cases[3] = {
      {"gl", "--focus-depth 40 --aperture disc --aperture-size 3"},
      {"gl-accum",
       "--focus-depth 30 --position 0.3,-0.2,-4 --rotate 3,-2,1 --aperture tent --aperture-size 3 "
       "--vignetting raw"},
      {"gl-accum",
       "--focus-depthmap tiny/depth/depth_01_02.pfm --depthmap-camera 1,2 --position 0.3,-0.2,-4 "
       "--aperture disc --aperture-size 3"}};
  for (int k = 0; k < 3; ++k) {
    const auto& [gl, flags] = cases[k];
    for (const char* r : {"raytrace", gl}) {
      const Result res =
          Run(fmt::format("-q render tiny -o gl_{}_{}.png {} --renderer {}", k, r, flags, r));
      ASSERT_EQ(res.status, 0) << res.err;
    }
    EXPECT_LE(MaxCodeDifference(Path(fmt::format("gl_{}_raytrace.png", k)),
                                Path(fmt::format("gl_{}_{}.png", k, gl))),
              1)
        << flags << " --renderer " << gl;
  }
}

TEST_F(CliTest, GlSweepAndBenchRunOnOneContext) {
  DRLF_REQUIRE_GL_CLI();
  const Result sweep = Run("-q sweep tiny -o gl_stack --depths 10:100:3 --no-movie --renderer gl");
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  for (const char* f : {"frame_000.png", "frame_001.png", "frame_002.png", "sweep.json"})
    EXPECT_TRUE(fs::exists(Path("gl_stack") / f)) << f;
  const Result bench = Run("bench tiny --frames 1 -q --renderer gl-accum");
  ASSERT_EQ(bench.status, 0) << bench.err;
  std::istringstream lines(bench.out);
  std::string line;
  int timed = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    if (!j.contains("ms_per_frame")) continue;
    ++timed;
    EXPECT_EQ(j.at("renderer"), "gl");
    EXPECT_EQ(j.at("method"), "accum");
    EXPECT_GT(j.at("ms_per_frame").get<double>(), 0.0);
  }
  EXPECT_GE(timed, 4) << bench.out;  // shift-full, shift-disc13, general-tent5, shift-box1, ...
}

TEST_F(CliTest, GlBadInputGivesOneLineErrors) {
  DRLF_REQUIRE_GL_CLI();
  const Result bad = Run("render tiny -o gl_bad.png --renderer gl-fast");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("gl-accum"), std::string::npos) << bad.err;
}

TEST_F(CliTest, GlWithoutEglDisplayIsAOneLineInputError) {
  // glvnd's libEGL with no vendor library: no EGL display can be made (set for the child only).
  // Where there is no OpenGL at all, a plain run shows the error.
  const Result none =
      GlProbe().empty() ? testing::RunCommand(
                              dir_->path(), "/usr/bin/env",
                              std::string("__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json ") +
                                  DRLF_CLI_BINARY + " -q render tiny -o gl_none.png --renderer gl")
                        : Run("-q render tiny -o gl_none.png --renderer gl");
  if (none.status == 0) GTEST_SKIP() << "this libEGL is not glvnd: EGL cannot be hidden";
  EXPECT_EQ(none.status, 1) << none.err;
  EXPECT_NE(none.err.find("--renderer gl"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("coherent"), std::string::npos) << none.err;
  EXPECT_EQ(CountLines(none.err), 1) << none.err;
  EXPECT_FALSE(fs::exists(Path("gl_none.png")));
}

}  // namespace
}  // namespace drlf
