#include "bench.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "app.h"
#include "drlf/benchsuite/bench_suite.h"
#include "drlf/render/render.h"

namespace drlf::viewer {

const std::vector<BenchConfig>& BenchConfigs() {
  static const std::vector<BenchConfig> configs = [] {
    std::vector<BenchConfig> c;
    for (const BenchFrame& f : ViewerBenchFrames()) c.push_back({f.w, f.h, f.diameter});
    return c;
  }();
  return configs;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int App::RunBench() {
  // Wait for the light field.
  while (load_.running()) {
    glfwPollEvents();
    PollJobs();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  PollJobs();
  if (!model_.lf) {
    std::fprintf(stderr, "drlf-view: error: %s\n", status_.text.c_str());
    return 1;
  }
  ViewModel& m = model_;
  const View base = m.view;
  // The disparity map the per-ray configurations focus on (scored once, before any timing).
  const std::shared_ptr<const Image> disparity_map = BenchDisparityMap(*m.lf);
  const NavCamera base_nav = m.nav;
  for (const BenchConfig& c : BenchConfigs()) {
    // The frame c.w x c.h, beside the docked panel when the panels show.
    UpdateLayout();
    glfwSetWindowSize(window_, c.w + frame_x_, c.h);
    for (int i = 0; i < 50; ++i) {  // let the window manager (or Xvfb) apply the size
      glfwPollEvents();
      UpdateLayout();
      if (m.fb_w == c.w && m.fb_h == c.h) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    m.view = base;
    m.nav = base_nav;
    m.view.aperture.shape = ApertureShape::kDisc;
    m.view.aperture.size = c.diameter;
    // The planar frame, then the per-ray focal surfaces and apertures of the same size and
    // aperture (issue 29), each against it.
    double planar_ms = 0, planar_render_ms = 0;
    for (const PerRayBenchView& v : PerRayBenchViews(*m.lf, m.view, disparity_map)) {
      m.view = v.view;
      m.Changed();
      std::vector<double> frame_ms, render_ms;
      for (int f = 0; f < opt_.bench_frames + 1; ++f) {
        const auto t0 = Clock::now();
        glfwPollEvents();
        m.Changed();  // every frame is a new exact frame, as while the user drags
        RequestFrame(true);
        if (m.view.renderer == ViewRenderer::kCoherent) {
          worker_->Wait();
          if (worker_->Take(&frame_)) UploadFrame(frame_);
        }
        DrawWindow(/*help=*/false);
        glfwSwapBuffers(window_);
        glFinish();
        // The first frame warms up (texture allocation, GL upload; a plane set is scored then).
        if (f > 0) {
          frame_ms.push_back(MsSince(t0));
          render_ms.push_back(last_render_ms_);
        }
        frame_ms_ = MsSince(t0);
      }
      if (render_error_) {
        std::fprintf(stderr, "drlf-view: error: %s\n", status_.text.c_str());
        return 1;
      }
      const ResolvedView rv = ResolveView(*m.lf, m.ViewOfFrame());
      const double ms = Median(frame_ms), rms = Median(render_ms);
      if (v.name == "planar") {
        planar_ms = ms;
        planar_render_ms = rms;
      }
      nlohmann::ordered_json j;
      j["config"] = fmt::format("{}x{}-disc{:g}{}", c.w, c.h, c.diameter,
                                v.name == "planar" ? "" : "-" + v.name);
      j["renderer"] = ToString(m.view.renderer);
      j["path"] = render_path_;
      j["width"] = m.fb_w;
      j["height"] = m.fb_h;
      j["aperture"] = "disc";
      j["aperture_size"] = c.diameter;
      j["focus_disparity"] = m.focus_disparity;
      j["focus"] = v.name;
      j["cameras_in_aperture"] = CamerasInAperture(*m.lf, rv.camera, rv.settings);
      j["frames"] = opt_.bench_frames;
      j["ui"] = show_ui_;
      j["ms_per_frame"] = std::round(ms * 100) / 100;
      j["render_ms"] = std::round(rms * 100) / 100;
      j["ratio_to_planar"] = std::round(ms / planar_ms * 1000) / 1000;
      j["render_ratio_to_planar"] = std::round(rms / planar_render_ms * 1000) / 1000;
      std::printf("%s\n", j.dump().c_str());
      std::fflush(stdout);
    }
  }
  BenchAutoFocus();
  return 0;
}

// Auto-focus of the whole frame (F) at the last configuration's size: the exhaustive sweep and
// the subsampled one the viewer runs, timed in the same run, one JSON line.
void App::BenchAutoFocus() {
  ViewModel& m = model_;
  const DesiredCamera camera = m.FrameCamera();
  const PlaneStack stack =
      PlanesByDisparity(*m.lf, m.range.near_disparity, m.range.far_disparity, kAutoFocusPlanes);
  AutoFocusOptions o =
      ViewerAutoFocusOptions(PixelRegion{0, 0, m.fb_w, m.fb_h}, m.view.aperture.vignetting, {});
  const std::optional<AutoFocusSubsample> sub = o.subsample;
  o.subsample.reset();
  auto t0 = Clock::now();
  const AutoFocusResult full = AutoFocus(*m.lf, camera, stack, o);
  const double full_ms = MsSince(t0);
  o.subsample = sub;
  t0 = Clock::now();
  const AutoFocusResult fast = AutoFocus(*m.lf, camera, stack, o);
  const double fast_ms = MsSince(t0);
  nlohmann::ordered_json j;
  j["config"] = fmt::format("autofocus-{}x{}", m.fb_w, m.fb_h);
  j["planes"] = kAutoFocusPlanes;
  j["subsampled"] = sub.has_value();
  j["exhaustive_ms"] = std::round(full_ms);
  j["subsampled_ms"] = std::round(fast_ms);
  j["speedup"] = std::round(10 * full_ms / std::max(1e-3, fast_ms)) / 10;
  j["exhaustive_disparity"] = stack.disparities[full.best];
  j["subsampled_disparity"] = stack.disparities[fast.best];
  j["planes_apart"] = std::abs(full.best - fast.best);
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
}

}  // namespace drlf::viewer
