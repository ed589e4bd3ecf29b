// The synthetic posed captures (drlf synth --layout jittered|handheld|flight) against their exact
// truth, as the grid sample's tests do: the cameras are off the grid and turned, and each view
// comes with its exact depth. The renderers and depth from focus must do as well on them as on
// the grid (issue: posed captures, "Done when"):
//  - leave-one-out: a held-out camera's view rebuilt from the others with its true depth map as
//    the focal surface is within 1 dB of the same rebuild on the grid;
//  - depth from focus of a view keeps BadPix(0.07) within 1.5x of the grid's;
// and the written capture (LLFF and COLMAP text) loads back with every camera's projection.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>

#include "drlf/analysis/depth_from_focus.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/image/metrics.h"
#include "drlf/lightfield/lightfield_testing.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/render/coherent.h"
#include "drlf/render/desired_camera.h"
#include "drlf/render/render.h"
#include "drlf/synth/synth_testing.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/view/view.h"

namespace drlf {
namespace {
namespace fs = std::filesystem;

constexpr int kRows = 5, kCols = 5, kW = 160, kH = 120;

const SyntheticLightField& Layout(CameraLayout layout) {
  static std::map<CameraLayout, SyntheticLightField> sets;
  auto it = sets.find(layout);
  if (it == sets.end()) {
    SyntheticOptions o = testing::SampleOptions(kRows, kCols, kW, kH, 2);
    o.layout = layout;
    it = sets.emplace(layout, MakeSyntheticLightField(o)).first;
  }
  return it->second;
}

constexpr CameraLayout kPosed[] = {CameraLayout::kJittered, CameraLayout::kHandheld,
                                   CameraLayout::kFlight};

std::string Name(CameraLayout l) { return std::string(kCameraLayoutNames.Name(l)); }

// The camera nearest the middle of the set (the centre camera of a grid, or of a pass).
int MiddleCamera(const SyntheticLightField& s) { return s.lf.CentreCamera(); }

// Pixels at least 12 pixels inside the view.
std::vector<uint8_t> Interior() {
  std::vector<uint8_t> m(static_cast<size_t>(kW) * kH, 0);
  for (int y = 12; y < kH - 12; ++y)
    for (int x = 12; x < kW - 12; ++x) m[static_cast<size_t>(y) * kW + x] = 1;
  return m;
}

constexpr double kLooAperture = 2.5;  // tent, camera spacings

// Interior pixels of the held-out view whose surface point every other camera the aperture
// weighs sees unoccluded (its depth there agrees with the point's to 1%): the pixels on which a
// rebuild is judged on resampling and focus rather than on occlusion seams.
std::vector<uint8_t> UnoccludedInterior(const SyntheticLightField& s, int held,
                                        const Aperture& aperture) {
  std::vector<uint8_t> m = Interior();
  const Projection& P = s.lf.camera(held).projection;
  const Vec2 st = s.lf.camera(held).st;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      uint8_t& keep = m[static_cast<size_t>(y) * kW + x];
      const double z = s.depth[held].at(x, y, 0);
      if (!keep || !std::isfinite(z)) {
        keep = 0;
        continue;
      }
      const Vec3 X = P.Unproject(x, y, z);
      for (size_t j = 0; j < s.lf.size() && keep; ++j) {
        const DataCamera& c = s.lf.camera(j);
        if (static_cast<int>(j) == held ||
            !(aperture.Weight(c.st.x() - st.x(), c.st.y() - st.y()) > 0))
          continue;
        const Vec2 p = *c.projection.Project(X);
        const int px = static_cast<int>(std::lround(p.x())),
                  py = static_cast<int>(std::lround(p.y()));
        if (px < 0 || py < 0 || px >= kW || py >= kH) continue;  // outside that view: no vote
        const double seen = s.depth[j].at(px, py, 0);
        keep = std::abs(seen - c.projection.Depth(X)) < 0.01 * c.projection.Depth(X);
      }
    }
  return m;
}

struct LooFigures {
  double all = 0, unoccluded = 0;
  size_t unoccluded_pixels = 0;
};

// The middle camera's view rebuilt from the others through its true depth map: PSNR over the
// interior (occlusion seams included) and over its unoccluded pixels.
LooFigures LeaveOneOut(const SyntheticLightField& s) {
  const int held = MiddleCamera(s);
  const DesiredCamera cam = DesiredCamera::OfDataCamera(s.lf, held);
  RenderSettings settings;
  settings.focal = std::make_shared<const DepthMapSurface>(cam.projection(), s.depth[held]);
  settings.aperture = Aperture(ApertureShape::kTent, kLooAperture);
  settings.excluded.assign(s.lf.size(), 0);
  settings.excluded[held] = 1;
  const Image rebuilt = RenderRayTraced(s.lf, cam, settings).color;
  const std::vector<uint8_t> interior = Interior(),
                             clear = UnoccludedInterior(s, held, settings.aperture);
  LooFigures f;
  f.all = Psnr(rebuilt, s.lf.camera(held).image, &interior);
  f.unoccluded = Psnr(rebuilt, s.lf.camera(held).image, &clear);
  for (uint8_t k : clear) f.unoccluded_pixels += k;
  return f;
}

TEST(PosedSynthetic, LayoutsMoveAndTurnTheCamerasWithinTheirBounds) {
  SyntheticOptions o;
  o.rows = 4;
  o.cols = 6;
  const std::vector<SyntheticPose> grid = SyntheticPoses(o);
  for (CameraLayout l : kPosed) {
    o.layout = l;
    const std::vector<SyntheticPose> a = SyntheticPoses(o), b = SyntheticPoses(o);
    ASSERT_EQ(a.size(), 24u);
    o.seed = 2;
    const std::vector<SyntheticPose> c = SyntheticPoses(o);
    o.seed = 1;
    double moved = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].centre, b[i].centre) << Name(l);  // deterministic
      EXPECT_NEAR(a[i].R.determinant(), 1.0, 1e-12);
      moved += (a[i].centre - c[i].centre).norm();
      // The forward axis stays within 20 degrees of +z (forward-facing), the offsets bounded.
      EXPECT_GT(a[i].R.row(2).z(), std::cos(Radians(20))) << Name(l) << " " << i;
    }
    EXPECT_GT(moved, 0.1) << Name(l) << ": the seed changes the offsets";
    if (l == CameraLayout::kJittered)
      for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_LE((a[i].centre - grid[i].centre).head<2>().cwiseAbs().maxCoeff(), 0.3 + 1e-12);
        EXPECT_LE(Degrees(Eigen::AngleAxisd(a[i].R).angle()), 3.0 + 1e-9);
      }
  }
  // The arc looks at its target: lines of sight of opposite corners cross near the axis.
  o.layout = CameraLayout::kHandheld;
  const std::vector<SyntheticPose> arc = SyntheticPoses(o);
  const Vec3 f0 = arc.front().R.row(2).transpose(), f1 = arc.back().R.row(2).transpose();
  EXPECT_GT(f0.x(), 0.05);  // the left camera turns right, the right one left
  EXPECT_LT(f1.x(), -0.05);
  // A flight's second pass runs backwards.
  o.layout = CameraLayout::kFlight;
  const std::vector<SyntheticPose> flight = SyntheticPoses(o);
  EXPECT_GT(flight[6].centre.x(), flight[7].centre.x());
  EXPECT_GT(flight[7].centre.x(), flight[11].centre.x());
}

TEST(PosedSynthetic, WrittenCaptureLoadsBackAsLlffAndColmap) {
  SyntheticOptions o = testing::SampleOptions(2, 3, 48, 36, 1);
  o.layout = CameraLayout::kHandheld;
  const SyntheticLightField s = MakeSyntheticLightField(o);
  ASSERT_FALSE(s.lf.grid());
  const testing::TempDir dir;
  const fs::path out = dir.path() / "arc";
  WriteSyntheticLightField(s, out);
  EXPECT_TRUE(fs::exists(out / "images" / "view_000.png"));
  EXPECT_TRUE(fs::exists(out / "depth" / "view_005.pfm"));
  EXPECT_EQ(DetectFormat(out), LightFieldFormat::kLlff);
  for (const LightField& lf :
       {LoadLlff(out, testing::Quiet()), LoadColmap(out, testing::Quiet())}) {
    ASSERT_EQ(lf.size(), s.lf.size());
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-4, 4), z(10, 100);
    for (size_t i = 0; i < lf.size(); ++i) {
      EXPECT_LT((lf.camera(i).projection.centre() - s.lf.camera(i).projection.centre()).norm(),
                1e-9);
      for (int k = 0; k < 10; ++k) {
        const Vec3 p(u(rng), u(rng), z(rng));
        EXPECT_LT(
            (*lf.camera(i).projection.Project(p) - *s.lf.camera(i).projection.Project(p)).norm(),
            1e-6)
            << lf.source_format() << " camera " << i;
      }
      const Image& a = lf.camera(i).image;
      const Image& b = s.lf.camera(i).image;
      ASSERT_EQ(a.num_values(), b.num_values());
      EXPECT_EQ(std::memcmp(a.data<uint8_t>(), b.data<uint8_t>(), a.num_values()), 0);
    }
    // The same fitted surface, and a depth range inside the scene's and close to the views'.
    EXPECT_LT((lf.surface().normal() - s.lf.surface().normal()).norm(), 1e-9);
    ASSERT_TRUE(lf.depth_range);
    EXPECT_GT(lf.depth_range->first, 0.8 * s.lf.depth_range->first);
    EXPECT_LT(lf.depth_range->second, 1.2 * s.lf.depth_range->second);
  }
}

TEST(PosedSynthetic, LeaveOneOutWithTrueDepthMatchesTheGrid) {
  const LooFigures grid = LeaveOneOut(Layout(CameraLayout::kGrid));
  std::printf(
      "leave-one-out with the true depth, %dx%d views of %dx%d, unoccluded pixels (all interior "
      "pixels): grid %.2f dB (%.2f)",
      kRows, kCols, kW, kH, grid.unoccluded, grid.all);
  for (CameraLayout l : kPosed) {
    const LooFigures posed = LeaveOneOut(Layout(l));
    std::printf(", %s %.2f dB (%.2f)", Name(l).c_str(), posed.unoccluded, posed.all);
    EXPECT_GT(posed.unoccluded_pixels, static_cast<size_t>(kW * kH / 3)) << Name(l);
    EXPECT_GT(posed.unoccluded, grid.unoccluded - 1.0) << Name(l);
    // Occlusion seams (another camera layout, other seams) cost them about as much.
    EXPECT_GT(posed.all, grid.all - 2.0) << Name(l);
  }
  std::printf("\n");
  // The exact views and the exact depth: only resampling of 8-bit views remains
  EXPECT_GT(grid.unoccluded, 32.0);  // measured 35.6 dB; a wrong depth gives about 20
}

// Depth from focus of the middle camera against its true disparity: the disparity, in the light
// field's model, of the plane parallel to the camera surface through each pixel's surface point
// (on the grid, that of its camera-space depth).
DisparityErrors DepthErrors(const SyntheticLightField& s) {
  const int view = MiddleCamera(s);
  DepthOptions o;
  o.view = view;
  o.planes = 48;
  const Image ours = DepthFromFocus(s.lf, o).disparity;
  Image truth(kW, kH, 1);
  const Projection& P = s.lf.camera(view).projection;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double d = s.lf.surface().Distance(P.Unproject(x, y, s.depth[view].at(x, y, 0)));
      truth.at(x, y, 0) =
          static_cast<float>(s.lf.disparity_model().DisparityFromInverseDistance(1.0 / d));
    }
  return EvaluateDisparity(ours, truth, 0.07);
}

TEST(PosedSynthetic, DepthFromFocusKeepsTheGridsBadPixels) {
  const double grid = DepthErrors(Layout(CameraLayout::kGrid)).bad_pixel_percent;
  std::printf("depth from focus BadPix(0.07): grid %.2f%%", grid);
  for (CameraLayout l : kPosed) {
    const double posed = DepthErrors(Layout(l)).bad_pixel_percent;
    std::printf(", %s %.2f%%", Name(l).c_str(), posed);
    EXPECT_LE(posed, 1.5 * grid + 0.5) << Name(l);
  }
  std::printf("\n");
}

// The defaults on a posed set: the desired camera at the mean pose, the focus in the middle of
// the depth range (in disparity), and an aperture that reaches the nearest few cameras.
TEST(PosedSynthetic, DefaultViewSitsAtTheMeanPoseAndSeesSeveralCameras) {
  for (CameraLayout l : kPosed) {
    const SyntheticLightField& s = Layout(l);
    Vec3 mean = Vec3::Zero();
    for (const DataCamera& c : s.lf.cameras()) mean += c.projection.centre();
    mean /= static_cast<double>(s.lf.size());
    const DesiredCamera cam = DesiredCamera::Default(s.lf);
    EXPECT_LT((cam.projection().centre() - mean).norm(), 1e-9) << Name(l);
    const ResolvedView v = ResolveView(s.lf, WithDataSetAperture(View{}, s.lf));
    const auto* plane = std::get_if<FocalPlane>(&v.settings.focal);
    ASSERT_TRUE(plane) << Name(l);
    const Vec4 x = plane->world_from_fg(0, 0);
    const DisparityModel& dm = s.lf.disparity_model();
    const double mid = 0.5 * (dm.DisparityFromDepth(s.lf.depth_range->first) +
                              dm.DisparityFromDepth(s.lf.depth_range->second));
    EXPECT_NEAR(dm.DisparityFromDepth(s.lf.surface().Distance(x.head<3>() / x.w())), mid,
                0.1 * std::abs(mid))
        << Name(l);
    // Cameras the aperture weighs from the desired camera's place on the surface.
    const Vec2 st = s.lf.surface().st_from_world(cam.projection().centre());
    int weighed = 0;
    for (const DataCamera& c : s.lf.cameras())
      weighed += v.settings.aperture.Weight(c.st.x() - st.x(), c.st.y() - st.y()) > 0;
    EXPECT_GE(weighed, 3) << Name(l);
    // And the default view is covered but for its corners (turned cameras see less of them).
    const Image w = RenderRayTraced(s.lf, v.camera, v.settings).weight;
    size_t empty = 0;
    for (size_t k = 0; k < w.num_values(); ++k) empty += !(w.data<float>()[k] > 0);
    EXPECT_LT(empty, w.num_values() / 20) << Name(l);
  }
}

// The coherent renderer renders posed sets camera by camera (not by falling back to the ray
// tracer) and equals the ray tracer (the planar paths' tolerance, docs/performance.md).
TEST(PosedSynthetic, CoherentRendererEqualsTheRayTracer) {
  for (CameraLayout l : kPosed) {
    const SyntheticLightField& s = Layout(l);
    const ResolvedView v = ResolveView(s.lf, WithDataSetAperture(View{}, s.lf));
    EXPECT_NE(CoherentPathFor(s.lf, v.camera, v.settings), CoherentPath::kReference) << Name(l);
    const Image a = RenderCoherent(s.lf, v.camera, v.settings).color;
    const Image b = RenderRayTraced(s.lf, v.camera, v.settings).color;
    EXPECT_GT(Psnr(a, b), 60.0) << Name(l);
  }
}

}  // namespace
}  // namespace drlf
