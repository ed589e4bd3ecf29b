#include "drlf/view/view.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/synth/synth_testing.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/view/view_file.h"

namespace drlf {
namespace {

namespace fs = std::filesystem;

// The built-in sample at 5x5 views of 64x48: small, fast, with exact depth maps.
const SyntheticLightField& Sample() {
  static const SyntheticLightField s = testing::MakeSample(5, 5, 64, 48);
  return s;
}

bool SameImage(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() && a.channels() == b.channels() &&
         a.size_bytes() == b.size_bytes() && std::memcmp(a.raw(), b.raw(), a.size_bytes()) == 0;
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

// A view of every kind of focal surface, a camera off the camera surface, a non-default aperture.
std::vector<View> EveryKindOfView(const fs::path& dir) {
  const SyntheticLightField& s = Sample();
  const int ref = s.lf.CameraAt(2, 2);
  WriteImage(dir / "depth.pfm", s.depth[ref], WriteOptions{});
  std::vector<View> views;
  View base;
  base.camera.edit.position_stz = Vec3(0.7, -0.4, -3.0);  // off the camera surface
  base.camera.edit.fov_deg = 50.0;
  base.aperture.shape = ApertureShape::kDisc;
  base.aperture.size = 3.0;
  for (ViewFocus f : std::vector<ViewFocus>{
           FocusDefault{}, FocusDepth{40.0}, FocusDepth{std::numeric_limits<double>::infinity()},
           FocusDisparity{1.5}, FocusPlane{Vec3(0, 0, 40), Vec3(0.3, 0, -1)},
           FocusPoints{{Vec3(0, 0, 20), Vec3(0, 10, 20), Vec3(10, 0, 80)}}}) {
    View v = base;
    v.focus = f;
    views.push_back(v);
  }
  View map = base;
  map.camera = ViewCamera{std::nullopt, CameraRef::AtGrid(2, 2), {}};
  map.focus = FocusMap{dir / "depth.pfm", nullptr, false, CameraRef::AtGrid(2, 2)};
  views.push_back(map);
  View set = base;
  FocusPlaneSet ps;
  ps.range = std::pair(14.0, 120.0);
  ps.count = 8;
  ps.squash_to = 3;
  ps.n_best = 2;
  set.focus = ps;
  set.aperture.shrink_at_edge = true;
  set.exclude = {CameraRef::AtGrid(1, 1), CameraRef::AtIndex(7)};
  views.push_back(set);
  return views;
}

// What the issue asks of a view file: a view resolved, saved with its camera made exact, read back
// and resolved again renders the same bytes, for every kind of focal surface.
TEST(ViewFile, SavedViewRendersTheSameBytesForEveryFocalSurface) {
  const LightField& lf = Sample().lf;
  testing::TempDir dir;
  const auto renderer = MakeRenderer(RendererKind::kCoherent);
  int k = 0;
  for (const View& v : EveryKindOfView(dir.path())) {
    SCOPED_TRACE(k);
    const ResolvedView a = ResolveView(lf, v);
    const fs::path file = dir.path() / ("view" + std::to_string(k++) + ".json");
    WriteViewFile(file, WithCamera(v, a.camera), false);
    const View read = ReadViewFile(file);
    ASSERT_TRUE(read.camera.given.has_value());
    EXPECT_EQ(read.camera.given->projection().pixel_from_world(),
              a.camera.projection().pixel_from_world());
    EXPECT_EQ(read.focus.index(), v.focus.index());
    const ResolvedView b = ResolveView(lf, read);
    const RenderOutput ra = renderer->Render(lf, a.camera, a.settings);
    const RenderOutput rb = renderer->Render(lf, b.camera, b.settings);
    EXPECT_TRUE(SameImage(ra.color, rb.color));
    EXPECT_TRUE(SameImage(ra.weight, rb.weight));
    EXPECT_EQ(a.focus_description, b.focus_description);
  }
}

TEST(ViewFile, EveryFieldRoundTrips) {
  testing::TempDir dir;
  View v;
  v.camera.of = CameraRef::AtGrid(1, 3);
  v.camera.edit.size = std::pair(320, 200);
  v.camera.edit.rotate_deg = Vec3(5, -2, 1);
  v.camera.edit.look_at = Vec3(1, 2, 50);
  FocusPlaneSet ps;
  ps.range = std::pair(24.0, 3.0);
  ps.by_disparity = true;
  ps.count = 32;
  ps.squash_to = 8;
  ps.lambda = SquashLambda::kMean;
  ps.cost = ColorCost::kMedianAbsoluteDeviation;
  ps.keep = 0.75;
  ps.tolerance = 0.05;
  ps.scores_camera = CameraRef::AtIndex(3);
  ps.n_best = 3;
  v.focus = ps;
  v.aperture.shape = ApertureShape::kGaussian;
  v.aperture.size = 6.5;
  v.aperture.vignetting = Vignetting::kRaw;
  v.exclude = {CameraRef::AtGrid(0, 0)};
  v.renderer = ViewRenderer::kGlAccumulate;
  v.data_cameras.focal_scale = 1.25;
  WriteViewFile(dir.path() / "v.json", v, false);
  const View r = ReadViewFile(dir.path() / "v.json");
  EXPECT_EQ(r.camera.of, v.camera.of);
  EXPECT_EQ(r.camera.edit.size, v.camera.edit.size);
  EXPECT_EQ(*r.camera.edit.rotate_deg, *v.camera.edit.rotate_deg);
  EXPECT_EQ(*r.camera.edit.look_at, *v.camera.edit.look_at);
  const auto& rp = std::get<FocusPlaneSet>(r.focus);
  EXPECT_EQ(rp.range, ps.range);
  EXPECT_TRUE(rp.by_disparity);
  EXPECT_EQ(rp.count, 32);
  EXPECT_EQ(rp.squash_to, 8);
  EXPECT_EQ(rp.lambda, SquashLambda::kMean);
  EXPECT_EQ(rp.cost, ColorCost::kMedianAbsoluteDeviation);
  EXPECT_EQ(rp.keep, 0.75);
  EXPECT_EQ(rp.tolerance, 0.05);
  EXPECT_EQ(rp.scores_camera, ps.scores_camera);
  EXPECT_EQ(rp.n_best, 3);
  EXPECT_EQ(r.aperture.shape, ApertureShape::kGaussian);
  EXPECT_EQ(r.aperture.size, 6.5);
  EXPECT_EQ(r.aperture.vignetting, Vignetting::kRaw);
  EXPECT_EQ(r.exclude, v.exclude);
  EXPECT_EQ(r.renderer, ViewRenderer::kGlAccumulate);
  EXPECT_EQ(r.data_cameras.focal_scale, 1.25);
  // Without --force the file is not replaced.
  EXPECT_THROW(WriteViewFile(dir.path() / "v.json", v, false), OutputExistsError);
}

// Relative file names in a view file are taken from the file's folder, so a view travels with it.
TEST(ViewFile, RelativePathsAreRelativeToTheFile) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "sub");
  WriteImage(dir.path() / "sub" / "d.pfm", Sample().depth[0], WriteOptions{});
  View v;
  v.focus = FocusMap{dir.path() / "sub" / "d.pfm", nullptr, true, CameraRef::AtIndex(0)};
  WriteViewFile(dir.path() / "sub" / "v.json", v, false);
  EXPECT_NE(testing::ReadTextFile(dir.path() / "sub" / "v.json").find("\"file\": \"d.pfm\""),
            std::string::npos);
  const View r = ReadViewFile(dir.path() / "sub" / "v.json");
  EXPECT_EQ(std::get<FocusMap>(r.focus).file, dir.path() / "sub" / "d.pfm");
  EXPECT_TRUE(std::get<FocusMap>(r.focus).disparity);
}

// Errors name the file and the JSON path, in the library's terms (never a flag).
TEST(ViewFile, ErrorsNameTheFileAndTheJsonPath) {
  testing::TempDir dir;
  const fs::path f = dir.path() / "bad.json";
  const std::pair<std::string, std::string> cases[] = {
      {R"({"camera": {}})", "drlf_view: missing"},
      {R"({"drlf_view": 2})", "drlf_view: unsupported version 2"},
      {R"({"drlf_view": 1, "camera": {"fov_deg": 200}})",
       "camera.fov_deg: expected an angle in (0, 180) degrees, got 200"},
      {R"({"drlf_view": 1, "camera": {"P": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "width": 4,
           "height": 4}})",
       "camera.P: expected 3x4, got 3x3"},
      {R"({"drlf_view": 1, "focus": {"type": "depth", "depth": 0}})",
       "focus.depth: expected a distance in [-1e+12, 1e+12] or inf but not 0, got 0"},
      {R"({"drlf_view": 1, "focus": {"type": "cylinder"}})", "focus.type: expected default"},
      {R"({"drlf_view": 1, "focus": {"type": "plane_set", "count": 4, "squash_to": 9}})",
       "focus.squash_to: 9"},
      {R"({"drlf_view": 1, "focus": {"type": "points", "points": [[0,0,1],[0,0,2],[0,0,3]]}})",
       "focus.points: the three points are collinear"},
      {R"({"drlf_view": 1, "aperture": {"shape": "disc", "size": -1}})", "aperture.size"},
      {R"({"drlf_view": 1, "aperture": {"shape": "hexagon"}})", "aperture.shape: expected box"},
      {R"({"drlf_view": 1, "exclude": ["a,b"]})", "exclude[0]: expected a data camera"},
      {R"({"drlf_view": 1, "renderer": "fast"})", "renderer: expected coherent"},
      {R"({"drlf_view": 1, "camera": {"size": [0, 10]}})", "camera.size[0]: expected an integer"},
      {R"({"drlf_view": 1,)", "invalid JSON"},
  };
  for (const auto& [text, expected] : cases) {
    SCOPED_TRACE(text);
    WriteText(f, text);
    try {
      ReadViewFile(f);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(f.string() + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(expected), std::string::npos) << what;
      EXPECT_EQ(what.find("--"), std::string::npos) << what;  // no flag names in the library
    }
  }
}

// The parameter ValidateView names, or "" when the view is valid.
std::string RefusedParameter(const View& v) {
  try {
    ValidateView(v);
  } catch (const ParameterError& e) {
    return e.parameter();
  }
  return "";
}

TEST(View, ValidateViewNamesTheField) {
  View v;
  EXPECT_EQ(RefusedParameter(v), "");
  v.camera.edit.fov_deg = 0.0;
  EXPECT_EQ(RefusedParameter(v), "camera.fov_deg");
  v = View{};
  v.aperture.size = 2000;
  EXPECT_EQ(RefusedParameter(v), "aperture.size");
  v = View{};
  v.focus = FocusPlane{Vec3(0, 0, 40), Vec3::Zero()};
  EXPECT_EQ(RefusedParameter(v), "focus.normal");
  v = View{};
  FocusPlaneSet ps;
  ps.n_best = 0;
  v.focus = ps;
  EXPECT_EQ(RefusedParameter(v), "focus.n_best");
  for (double bad : {0.0, -1.0, 0.005, 101.0, std::numeric_limits<double>::quiet_NaN()}) {
    v = View{};
    v.data_cameras.focal_scale = bad;
    EXPECT_EQ(RefusedParameter(v), "data_cameras.focal_scale") << bad;
  }
}

// Section 9.2: a set whose focal length is a guess. The sample's views (fov 30 degrees: f = 179 px
// at 96 px wide) given the shift-only grid's guess, f = max(W, H) = 96 px, are the uncalibrated
// set; the data-camera focal scale 179 / 96 recovers the true cameras exactly, and only then does
// a desired camera off the camera surface, focused on the exact depth of what it sees, reproduce
// the scene's own ray-cast picture of that camera.
TEST(View, DataCameraFocalScaleRecoversAnUncalibratedSet) {
  SyntheticOptions o;
  o.rows = 6;
  o.cols = 6;
  o.width = 96;
  o.height = 72;
  o.fov_deg = 30;
  o.show_progress = false;
  const SyntheticLightField s = MakeSyntheticLightField(o);
  const double f_true = SyntheticIntrinsics(o)(0, 0), f_guess = 96;
  std::vector<DataCamera> cams;
  for (const DataCamera& c : s.lf.cameras()) {
    DataCamera d = c;
    d.projection = ShiftOnlyProjection(c.grid->row, c.grid->col, GridShape{6, 6}, 96, 72);
    cams.push_back(std::move(d));
  }
  auto guessed = std::make_shared<const LightField>(std::move(cams), GridShape{6, 6});

  // The desired camera: the true intrinsics, 0.4 spacings off the lattice and 6 towards the scene.
  const Projection truth = SyntheticCamera(o, Vec3(0.4, -0.3, 6.0));
  Image depth;
  const Image reference = s.scene.RenderView(truth, 96, 72, 3, &depth);
  View v;
  v.camera.given = DesiredCamera(truth, 96, 72);
  v.focus = FocusMap{{}, std::make_shared<const Image>(depth), false, std::nullopt};
  v.aperture.shape = ApertureShape::kTent;
  v.aperture.size = 2;
  v.renderer = ViewRenderer::kRayTrace;
  auto psnr_at = [&](double scale) {
    View w = v;
    w.data_cameras.focal_scale = scale;
    const auto lf = ApplyViewDataCameras(guessed, w.data_cameras);
    const ResolvedView r = ResolveView(*lf, w);
    return Psnr(RenderRayTraced(*lf, r.camera, r.settings).color, reference);
  };
  const double exact = f_true / f_guess;
  const auto recovered = ApplyViewDataCameras(guessed, ViewDataCameras{exact});
  for (size_t i = 0; i < s.lf.size(); ++i) {
    const Vec3 p(3.0 - 0.1 * i, -2.0, 35.0 + i);  // a point in front of every camera
    const Vec2 a = *s.lf.camera(i).projection.Project(p);
    const Vec2 b = *recovered->camera(i).projection.Project(p);
    EXPECT_LT((a - b).norm(), 1e-9) << s.lf.camera(i).name;
    // The pixels are shared, not copied.
    EXPECT_EQ(recovered->camera(i).image.raw(), guessed->camera(i).image.raw());
  }
  EXPECT_NEAR(recovered->disparity_model().alpha, s.lf.disparity_model().alpha, 1e-6);
  const double at_exact = psnr_at(exact), at_guess = psnr_at(1.0);
  // As good as the calibrated set itself (what is left is resampling and disocclusion).
  const ResolvedView calibrated = ResolveView(s.lf, v);
  EXPECT_NEAR(at_exact,
              Psnr(RenderRayTraced(s.lf, calibrated.camera, calibrated.settings).color, reference),
              0.05);
  EXPECT_GT(at_exact, 24.0);
  EXPECT_GT(at_exact, at_guess + 6.0) << "guess " << at_guess;
  EXPECT_GT(at_exact, psnr_at(0.9 * exact) + 1.0);
  EXPECT_GT(at_exact, psnr_at(1.1 * exact) + 1.0);
  // Scale 1 is the light field itself; a bad scale names the view field.
  EXPECT_EQ(ApplyViewDataCameras(guessed, ViewDataCameras{}).get(), guessed.get());
  try {
    ApplyViewDataCameras(guessed, ViewDataCameras{0});
    ADD_FAILURE() << "scale 0 accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "data_cameras.focal_scale");
  }
}

// A plane set in a view builds through the analysis pipeline and renders through the one render
// path: the resolved set has the squashed number of planes, and n_best reaches the settings.
TEST(View, PlaneSetResolvesThroughTheAnalysisPipeline) {
  const LightField& lf = Sample().lf;
  View v;
  FocusPlaneSet ps;
  ps.range = std::pair(14.0, 120.0);
  ps.count = 8;
  ps.squash_to = 2;
  ps.n_best = 2;
  v.focus = ps;
  const ResolvedView r = ResolveView(lf, v);
  const FocalSurfaceSet* set = AsSet(r.settings.focal);
  ASSERT_NE(set, nullptr);
  EXPECT_EQ(set->size(), 2u);
  EXPECT_EQ(r.settings.n_best, 2);
  ASSERT_TRUE(r.plane_set != nullptr);
  EXPECT_EQ(r.plane_set->scored_planes, 8);
  EXPECT_NE(r.focus_description.find("squashed from 8"), std::string::npos);
  // The same set built directly gives the same render.
  MultiFocalOptions mf;
  mf.planes = PlanesByDepth(lf, 14.0, 120.0, 8);
  mf.squash_to = 2;
  const ScoredPlaneSet direct = BuildFocalSurfaceSet(lf, mf);
  RenderSettings s = r.settings;
  s.focal = direct.set;
  EXPECT_TRUE(SameImage(RenderRayTraced(lf, r.camera, s).color,
                        RenderRayTraced(lf, r.camera, r.settings).color));
}

TEST(View, ReferencesToMissingCamerasAreParameterErrors) {
  const LightField& lf = Sample().lf;
  View v;
  v.exclude = {CameraRef::AtGrid(9, 9)};
  try {
    ResolveView(lf, v);
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "exclude");
    EXPECT_NE(e.message().find("no camera at row 9"), std::string::npos) << e.message();
  }
  v = View{};
  for (size_t i = 0; i < lf.size(); ++i) v.exclude.push_back(CameraRef::AtIndex(i));
  EXPECT_THROW(ResolveView(lf, v), ParameterError);
}

}  // namespace
}  // namespace drlf
