#include "drlf/render/render.h"

#include <gtest/gtest.h>

#include <cmath>

#include "drlf/image/image_io.h"
#include "drlf/image/metrics.h"
#include "drlf/lightfield/lightfield_testing.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/synth/synth_testing.h"
#include "drlf/synth/synthetic.h"
#include "drlf/testing/testing.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

// The built-in sample with fewer cameras (7x7 of 320x240), shared by the tests below.
const SyntheticLightField& Sample() { return testing::FullSizeSample(); }

std::vector<uint8_t> ExcludeOnly(const LightField& lf, int index) {
  std::vector<uint8_t> e(lf.size(), 0);
  e[index] = 1;
  return e;
}

size_t Count(const std::vector<uint8_t>& m) { return std::count(m.begin(), m.end(), 1); }

TEST(RayTrace, RefocusAtPlaneDepthReproducesHeldOutView) {
  const SyntheticLightField& s = Sample();
  const LightField& lf = s.lf;
  const auto [held, panel, mask] = testing::SeeObject(s, 3, 4, "middle panel", 2);
  ASSERT_GT(Count(mask), 8000u) << "the middle panel should be widely visible";

  RenderSettings settings;
  settings.aperture = Aperture(ApertureShape::kTent, 4.0);  // the 3x3 neighbours, centre left out
  settings.excluded = ExcludeOnly(lf, held);
  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, held);
  const double z = panel.point.z();

  settings.focal = FocalPlane::ParallelToSurface(lf.surface(), z);
  const double right = Psnr(RenderRayTraced(lf, cam, settings).color, lf.camera(held).image, &mask);
  settings.focal = FocalPlane::ParallelToSurface(lf.surface(), z * 1.15);
  const double wrong = Psnr(RenderRayTraced(lf, cam, settings).color, lf.camera(held).image, &mask);
  RecordProperty("psnr_right_depth", std::to_string(right));
  std::printf("held-out view (3,4), middle panel: PSNR %.2f dB at its depth, %.2f dB at 1.15x\n",
              right, wrong);
  EXPECT_GE(right, 40.0);
  EXPECT_LT(wrong, 40.0);
  EXPECT_GT(right - wrong, 10.0);
}

TEST(RayTrace, TiltedFocalPlaneBeatsEveryFrontoParallelPlane) {
  const SyntheticLightField& s = Sample();
  const LightField& lf = s.lf;
  const auto [view, tilted, mask] = testing::SeeObject(s, 4, 4, "tilted panel", 2);
  ASSERT_GT(Count(mask), 2000u);
  RenderSettings settings;
  settings.aperture = Aperture(ApertureShape::kTent, 6.0);  // wide: shallow depth of field
  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, view);
  const Image& truth = lf.camera(view).image;

  settings.focal = FocalPlane::ThroughPoint(tilted.point, tilted.normal);
  const double psnr_tilted = Psnr(RenderRayTraced(lf, cam, settings).color, truth, &mask);
  double best_parallel = 0, best_z = 0;
  // Fronto-parallel planes spanning the tilted panel's depths, uniform in inverse depth.
  for (int i = 0; i <= 12; ++i) {
    const double z = 1.0 / (1.0 / 20 + (1.0 / 80 - 1.0 / 20) * i / 12.0);
    settings.focal = FocalPlane::ParallelToSurface(lf.surface(), z);
    const double p = Psnr(RenderRayTraced(lf, cam, settings).color, truth, &mask);
    if (p > best_parallel) {
      best_parallel = p;
      best_z = z;
    }
  }
  std::printf("tilted panel: tilted focal plane %.2f dB, best parallel plane (z=%.1f) %.2f dB\n",
              psnr_tilted, best_z, best_parallel);
  EXPECT_GT(psnr_tilted, best_parallel + 3.0);
}

TEST(RayTrace, RenormalisationRemovesVignettingAtTheEdge) {
  const SyntheticLightField& s = Sample();
  const LightField& lf = s.lf;
  const auto [corner, wall, mask] = testing::SeeObject(s, 0, 0, "back wall", 0);
  ASSERT_GT(Count(mask), 4000u);
  RenderSettings settings;
  settings.aperture = Aperture(ApertureShape::kBox, 5.0);
  settings.focal = FocalPlane::ParallelToSurface(lf.surface(), wall.point.z());
  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, corner);
  const Vec3f truth = MeanColor(lf.camera(corner).image, &mask);

  settings.vignetting = Vignetting::kRaw;
  const RenderOutput raw = RenderRayTraced(lf, cam, settings);
  settings.vignetting = Vignetting::kRenormalize;
  const RenderOutput fixed = RenderRayTraced(lf, cam, settings);
  const double raw_ratio = MeanColor(raw.color, &mask).sum() / truth.sum();
  const double fixed_ratio = MeanColor(fixed.color, &mask).sum() / truth.sum();
  // At a corner a 5x5 box covers only a 3x3 populated corner: raw keeps 9/25 of the light.
  EXPECT_NEAR(raw_ratio, 9.0 / 25, 0.03);
  EXPECT_NEAR(fixed_ratio, 1.0, 0.03);
  EXPECT_NEAR(raw.weight.at(160, 120, 0), 9.0 / 25, 1e-6);
  EXPECT_NEAR(fixed.weight.at(160, 120, 0), 9.0 / 25, 1e-6);  // coverage is reported either way
  // In the interior both agree: no vignetting where the aperture is fully populated.
  const DesiredCamera inner = DesiredCamera::OfDataCamera(lf, lf.CameraAt(4, 4));
  settings.vignetting = Vignetting::kRaw;
  const RenderOutput inner_raw = RenderRayTraced(lf, inner, settings);
  EXPECT_NEAR(inner_raw.weight.at(160, 120, 0), 1.0, 1e-6);
}

TEST(RayTrace, WideApertureSeesThroughTheOccluder) {
  const SyntheticLightField& s = Sample();
  const LightField& lf = s.lf;
  const int view = lf.CameraAt(4, 4);
  const SceneObject& occ = s.scene.Object("occluder");
  const SceneObject& panel = s.scene.Object("middle panel");
  // Pixels where the reference view sees the occluder, and the panel lies behind it (traced
  // without the occluder by starting the ray just past it), and what the panel looks like there.
  const auto [mask, behind] = testing::LookBehind(s, view, occ.id, panel.id);
  ASSERT_GT(Count(mask), 200u);
  RenderSettings settings;
  settings.focal = FocalPlane::ParallelToSurface(lf.surface(), panel.point.z());
  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, view);
  settings.aperture = Aperture(ApertureShape::kTent, 2.0);
  const double narrow = Psnr(RenderRayTraced(lf, cam, settings).color, behind, &mask);
  settings.aperture = Aperture(ApertureShape::kDisc, 8.0);
  const double wide = Psnr(RenderRayTraced(lf, cam, settings).color, behind, &mask);
  std::printf("behind the occluder: narrow aperture %.2f dB, wide aperture %.2f dB\n", narrow,
              wide);
  EXPECT_GT(wide, narrow + 6.0);
}

TEST(RayTrace, SmallApertureIsBilinearInterpolationBetweenNearestCameras) {
  const SyntheticLightField& s = Sample();
  const LightField& lf = s.lf;
  // A desired camera at st between four cameras, with their orientation.
  DesiredCameraEdit edit;
  const Vec2 st =
      0.5 * (lf.camera(lf.CameraAt(2, 2)).st + lf.camera(lf.CameraAt(3, 3)).st) + Vec2(0.1, -0.2);
  edit.position_stz = Vec3(st.x(), st.y(), 0.0);
  const DesiredCamera cam = MakeDesiredCamera(lf, DesiredCamera::OfDataCamera(lf, 0), edit);
  RenderSettings settings;
  settings.focal = FocalPlane::ParallelToSurface(lf.surface(), 40.0);
  settings.aperture = Aperture(ApertureShape::kBox, 0.25);  // degenerate: bilinear
  const RenderOutput out = RenderRayTraced(lf, cam, settings);
  // By hand: bilinear weights of the four cameras around st, each sampled at the focal point.
  const int y = 100;
  for (int x : {40, 160, 280}) {
    const Ray r = cam.RayThroughPixel(x, y);
    const Vec4 X = std::get<FocalPlane>(settings.focal).Intersect(r).value();
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    const double fs = st.x() - lf.camera(lf.CameraAt(2, 2)).st.x();
    const double ft = st.y() - lf.camera(lf.CameraAt(2, 2)).st.y();
    for (int dr = 0; dr <= 1; ++dr)
      for (int dc = 0; dc <= 1; ++dc) {
        const DataCamera& c = lf.camera(lf.CameraAt(2 + dr, 2 + dc));
        const auto uv = c.projection.Project(X);
        Vec3f rgb;
        ASSERT_TRUE(c.image.Bilerp(uv->x(), uv->y(), &rgb));
        acc += (dc ? fs : 1 - fs) * (dr ? ft : 1 - ft) * rgb.cast<double>();
      }
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(out.color.at(x, y, ch), acc[ch], 1e-5) << x;
  }
}

TEST(RayTrace, ResultDoesNotDependOnThreadCount) {
  const SyntheticLightField& s = Sample();
  RenderSettings settings;
  settings.focal = FocalPlane::AtDisparity(s.lf, 5.0);
  settings.aperture = Aperture(ApertureShape::kGaussian, 5.0);
  const DesiredCamera cam = DesiredCamera::Default(s.lf);
  const RenderOutput many = RenderRayTraced(s.lf, cam, settings);
  RenderOutput one;
  {
    ThreadLimit limit(1);
    one = RenderRayTraced(s.lf, cam, settings);
  }
  ASSERT_EQ(many.color.size_bytes(), one.color.size_bytes());
  EXPECT_EQ(std::memcmp(many.color.raw(), one.color.raw(), many.color.size_bytes()), 0);
}

TEST(RayTrace, DefaultCameraSitsAtTheCentreOfTheCameraSurface) {
  const LightField& lf = Sample().lf;
  const DesiredCamera cam = DesiredCamera::Default(lf);
  const Vec2 st = lf.surface().st_from_world(cam.projection().centre());
  EXPECT_NEAR(st.x(), 0.0, 1e-9);
  EXPECT_NEAR(st.y(), 0.0, 1e-9);
  EXPECT_NEAR(lf.surface().Distance(cam.projection().centre()), 0.0, 1e-9);
  EXPECT_EQ(cam.width(), 320);
  RenderSettings bad;
  bad.excluded = {1, 0};
  EXPECT_THROW(RenderRayTraced(lf, cam, bad), std::invalid_argument);
}

// A 5x5 shift-only set (no calibration: the disparity model is the guess d = f / z) of textured
// 48x40 views.
LightField ShiftOnlySet() {
  const GridShape grid{5, 5};
  std::vector<DataCamera> cams;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      DataCamera cam;
      cam.image = MakeRgbImage(48, 40);
      for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 48; ++x)
          for (int ch = 0; ch < 3; ++ch)
            cam.image.at(x, y, ch) =
                0.5f + 0.4f * std::sin(0.7f * x + 1.3f * y + 2.1f * ch + 0.9f * r + 0.4f * c);
      cam.grid = GridIndex{r, c};
      cam.projection = ShiftOnlyProjection(r, c, grid, 48, 40);
      cams.push_back(std::move(cam));
    }
  LightField lf(std::move(cams), grid);
  lf.set_calibrated(false);
  return lf;
}

// Signed disparity maps: a constant map of disparity d focuses where the plane at disparity d
// does, for d beyond the model's plane at infinity (d < 0), at it (d = 0) and before it, seen
// from a desired camera off the map's reference (so rays are intersected by the march).
TEST(RayTrace, AConstantDisparityMapOfAnySignIsThePlaneAtThatDisparity) {
  const LightField lf = ShiftOnlySet();
  ASSERT_FALSE(lf.disparity_model().depth_known());
  const Projection& ref = lf.camera(lf.CentreCamera()).projection;
  DesiredCameraEdit edit;
  edit.position_stz = Vec3(0.35, -0.2, 0.0);
  const DesiredCamera cam = MakeDesiredCamera(lf, DesiredCamera::Default(lf), edit);
  for (const double d : {-0.25, -1.5, 0.0, 0.8}) {
    Image map(48, 40, 1);
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 48; ++x) map.at(x, y, 0) = static_cast<float>(d);
    RenderSettings s;
    s.aperture = Aperture(ApertureShape::kTent, 2.0);
    s.focal = FocalPlane::AtDisparity(lf, d);
    const Image plane = RenderRayTraced(lf, cam, s).color;
    s.focal = std::make_shared<const DepthMapSurface>(DepthMapSurface::FromDisparity(lf, ref, map));
    const Image mapped = RenderRayTraced(lf, cam, s).color;
    double worst = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 48; ++x)
        for (int ch = 0; ch < 3; ++ch)
          worst = std::max(worst,
                           static_cast<double>(std::abs(mapped.at(x, y, ch) - plane.at(x, y, ch))));
    EXPECT_LT(worst, 1e-4) << "disparity " << d;
  }
  // A map of holes only is refused; one finite (negative) disparity is enough.
  Image holes(48, 40, 1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 48; ++x) holes.at(x, y, 0) = std::nanf("");
  EXPECT_THROW(DepthMapSurface::FromDisparity(lf, ref, holes), std::invalid_argument);
  holes.at(3, 3, 0) = -0.25f;
  EXPECT_NO_THROW(DepthMapSurface::FromDisparity(lf, ref, holes));
}

// Leave-one-out on the HCI benchmark: the centre view rebuilt from its neighbours, with the
// ground-truth disparity map as the focal surface (the lumigraph's depth correction). Only the
// centre row is used: in the shared backgammon sample the vertical neighbours do not follow the
// documented y - d (r - r0) relation (block matching finds about -0.3 d per row step), while
// the horizontal ones follow x - d (c - c0) to a quarter pixel.
TEST(RayTrace, HciLeaveOneOutWithGroundTruthDisparity) {
  DRLF_REQUIRE_SHARED_DATA(dir, "hci-backgammon");
  const LightField lf = LoadLightField(dir, testing::Quiet());
  const int centre = lf.CameraAt(4, 4);
  const Image disparity = ReadImage(dir / "gt_disp_lowres.pfm", ReadOptions{std::nullopt, false});
  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, centre);
  RenderSettings settings;
  settings.focal = std::make_shared<const DepthMapSurface>(
      DepthMapSurface::FromDisparity(lf, cam.projection(), disparity));
  settings.aperture = Aperture(ApertureShape::kTent, 4.0);
  settings.excluded.assign(lf.size(), 1);
  for (int c = 0; c < 9; ++c) settings.excluded[lf.CameraAt(4, c)] = c == 4;
  const Image& truth = lf.camera(centre).image;
  // The benchmark ignores a 15-pixel border.
  std::vector<uint8_t> interior(static_cast<size_t>(lf.width()) * lf.height(), 0);
  for (int y = 15; y < lf.height() - 15; ++y)
    for (int x = 15; x < lf.width() - 15; ++x)
      interior[static_cast<size_t>(y) * lf.width() + x] = 1;
  const double with_gt = Psnr(RenderRayTraced(lf, cam, settings).color, truth, &interior);
  settings.focal = FocalPlane::AtDisparity(lf, 0.0);
  const double with_plane = Psnr(RenderRayTraced(lf, cam, settings).color, truth, &interior);
  std::printf(
      "HCI backgammon leave-one-out (centre view from its row neighbours): %.2f dB with the "
      "ground-truth disparity, %.2f dB with the plane d = 0\n",
      with_gt, with_plane);
  RecordProperty("hci_loo_psnr", std::to_string(with_gt));
  EXPECT_GT(with_gt, 33.0);
  EXPECT_GT(with_gt, with_plane + 3.0);
}

}  // namespace
}  // namespace drlf
