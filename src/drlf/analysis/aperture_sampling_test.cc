// Virtual cameras and occlusion-aware blending (render/aperture_sampling.h) against independent
// ground truth: the ray caster's true thin lens (SyntheticScene::RenderThinLens) for wide
// apertures, its pinhole view of a novel camera for a view focused on the true depth surface.
//  - where the exact refocus ghosts, the densely sampled aperture is closer to the thin lens;
//  - where nothing is defocused by a pixel per spacing, the frame is the thesis' sum, unchanged;
//  - a view focused on the true depth surface scores over all its pixels nearly what it scores
//    where no camera sees an occluder, once the occlusion test leaves those cameras out;
//  - a depth map warped from one camera to another matches the other's true map.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "drlf/analysis/fidelity_testing.h"
#include "drlf/aperture/aperture.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/image/metrics.h"
#include "drlf/render/aperture_sampling.h"
#include "drlf/render/desired_camera.h"
#include "drlf/render/render.h"
#include "drlf/synth/synth_testing.h"
#include "drlf/synth/synthetic.h"

namespace drlf {
namespace {

constexpr int kW = 96, kH = 72;

const SyntheticLightField& Sample() {
  static const SyntheticLightField s = testing::MakeSample(6, 6, kW, kH, 2);
  return s;
}

using testing::EstimatedDepths;
using testing::Scores;
using testing::TrueDepths;

Scores AgainstThinLens(double focus_depth, const Aperture& aperture, int density,
                       std::shared_ptr<const CameraDepthMaps> depths = nullptr) {
  const SyntheticLightField& s = Sample();
  return testing::AgainstThinLens(s, focus_depth, aperture, density,
                                  depths ? depths : TrueDepths(s));
}

TEST(ApertureSampling, VirtualCamerasRemoveTheGhostsOfAWideAperture) {
  // Focused near (z = 15, about 6.9 px of disparity per spacing at this size): the back wall
  // (about 0.9 px) is defocused by 6 px per spacing, and a disc 4 spacings wide sums copies 6 px
  // apart. Focused far (z = 110): the near objects' blur is the ghosted one.
  const Scores near = AgainstThinLens(15.0, Aperture(ApertureShape::kDisc, 4.0), 8);
  const Scores far = AgainstThinLens(110.0, Aperture(ApertureShape::kDisc, 4.0), 8);
  // A tent 2 wide at the middle depth: copies at most about 4 px apart, blended by the tent.
  const Scores small = AgainstThinLens(40.0, Aperture(ApertureShape::kTent, 2.0), 8);
  for (const auto& [name, sc] : {std::pair{"disc 4, focus 15", near},
                                 {"disc 4, focus 110", far},
                                 {"tent 2, focus 40", small}})
    std::printf("%s: exact refocus %.2f dB, virtual cameras %.2f dB\n", name, sc.exact, sc.sampled);
  EXPECT_GT(near.sampled, near.exact + 3.0);
  EXPECT_GT(far.sampled, far.exact + 0.5);
  EXPECT_GT(small.sampled, small.exact - 0.1);
}

TEST(ApertureSampling, DepthFromFocusKeepsMostOfTheGain) {
  // What users get: the same cases with the centre camera's depth from focus instead of the
  // truth.
  const auto depths = EstimatedDepths(Sample());
  const Scores near = AgainstThinLens(15.0, Aperture(ApertureShape::kDisc, 4.0), 8, depths);
  const Scores far = AgainstThinLens(110.0, Aperture(ApertureShape::kDisc, 4.0), 8, depths);
  std::printf(
      "depth from focus: disc 4, focus 15: exact %.2f dB, virtual %.2f dB; focus 110: "
      "exact %.2f dB, virtual %.2f dB\n",
      near.exact, near.sampled, far.exact, far.sampled);
  EXPECT_GT(near.sampled, near.exact + 2.0);
  EXPECT_GT(far.sampled, far.exact - 0.1);
}

TEST(ApertureSampling, NothingChangesWhereTheSceneIsInFocus) {
  // A scene that is one fronto-parallel plane, focused on: every copy lands on the same pixel,
  // so every ray keeps the data cameras alone and the frame is the thesis' sum bit for bit.
  const SyntheticLightField& s = Sample();
  const DesiredCamera cam = DesiredCamera::Default(s.lf);
  auto flat = std::make_shared<CameraDepthMaps>();
  for (const Image& z : s.depth) {
    Image f(z.width(), z.height(), 1);
    for (int y = 0; y < f.height(); ++y)
      for (int x = 0; x < f.width(); ++x) f.at(x, y, 0) = 40.0f;
    flat->z.push_back(std::move(f));
  }
  RenderSettings exact;
  exact.focal = FocalPlane::ParallelToSurface(s.lf.surface(), 40.0);
  exact.aperture = Aperture(ApertureShape::kDisc, 4.0);
  RenderSettings sampled = exact;
  sampled.sampling.density = 8;
  sampled.sampling.depths = flat;
  const RenderOutput a = RenderRayTraced(s.lf, cam, exact);
  const RenderOutput b = RenderRayTraced(s.lf, cam, sampled);
  double max_density = 0, max_diff = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      max_density = std::max(max_density, static_cast<double>(b.density.at(x, y, 0)));
      for (int c = 0; c < 3; ++c)
        max_diff = std::max(
            max_diff, static_cast<double>(std::abs(a.color.at(x, y, c) - b.color.at(x, y, c))));
    }
  EXPECT_EQ(max_density, 1.0);
  EXPECT_LT(max_diff, 1e-6);
}

TEST(ApertureSampling, WeightsSumToTheLatticesAndAConstantSceneStaysConstant) {
  // Every view one colour: whatever the virtual cameras find, the sum is that colour, and the
  // coverage inside the populated cameras is 1.
  const SyntheticLightField& s = Sample();
  std::vector<DataCamera> cams = s.lf.cameras();
  for (DataCamera& c : cams) {
    Image im(kW, kH, 3);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        for (int ch = 0; ch < 3; ++ch) im.at(x, y, ch) = 0.25f + 0.25f * ch;
    c.image = std::move(im);
  }
  const LightField lf(std::move(cams), s.lf.grid());
  const DesiredCamera cam = DesiredCamera::Default(lf);
  RenderSettings sampled;
  sampled.focal = FocalPlane::ParallelToSurface(lf.surface(), 15.0);
  sampled.aperture = Aperture(ApertureShape::kTent, 2.0);
  sampled.sampling.density = 4;
  sampled.sampling.depths = TrueDepths(s);
  const RenderOutput out = RenderRayTraced(lf, cam, sampled);
  const int x = kW / 2, y = kH / 2;
  EXPECT_GT(out.density.at(x, y, 0), 1.0f);  // the near focus defocuses the back wall
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(out.color.at(x, y, ch), 0.25f + 0.25f * ch, 1e-5);
  EXPECT_NEAR(out.weight.at(x, y, 0), 1.0f, 1e-6);
}

TEST(ApertureSampling, OcclusionTestRemovesTheSeamsOfANovelView) {
  // A desired camera between the data cameras and in front of them, focused on its own true
  // depth map: the pinhole view is the truth. Pixels where some camera under the aperture sees
  // something nearer than the focal point are the seams.
  const SyntheticLightField& s = Sample();
  const testing::NovelView view = testing::MakeNovelView(s, kW, kH);
  const DesiredCamera& cam = view.camera;
  const Image& truth = view.truth;
  const RenderSettings& plain = view.settings;
  RenderSettings occl = plain;
  occl.sampling.occlusion = true;
  occl.sampling.depths = TrueDepths(s);
  // The seam mask: pixels where a camera the disc reaches sees nearer than the focal point.
  std::vector<uint8_t> clear(static_cast<size_t>(kW) * kH, 0);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const Ray ray = cam.RayThroughPixel(x, y);
      const auto st0 = s.lf.surface().Intersect(ray);
      const auto xf = Intersect(plain.focal, ray);
      bool seen = st0 && xf && std::abs(xf->w()) > 1e-12;
      if (seen)
        ForEachApertureCamera(s.lf, *st0, plain.aperture, {}, [&](int i, double) {
          const DataCamera& c = s.lf.camera(i);
          const Vec3 p = xf->head<3>() / xf->w();
          const auto uv = c.projection.Project(p);
          if (!uv) return;
          const int u = std::clamp(static_cast<int>(std::lround(uv->x())), 0, kW - 1);
          const int v = std::clamp(static_cast<int>(std::lround(uv->y())), 0, kH - 1);
          if (s.depth[i].at(u, v, 0) < c.projection.Depth(p) * 0.97) seen = false;
        });
      clear[static_cast<size_t>(y) * kW + x] = seen ? 1 : 0;
    }
  const Image a = RenderRayTraced(s.lf, cam, plain).color;
  const Image b = RenderRayTraced(s.lf, cam, occl).color;
  const double all_plain = Psnr(a, truth), all_occl = Psnr(b, truth);
  const double clear_plain = Psnr(a, truth, &clear), clear_occl = Psnr(b, truth, &clear);
  std::printf(
      "novel view on the true depth: plain %.2f dB over all pixels, %.2f dB occlusion-free; "
      "occlusion test %.2f dB over all, %.2f dB occlusion-free\n",
      all_plain, clear_plain, all_occl, clear_occl);
  EXPECT_GT(clear_plain - all_plain, 3.0);  // the seams cost the plain blend
  EXPECT_LT(clear_occl - all_occl, 2.0);    // the goal
  EXPECT_NEAR(clear_occl, clear_plain, 0.5);
}

TEST(ApertureSampling, AWarpedDepthMapMatchesTheOtherCamerasTrueMap) {
  const SyntheticLightField& s = Sample();
  const int ref = s.lf.CentreCamera(), other = 0;
  const Image warped = WarpDepthMap(s.lf.camera(ref).projection, s.depth[ref],
                                    s.lf.camera(other).projection, kW, kH);
  int close = 0, n = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double t = s.depth[other].at(x, y, 0), w = warped.at(x, y, 0);
      if (!std::isfinite(t)) continue;
      ++n;
      if (std::abs(w - t) < 0.02 * t) ++close;
    }
  std::printf("warped depth within 2%% of the truth on %.1f%% of the pixels\n", 100.0 * close / n);
  EXPECT_GT(close, 0.85 * n);  // the corner camera, 3.5 spacings away: disocclusions
}

TEST(ApertureSampling, RefusesWhatItCannotDo) {
  const SyntheticLightField& s = Sample();
  RenderSettings r;
  r.focal = FocalPlane::ParallelToSurface(s.lf.surface(), 40.0);
  r.sampling.density = 2;
  EXPECT_THROW(ValidateApertureSampling(s.lf, r.sampling), std::invalid_argument);  // no maps
  r.sampling.density = 9;
  EXPECT_THROW(ValidateApertureSampling(s.lf, r.sampling), ParameterError);
  r.sampling.density = 2;
  r.sampling.occlusion_tolerance = std::nan("");
  EXPECT_THROW(ValidateApertureSampling(s.lf, r.sampling), ParameterError);
}

}  // namespace
}  // namespace drlf
