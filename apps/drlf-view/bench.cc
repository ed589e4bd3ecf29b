#include "bench.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "app.h"
#include "drlf/render/render.h"

namespace drlf::viewer {

const std::vector<BenchConfig>& BenchConfigs() {
  static const std::vector<BenchConfig> configs = {
      {510, 510, 5.8}, {510, 510, 14.5}, {1024, 768, 5.8}, {1024, 768, 14.5}};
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
  const NavCamera base_nav = m.nav;
  for (const BenchConfig& c : BenchConfigs()) {
    glfwSetWindowSize(window_, c.w, c.h);
    for (int i = 0; i < 50; ++i) {  // let the window manager (or Xvfb) apply the size
      glfwPollEvents();
      glfwGetFramebufferSize(window_, &m.fb_w, &m.fb_h);
      if (m.fb_w == c.w && m.fb_h == c.h) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    m.view = base;
    m.nav = base_nav;
    m.view.aperture.shape = ApertureShape::kDisc;
    m.view.aperture.size = c.diameter;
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
      if (f > 0) {  // the first frame warms up (texture allocation, GL upload)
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
    nlohmann::ordered_json j;
    j["config"] = fmt::format("{}x{}-disc{:g}", c.w, c.h, c.diameter);
    j["renderer"] = ToString(m.view.renderer);
    j["path"] = render_path_;
    j["width"] = m.fb_w;
    j["height"] = m.fb_h;
    j["aperture"] = "disc";
    j["aperture_size"] = c.diameter;
    j["focus_disparity"] = m.focus_disparity;
    j["cameras_in_aperture"] = CamerasInAperture(*m.lf, rv.camera, rv.settings);
    j["frames"] = opt_.bench_frames;
    j["ui"] = show_ui_;
    j["ms_per_frame"] = std::round(Median(frame_ms) * 100) / 100;
    j["render_ms"] = std::round(Median(render_ms) * 100) / 100;
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace drlf::viewer
