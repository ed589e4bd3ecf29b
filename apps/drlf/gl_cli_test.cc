// End-to-end tests of --renderer gl and gl-accum (the OpenGL renderer of Section 7.3) in render,
// sweep and bench, against --renderer raytrace, and their one-line errors.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "drlf/image/image_io.h"
#include "drlf/render/gl/gl_context.h"
#include "drlf/testing/testing.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;
using Result = testing::CommandResult;

class GlCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    const Result r = Run("-q synth -o tiny --rows 4 --cols 4 --size 80x60 --supersample 1");
    ASSERT_EQ(r.status, 0) << r.err;
    // Whether this machine has any EGL display: the OpenGL cases skip without one.
    try {
      GlContext::CreateHeadless();
      has_gl_ = true;
    } catch (const GlError& e) {
      probe_err_ = e.what();
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path Path(const std::string& name) { return dir_->path() / name; }
  static Result Run(const std::string& args) {
    return testing::RunCommand(dir_->path(), DRLF_CLI_BINARY, args);
  }

  static testing::TempDir* dir_;
  static bool has_gl_;
  static std::string probe_err_;
};

testing::TempDir* GlCliTest::dir_ = nullptr;
bool GlCliTest::has_gl_ = false;
std::string GlCliTest::probe_err_;

#define DRLF_REQUIRE_GL_CLI() \
  if (!has_gl_) GTEST_SKIP() << "no OpenGL through EGL here: " << probe_err_

// Largest difference between two 8-bit images' codes.
int MaxCodeDifference(const fs::path& a, const fs::path& b) {
  const Image x = ReadImage(a), y = ReadImage(b);
  EXPECT_EQ(x.size_bytes(), y.size_bytes());
  int m = 0;
  const auto* p = x.data<uint8_t>();
  const auto* q = y.data<uint8_t>();
  for (size_t i = 0; i < std::min(x.size_bytes(), y.size_bytes()); ++i)
    m = std::max(m, std::abs(static_cast<int>(p[i]) - static_cast<int>(q[i])));
  return m;
}

TEST_F(GlCliTest, RenderMatchesTheRayTracerWithinOneCode) {
  DRLF_REQUIRE_GL_CLI();
  // On the camera plane with a disc (single pass), and the general case (behind C, rotated, tent,
  // raw vignetting) with the accumulation method.
  const std::pair<const char*, const char*> cases[2] = {
      {"gl", "--focus-depth 40 --aperture disc --aperture-size 3"},
      {"gl-accum",
       "--focus-depth 30 --position 0.3,-0.2,-4 --rotate 3,-2,1 --aperture tent --aperture-size 3 "
       "--vignetting raw"}};
  for (const auto& [gl, flags] : cases) {
    for (const char* r : {"raytrace", gl}) {
      const Result res =
          Run(fmt::format("-q render tiny -o {}_{}.png {} --renderer {}", gl, r, flags, r));
      ASSERT_EQ(res.status, 0) << res.err;
    }
    EXPECT_LE(MaxCodeDifference(Path(fmt::format("{}_raytrace.png", gl)),
                                Path(fmt::format("{}_{}.png", gl, gl))),
              1)
        << flags << " --renderer " << gl;
  }
}

TEST_F(GlCliTest, SweepAndBenchRunOnOneContext) {
  DRLF_REQUIRE_GL_CLI();
  const Result sweep = Run("-q sweep tiny -o stack --depths 10:100:3 --no-movie --renderer gl");
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  for (const char* f : {"frame_000.png", "frame_001.png", "frame_002.png", "sweep.json"})
    EXPECT_TRUE(fs::exists(Path("stack") / f)) << f;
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

TEST_F(GlCliTest, BadInputGivesOneLineErrors) {
  DRLF_REQUIRE_GL_CLI();
  // A depth-map focal surface is not planar: the GL renderer refuses it and names the flag.
  const Result dm =
      Run("-q render tiny -o dm.png --renderer gl --focus-depthmap tiny/depth/depth_01_02.pfm "
          "--depthmap-camera 1,2");
  EXPECT_EQ(dm.status, 1);
  EXPECT_NE(dm.err.find("--renderer gl"), std::string::npos) << dm.err;
  EXPECT_EQ(std::count(dm.err.begin(), dm.err.end(), '\n'), 1) << dm.err;
  EXPECT_FALSE(fs::exists(Path("dm.png")));
  const Result bad = Run("render tiny -o bad.png --renderer gl-fast");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("gl-accum"), std::string::npos) << bad.err;
}

TEST_F(GlCliTest, NoEglDisplayIsAOneLineInputError) {
  // glvnd's libEGL with no vendor library: no EGL display can be made (set for the child only).
  // Where there is no OpenGL at all, a plain run shows the error.
  const Result none =
      has_gl_
          ? testing::RunCommand(dir_->path(), "/usr/bin/env",
                                std::string("__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json ") +
                                    DRLF_CLI_BINARY + " -q render tiny -o none2.png --renderer gl")
          : Run("-q render tiny -o none2.png --renderer gl");
  if (none.status == 0) GTEST_SKIP() << "this libEGL is not glvnd: EGL cannot be hidden";
  EXPECT_EQ(none.status, 1) << none.err;
  EXPECT_NE(none.err.find("--renderer gl"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("coherent"), std::string::npos) << none.err;
  EXPECT_EQ(std::count(none.err.begin(), none.err.end(), '\n'), 1) << none.err;
  EXPECT_FALSE(fs::exists(Path("none2.png")));
}

}  // namespace
}  // namespace drlf
