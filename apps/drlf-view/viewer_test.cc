// End-to-end tests of drlf-view in a real GLFW window under Xvfb (xvfb-run), in scripted mode:
// the script's events go through the same input handlers as the window's callbacks.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

#include "drlf/analysis/radiance.h"
#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/render/desired_camera.h"
#include "drlf/render/render.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/view/view_file.h"
#include "navigation.h"
#include "viewer_window_testing.h"

namespace drlf::viewer {
namespace {

TEST_F(ViewerTest, ScriptedSessionMovesTheDocumentedAmountsAndMatchesDrlfRender) {
  // Pan 50 px right and 20 up, dolly 40 px up, D and E once, two wheel notches, then turn right
  // 25 px about the eye.
  Write("actions.json", R"([
    {"wait": "exact"},
    {"drag": [[100, 100], [150, 80]]},
    {"drag": [[10, 100], [10, 60]], "mods": ["shift"]},
    {"key": "D"}, {"key": "E"},
    {"scroll": 2, "at": [160, 120]},
    {"drag": [[200, 50], [225, 50]], "button": "right"},
    {"wait": "exact"}])");
  nlohmann::json status;
  ASSERT_NO_FATAL_FAILURE(RunScriptedSession(&status));

  const LightField lf = Load();
  const View v = ReadViewFile(dir_.path() / "view.json");
  ASSERT_TRUE(v.camera.given);
  EXPECT_EQ(v.camera.given->width(), kW);
  EXPECT_EQ(v.camera.given->height(), kH);
  const Projection& p = v.camera.given->projection();
  // Started at the centre of the camera surface (s, t, z) = (0, 0, 0), in camera spacings.
  const Vec3 stz = PositionStz(lf, p.centre());
  EXPECT_NEAR(stz.x(), -50 * kPanSpacingsPerPixel + kKeyStepSpacings, 1e-9);  // -1 + 0.25
  EXPECT_NEAR(stz.y(), 20 * kPanSpacingsPerPixel - kKeyStepSpacings, 1e-9);   // 0.4 - 0.25
  // Into the scene: half the way to the focus (the middle of the suggested range) over the
  // frame's height, from where the drag started (on C).
  const FocusRange start = SuggestFocusRange(lf);
  const double focus_distance =
      lf.disparity_model().DepthFromDisparity(start.MiddleDisparity()) / CameraSpacing(lf);
  EXPECT_NEAR(stz.z(), 40 * DollySpacingsPerPixel(focus_distance, GridExtent(lf), kH), 1e-9);
  // The right-drag turned the view left by 25 * 0.2 = 5 degrees about the eye (y stays up).
  const Vec3 f = p.forward();
  EXPECT_NEAR(std::atan2(f.x(), f.z()) * 180 / M_PI, -25 * kRotateDegreesPerPixel, 1e-6);
  EXPECT_NEAR(f.y(), 0, 1e-9);
  // Two wheel notches nearer, from the middle of the suggested range, 1/64 of it each.
  const FocusRange range = SuggestFocusRange(lf);
  const auto* focus = std::get_if<FocusDisparity>(&v.focus);
  ASSERT_NE(focus, nullptr);
  EXPECT_NEAR(focus->disparity,
              range.MiddleDisparity() + 2 * (range.near_disparity - range.far_disparity) / 64,
              1e-9);

  // The window shows what `drlf render --view` of the saved file renders (the viewer encodes to
  // 8-bit sRGB through a table: at most a code apart).
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY, "render -q sample --view view.json -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);
  EXPECT_EQ(ReadJson("status.json")["error"], false);

  // Opening the saved view (at its frame size, no --size) shows the same frame, code for code.
  const CommandResult again =
      Viewer("sample --view view.json --no-ui --exit --screenshot again.png");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(testing::MaxCodeDifference(dir_.path() / "shot.png", dir_.path() / "again.png"), 0);
}

TEST_F(ViewerTest, TheGlRendererDrawsInTheWindowsOwnContext) {
  Write("actions.json", R"([{"wait": "exact"}, {"drag": [[100, 100], [140, 90]]}, {"key": "X"},
                            {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --renderer gl-accum --script actions.json "
      "--screenshot shot.png --save-view view.json --save-status status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadJson("status.json")["error"], false) << ReadJson("status.json").dump(2);
  const View v = ReadViewFile(dir_.path() / "view.json");
  EXPECT_EQ(v.renderer, ViewRenderer::kGlAccumulate);
  EXPECT_DOUBLE_EQ(v.aperture.size, 2.0 * 1.25);  // X: 25% larger
  // Against the CPU renderer of the same view (docs/gl.md: float precision, 8-bit output).
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY,
                 "render -q sample --view view.json --renderer coherent -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);
}

// Section 9.2: "modifying the focal length using the real-time viewer until the images look
// undistorted". Four presses of '.' lengthen the data cameras' focal length by 2^(4/8); the saved
// view carries it, `drlf render --view` draws the same frame from it, and reopening the view in the
// viewer restores it.
TEST_F(ViewerTest, TheDataCamerasFocalLengthTravelsWithTheView) {
  Write("actions.json", R"([{"wait": "exact"}, {"key": "."}, {"key": "."}, {"key": "period"},
                            {"key": "."}, {"drag": [[100, 100], [130, 110]]},
                            {"drag": [[10, 100], [10, 60]], "mods": ["shift"]},
                            {"wait": "exact"}])");
  nlohmann::json status;
  ASSERT_NO_FATAL_FAILURE(RunScriptedSession(&status));
  EXPECT_NEAR(status["data_focal_scale"].get<double>(), std::sqrt(2.0), 1e-12);
  const View v = ReadViewFile(dir_.path() / "view.json");
  EXPECT_NEAR(v.data_cameras.focal_scale, std::sqrt(2.0), 1e-12);
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY, "render -q sample --view view.json -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);
  // Not a no-op: the same view on the cameras as loaded is another picture.
  const CommandResult loaded = RunCommand(dir_.path(), DRLF_CLI_BINARY,
                                          "render -q sample --view view.json "
                                          "--data-focal-scale 1 -o loaded.png");
  ASSERT_EQ(loaded.status, 0) << loaded.err;
  EXPECT_LT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "loaded.png"), 35.0);
  const CommandResult again =
      Viewer("sample --view view.json --no-ui --exit --screenshot again.png");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(testing::MaxCodeDifference(dir_.path() / "shot.png", dir_.path() / "again.png"), 0);
}

// Where the default desired camera at the viewer's frame sees `name` best: the pixel of that
// object farthest (in pixels, L-infinity) from any other object, and the true depth there.
struct Target {
  int x = -1, y = -1;
  int clear = 0;     // every pixel within this many pixels (L-infinity) shows the object
  double depth = 0;  // distance from C (z = 0) of the surface at the pixel
};
Target FindObject(const SyntheticScene& scene, const DesiredCamera& camera,
                  const std::string& name) {
  const int id = scene.Object(name).id;
  std::vector<int> dist(kW * kH);
  std::vector<double> z(kW * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      double lambda = 0;
      int hit = 0;
      const Ray ray = camera.RayThroughPixel(x, y);
      scene.Trace(ray, nullptr, &lambda, &hit);
      const bool border = x == 0 || y == 0 || x == kW - 1 || y == kH - 1;
      dist[y * kW + x] = hit == id && !border ? kW : 0;
      z[y * kW + x] = ray.At(lambda).z();
    }
  // Two-pass chessboard distance transform.
  for (int y = 1; y < kH - 1; ++y)
    for (int x = 1; x < kW - 1; ++x)
      for (int n : {-1 - kW, -kW, 1 - kW, -1})
        dist[y * kW + x] = std::min(dist[y * kW + x], dist[y * kW + x + n] + 1);
  for (int y = kH - 2; y > 0; --y)
    for (int x = kW - 2; x > 0; --x)
      for (int n : {1 + kW, kW, kW - 1, 1})
        dist[y * kW + x] = std::min(dist[y * kW + x], dist[y * kW + x + n] + 1);
  Target best;
  for (int i = 0; i < kW * kH; ++i)
    if (dist[i] > best.clear) best = {i % kW, i / kW, dist[i], z[i]};
  return best;
}

TEST_F(ViewerTest, ClickToFocusAndRectangleAutoFocusFindTheObjectsDepth) {
  const LightField lf = Load();
  const SyntheticScene scene = SyntheticScene::Default();
  const DesiredCamera camera = WindowCamera(lf);
  // Click the middle panel (z = 40) and drag a rectangle over the front of box 2 (z 22 to 26).
  const Target panel = FindObject(scene, camera, "middle panel");
  const Target box = FindObject(scene, camera, "box 2");
  ASSERT_GE(panel.clear, 8);
  ASSERT_GE(box.clear, 16);
  Write("actions.json",
        nlohmann::json::array(
            {{{"wait", "exact"}},
             {{"click", {panel.x, panel.y}}},
             {{"wait", "exact"}},
             {{"drag", {{box.x - 12, box.y - 12}, {box.x + 12, box.y + 12}}}, {"mods", {"ctrl"}}},
             // Then orbit about the focus (the box's plane) under the clicked pixel (O, then a
             // right-drag from it): no click needed.
             {{"key", "O"}},
             {{"drag", {{panel.x, panel.y}, {panel.x + 100, panel.y}}}, {"button", "right"}}})
            .dump());
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --script actions.json --save-status status.json "
      "--save-view view.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  ASSERT_EQ(status["focus_results"].size(), 2u) << status.dump(2);

  // The sweep: 32 planes over the suggested range, uniform in disparity (docs/viewer.md).
  const FocusRange range = SuggestFocusRange(lf);
  const double step = std::abs(range.far_disparity - range.near_disparity) / 31;
  const DisparityModel& m = lf.disparity_model();
  const nlohmann::json& click = status["focus_results"][0];
  EXPECT_EQ(click["kind"], "click");
  EXPECT_NEAR(click["disparity"].get<double>(), m.DisparityFromDepth(panel.depth), step / 2)
      << "clicked the middle panel at depth " << panel.depth;
  const nlohmann::json& region = status["focus_results"][1];
  EXPECT_EQ(region["kind"], "region");
  // Auto-focus finds the plane of most gradient energy in the rectangle: one through the box,
  // within half a step of its depth extent.
  const SceneObject& b = scene.Object("box 2");
  const double d = region["disparity"].get<double>();
  EXPECT_GE(d, m.DisparityFromDepth(b.point.z() + b.half_size.z()) - step / 2);
  EXPECT_LE(d, m.DisparityFromDepth(b.point.z() - b.half_size.z()) + step / 2);
  // The view file keeps the last focus: the box's.
  const View saved = ReadViewFile(dir_.path() / "view.json");
  // The orbit kept the focal plane's point under the drag's first pixel at that pixel, and
  // swung the camera 100 / 320 of the grid's 7 spacings off C's centre.
  ASSERT_TRUE(saved.camera.given);
  const std::optional<Vec4> pivot =
      FocalPlane::AtDisparity(lf, d).Intersect(camera.projection().RayThrough(panel.x, panel.y));
  ASSERT_TRUE(pivot);
  const Vec2 seen = *saved.camera.given->projection().Project(*pivot);
  EXPECT_NEAR(seen.x(), panel.x, 1e-6);
  EXPECT_NEAR(seen.y(), panel.y, 1e-6);
  EXPECT_NEAR(saved.camera.given->projection().centre().norm(), 100.0 / kW * 7, 0.2);
  const auto* focus = std::get_if<FocusDisparity>(&saved.focus);
  ASSERT_NE(focus, nullptr);
  EXPECT_DOUBLE_EQ(focus->disparity, region["disparity"].get<double>());
}

TEST_F(ViewerTest, ThreeClickedPointsGiveThePlaneThroughTheScenePointsUnderThem) {
  const LightField lf = Load();
  const SyntheticScene scene = SyntheticScene::Default();
  const DesiredCamera camera = WindowCamera(lf);
  // Fig. 4-7: L, then clicks on three objects at different depths (z 40, 22 and 110).
  const std::vector<Target> targets = {FindObject(scene, camera, "middle panel"),
                                       FindObject(scene, camera, "box 2"),
                                       FindObject(scene, camera, "back wall")};
  nlohmann::json actions = {{{"wait", "exact"}}, {{"key", "L"}}};
  for (const Target& t : targets) {
    ASSERT_GE(t.clear, 8);
    actions.push_back({{"click", {t.x, t.y}}});
  }
  actions.push_back({{"wait", "exact"}});
  Write("actions.json", actions.dump());
  nlohmann::json status;
  ASSERT_NO_FATAL_FAILURE(RunScriptedSession(&status));
  EXPECT_EQ(status["focus_type"], "points");
  EXPECT_EQ(status["focus_results"].size(), 3u);
  const View v = ReadViewFile(dir_.path() / "view.json");
  const auto* points = std::get_if<FocusPoints>(&v.focus);
  ASSERT_NE(points, nullptr) << status.dump(2);
  // Where each clicked pixel's ray meets the plane: within half a sweep step (in disparity) of
  // the true depth of the scene there.
  const Vec3& p0 = points->points[0];
  const Vec3 n = (points->points[1] - p0).cross(points->points[2] - p0);
  const FocusRange range = SuggestFocusRange(lf);
  const double step = std::abs(range.far_disparity - range.near_disparity) / 31;
  const DisparityModel& m = lf.disparity_model();
  for (const Target& t : targets) {
    const Ray ray = camera.RayThroughPixel(t.x, t.y);
    const double z = ray.At(n.dot(p0 - ray.o) / n.dot(ray.d)).z();
    EXPECT_NEAR(m.DisparityFromDepth(z), m.DisparityFromDepth(t.depth), step / 2)
        << "at pixel (" << t.x << ", " << t.y << "), true depth " << t.depth;
  }
  // And the window shows the plane as `drlf render --view` does.
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY, "render -q sample --view view.json -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);
}

TEST_F(ViewerTest, MultiFocalModeRendersTheScoredPlaneSetAsDrlfRenderDoes) {
  // M: multi-focal with the panel's defaults (16 planes squashed to 4 with max); N: blend the two
  // best planes per ray; then a pan, which moves the camera but keeps the scores.
  Write("actions.json", R"([{"wait": "exact"}, {"key": "M"}, {"wait": "exact"}, {"key": "N"},
                            {"drag": [[100, 100], [130, 110]]}, {"wait": "exact"}])");
  nlohmann::json status;
  ASSERT_NO_FATAL_FAILURE(RunScriptedSession(&status));
  EXPECT_EQ(status["focus_type"], "plane_set");
  const View v = ReadViewFile(dir_.path() / "view.json");
  const auto* set = std::get_if<FocusPlaneSet>(&v.focus);
  ASSERT_NE(set, nullptr);
  EXPECT_EQ(set->count, 16);
  EXPECT_EQ(set->squash_to, 4);
  EXPECT_EQ(set->cost, ColorCost::kVariance);  // Section 4.3's radiance variance, the fast sweep
  EXPECT_EQ(set->lambda, SquashLambda::kMax);
  EXPECT_EQ(set->n_best, 2);
  // The score view shows the set the library builds for the saved view.
  const LightField lf = Load();
  const ResolvedView resolved = ResolveView(lf, v);
  ASSERT_TRUE(resolved.plane_set);
  EXPECT_EQ(status["plane_set"], resolved.plane_set->Describe());
  EXPECT_EQ(status["score_planes"], 4);
  // The window shows what `drlf render --view` renders.
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY, "render -q sample --view view.json -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);
}

// The gl renderer draws a plane set itself (its per-ray pass, docs/gl.md): no switch to coherent,
// the scores shown, the frame what `drlf render` draws.
TEST_F(ViewerTest, TheGlRendererDrawsAPlaneSetItself) {
  Write("actions.json", R"([{"wait": "exact"}, {"key": "M"}, {"wait": "exact"}, {"key": "N"},
                            {"drag": [[100, 100], [130, 110]]}, {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --renderer gl --script actions.json "
      "--screenshot shot.png --save-view view.json --save-status status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  EXPECT_EQ(status["error"], false) << status.dump(2);
  EXPECT_EQ(status["renderer"], "gl") << status.dump(2);
  EXPECT_EQ(status["focus_type"], "plane_set");
  EXPECT_EQ(status["score_planes"], 4);
  const View v = ReadViewFile(dir_.path() / "view.json");
  ASSERT_NE(std::get_if<FocusPlaneSet>(&v.focus), nullptr);
  EXPECT_EQ(std::get<FocusPlaneSet>(v.focus).n_best, 2);
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY,
                 "render -q sample --view view.json --renderer coherent -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);
}

TEST_F(ViewerTest, DepthFromFocusAndADroppedMapFocusAsDrlfDepthAndDrlfRenderDo) {
  // J: depth from focus at the centre camera, then focus on that map; saving the view writes the
  // map beside it.
  Write("actions.json", R"([{"wait": "exact"}, {"key": "J"}, {"wait": "exact"}])");
  nlohmann::json status;
  ASSERT_NO_FATAL_FAILURE(RunScriptedSession(&status));
  EXPECT_EQ(status["focus_type"], "disparity_map");
  const View v = ReadViewFile(dir_.path() / "view.json");
  const auto* map = std::get_if<FocusMap>(&v.focus);
  ASSERT_NE(map, nullptr);
  EXPECT_EQ(map->file, dir_.path() / "view-disparity.pfm");
  EXPECT_TRUE(map->disparity);
  // The map is the one `drlf depth` estimates without options.
  const CommandResult depth =
      RunCommand(dir_.path(), DRLF_CLI_BINARY, "depth -q sample -o depth.pfm --no-png");
  ASSERT_EQ(depth.status, 0) << depth.err;
  const Image ours = ReadImage(map->file), theirs = ReadImage(dir_.path() / "depth.pfm");
  ASSERT_EQ(ours.width(), theirs.width());
  ASSERT_EQ(ours.height(), theirs.height());
  double max_diff = 0;
  for (int y = 0; y < ours.height(); ++y)
    for (int x = 0; x < ours.width(); ++x)
      max_diff = std::max<double>(max_diff, std::abs(ours.at(x, y, 0) - theirs.at(x, y, 0)));
  EXPECT_LT(max_diff, 1e-5);
  // The window shows the map focus as `drlf render --view` does.
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY, "render -q sample --view view.json -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);

  // Dropping drlf depth's file focuses on it (a disparity map of the centre camera, the panel's
  // defaults): the same frame.
  Write("drop.json", R"([{"wait": "exact"}, {"drop": ["depth.pfm"]}, {"wait": "exact"}])");
  const CommandResult dropped = Viewer(
      "sample --size 320x240 --no-ui --script drop.json --screenshot dropped.png "
      "--save-view dropped.json --exit");
  ASSERT_EQ(dropped.status, 0) << dropped.err;
  const View d = ReadViewFile(dir_.path() / "dropped.json");
  const auto* dropped_map = std::get_if<FocusMap>(&d.focus);
  ASSERT_NE(dropped_map, nullptr);
  EXPECT_EQ(dropped_map->file, dir_.path() / "depth.pfm");
  EXPECT_GT(FilePsnr(dir_.path() / "dropped.png", dir_.path() / "shot.png"), 50.0);
}

TEST_F(ViewerTest, LookInsideShowsTheRadianceImageAndTheEpiOfTheRayUnderTheCursor) {
  const LightField lf = Load();
  const SyntheticScene scene = SyntheticScene::Default();
  const DesiredCamera camera = WindowCamera(lf);
  // Focus on the middle panel (z = 40) and look inside a ray that meets it.
  const Target panel = FindObject(scene, camera, "middle panel");
  const double d = lf.disparity_model().DisparityFromDepth(40);
  Write("actions.json", nlohmann::json::array({{{"wait", "exact"}},
                                               {{"hover", {panel.x, panel.y}}},
                                               {{"key", "I"}},
                                               {{"wait", "exact"}}})
                            .dump());
  const CommandResult r = Viewer(
      fmt::format("sample --size 320x240 --no-ui --focus-disparity {:.17g} --script actions.json "
                  "--save-view view.json "
                  "--save-status status.json --save-epi epi.pfm --exit",
                  d));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  ASSERT_TRUE(status.contains("look_inside")) << status.dump(2);
  const nlohmann::json& look = status["look_inside"];
  EXPECT_EQ(look["pixel"][0], panel.x);
  EXPECT_EQ(look["pixel"][1], panel.y);
  EXPECT_DOUBLE_EQ(look["epi_disparity"].get<double>(), d);

  // The radiance image is the library's for that ray on the saved view's focal plane: on the
  // panel's plane the 64 cameras agree (a small colour spread, a high score).
  const View v = ReadViewFile(dir_.path() / "view.json");
  const ResolvedView rv = ResolveView(lf, v);
  const Ray ray = rv.camera.projection().RayThrough(panel.x, panel.y);
  const RadianceImage radiance = RadianceAt(lf, ray, rv.settings.focal);
  int seen = 0;
  for (uint8_t c : radiance.valid) seen += c;
  EXPECT_EQ(look["cameras_seen"], seen);
  EXPECT_NEAR(look["cost"].get<double>(), radiance.cost, 1e-6);
  EXPECT_GT(look["score"].get<double>(), 0.5);

  // The EPI: image row v of the camera row is where the focal point lies in that row's views.
  const int row = look["epi_camera_row"], image_row = look["epi_image_row"];
  const Vec3 focal_point = ray.At((40 - ray.o.z()) / ray.d.z());
  const Vec2 seen_at = *lf.camera(lf.CameraAt(row, 0)).projection.Project(focal_point);
  EXPECT_LE(std::abs(seen_at.y() - image_row), 0.5);
  // ... and it is `drlf epi` of that slice, sheared by the focus.
  const CommandResult epi =
      RunCommand(dir_.path(), DRLF_CLI_BINARY,
                 fmt::format("epi -q sample --row {} --v {} --focus-disparity {:.17g} -o raw.png "
                             "--sheared sheared.pfm",
                             row, image_row, d));
  ASSERT_EQ(epi.status, 0) << epi.err;
  const Image ours = ReadImage(dir_.path() / "epi.pfm"),
              theirs = ReadImage(dir_.path() / "sheared.pfm");
  ASSERT_EQ(ours.width(), theirs.width());
  ASSERT_EQ(ours.height(), theirs.height());
  ASSERT_EQ(ours.channels(), theirs.channels());
  double max_diff = 0;
  for (int y = 0; y < ours.height(); ++y)
    for (int x = 0; x < ours.width(); ++x)
      for (int c = 0; c < ours.channels(); ++c)
        max_diff = std::max<double>(max_diff, std::abs(ours.at(x, y, c) - theirs.at(x, y, c)));
  EXPECT_LT(max_diff, 1e-6);
}

TEST_F(ViewerTest, TheCameraSurfaceInsetShowsTheAperturesCamerasAndWeights) {
  // Snapped to a data camera (C), a tent of width 4 holds the 3x3 cameras around it with weights
  // (1 - |ds| / 2)(1 - |dt| / 2), renormalised: 1/4 in the middle, 1/8 beside, 1/16 diagonally.
  Write("actions.json", R"([{"wait": "exact"}, {"key": "C"}, {"key": "K"}, {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --aperture tent --aperture-size 4 --script actions.json "
      "--save-status status.json --save-view view.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  ASSERT_TRUE(status.contains("aperture_inset")) << status.dump(2);
  const LightField lf = Load();
  const View v = ReadViewFile(dir_.path() / "view.json");
  ASSERT_TRUE(v.camera.given);
  int at = -1;
  for (size_t i = 0; i < lf.size(); ++i)
    if ((lf.camera(i).projection.centre() - v.camera.given->projection().centre()).norm() < 1e-9)
      at = static_cast<int>(i);
  ASSERT_GE(at, 0) << "the view is at no data camera";
  const GridIndex g = *lf.camera(at).grid;
  const nlohmann::json& cams = status["aperture_inset"]["cameras"];
  ASSERT_EQ(cams.size(), 9u) << cams.dump();
  double sum = 0;
  for (const nlohmann::json& c : cams) {
    const int dr = c["grid"][0].get<int>() - g.row, dc = c["grid"][1].get<int>() - g.col;
    ASSERT_LE(std::abs(dr), 1);
    ASSERT_LE(std::abs(dc), 1);
    EXPECT_NEAR(c["weight"].get<double>(), (1 - std::abs(dr) / 2.0) * (1 - std::abs(dc) / 2.0) / 4,
                1e-12);
    sum += c["weight"].get<double>();
  }
  EXPECT_NEAR(sum, 1, 1e-12);
}

TEST_F(ViewerTest, AnImageApertureRendersAsDrlfRenderDoes) {
  // A cone of weights 1 - r/R over a 33x33 filter image, as the peer viewer's aperture.
  Image cone(33, 33, 1);
  for (int y = 0; y < 33; ++y)
    for (int x = 0; x < 33; ++x)
      cone.at(x, y, 0) = static_cast<float>(std::max(0.0, 1 - std::hypot(x - 16, y - 16) / 16.5));
  WriteImage(dir_.path() / "cone.pfm", cone);
  Write("actions.json", R"([{"wait": "exact"}, {"drag": [[100, 100], [120, 110]]},
                            {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --aperture cone.pfm --aperture-size 5 --script actions.json "
      "--screenshot shot.png --save-view view.json --save-status status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadJson("status.json")["error"], false) << ReadJson("status.json").dump(2);
  const View v = ReadViewFile(dir_.path() / "view.json");
  EXPECT_EQ(v.aperture.shape, ApertureShape::kImage);
  EXPECT_EQ(v.aperture.image, dir_.path() / "cone.pfm");
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY, "render -q sample --view view.json -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);
  // A file that is no image is a message on screen, and the aperture stays.
  Write("bad.png", "not an image\n");
  const CommandResult bad =
      Viewer("sample --size 320x240 --no-ui --aperture bad.png --save-status bad.json --exit");
  ASSERT_EQ(bad.status, 0) << bad.err;
  const nlohmann::json b = ReadJson("bad.json");
  EXPECT_EQ(b["error"], true);
  EXPECT_NE(b["status"].get<std::string>().find("bad.png"), std::string::npos) << b.dump(2);
}

TEST_F(ViewerTest, ACameraPathExportsItsInterpolatedViewsAsFramesAndAsMp4) {
  // Key view 1 at the centre, key view 2 four presses forward (W x 4) and two focus notches
  // nearer; at 4 frames per second and 1 s per key the path has 5 frames.
  Write("actions.json", R"([{"wait": "exact"}, {"key": "B"}, {"key": "W", "repeat": 4},
                            {"scroll": 2}, {"key": "B"}, {"wait": "exact"}])");
  const std::string common =
      "sample --size 160x120 --no-ui --script actions.json --path-fps 4 --seconds-per-key 1 "
      "--exit ";
  const CommandResult r =
      Viewer(common +
             "--export-path frames --save-status status.json --save-view last.json "
             "--save-camera-path path.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  EXPECT_EQ(status["error"], false) << status.dump(2);
  EXPECT_EQ(status["key_views"], 2);
  const LightField lf = Load();
  const FocusRange range = SuggestFocusRange(lf);
  const double d0 = range.MiddleDisparity();
  const double d1 = d0 + 2 * (range.near_disparity - range.far_disparity) / 64;
  // Four W presses, each 1/40 of the way to the focus left.
  const double focus_distance = lf.disparity_model().DepthFromDisparity(d0) / CameraSpacing(lf);
  double z4 = 0;
  for (int i = 0; i < 4; ++i) z4 += KeyDollySpacings(focus_distance - z4, GridExtent(lf));
  EXPECT_GT(z4, 4 * kKeyStepSpacings);
  for (int k = 0; k < 5; ++k) {
    const fs::path png = dir_.path() / "frames" / fmt::format("frame_{:04d}.png", k);
    const fs::path json = dir_.path() / "frames" / fmt::format("frame_{:04d}.json", k);
    ASSERT_TRUE(fs::exists(png)) << png;
    const View v = ReadViewFile(json);
    ASSERT_TRUE(v.camera.given);
    // The interpolated key view: k/4 of the way, in position and in focus.
    const Vec3 stz = PositionStz(lf, v.camera.given->projection().centre());
    EXPECT_NEAR(stz.z(), k / 4.0 * z4, 1e-9);
    EXPECT_NEAR(std::get<FocusDisparity>(v.focus).disparity, d0 + k / 4.0 * (d1 - d0), 1e-9);
    if (k % 2 == 0) {  // each such frame is `drlf render --view` of its view
      const CommandResult ref = RunCommand(
          dir_.path(), DRLF_CLI_BINARY,
          fmt::format("render -q sample --view frames/frame_{:04d}.json -o ref{}.png", k, k));
      ASSERT_EQ(ref.status, 0) << ref.err;
      EXPECT_GT(FilePsnr(png, dir_.path() / fmt::format("ref{}.png", k)), 50.0);
    }
  }
  EXPECT_FALSE(fs::exists(dir_.path() / "frames" / "frame_0005.png"));
  // The last frame is the last key view: the view on screen at the end of the script.
  const View last = ReadViewFile(dir_.path() / "last.json");
  const View end = ReadViewFile(dir_.path() / "frames" / "frame_0004.json");
  EXPECT_LT((last.camera.given->projection().pixel_from_world() -
             end.camera.given->projection().pixel_from_world())
                .norm(),
            1e-9);

  // The saved camera path exports the same frames without the script.
  const CommandResult replay = Viewer(
      "sample --size 160x120 --no-ui --camera-path path.json --path-fps 4 --export-path frames2 "
      "--exit");
  ASSERT_EQ(replay.status, 0) << replay.err;
  for (int k : {1, 3})
    EXPECT_EQ(
        testing::MaxCodeDifference(dir_.path() / "frames" / fmt::format("frame_{:04d}.png", k),
                                   dir_.path() / "frames2" / fmt::format("frame_{:04d}.png", k)),
        0);
  EXPECT_FALSE(fs::exists(dir_.path() / "frames2" / "frame_0005.png"));

  // Again into the same folder: refused before any window opens, nothing overwritten.
  const auto before = fs::last_write_time(dir_.path() / "frames" / "frame_0000.png");
  const CommandResult again = Viewer(common + "--export-path frames");
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("frames"), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(dir_.path() / "frames" / "frame_0000.png"), before);

  // As an MP4 through ffmpeg: 5 frames, and no temporary left beside it.
  if (std::system("ffmpeg -version >/dev/null 2>&1 && ffprobe -version >/dev/null 2>&1") != 0)
    DRLF_SKIP_OR_FAIL("DRLF_REQUIRE_GL", "ffmpeg is not installed (scripts/setup.sh installs it)");
  const CommandResult mp4 = Viewer(common + "--export-path path.mp4");
  ASSERT_EQ(mp4.status, 0) << mp4.err;
  const CommandResult probe =
      RunCommand(dir_.path(), "ffprobe",
                 "-v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                 "-of csv=p=0 path.mp4");
  ASSERT_EQ(probe.status, 0) << probe.err;
  EXPECT_EQ(std::stoi(probe.out), 5);
  for (const auto& e : fs::directory_iterator(dir_.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(ViewerTest, PreviewsWhileDraggingUseFewerCamerasThenTheExactFrameComes) {
  // --preview-ms 0.001: every frame while input is active is a preview. A disc of 7 spacings
  // holds more than 32 cameras, so the previews keep a quarter of them (every second camera of
  // the grid in s and t).
  Write("actions.json", R"([{"wait": "exact"}, {"drag": [[100, 100], [140, 110]], "steps": 4},
                            {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --aperture disc --aperture-size 7 --preview-ms 0.001 "
      "--script actions.json --screenshot shot.png --save-view view.json "
      "--save-status status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  const LightField lf = Load();
  const View v = ReadViewFile(dir_.path() / "view.json");
  const ResolvedView rv = ResolveView(lf, v);
  const int full = CamerasInAperture(lf, rv.camera, rv.settings);
  EXPECT_EQ(status["cameras_in_aperture"], full);
  ASSERT_GE(full, 32);
  bool fewer = false;
  for (const nlohmann::json& p : status["previews"]) {
    EXPECT_LT(p["scale"].get<double>(), 1.0 + 1e-12);
    if (p["camera_stride"] == 2) {
      fewer = true;
      // A quarter of the lattice, give or take the disc's edge.
      EXPECT_GE(p["cameras"].get<int>(), full / 4 - 4) << p.dump();
      EXPECT_LE(p["cameras"].get<int>(), full / 4 + 4) << p.dump();
    }
  }
  EXPECT_TRUE(fewer) << status["previews"].dump();
  // Then the exact frame, with every camera: `drlf render --view`'s.
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY, "render -q sample --view view.json -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);
}

TEST_F(ViewerTest, DroppingAFileThatIsNoLightFieldShowsTheRefusalAndKeepsTheOpenOne) {
  Write("notes.txt", "not a light field\n");
  Write("actions.json",
        R"([{"wait": "exact"}, {"drop": ["notes.txt"]}, {"wait": 100}, {"wait": "exact"}])");
  const CommandResult r = Viewer(
      "sample --size 320x240 --script actions.json --save-status status.json "
      "--screenshot shot.png --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  EXPECT_EQ(status["error"], true);
  const std::string message = status["status"];
  EXPECT_NE(message.find("cannot open notes.txt: "), std::string::npos) << message;
  EXPECT_EQ(status["lightfield"], "sample");  // still showing the sample
  EXPECT_TRUE(fs::exists(dir_.path() / "shot.png"));
}

TEST_F(ViewerTest, AMissingLightFieldOnTheCommandLineIsAMessageNotACrash) {
  const CommandResult r = Viewer("no-such-folder --size 320x240 --save-status status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  EXPECT_EQ(status["error"], true);
  EXPECT_EQ(status["status"], "cannot open no-such-folder: no-such-folder: no such file or folder");
}

}  // namespace
}  // namespace drlf::viewer

namespace drlf::viewer {
namespace {

// The conformance table (src/drlf/view/testdata/conformance.json) through the viewer's scripted
// session: each input set as a widget sets it ({"set": PATH, "value": V}), accepted or refused as
// the table says, refused with the message of the view file's reader (which the command line's
// flags and Python give too: conformance_cli_test.cc, test_conformance.py).
TEST_F(ViewerTest, ScriptedSetsAcceptAndRefuseTheConformanceTableAsEveryFrontEnd) {
  std::ifstream in(DRLF_CONFORMANCE_TABLE);
  ASSERT_TRUE(in) << DRLF_CONFORMANCE_TABLE;
  const nlohmann::json table = nlohmann::json::parse(in)["inputs"];
  nlohmann::json actions = nlohmann::json::array({{{"wait", "exact"}}});
  std::vector<std::string> expected;
  for (const auto& input : table) {
    std::string path = input["field"];
    nlohmann::json value = input["value"];
    if (path.rfind("focus.", 0) == 0) {  // a field of a focus: the whole focus it belongs to
      const std::string key = path.substr(6);
      nlohmann::json focus =
          input.value("plane_set", false)
              ? nlohmann::json{{"type", "plane_set"}, {"depths", {10, 100}}, {"count", 4}}
              : nlohmann::json{{"type", key}};
      focus[key] = value;
      path = "focus";
      value = focus;
    }
    actions.push_back({{"set", path}, {"value", value}});
    try {
      (void)WithViewFileField(View{}, path, value, "set");
      EXPECT_TRUE(input["accept"].get<bool>()) << input.dump() << " was accepted";
    } catch (const InputError& e) {
      EXPECT_FALSE(input["accept"].get<bool>()) << input.dump() << ": " << e.what();
      expected.push_back(e.what());
    }
  }
  actions.push_back({{"wait", "exact"}});
  Write("actions.json", actions.dump());
  const CommandResult r = Viewer(
      "sample --size 320x240 --no-ui --script actions.json --save-status status.json --exit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json status = ReadJson("status.json");
  std::vector<std::string> refused;
  for (const auto& m : status["messages"])
    if (m.get<std::string>().rfind("set: ", 0) == 0) refused.push_back(m);
  EXPECT_EQ(refused, expected) << status.dump(1) << "\n" << actions.dump().substr(0, 400);
  EXPECT_GT(expected.size(), 20u);
}

}  // namespace
}  // namespace drlf::viewer

namespace drlf::viewer {
namespace {

// A view whose focus is "default" on a set that states its own default focus (a manifest's
// default_focus_depth): the window draws the stated plane, as `drlf render` of the same view file
// does (the one rule, DefaultFocusDisparity), not the middle of the suggested range.
TEST_F(ViewerTest, ADefaultFocusOnASetThatStatesOneIsThatPlaneAsInDrlfRender) {
  const fs::path manifest = dir_.path() / "sample" / "lightfield.json";
  nlohmann::json m = nlohmann::json::parse(testing::ReadTextFile(manifest));
  m["default_focus_depth"] = 30.0;
  Write("sample/lightfield.json", m.dump());
  Write("v.json", R"({"drlf_view": 1, "focus": {"type": "default"},
                      "aperture": {"shape": "disc", "size": 4}, "camera": {"size": [320, 240]}})");
  const CommandResult r =
      Viewer("sample --view v.json --no-ui --exit --screenshot shot.png --save-view saved.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const LightField lf = Load();
  ASSERT_TRUE(lf.default_focus_depth.has_value());
  const View saved = ReadViewFile(dir_.path() / "saved.json");
  const auto* d = std::get_if<FocusDisparity>(&saved.focus);
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(d->disparity, lf.disparity_model().DisparityFromDepth(30.0), 1e-9);
  const CommandResult ref =
      RunCommand(dir_.path(), DRLF_CLI_BINARY, "render -q sample --view v.json -o ref.png");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_GT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "ref.png"), 50.0);
  // The middle of the suggested range is another picture: the test would see the old rule.
  const double middle = SuggestFocusRange(lf).MiddleDisparity();
  const CommandResult mid = RunCommand(
      dir_.path(), DRLF_CLI_BINARY,
      fmt::format("render -q sample --view v.json --focus-disparity {} -o mid.png", middle));
  ASSERT_EQ(mid.status, 0) << mid.err;
  EXPECT_LT(FilePsnr(dir_.path() / "shot.png", dir_.path() / "mid.png"), 40.0);
}

}  // namespace
}  // namespace drlf::viewer
