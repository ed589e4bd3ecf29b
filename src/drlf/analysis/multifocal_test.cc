#include "drlf/analysis/multifocal.h"

#include <gtest/gtest.h>

#include "drlf/analysis/analysis_testing.h"
#include "drlf/image/metrics.h"

namespace drlf {
namespace {

// Section 4.3's claim: 16 planes of scores squashed to 4 render a deep scene better than any one
// focal plane. A held-out view is predicted from its neighbours and compared with the exact view.
TEST(RenderMultiFocal, SquashedScoresBeatEveryFocalPlaneOnAHeldOutView) {
  const SyntheticLightField& s = testing::SmallSample();
  const LightField& lf = s.lf;
  const int held = lf.CameraAt(3, 4);
  std::vector<uint8_t> excluded(lf.size(), 0);
  excluded[held] = 1;
  // Scores at the centre camera's pixels, from every camera but the held-out one; the held-out
  // view looks them up through the plane-to-reference homographies.
  ScoreOptions so;
  so.excluded = excluded;
  const PlaneStack stack = PlanesByDepth(lf, 14.0, 120.0, 16);
  const ScoreVolume volume =
      ComputeScores(lf, DesiredCamera::OfDataCamera(lf, lf.CameraAt(3, 3)), stack, so);
  const auto set = std::make_shared<const FocalSurfaceSet>(
      MakeFocalSurfaceSet(SquashScores(lf, volume, 4, SquashLambda::kMax)));

  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, held);
  const Image& truth = lf.camera(held).image;
  RenderSettings mf;
  mf.focal = set;
  mf.aperture = Aperture(ApertureShape::kTent, 4.0);  // the 3x3 neighbours, centre left out
  mf.excluded = excluded;
  // Judged where the aperture's cameras see the held-out view's surfaces unoccluded (silhouettes
  // are blended by any focal surface, even the exact depth map); the whole frame is printed too.
  const std::vector<uint8_t> mask = testing::UnoccludedMask(s, held, 1);
  ASSERT_GT(std::count(mask.begin(), mask.end(), 1), lf.width() * lf.height() / 2);
  const RenderOutput out = RenderRayTraced(lf, cam, mf);
  const double multi = Psnr(out.color, truth, &mask);
  const double multi_frame = Psnr(out.color, truth);

  RenderSettings single;
  single.aperture = mf.aperture;
  single.excluded = excluded;
  double best_single = 0, best_single_frame = 0;
  for (size_t k = 0; k < stack.size(); ++k) {
    single.focal = stack.planes[k];
    const Image img = RenderRayTraced(lf, cam, single).color;
    best_single = std::max(best_single, Psnr(img, truth, &mask));
    best_single_frame = std::max(best_single_frame, Psnr(img, truth));
  }
  // The ceiling: the exact depth map as the focal surface.
  single.focal = std::make_shared<const DepthMapSurface>(lf.camera(held).projection, s.depth[held]);
  const double oracle = Psnr(RenderRayTraced(lf, cam, single).color, truth, &mask);
  mf.n_best = 2;
  const double blend2 = Psnr(RenderRayTraced(lf, cam, mf).color, truth, &mask);
  std::printf(
      "held-out view (3,4), unoccluded pixels: multi-focal 16->4 %.2f dB (2-best blend "
      "%.2f dB), best of 16 single planes %.2f dB, exact depth map %.2f dB; whole frame: "
      "%.2f vs %.2f dB\n",
      multi, blend2, best_single, oracle, multi_frame, best_single_frame);
  EXPECT_GT(multi_frame, best_single_frame);
  EXPECT_GT(multi, best_single + 3.0);
  EXPECT_GT(blend2, best_single + 1.0);
}

TEST(RenderMultiFocal, OneSurfaceMatchesTheReferenceRenderer) {
  const LightField& lf = testing::SmallSample().lf;
  const DesiredCamera cam = DesiredCamera::OfDataCamera(lf, lf.CameraAt(2, 5));
  const FocalPlane plane = FocalPlane::ParallelToSurface(lf.surface(), 40.0);
  RenderSettings mf;
  mf.aperture = Aperture(ApertureShape::kGaussian, 3.0);
  mf.n_best = 2;  // two copies of one plane: the blend is that plane's render
  mf.focal = std::make_shared<const FocalSurfaceSet>(FocalSurfaceSet::Unscored({plane, plane}));
  const RenderOutput out = RenderRayTraced(lf, cam, mf);
  RenderSettings rs;
  rs.focal = plane;
  rs.aperture = mf.aperture;
  const RenderOutput ref = RenderRayTraced(lf, cam, rs);
  double max_diff = 0;
  for (int y = 0; y < lf.height(); ++y)
    for (int x = 0; x < lf.width(); ++x)
      for (int c = 0; c < 3; ++c)
        max_diff =
            std::max<double>(max_diff, std::abs(out.color.at(x, y, c) - ref.color.at(x, y, c)));
  EXPECT_LT(max_diff, 1e-5);
  mf.n_best = 0;
  mf.focal = std::make_shared<const FocalSurfaceSet>(FocalSurfaceSet::Unscored({plane}));
  EXPECT_THROW(RenderRayTraced(lf, cam, mf), std::invalid_argument);
}

// Section 4.3's multiple apertures: near the edge of the camera surface the aperture shrinks so
// that it stays inside the populated cameras, and no light is lost even with raw vignetting.
TEST(RenderMultiFocal, ApertureShrinksInsideTheCameraSurface) {
  const LightField& lf = testing::SmallSample().lf;
  const DesiredCamera corner = DesiredCamera::OfDataCamera(lf, lf.CameraAt(0, 0));
  const DesiredCamera edge = DesiredCamera::OfDataCamera(lf, lf.CameraAt(1, 3));
  RenderSettings mf;
  mf.focal = std::make_shared<const FocalSurfaceSet>(
      FocalSurfaceSet::Unscored({FocalPlane::ParallelToSurface(lf.surface(), 110.0)}));
  mf.aperture = Aperture(ApertureShape::kBox, 5.0);
  mf.vignetting = Vignetting::kRaw;
  const RenderOutput wide = RenderRayTraced(lf, corner, mf);
  EXPECT_NEAR(wide.weight.at(80, 60, 0), 9.0 / 25, 1e-6);  // a 3x3 corner of the 5x5 box
  mf.shrink_aperture = true;
  const RenderOutput shrunk = RenderRayTraced(lf, corner, mf);
  EXPECT_NEAR(shrunk.weight.at(80, 60, 0), 1.0, 1e-6);
  EXPECT_NEAR(shrunk.aperture_size.at(80, 60, 0), 1.0, 1e-9);  // 2 * 0 + 1: the corner camera
  // One step in from the edge: width 2 * 1 + 1 = 3 (a 3x3 box, fully populated).
  const RenderOutput one_in = RenderRayTraced(lf, edge, mf);
  EXPECT_NEAR(one_in.aperture_size.at(80, 60, 0), 3.0, 1e-9);
  EXPECT_NEAR(one_in.weight.at(80, 60, 0), 1.0, 1e-6);
  // A per-pixel aperture map scales the size pixel by pixel.
  mf.shrink_aperture = false;
  mf.aperture_scale = Image(lf.width(), lf.height(), 1);
  for (int y = 0; y < lf.height(); ++y)
    for (int x = 0; x < lf.width(); ++x) mf.aperture_scale.at(x, y, 0) = x < 80 ? 0.6f : 1.0f;
  const RenderOutput map = RenderRayTraced(lf, edge, mf);
  EXPECT_NEAR(map.aperture_size.at(10, 60, 0), 3.0, 1e-9);
  EXPECT_NEAR(map.aperture_size.at(120, 60, 0), 5.0, 1e-9);
}

}  // namespace
}  // namespace drlf
