// Fidelity of the aperture sampling (render/aperture_sampling.h) against the ray caster's ground
// truth on every synthetic scene kind, not a timing benchmark: per scene, focus and aperture, the
// exact refocus and the virtual cameras (true depth and depth from focus) against the true thin
// lens, and a novel view focused on its own true depth with and without the occlusion test
// against the pinhole view. Prints a markdown table (docs/sampling.md quotes it).
//
//   build/bench/drlf_fidelity [--size WxH] [--grid N] [--density N]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "drlf/analysis/fidelity_testing.h"
#include "drlf/synth/synth_testing.h"

namespace drlf {
namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The novel view of the occlusion test (MakeNovelView): PSNR over all pixels against the pinhole
// view, plain and tested.
std::pair<double, double> NovelView(const SyntheticLightField& s, int w, int h) {
  const testing::NovelView v = testing::MakeNovelView(s, w, h);
  RenderSettings tested = v.settings;
  tested.sampling.occlusion = true;
  tested.sampling.depths = testing::TrueDepths(s);
  return {Psnr(RenderRayTraced(s.lf, v.camera, v.settings).color, v.truth),
          Psnr(RenderRayTraced(s.lf, v.camera, tested).color, v.truth)};
}

int Main(int argc, char** argv) {
  int w = 96, h = 72, grid = 6, density = 8;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--size")) std::sscanf(argv[i + 1], "%dx%d", &w, &h);
    if (!std::strcmp(argv[i], "--grid")) grid = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--density")) density = std::atoi(argv[i + 1]);
  }
  std::printf(
      "%dx%d cameras of %dx%d, %d virtual cameras per spacing; PSNR in dB against the "
      "true thin lens (24x24 strata), an 8-pixel border left out\n\n",
      grid, grid, w, h, density);
  std::printf(
      "| scene | focus z | aperture | exact | virtual, true depth | virtual, depth from "
      "focus | time ratio |\n|---|---|---|---|---|---|---|\n");
  std::string seams;
  for (const SceneKind kind : {SceneKind::kDefault, SceneKind::kSlanted, SceneKind::kWeakTexture,
                               SceneKind::kFineOccluders}) {
    SyntheticOptions o = testing::SampleOptions(grid, grid, w, h, 2);
    o.scene = kind;
    const SyntheticLightField s = MakeSyntheticLightField(o);
    const auto truth_depths = testing::TrueDepths(s);
    const auto estimated = testing::EstimatedDepths(s);
    const double near = s.scene.min_depth() * 1.05, far = s.scene.max_depth() * 0.95;
    const double middle = 2.0 / (1.0 / near + 1.0 / far);
    for (const double z : {near, middle, far})
      for (const Aperture& a :
           {Aperture(ApertureShape::kDisc, 4.0), Aperture(ApertureShape::kTent, 2.0)}) {
        auto t0 = std::chrono::steady_clock::now();
        const testing::Scores with_truth = testing::AgainstThinLens(s, z, a, density, truth_depths);
        const double t_all = Seconds(t0);
        const testing::Scores with_dff = testing::AgainstThinLens(s, z, a, density, estimated);
        // The time of the sampled frame over the exact one, from one more pair of renders.
        RenderSettings r;
        r.focal = FocalPlane::ParallelToSurface(s.lf.surface(), z);
        r.aperture = a;
        const DesiredCamera cam = DesiredCamera::Default(s.lf);
        t0 = std::chrono::steady_clock::now();
        RenderRayTraced(s.lf, cam, r);
        const double t_exact = Seconds(t0);
        r.sampling.density = density;
        r.sampling.depths = truth_depths;
        t0 = std::chrono::steady_clock::now();
        RenderRayTraced(s.lf, cam, r);
        const double t_sampled = Seconds(t0);
        (void)t_all;
        std::printf("| %s | %.0f | %s %g | %.2f | %.2f | %.2f | %.0fx |\n", ToString(kind).c_str(),
                    z, ToString(a.shape()).c_str(), a.size(), with_truth.exact, with_truth.sampled,
                    with_dff.sampled, t_sampled / std::max(t_exact, 1e-6));
        std::fflush(stdout);
      }
    const auto [plain, tested] = NovelView(s, w, h);
    char line[200];
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f |\n", ToString(kind).c_str(), plain,
                  tested);
    seams += line;
  }
  std::printf(
      "\nA novel view focused on its own true depth (disc 3), over all pixels against the "
      "pinhole view:\n\n| scene | plain blend | occlusion test |\n|---|---|---|\n%s",
      seams.c_str());
  return 0;
}

}  // namespace
}  // namespace drlf

int main(int argc, char** argv) { return drlf::Main(argc, argv); }
