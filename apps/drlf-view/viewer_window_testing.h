#pragma once
// Shared by drlf-view's window tests (viewer_test.cc, viewer_layout_test.cc): the fixture that
// makes the built-in sample and runs drlf-view in an X server of its own, and their helpers.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/render/desired_camera.h"
#include "drlf/testing/testing.h"

namespace drlf::viewer::window_testing {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCommand;
using testing::TempDir;

// The viewer's frame in these tests: twice the sample's 160x120 views.
constexpr int kW = 320, kH = 240;

class ViewerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(DRLF_XVFB_RUN).empty())
      DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_GL",
                        "xvfb-run is not installed (scripts/setup.sh installs it)");
    // A small built-in sample: 8x8 views of 160x120, exact depth (src/drlf/synth).
    const CommandResult r =
        RunCommand(dir_.path(), DRLF_CLI_BINARY,
                   "synth -q -o sample --rows 8 --cols 8 --size 160x120 --supersample 1");
    ASSERT_EQ(r.status, 0) << r.err;
    sample_ = dir_.path() / "sample";
  }

  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_.path() / name) << text;
  }

  // Runs drlf-view in a fresh X server of its own.
  CommandResult Viewer(const std::string& args) {
    return RunCommand(
        dir_.path(), DRLF_XVFB_RUN,
        std::string("-a -s '-screen 0 1280x1024x24' ") + DRLF_VIEW_BINARY + " " + args);
  }

  // The default desired camera at the window's frame size (what a scripted session shows).
  static DesiredCamera WindowCamera(const LightField& lf) {
    DesiredCameraEdit edit;
    edit.size = std::pair{kW, kH};
    return MakeDesiredCamera(lf, DesiredCamera::Default(lf), edit);
  }

  LightField Load() {
    LoadOptions o;
    o.show_progress = false;
    return LoadLightField(sample_, o);
  }

  nlohmann::json ReadJson(const std::string& name) {
    return nlohmann::json::parse(testing::ReadTextFile(dir_.path() / name));
  }

  // The scripted session of actions.json on the sample in a 320x240 window without panels,
  // saving shot.png, view.json and status.json: it must exit 0 and report no error.
  void RunScriptedSession(nlohmann::json* status) {
    const CommandResult r = Viewer(
        "sample --size 320x240 --no-ui --script actions.json --screenshot shot.png "
        "--save-view view.json --save-status status.json --exit");
    ASSERT_EQ(r.status, 0) << r.err;
    *status = ReadJson("status.json");
    EXPECT_EQ((*status)["error"], false) << status->dump(2);
  }

  TempDir dir_;
  fs::path sample_;
};

// PSNR of two 8-bit files on their codes (sRGB values in [0, 1]).
inline double FilePsnr(const fs::path& a, const fs::path& b) {
  ReadOptions o;
  o.encoding = ColorEncoding::kLinear;  // the codes themselves, / 255
  return Psnr(ReadImage(a, o), ReadImage(b, o));
}

}  // namespace drlf::viewer::window_testing

namespace drlf::viewer {
// What every window test file uses.
namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCommand;
using window_testing::FilePsnr;
using window_testing::kH;
using window_testing::kW;
using window_testing::ViewerTest;
}  // namespace drlf::viewer
