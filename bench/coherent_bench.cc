// The fast renderers against the baseline a competent engineer writes with OpenCV, and against
// the memory limit, side by side in one run (docs/performance.md has the figures):
//   BM_MemoryRead          read every byte of the 17x17 x 512x512 RGB views once (the limit)
//   BM_OpenCvShiftSum      cv::warpAffine of each view (bilinear) into float accumulators over
//                          row stripes with cv::parallel_for_, then divide (the baseline)
//   BM_Coherent            drlf's memory-coherent renderer on the standard suite
//   BM_CoherentScaling     frame time against cameras in the aperture, with a linear fit
// Run: build/bench/drlf_bench --benchmark_filter='Memory|OpenCv|Coherent' --benchmark_min_time=1
// OpenCV is used here only.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_common.h"
#include "drlf/benchsuite/bench_suite.h"
#include "drlf/render/coherent.h"

namespace drlf {
namespace {

using bench::BenchLightField;
using bench::kFocusDisparity;

// The machine is shared: with --benchmark_repetitions=N the minimum over repetitions is the
// figure least disturbed by other processes.
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
// Every benchmark here: milliseconds of real time (the work is parallel), with that minimum.
void MillisecondsAndMin(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", Min);
}

const std::vector<BenchConfig>& Suite() {
  static const std::vector<BenchConfig> s = StandardBenchSuite(BenchLightField(), kFocusDisparity);
  return s;
}
const std::vector<BenchConfig>& Scaling() {
  static const std::vector<BenchConfig> s =
      ApertureScalingSuite(BenchLightField(), kFocusDisparity);
  return s;
}

// Reads every byte of every view once, 8 bytes at a time with independent sums (vectorised by the
// compiler), in parallel over views: the time below which no renderer that reads the views can go.
void BM_MemoryRead(benchmark::State& state) {
  const LightField& lf = BenchLightField();
  const int n = static_cast<int>(state.range(0));  // views read (the aperture's cameras)
  for (auto _ : state) {
    const uint64_t total = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, n), uint64_t{0},
        [&](const tbb::blocked_range<int>& r, uint64_t acc) {
          for (int i = r.begin(); i != r.end(); ++i) {
            const Image& img = lf.camera(i).image;
            const auto* p = static_cast<const uint64_t*>(img.raw());
            const size_t words = img.size_bytes() / 8;
            uint64_t s[4] = {0, 0, 0, 0};
            for (size_t k = 0; k + 4 <= words; k += 4)
              for (int j = 0; j < 4; ++j) s[j] += p[k + j];
            acc += s[0] + s[1] + s[2] + s[3];
          }
          return acc;
        },
        [](uint64_t a, uint64_t b) { return a + b; });
    benchmark::DoNotOptimize(total);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * n *
                          static_cast<int64_t>(lf.camera(0).image.size_bytes()));
  state.counters["views"] = n;
}
BENCHMARK(BM_MemoryRead)->Arg(289)->Arg(13)->Apply(MillisecondsAndMin);

// The baseline: shift-and-sum refocus with OpenCV. Each view is warped (cv::warpAffine, bilinear,
// constant border) by its shift into an 8-bit stripe and added to a float accumulator
// (cv::accumulate), stripes in parallel with cv::parallel_for_, then scaled by 1 / views. It
// blends sRGB codes (no linear light) and does not renormalise at the borders: less work than
// drlf does, so the ratio is conservative.
void OpenCvShiftSum(const LightField& lf, const std::vector<int>& views, cv::Mat* out) {
  const int w = lf.width(), h = lf.height();
  const Vec2 c0 = lf.camera(lf.CentreCamera()).st;
  std::vector<cv::Mat> mats;
  std::vector<Vec2> shifts;
  for (int i : views) {
    const Image& img = lf.camera(i).image;
    mats.emplace_back(h, w, CV_8UC3, const_cast<void*>(img.raw()));
    // HCI sign: a point at disparity d moves by -d per unit step; sample the view there.
    const Vec2 d = lf.camera(i).st - c0;
    shifts.emplace_back(-kFocusDisparity * d.x(), -kFocusDisparity * d.y());
  }
  out->create(h, w, CV_32FC3);
  const int stripe = 16;
  cv::parallel_for_(cv::Range(0, (h + stripe - 1) / stripe), [&](const cv::Range& range) {
    cv::Mat tmp;
    for (int k = range.start; k < range.end; ++k) {
      const int y0 = k * stripe, y1 = std::min(h, y0 + stripe);
      cv::Mat acc = (*out)(cv::Rect(0, y0, w, y1 - y0));
      acc.setTo(cv::Scalar::all(0));
      for (size_t v = 0; v < mats.size(); ++v) {
        // dst(x, y) = src(x + sx, y + y0 + sy) for the stripe's rows.
        const cv::Matx23d m(1, 0, shifts[v].x(), 0, 1, shifts[v].y() + y0);
        cv::warpAffine(mats[v], tmp, m, cv::Size(w, y1 - y0),
                       cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT);
        cv::accumulate(tmp, acc);
      }
      acc *= 1.0 / static_cast<double>(mats.size());
    }
  });
}

std::vector<int> ApertureViews(const BenchConfig& config) {
  std::vector<int> views;
  const LightField& lf = BenchLightField();
  const Vec2 st0 = lf.surface().st_from_world(config.camera.projection().centre());
  ForEachApertureCamera(lf, st0, config.settings.aperture, {},
                        [&](int i, double) { views.push_back(i); });
  return views;
}

void BM_OpenCvShiftSum(benchmark::State& state) {
  const BenchConfig& config = Suite()[state.range(0)];
  const std::vector<int> views = ApertureViews(config);
  cv::Mat out;
  for (auto _ : state) {
    OpenCvShiftSum(BenchLightField(), views, &out);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetLabel(config.name);
  state.counters["cameras"] = static_cast<double>(views.size());
}
// 0: shift-full (289 views), 1: shift-disc13.
BENCHMARK(BM_OpenCvShiftSum)->Arg(0)->Arg(1)->Apply(MillisecondsAndMin);

// Renders config frame after frame, as many as the state asks for.
void RenderFrames(benchmark::State& state, const BenchConfig& config) {
  RenderOutput out;  // reused frame to frame, as the OpenCV baseline reuses its accumulator
  for (auto _ : state) {
    RenderCoherent(BenchLightField(), config.camera, config.settings, &out);
    benchmark::DoNotOptimize(out.color.raw());
  }
  state.counters["cameras"] = config.cameras_in_aperture;
}

void BM_Coherent(benchmark::State& state) {
  const BenchConfig& config = Suite()[state.range(0)];
  RenderFrames(state, config);
  state.SetLabel(config.name + " (" +
                 ToString(CoherentPathFor(BenchLightField(), config.camera, config.settings)) +
                 ")");
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Coherent)->DenseRange(0, 2)->Apply(MillisecondsAndMin);

void BM_CoherentScaling(benchmark::State& state) {
  const BenchConfig& config = Scaling()[state.range(0)];
  RenderFrames(state, config);
  state.SetLabel(config.name);
  state.SetComplexityN(config.cameras_in_aperture);
}
// Box widths 1, 3, ..., 17: 1 to 289 cameras. The oN fit reports ms per camera and its RMS error.
BENCHMARK(BM_CoherentScaling)
    ->DenseRange(0, 8)
    ->Apply(MillisecondsAndMin)
    ->Complexity(benchmark::oN);

}  // namespace
}  // namespace drlf
