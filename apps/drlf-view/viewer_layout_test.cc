// drlf-view in a real window under Xvfb, issue 28's cases: navigation that stays on the data,
// the picture never under a panel, sets without calibration in disparity, the quilt export.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/testing/testing.h"
#include "drlf/view/view_file.h"
#include "layout.h"
#include "navigation.h"
#include "viewer_window_testing.h"

namespace drlf::viewer {
namespace {

// ---- Issue 28: navigation that stays on the data, the picture never hidden, uncalibrated sets.

// The knights (Stanford, shift-only: no calibration) in a window of its own; fs path or skip.
#define REQUIRE_KNIGHTS(var) DRLF_REQUIRE_SHARED_DATA(var, "stanford-lego-knights-17x17")

// O, then right-drags about the focal surface's point under the cursor across most of the
// window and back: the camera swings across the grid, and every view on the way has cameras in
// its aperture (the rate is scaled so a drag across the window spans the grid, however far the
// pivot: on the knights it is hundreds of spacings away).
TEST_F(ViewerTest, RotatingAboutAPointOnTheKnightsKeepsCamerasInTheApertureAllTheWay) {
  REQUIRE_KNIGHTS(knights);
  Write("actions.json", R"([{"wait": "exact"}, {"key": "O"},
    {"drag": [[256, 200], [460, 200]], "button": "right", "steps": 30},
    {"drag": [[460, 200], [52, 220]], "button": "right", "steps": 60},
    {"drag": [[52, 220], [52, 360]], "button": "right", "steps": 20},
    {"wait": "exact"}])");
  const CommandResult r = Viewer(fmt::format(
      "{} --size 512x400 --no-ui --script actions.json --screenshot orbit.png --save-view "
      "view.json --save-status status.json --exit",
      knights.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  EXPECT_EQ(status["error"], false) << status.dump(2);
  EXPECT_GE(status["views_checked"].get<int>(), 110) << status.dump(2);
  EXPECT_GT(status["cameras_in_aperture_min"].get<int>(), 0) << status.dump(2);
  for (const auto& m : status["messages"])
    EXPECT_EQ(m.get<std::string>().find("left the data"), std::string::npos) << m;
  bool rotating = false;
  for (const auto& m : status["messages"])
    rotating |= m.get<std::string>().find("rotating about the focal surface") != std::string::npos;
  EXPECT_TRUE(rotating) << status["messages"].dump(2);
  // The camera really swung across the grid (16 spacings): 0.4 of it right, then 0.8 left.
  LoadOptions o;
  o.show_progress = false;
  const LightField lf = LoadLightField(knights, o);
  const View v = ReadViewFile(dir_.path() / "view.json");
  ASSERT_TRUE(v.camera.given);
  const Vec3 stz = PositionStz(lf, v.camera.given->projection().centre());
  EXPECT_LT(stz.x(), -3.0) << stz.transpose();
  EXPECT_GT(stz.x(), -8.0) << stz.transpose();
}

// A pan far off the grid: the status says the camera has left the data and names the key; Home
// (back_to_data in the one action table) brings it back over the cameras.
TEST_F(ViewerTest, LeavingTheDataIsSaidAndOneKeyComesBack) {
  Write("actions.json", R"([{"wait": "exact"},
    {"drag": [[10, 100], [310, 100]], "steps": 6}, {"drag": [[10, 100], [310, 100]], "steps": 6},
    {"drag": [[10, 100], [310, 100]], "steps": 6}, {"wait": "exact"},
    {"action": "back_to_data"}, {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --script actions.json --screenshot back.png "
      "--save-status status.json --save-view view.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  bool left = false;
  for (const auto& m : status["messages"])
    left |= m.get<std::string>().find(
                "left the data: no camera in the aperture (Home brings it "
                "back)") != std::string::npos;
  EXPECT_TRUE(left) << status["messages"].dump(2);
  EXPECT_EQ(status["cameras_in_aperture_min"], 0);
  EXPECT_GT(status["cameras_in_aperture"].get<int>(), 0) << status.dump(2);
  EXPECT_NE(status["status"].get<std::string>().find("back over the data"), std::string::npos);
  // The help lists the key (the one table).
  const CommandResult help = RunCommand(dir_.path(), DRLF_VIEW_BINARY, "--help");
  EXPECT_NE(help.out.find("Home"), std::string::npos) << help.out;
}

// Gradient energy of an 8-bit file's region (the sharpness auto-focus measures).
double FileGradientEnergy(const fs::path& file, const PixelRegion& region) {
  ReadOptions o;
  o.encoding = ColorEncoding::kLinear;
  return GradientEnergy(ReadImage(file, o), region);
}

// Where the nearest knight (the left one, with the shield) stands in the knights' centre view.
constexpr PixelRegion kNearKnights{15, 110, 80, 120};

// A constant disparity map of the knights' centre camera, as drlf depth writes one.
void WriteConstantMap(const fs::path& file, float d) {
  Image map(256, 256, 1);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) map.at(x, y, 0) = d;
  WriteImage(file, map);
}

// Depth-map focus keeps negative disparities: on the knights (no calibration), a map of -0.25
// (dropped on the window) is accepted, renders as the plane at -0.25 does, and sharpens the near
// knights against a map of +0.25. A click-to-focus before it reports a disparity and no depth.
TEST_F(ViewerTest, ANegativeDisparityMapOnTheKnightsSharpensTheNearKnights) {
  REQUIRE_KNIGHTS(knights);
  WriteConstantMap(dir_.path() / "minus.pfm", -0.25f);
  WriteConstantMap(dir_.path() / "plus.pfm", 0.25f);
  for (const char* name : {"minus", "plus"}) {
    Write("actions.json",
          fmt::format(R"([{{"wait": "exact"}}, {{"click": [128, 128]}}, {{"wait": "exact"}},
                          {{"drop": ["{}.pfm"]}}, {{"wait": "exact"}}])",
                      name));
    const CommandResult r = Viewer(fmt::format(
        "{} --size 256x256 --no-ui --aperture disc --aperture-size 8 --script actions.json "
        "--screenshot {}.png --save-status {}.json --exit",
        knights.string(), name, name));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json status = ReadJson(std::string(name) + ".json");
    EXPECT_EQ(status["error"], false) << status.dump(2);
    EXPECT_EQ(status["focus_type"], "disparity_map") << status.dump(2);
    // The click-to-focus before the drop: a disparity, and no depth (the set knows none).
    ASSERT_EQ(status["focus_results"].size(), 1u) << status.dump(2);
    EXPECT_TRUE(status["focus_results"][0]["disparity"].is_number()) << status.dump(2);
    EXPECT_TRUE(status["focus_results"][0]["depth"].is_null()) << status.dump(2);
  }
  const CommandResult plane =
      RunCommand(dir_.path(), DRLF_CLI_BINARY,
                 fmt::format("render -q {} --size 256x256 --aperture disc --aperture-size 8 "
                             "--focus-disparity -0.25 -o plane.png",
                             knights.string()));
  ASSERT_EQ(plane.status, 0) << plane.err;
  EXPECT_GT(FilePsnr(dir_.path() / "minus.png", dir_.path() / "plane.png"), 40.0);
  const PixelRegion near = kNearKnights;
  const double minus = FileGradientEnergy(dir_.path() / "minus.png", near);
  const double plus = FileGradientEnergy(dir_.path() / "plus.png", near);
  std::printf("near knights' gradient energy: %.5f with the -0.25 map, %.5f with the +0.25 one\n",
              minus, plus);
  EXPECT_GT(minus, 1.25 * plus);  // 1.4 times, measured
}

// A click that lands on a widget of the panel (the title, the path field, the field-of-view
// slider) is the widget's: no focus search runs, and the slider takes it (the script's mouse is
// ImGui's); the same click on the frame focuses there (in the frame's pixels).
TEST_F(ViewerTest, AClickOnAWidgetChangesNoFocus) {
  Write("actions.json", R"([{"wait": "exact"}, {"click": [60, 12]}, {"click": [100, 40]},
    {"click": [120, 198]}, {"wait": "exact"}, {"click": [500, 230]}, {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 800x480 --script actions.json --screenshot clicks.png "
      "--save-status status.json --save-view view.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  const nlohmann::json& results = status["focus_results"];
  ASSERT_EQ(results.size(), 1u) << status.dump(2);
  const double frame_x = status["frame_rect"][0].get<double>();
  EXPECT_GT(frame_x, 200);
  EXPECT_NEAR(results[0]["pixel"][0].get<double>(), 500 - frame_x, 1e-9) << results.dump(2);
  // The slider moved the field of view off the reference camera's 50 degrees.
  const View v = ReadViewFile(dir_.path() / "view.json");
  ASSERT_TRUE(v.camera.given);
  Mat3 K, R;
  Vec3 t;
  v.camera.given->projection().Decompose(&K, &R, &t);
  const double fov = 2 * std::atan(0.5 * v.camera.given->width() / K(0, 0)) * 180 / M_PI;
  EXPECT_GT(std::abs(fov - 50), 1.0) << fov;
}

// The docked panel lies beside the frame, never over it, and no window covers the frame's centre
// or another window: at 640x480 with the camera-surface inset, and at 1600x1000 with look inside
// and the inset too.
void ExpectLayout(const nlohmann::json& status, int w, int h) {
  const nlohmann::json& fr = status["frame_rect"];
  const UiRect frame{fr[0].get<float>(), fr[1].get<float>(), fr[2].get<float>(),
                     fr[3].get<float>()};
  EXPECT_NEAR(frame.x + frame.w, w, 0.5) << fr;
  EXPECT_NEAR(frame.h, h, 0.5) << fr;
  std::vector<UiWindow> windows;
  for (const auto& j : status["windows"])
    windows.push_back({j["name"], {j["rect"][0], j["rect"][1], j["rect"][2], j["rect"][3]}});
  bool panel = false;
  for (const UiWindow& win : windows) {
    const UiRect& r = win.rect;
    if (win.name == "drlf-view") {
      panel = true;
      EXPECT_LE(r.x + r.w, frame.x + 0.5f) << "the panel is over the frame";
      EXPECT_NEAR(r.h, h, 0.5) << "the panel is the window's height";
      continue;
    }
    EXPECT_GE(r.x, frame.x - 0.5f) << win.name << " is over the panel";
    EXPECT_LE(r.x + r.w, frame.x + frame.w + 0.5f) << win.name << " leaves the window";
    EXPECT_GE(r.y, -0.5f) << win.name << " leaves the window";
    EXPECT_LE(r.y + r.h, frame.y + frame.h + 0.5f) << win.name << " leaves the window";
    EXPECT_FALSE(r.Contains(frame.x + 0.5f * frame.w, frame.y + 0.5f * frame.h))
        << win.name << " covers the frame's centre";
  }
  EXPECT_TRUE(panel) << status["windows"].dump(2);
  for (size_t a = 0; a < windows.size(); ++a)
    for (size_t b = a + 1; b < windows.size(); ++b)
      EXPECT_FALSE(windows[a].rect.Overlaps(windows[b].rect))
          << windows[a].name << " overlaps " << windows[b].name;
}

TEST_F(ViewerTest, NoWindowCoversTheFrameOrAnotherAt640x480And1600x1000) {
  Write("small.json", R"([{"wait": "exact"}, {"key": "K"}, {"wait": 300}, {"wait": "exact"}])");
  CommandResult r = Viewer(
      "sample --size 640x480 --script small.json --screenshot small.png "
      "--save-status small_status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectLayout(ReadJson("small_status.json"), 640, 480);
  EXPECT_EQ(ReadJson("small_status.json")["windows"].size(), 2u);
  // The look-inside pixel lies where its window would open (the frame's bottom right).
  Write("large.json", R"([{"wait": "exact"}, {"key": "K"}, {"hover": [1400, 800]}, {"key": "I"},
    {"wait": 300}, {"wait": "exact"}])");
  r = Viewer(
      "sample --size 1600x1000 --script large.json --screenshot large.png "
      "--save-status large_status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json large = ReadJson("large_status.json");
  ExpectLayout(large, 1600, 1000);
  EXPECT_EQ(large["windows"].size(), 3u) << large["windows"].dump(2);
  // Look inside is of the hovered pixel, which no window covers.
  const double fx = large["frame_rect"][0].get<double>();
  for (const auto& j : large["windows"]) {
    const UiRect rect{j["rect"][0], j["rect"][1], j["rect"][2], j["rect"][3]};
    EXPECT_FALSE(rect.Contains(1400, 800)) << j.dump();
  }
  EXPECT_NEAR(large["look_inside"]["pixel"][0].get<double>(), 1400 - fx, 1.0) << large.dump(2);
  EXPECT_NEAR(large["look_inside"]["pixel"][1].get<double>(), 800, 1.0) << large.dump(2);
}

// ctrl+E (export_quilt): the view as a Looking Glass quilt from the window, the very file
// `drlf quilt` writes for the same view.
TEST_F(ViewerTest, TheViewExportsAsTheQuiltDrlfQuiltWrites) {
  Write("actions.json", R"([{"wait": "exact"}, {"action": "export_quilt"}, {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --script actions.json --save-status status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  EXPECT_EQ(status["error"], false) << status.dump(2);
  EXPECT_NE(status["status"].get<std::string>().find("wrote the quilt view_qs8x6a0.75.png"),
            std::string::npos)
      << status.dump(2);
  const CommandResult ref = RunCommand(dir_.path(), DRLF_CLI_BINARY, "quilt -q sample -o ref");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_EQ(testing::MaxCodeDifference(dir_.path() / "view_qs8x6a0.75.png",
                                       dir_.path() / "ref_qs8x6a0.75.png"),
            0);
}

// ctrl+I and ctrl+L (export_integral, export_lenticular): the view as an integral photograph and
// as a lenticular print from the window, the very files `drlf integral --view` and `drlf
// lenticular --view` write for the saved view (its camera places the sheet and the views' row),
// the print's sidecar too.
TEST_F(ViewerTest, TheViewExportsAsThePrintsDrlfIntegralAndLenticularWrite) {
  Write("actions.json", R"([{"wait": "exact"}, {"scroll": 3}, {"key": "D", "repeat": 2},
      {"wait": "exact"}, {"action": "export_integral"}, {"wait": "exact"},
      {"action": "export_lenticular"}, {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --script actions.json --save-view view.json "
      "--save-status status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  EXPECT_EQ(status["error"], false) << status.dump(2);
  const std::string messages = status["messages"].dump();
  EXPECT_NE(messages.find("wrote the integral photograph integral.png"), std::string::npos)
      << messages;
  EXPECT_NE(messages.find("wrote the lenticular print lenticular.png"), std::string::npos)
      << messages;
  for (const char* command : {"integral -q sample --view view.json -o ref_integral.png",
                              "lenticular -q sample --view view.json -o ref_lenticular.png"}) {
    const CommandResult ref = RunCommand(dir_.path(), DRLF_CLI_BINARY, command);
    ASSERT_EQ(ref.status, 0) << command << ": " << ref.err;
  }
  for (const char* name : {"integral.png", "integral.png.json", "lenticular.png"})
    EXPECT_EQ(testing::ReadTextFile(dir_.path() / name),
              testing::ReadTextFile(dir_.path() / ("ref_" + std::string(name))))
        << name;
}

// The panel's widgets from a script ({"action": name, "value": V}): the pose and orientation
// fields, the focus distance and f-number (the sample is calibrated) and the tilted plane's
// angles set the view as the panel does; a value a widget refuses is a message naming it.
TEST_F(ViewerTest, AScriptSetsThePanelsWidgets) {
  Write("actions.json", R"([{"wait": "exact"},
      {"action": "integral_lens", "value": "lpi60"},
      {"action": "pose", "value": [1.5, -0.5, 0]},
      {"action": "orientation", "value": [3, -2, 1]},
      {"action": "focus_distance", "value": 30},
      {"action": "f_number", "value": 4},
      {"action": "tilt_angles", "value": [20, -10]},
      {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --script actions.json --save-view view.json "
      "--save-status status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  EXPECT_NE(status["messages"].dump().find("integral_lens: no fly's-eye array preset named "
                                           "'lpi60'"),
            std::string::npos)
      << status.dump(2);
  const LightField lf = Load();
  const View v = ReadViewFile(dir_.path() / "view.json");
  // The aperture: 30 / 4 world units wide.
  EXPECT_NEAR(v.aperture.size * CameraSpacing(lf), 30.0 / 4, 1e-9);
  // The tilted plane through the point 30 units above the camera on C's normal, turned 20
  // degrees about t and -10 about s.
  const auto* plane = std::get_if<FocusPlane>(&v.focus);
  ASSERT_NE(plane, nullptr) << ReadJson("view.json").dump(2);
  const Vec3 above = WorldFromStz(lf, Vec3(1.5, -0.5, 0)) + 30 * lf.surface().normal();
  EXPECT_LT((plane->point - above).norm(), 1e-6) << plane->point.transpose();
  const double deg = std::acos(-1.0) / 180;
  EXPECT_NEAR(plane->normal.normalized().dot(lf.surface().normal()),
              std::cos(20 * deg) * std::cos(10 * deg), 1e-9);
  // The camera: where the pose field put it, turned as the orientation field says.
  const DesiredCamera camera = ResolveView(lf, v).camera;
  EXPECT_LT((camera.projection().centre() - WorldFromStz(lf, Vec3(1.5, -0.5, 0))).norm(), 1e-6);
  const Mat3 home = NavCamera(DesiredCamera::Default(lf)).rotation();
  EXPECT_LT((NavCamera(camera).YawPitchRoll(home) - Vec3(3, -2, 1)).norm(), 1e-6);
}

// P in a script right after a move saves the exact frame of the moved view (it waits for it, as
// the window's key does), not the frame on screen when the key came: the same picture as the
// final --screenshot.
TEST_F(ViewerTest, PInAScriptSavesTheExactFrameOfTheViewItFollows) {
  Write("actions.json", R"([{"wait": "exact"}, {"key": "D", "repeat": 4}, {"scroll": 3},
      {"key": "P"}, {"wait": "exact"}])");
  const CommandResult r =
      Viewer("sample --size 320x240 --no-ui --script actions.json --screenshot shot.png --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<fs::path> shots;
  for (const auto& e : fs::directory_iterator(dir_.path()))
    if (e.path().filename().string().rfind("drlf-view-", 0) == 0) shots.push_back(e.path());
  ASSERT_EQ(shots.size(), 1u);
  EXPECT_EQ(testing::MaxCodeDifference(shots[0], dir_.path() / "shot.png"), 0);
}

}  // namespace
}  // namespace drlf::viewer
