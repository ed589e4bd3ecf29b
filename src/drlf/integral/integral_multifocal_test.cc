// Multi-focal integral prints (Ch. 8 with Section 4.3): every print pixel's ray is focused on its
// best-scoring plane through MultiFocalRenderer. Judged against the exact print: the built-in
// scene's radiance along each print pixel's line, cast by the scene's own ray tracer.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "drlf/analysis/multifocal.h"
#include "drlf/analysis/scores.h"
#include "drlf/image/metrics.h"
#include "drlf/integral/integral.h"
#include "drlf/integral/integral_testing.h"
#include "drlf/synth/synthetic.h"

namespace drlf {
namespace {

const SyntheticLightField& Sample() { return testing::IntegralSample(); }

struct ExactPrint {
  Image color;
  std::vector<uint8_t> judged;  // print pixels whose line crosses C inside the camera grid
  std::vector<double> depth;    // z of the surface each judged line meets (inf: none)
  std::vector<Ray> lines;       // each judged pixel's line, from C away from the cameras
};

// What the data cameras see along each print pixel's line: the scene traced from where the line
// crosses the camera plane z = 0, away from the cameras. Only lines that cross C well inside the
// grid (|s|, |t| <= 2.5, so a tent of width 2 has all its cameras) are judged.
ExactPrint ExactPrintOf(const LensArray& array, const ArrayPlacement& placement, SceneSide side) {
  ExactPrint e;
  e.color = Image(array.print_width(), array.print_height(), 3);
  e.judged.assign(static_cast<size_t>(array.print_width()) * array.print_height(), 0);
  for (int i = 0; i < array.size(); ++i) {
    int x0 = 0, y0 = 0;
    const DesiredCamera cam = LensletCamera(array, placement, i, side, &x0, &y0);
    for (int y = 0; y < cam.height(); ++y)
      for (int x = 0; x < cam.width(); ++x) {
        if (array.LensletAt(array.SheetFromPixel(x0 + x, y0 + y)) != i) continue;
        const Ray r = cam.RayThroughPixel(x, y);
        if (r.d.z() == 0) continue;
        const Vec3 on_c = r.At(-r.o.z() / r.d.z());
        if (std::abs(on_c.x()) > 2.5 || std::abs(on_c.y()) > 2.5) continue;
        Vec3f rgb;
        double lambda = 0;
        const Ray line{on_c, r.d.z() > 0 ? r.d : Vec3(-r.d)};
        Sample().scene.Trace(line, &rgb, &lambda, nullptr);
        for (int c = 0; c < 3; ++c) e.color.at(x0 + x, y0 + y, c) = rgb[c];
        e.judged[static_cast<size_t>(y0 + y) * array.print_width() + x0 + x] = 1;
        e.depth.push_back(line.At(lambda).z());
        e.lines.push_back(line);
      }
  }
  return e;
}

TEST(IntegralMultiFocal, PrintFocusedPerRayBeatsEverySinglePlane) {
  const LightField& lf = Sample().lf;
  // A 40 x 30 mm hex sheet of 1.5 mm lenslets at 150 dpi (9 px per lens), f = 6 mm, on the panel, 8
  // world units wide.
  const LensArray array(LensArraySpec::Custom(LensLayout::kHex, 1.5, 3.0, 40.0, 30.0, 150.0));
  const ArrayPlacement placement = DefaultPlacement(lf, array, Vec3(0, 0, 25), std::nullopt);
  const SceneSide side = SceneSide::kBehind;
  const ExactPrint exact = ExactPrintOf(array, placement, side);
  const auto judged = std::count(exact.judged.begin(), exact.judged.end(), 1);
  ASSERT_GT(judged, 1000);

  // Section 4.3: 16 planes scored at the centre camera's pixels, squashed to 4.
  const PlaneStack stack = PlanesByDepth(lf, 14.0, 120.0, 16);
  const ScoreVolume volume =
      ComputeScores(lf, DesiredCamera::OfDataCamera(lf, lf.CameraAt(4, 4)), stack, {});
  const ScoreVolume squashed = SquashScores(lf, volume, 4, SquashLambda::kMax);
  auto set = std::make_shared<const FocalSurfaceSet>(MakeFocalSurfaceSet(squashed));

  // The set is the focal surface of the print's renderer, like any other (one render path).
  RenderSettings settings;
  settings.aperture = Aperture(ApertureShape::kTent, 2.0);
  settings.focal = set;
  IntegralOptions io;
  io.show_progress = false;
  const auto coherent = MakeRenderer(RendererKind::kCoherent);
  const Image multi_print = RenderIntegral(lf, array, placement, settings, *coherent, io);
  const double multi_psnr = Psnr(multi_print, exact.color, &exact.judged);

  double best_single = 0;
  double best_depth = 0;
  for (size_t k = 0; k < stack.size(); ++k) {
    settings.focal = stack.planes[k];
    const double p = Psnr(RenderIntegral(lf, array, placement, settings, *coherent, io),
                          exact.color, &exact.judged);
    if (p > best_single) {
      best_single = p;
      best_depth = 1.0 / stack.inverse_depths[k];
    }
  }
  // Each print pixel's ray is focused on the plane nearest (in 1/z) the surface its line meets.
  int right = 0, counted = 0;
  std::vector<int> nearest_count(set->size(), 0);
  for (size_t j = 0; j < exact.lines.size(); ++j) {
    if (!std::isfinite(exact.depth[j])) continue;
    size_t nearest = 0;
    for (size_t k = 1; k < set->size(); ++k)
      if (std::abs(squashed.inverse_depths[k] - 1 / exact.depth[j]) <
          std::abs(squashed.inverse_depths[nearest] - 1 / exact.depth[j]))
        nearest = k;
    ++counted;
    ++nearest_count[nearest];
    right += set->BestFor(exact.lines[j]) == static_cast<int>(nearest) ? 1 : 0;
  }
  const double right_fraction = static_cast<double>(right) / counted;
  // A single plane is right for the lines whose surface lies nearest to it.
  const double single_fraction =
      static_cast<double>(*std::max_element(nearest_count.begin(), nearest_count.end())) / counted;
  std::printf(
      "print of %d lenslets, %lld pixels judged: multi-focal 16->4 %.2f dB, best single plane "
      "(depth %.1f) %.2f dB; %.1f%% of the rays focused on the plane nearest their surface (one "
      "plane: at most "
      "%.1f%%)\n",
      array.size(), static_cast<long long>(judged), multi_psnr, best_depth, best_single,
      100 * right_fraction, 100 * single_fraction);
  // The scene spans depths 15 to 110: no one plane is right everywhere, the per-ray choice is.
  // (The PSNRs are bounded near 25 dB by point-sampled truth against the 160 x 120 views' own
  // sampling of the fine textures, whatever the focus; the focus gain shows above that floor.)
  EXPECT_GT(right_fraction, 0.8);
  EXPECT_GT(right_fraction, single_fraction + 0.2);
  EXPECT_GT(multi_psnr, best_single + 0.5);
}

// A set as the focal surface goes through the one render path: every CPU renderer ray traces it
// with the settings' aperture, vignetting and excluded cameras, so a set of one plane renders as
// that plane does.
TEST(IntegralMultiFocal, ASetIsAFocalSurfaceOfEveryCpuRenderer) {
  const LightField& lf = Sample().lf;
  auto set = std::make_shared<const FocalSurfaceSet>(
      FocalSurfaceSet::Unscored({FocalPlane::ParallelToSurface(lf.surface(), 40.0)}));
  const DesiredCamera cam = DesiredCamera::Default(lf);
  RenderSettings settings;
  settings.aperture = Aperture(ApertureShape::kDisc, 3.0);
  settings.vignetting = Vignetting::kRaw;
  settings.excluded.assign(lf.size(), 0);
  settings.excluded[lf.CameraAt(4, 4)] = 1;
  settings.focal = set;
  const RenderOutput got = MakeRenderer(RendererKind::kCoherent)->Render(lf, cam, settings);
  settings.focal = set->plane(0);
  const RenderOutput want = RenderRayTraced(lf, cam, settings);
  EXPECT_GT(Psnr(got.color, want.color), 100.0);
  EXPECT_GT(Psnr(got.weight, want.weight, nullptr, false), 100.0);
  EXPECT_FALSE(got.surface_index.empty());  // ray traced per ray
}

}  // namespace
}  // namespace drlf
