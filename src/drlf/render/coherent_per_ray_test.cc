// The coherent renderer's per-ray path (CoherentPath::kPerRay) against the reference ray tracer
// (Section 7.1): depth and disparity maps, scored plane sets with n-best blending (Section 4.3),
// shrinking and per-pixel apertures, on the built-in sample and on noise views.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "drlf/render/coherent.h"
#include "drlf/render/per_ray_testing.h"
#include "drlf/synth/synthetic.h"
#include "drlf/util/parallel.h"

namespace drlf {
namespace {

// Float against double, as for the planar paths (coherent_test.cc): at least 100 dB over the
// pixels within 1e-4 (measured 125.8 to 147 dB; issue 29 asks for 60).
constexpr double kMinPsnr = 100.0;

const SyntheticLightField& Sample() {
  static const SyntheticLightField s = testing::MakeRenderSample(9, 9, 160, 120);
  return s;
}

const LightField& Noise() { return testing::PerRayNoise(); }

using testing::DifferentFraction;
std::vector<std::pair<std::string, DesiredCamera>> Cameras(const LightField& lf) {
  return testing::PerRayCameras(lf);
}

void ExpectPerRayMatches(const LightField& lf, const DesiredCamera& cam, const RenderSettings& s,
                         const std::string& what, CoherentPath path = CoherentPath::kPerRay) {
  SCOPED_TRACE(what);
  ASSERT_EQ(CoherentPathFor(lf, cam, s), path);
  const RenderOutput ref = RenderRayTraced(lf, cam, s);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectMostlyCovered(ref));
  const RenderOutput fast = RenderCoherent(lf, cam, s);
  testing::ExpectWithinTolerance(fast, ref, kMinPsnr, what);
  ASSERT_EQ(fast.surface_index.empty(), ref.surface_index.empty());
  if (!ref.surface_index.empty()) {
    // The same plane and aperture size per ray, chosen in double precision by both.
    EXPECT_EQ(DifferentFraction(fast.surface_index, ref.surface_index), 0.0);
    EXPECT_EQ(DifferentFraction(fast.aperture_size, ref.aperture_size), 0.0);
  }
}

std::shared_ptr<const DepthMapSurface> DisparityMap(const LightField& lf, double lo, double hi) {
  return testing::WavyDisparityMap(lf, lo, hi);
}
std::shared_ptr<const FocalSurfaceSet> PlaneSet(const LightField& lf,
                                                const std::vector<double>& disparities) {
  return testing::WavyPlaneSet(lf, disparities);
}

TEST(CoherentPerRay, DepthMapMatchesReference) {
  const SyntheticLightField& smp = Sample();
  const LightField& lf = smp.lf;
  const int ref = lf.CentreCamera();
  RenderSettings s;
  s.focal = std::make_shared<const DepthMapSurface>(lf.camera(ref).projection, smp.depth[ref]);
  for (const auto& [name, cam] : Cameras(lf)) {
    s.aperture = Aperture(ApertureShape::kTent, 3);
    ExpectPerRayMatches(lf, cam, s, "depth map, tent 3, " + name);
    s.aperture = Aperture(ApertureShape::kDisc, 5.8);
    ExpectPerRayMatches(lf, cam, s, "depth map, disc 5.8, " + name);
  }
}

TEST(CoherentPerRay, DisparityMapOnNoiseViewsMatchesReference) {
  const LightField& lf = Noise();
  RenderSettings s;
  s.focal = DisparityMap(lf, -0.5, 1.5);
  for (const auto& [name, cam] : Cameras(lf)) {
    // (Box 4.6: boxes of integer width have cameras exactly on their edge at the desired
    // cameras' positions, where float and double disagree by design: see the tolerance.)
    s.aperture = Aperture(ApertureShape::kBox, 4.6);
    s.vignetting = Vignetting::kRenormalize;
    ExpectPerRayMatches(lf, cam, s, "disparity map, box 4.6, " + name);
    s.aperture = Aperture(ApertureShape::kGaussian, 5).Elliptical(0.6, 30);
    s.vignetting = Vignetting::kRaw;
    ExpectPerRayMatches(lf, cam, s, "disparity map, turned Gaussian, raw, " + name);
  }
}

TEST(CoherentPerRay, PlaneSetsWithOneAndTwoBestMatchReference) {
  for (const LightField* lf : {&Sample().lf, &Noise()}) {
    const bool noise = lf == &Noise();
    RenderSettings s;
    s.focal = noise ? PlaneSet(*lf, {-0.5, 0.25, 0.8, 1.5}) : PlaneSet(*lf, {2.1, 3.4, 4.7, 6.3});
    s.aperture = Aperture(ApertureShape::kDisc, 4.2);
    for (int n_best : {1, 2}) {
      s.n_best = n_best;
      for (const auto& [name, cam] : Cameras(*lf))
        ExpectPerRayMatches(
            *lf, cam, s,
            fmt::format("{}, plane set, n_best {}, {}", noise ? "noise" : "sample", n_best, name),
            CoherentPath::kPlaneSet);
    }
  }
}

TEST(CoherentPerRay, ShrinkingAndPerPixelAperturesMatchReference) {
  const LightField& lf = Noise();
  for (const auto& [name, cam] : Cameras(lf)) {
    // (Tent 8: at the centre camera of the 7x7 grid it shrinks to 7.)
    RenderSettings s = testing::PlaneSettings(lf, 0.6, ApertureShape::kTent, 8);
    s.shrink_aperture = true;
    // On C every ray crosses C at the desired centre and takes one size: the planar frame.
    const bool on_c = name != "behind C";
    ExpectPerRayMatches(lf, cam, s, "plane, shrink at edge, tent 8, " + name,
                        on_c ? CoherentPath::kShiftAdd : CoherentPath::kPerRay);
    // Per-region apertures (a piecewise-constant scale): degenerate (bilinear), 0.7 and 1.3
    // times a disc of 4.3, with a camera left out. (Quantised sizes of even integers would put
    // cameras exactly on the disc's rim at these desired cameras, and disparity 0.6 samples on a
    // view's border: ties by design.)
    s = testing::RawSettingsWithoutOneCamera(lf, 0.55, ApertureShape::kDisc, 4.3);
    s.vignetting = Vignetting::kRenormalize;
    s.aperture_scale = testing::RegionApertureScale(cam);
    ExpectPerRayMatches(lf, cam, s, "plane, per-pixel disc, " + name);
    // Both with a plane set.
    s.focal = PlaneSet(lf, {-0.5, 0.25, 0.8, 1.5});
    s.shrink_aperture = true;
    s.n_best = 2;
    ExpectPerRayMatches(lf, cam, s, "plane set, shrink and per-pixel disc, " + name);
  }
}

TEST(CoherentPerRay, ImageAperturesFallBackToReference) {
  const LightField& lf = Noise();
  RenderSettings s;
  s.focal = DisparityMap(lf, -0.5, 1.5);
  Image filter(5, 5, 1);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) filter.at(x, y, 0) = static_cast<float>(1 + x * y);
  s.aperture = Aperture::FromImage(filter, 4);
  const DesiredCamera cam = DesiredCamera::Default(lf);
  ASSERT_EQ(CoherentPathFor(lf, cam, s), CoherentPath::kReference);
  const RenderOutput a = RenderCoherent(lf, cam, s), b = RenderRayTraced(lf, cam, s);
  EXPECT_EQ(0, std::memcmp(a.color.raw(), b.color.raw(), a.color.size_bytes()));
}

TEST(CoherentPerRay, ResultDoesNotDependOnThreadCountAndReusesOutput) {
  const LightField& lf = Noise();
  RenderSettings s;
  s.focal = PlaneSet(lf, {-0.5, 0.25, 0.8, 1.5});
  s.aperture = Aperture(ApertureShape::kDisc, 4.2);
  s.n_best = 2;
  s.shrink_aperture = true;
  const DesiredCamera cam = testing::GeneralTestCamera(lf);
  RenderOutput one;
  {
    const ThreadLimit limit(1);
    one = RenderCoherent(lf, cam, s);
  }
  RenderOutput reused = RenderCoherent(lf, DesiredCamera::Default(lf), s);
  RenderCoherent(lf, cam, s, &reused);
  for (const auto& [a, b] : {std::pair{&one.color, &reused.color},
                             {&one.weight, &reused.weight},
                             {&one.surface_index, &reused.surface_index},
                             {&one.aperture_size, &reused.aperture_size}})
    EXPECT_EQ(0, std::memcmp(a->raw(), b->raw(), a->size_bytes()));
}

}  // namespace
}  // namespace drlf
