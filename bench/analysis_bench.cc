// Analysis benchmarks (thesis Section 4.3, Ch. 10): focus scores of 64 planes on 9x9 views of
// 512x512 at the centre view's pixels, depth from focus of 80 planes on the same views, the
// 4-plane squashed set of a multi-focal frame, and one multi-focal frame of 512x512 from 4
// squashed planes. Run: build/bench/drlf_analysis_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include "drlf/analysis/depth_from_focus.h"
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

// drlf depth's defaults (occlusion-aware trimmed cost, Catmull-Rom samples, SGM, weighted median,
// local plane fit) and the method before SGM (winner-take-all, bilinear, weighted median r 12),
// 80 planes over the sample's depth range.
void BM_Depth80Planes(benchmark::State& state) {
  const LightField& lf = BenchLightField();
  DepthOptions o;
  o.planes = 80;
  if (state.range(0) == 1) {
    o.method = DepthMethod::kWinnerTakeAll;
    o.scores.filter = SampleFilter::kBilinear;
  }
  for (auto _ : state) {
    DepthMap m = DepthFromFocus(lf, o);
    benchmark::DoNotOptimize(m.disparity.raw());
  }
  state.SetLabel(fmt::format("{}, 81 views x 80 planes x 512x512", ToString(o.method)));
}
BENCHMARK(BM_Depth80Planes)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The score volume of depth's sweep alone (trimmed variance about the centre view, 30% kept,
// Catmull-Rom), 80 planes. Arg: the deviation window (depth's default 1, or 0: per pixel).
void BM_DepthSweep80Planes(benchmark::State& state) {
  const LightField& lf = BenchLightField();
  const DepthOptions d;
  ScoreOptions o = d.scores;
  o.centre_camera = lf.CentreCamera();
  o.deviation_window = static_cast<int>(state.range(0));
  const PlaneStack stack = PlanesByDepth(lf, 14.0, 120.0, 80);
  const DesiredCamera ref = DesiredCamera::OfDataCamera(lf, lf.CentreCamera());
  for (auto _ : state) {
    ScoreVolume v = ComputeScores(lf, ref, stack, o);
    benchmark::DoNotOptimize(v.score[0].raw());
  }
  state.SetLabel(
      fmt::format("trimmed about the view, cubic, deviation window {}, 81 views x 80 "
                  "planes x 512x512",
                  o.deviation_window));
}
BENCHMARK(BM_DepthSweep80Planes)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// The 4-plane set of a multi-focal frame (what the viewer's multi-focal mode needs): scores of
// 16 planes (or the thesis' 8, Fig. 4-15b) squashed to 4 with max, at the centre view's 512x512
// pixels, 81 views. Args: the colour cost (the command line's default is the trimmed variance
// about the median), the planes scored.
void BM_MultiFocalSet(benchmark::State& state) {
  const LightField& lf = BenchLightField();
  const DesiredCamera ref = DesiredCamera::OfDataCamera(lf, lf.CentreCamera());
  const int scored = static_cast<int>(state.range(1));
  const PlaneStack stack = PlanesByDepth(lf, 14.0, 120.0, scored);
  ScoreOptions o;
  o.cost = static_cast<ColorCost>(state.range(0));
  for (auto _ : state) {
    const ScoreVolume v = ComputeScores(lf, ref, stack, o);
    const ScoreVolume set = SquashScores(lf, v, 4, SquashLambda::kMax);
    benchmark::DoNotOptimize(set.score[0].raw());
  }
  state.SetLabel(
      fmt::format("{}, {} planes squashed to 4, 81 views, 512x512", ToString(o.cost), scored));
}
BENCHMARK(BM_MultiFocalSet)
    ->Args({static_cast<int>(ColorCost::kTrimmedVariance), 16})
    ->Args({static_cast<int>(ColorCost::kVariance), 16})
    ->Args({static_cast<int>(ColorCost::kVariance), 8})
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
