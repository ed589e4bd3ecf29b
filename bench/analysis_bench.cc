// Analysis benchmarks (thesis Section 4.3): focus scores of 64 planes on 9x9 views of 512x512 at
// the centre view's pixels, and one multi-focal frame of 512x512 from 4 squashed planes. Run:
// build/bench/drlf_analysis_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include "drlf/analysis/multifocal.h"
#include "drlf/analysis/scores.h"
#include "drlf/synth/synthetic.h"

namespace drlf {
namespace {

// The built-in sample at 9x9 views of 512x512 (one sample per pixel).
const LightField& BenchLightField() {
  static const SyntheticLightField s = [] {
    SyntheticOptions o;
    o.rows = o.cols = 9;
    o.width = o.height = 512;
    o.supersample = 1;
    o.show_progress = false;
    return MakeSyntheticLightField(o);
  }();
  return s.lf;
}

void BM_Scores64Planes(benchmark::State& state) {
  const LightField& lf = BenchLightField();
  const PlaneStack stack = PlanesByDepth(lf, 14.0, 120.0, 64);
  ScoreOptions o;
  o.cost = static_cast<ColorCost>(state.range(0));
  const DesiredCamera ref = DesiredCamera::OfDataCamera(lf, lf.CentreCamera());
  for (auto _ : state) {
    ScoreVolume v = ComputeScores(lf, ref, stack, o);
    benchmark::DoNotOptimize(v.score[0].raw());
  }
  state.SetLabel(ToString(o.cost) + ", 81 views x 64 planes x 512x512");
}
BENCHMARK(BM_Scores64Planes)
    ->Arg(static_cast<int>(ColorCost::kTrimmedVariance))
    ->Arg(static_cast<int>(ColorCost::kVariance))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_MultiFocalFrame(benchmark::State& state) {
  const LightField& lf = BenchLightField();
  const DesiredCamera ref = DesiredCamera::OfDataCamera(lf, lf.CentreCamera());
  const ScoreVolume v = ComputeScores(lf, ref, PlanesByDepth(lf, 14.0, 120.0, 16), {});
  RenderSettings mf;
  mf.focal = std::make_shared<const FocalSurfaceSet>(
      MakeFocalSurfaceSet(SquashScores(lf, v, 4, SquashLambda::kMax)));
  mf.aperture = Aperture(ApertureShape::kTent, static_cast<double>(state.range(0)));
  const DesiredCamera cam = DesiredCamera::Default(lf);
  for (auto _ : state) {
    RenderOutput out = RenderRayTraced(lf, cam, mf);
    benchmark::DoNotOptimize(out.color.raw());
  }
  state.SetLabel(fmt::format("4 planes, tent {}, 512x512", state.range(0)));
}
BENCHMARK(BM_MultiFocalFrame)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace drlf
