#pragma once
// drlf-view --bench: whole frames (render + UI + present) timed per configuration, one JSON line
// each on stdout (App::RunBench in bench.cc runs them in the window).

#include <vector>

namespace drlf::viewer {

// One configuration: the window's size and a disc aperture's diameter in camera spacings.
struct BenchConfig {
  int w, h;
  double diameter;
};

// 510x510 and 1024x768 with disc apertures of 5.8 and 14.5 spacings.
const std::vector<BenchConfig>& BenchConfigs();

// The median of v (the mean of the middle two for an even count); v not empty.
double Median(std::vector<double> v);

}  // namespace drlf::viewer
