// SyntheticScene::RenderThinLens, the ground truth of focal blur (the aperture sampled densely):
//  - a pupil too small to blur gives the pinhole view;
//  - the exact synthetic-aperture refocus converges to it as the cameras sample the same
//    aperture more densely, and the sparse one shows the ghosts the dense one does not
//    (defocus of several camera spacings' worth of disparity).

#include <gtest/gtest.h>

#include <cstdio>

#include "drlf/aperture/aperture.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/image/metrics.h"
#include "drlf/render/desired_camera.h"
#include "drlf/render/render.h"
#include "drlf/synth/synth_testing.h"
#include "drlf/synth/synthetic.h"

namespace drlf {
namespace {

constexpr int kW = 96, kH = 72;

TEST(ThinLens, ATinyPupilGivesThePinholeView) {
  const SyntheticLightField s = testing::MakeSample(3, 3, kW, kH, 4);
  const Projection& P = s.lf.camera(s.lf.CentreCamera()).projection;
  SyntheticScene::ThinLens lens;
  lens.surface = s.lf.surface();
  lens.focus = HPlane::FromPointNormal(Vec3(0, 0, 40), Vec3::UnitZ());
  lens.weight = [](double, double) { return 1.0; };
  lens.half_width = 1e-4;
  lens.samples = 16;
  const Image thin = s.scene.RenderThinLens(P, kW, kH, lens);
  const Image pinhole = s.scene.RenderView(P, kW, kH, 16);
  const double psnr = Psnr(thin, pinhole);
  std::printf("thin lens with a pupil of 1e-4 spacings against the pinhole view: %.2f dB\n", psnr);
  EXPECT_GT(psnr, 38.0);  // both box-filter the pixel, with other sample patterns
}

// The subset of a rows x cols grid light field taking every `step`-th camera: a grid `step`
// times as wide apart on the same camera plane.
LightField EveryOther(const LightField& lf, int step) {
  std::vector<DataCamera> cams;
  for (const DataCamera& c : lf.cameras())
    if (c.grid->row % step == 0 && c.grid->col % step == 0) {
      DataCamera d = c;
      d.grid = GridIndex{c.grid->row / step, c.grid->col / step};
      cams.push_back(std::move(d));
    }
  const GridShape g{(lf.grid()->rows - 1) / step + 1, (lf.grid()->cols - 1) / step + 1};
  return LightField(std::move(cams), g);
}

TEST(ThinLens, TheRefocusConvergesToItAsTheApertureIsSampledDensely) {
  const SyntheticLightField s = testing::MakeSample(9, 9, kW, kH, 2);
  const LightField sparse = EveryOther(s.lf, 2);  // 5x5 cameras 2 units apart
  ASSERT_EQ(sparse.size(), 25u);
  ASSERT_NEAR(sparse.surface().s_axis().norm(), 2.0, 1e-9);
  const DesiredCamera cam = DesiredCamera::Default(s.lf);
  // A tent 8 units wide (the whole 9x9 grid), focused on the middle panel at z = 40: the back
  // wall (disparity about 1 px per unit at these sizes) and the near objects are defocused by
  // several pixels per unit of the aperture.
  const double width = 8.0;
  const FocalPlane focus = FocalPlane::ParallelToSurface(s.lf.surface(), 40.0);
  SyntheticScene::ThinLens lens;
  lens.surface = s.lf.surface();
  lens.focus = focus.plane();
  const Aperture tent(ApertureShape::kTent, width);
  lens.weight = [&](double ds, double dt) { return tent.Weight(ds, dt); };
  lens.half_width = 0.5 * width;
  lens.samples = 40;
  const Image truth = s.scene.RenderThinLens(cam.projection(), kW, kH, lens);
  RenderSettings dense;
  dense.focal = focus;
  dense.aperture = tent;
  RenderSettings coarse = dense;
  coarse.focal = FocalPlane::ParallelToSurface(sparse.surface(), 40.0);
  coarse.aperture = Aperture(ApertureShape::kTent, width / 2);  // the same 8 units
  const double d = Psnr(RenderRayTraced(s.lf, cam, dense).color, truth);
  const double c = Psnr(RenderRayTraced(sparse, cam, coarse).color, truth);
  std::printf(
      "tent 8 units wide against the thin lens: 9x9 cameras 1 unit apart %.2f dB, "
      "5x5 cameras 2 units apart %.2f dB\n",
      d, c);
  EXPECT_GT(d, c + 3.0);
  EXPECT_GT(d, 30.0);
}

}  // namespace
}  // namespace drlf
