#include "render_worker.h"

#include <epoxy/gl.h>
// GLFW after epoxy, which provides the GL declarations.
#include <GLFW/glfw3.h>

#include <algorithm>

#include "drlf/image/color.h"
#include "drlf/render/coherent.h"
#include "drlf/render/render.h"
#include "drlf/util/parallel.h"
#include "drlf/view/session.h"
#include "view_model.h"

namespace drlf::viewer {

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void WakeUiThread() { glfwPostEmptyEvent(); }

void EncodeFrame(const Image& color, std::vector<uint8_t>* rgba) {
  const int w = color.width(), h = color.height();
  rgba->resize(static_cast<size_t>(w) * h * 4);
  ParallelFor(0, h, [&](int64_t y) {
    const float* src = color.data<float>() + static_cast<size_t>(y) * w * 3;
    uint8_t* dst = rgba->data() + static_cast<size_t>(y) * w * 4;
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) dst[4 * x + c] = LinearToSrgbU8ViaTable(src[3 * x + c]);
      dst[4 * x + 3] = 255;
    }
  });
}

RenderWorker::RenderWorker() : thread_([this] { Loop(); }) {}

RenderWorker::~RenderWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void RenderWorker::Submit(RenderRequest r) {
  {
    std::lock_guard lock(mutex_);
    pending_ = std::move(r);
  }
  cv_.notify_all();
}

bool RenderWorker::busy() const {
  std::lock_guard lock(mutex_);
  return pending_.has_value() || working_;
}

bool RenderWorker::Take(RenderResult* into) {
  std::lock_guard lock(mutex_);
  if (!done_) return false;
  std::swap(*into, ready_);
  done_ = false;
  return true;
}

void RenderWorker::Wait() {
  std::unique_lock lock(mutex_);
  idle_cv_.wait(lock, [&] { return !pending_ && !working_; });
}

void RenderWorker::Loop() {
  RenderResult work;
  // The view session of the light field shown: it keeps the focal surface while the focus is the
  // same (a plane set is scored once per focus, a depth map read once; one the desired camera
  // sees follows the camera).
  std::optional<ViewSession> session;
  for (;;) {
    RenderRequest req;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || pending_; });
      if (stop_) return;
      req = std::move(*pending_);
      pending_.reset();
      working_ = true;
    }
    const auto t0 = Clock::now();
    work.error.clear();
    try {
      if (!session || session->shared_light_field() != req.lf) session.emplace(req.lf);
      ResolvedView r = session->Resolve(req.view);
      ExcludeOffStride(*req.lf, r.camera, req.camera_stride, &r.settings.excluded);
      work.scores = r.plane_set;
      work.focal = std::make_shared<const FocalSurface>(r.settings.focal);
      work.path = ToString(CoherentPathFor(*req.lf, r.camera, r.settings));
      work.cameras = CamerasInAperture(*req.lf, r.camera, r.settings);
      session->RenderInto(r, ViewRenderer::kCoherent, &work.out);
      EncodeFrame(work.out.color, &work.rgba);
    } catch (const std::exception& e) {
      work.error = e.what();
      session.reset();
      work.scores.reset();
      work.focal.reset();
    }
    work.generation = req.generation;
    work.scale = req.scale;
    work.camera_stride = req.camera_stride;
    work.ms = MsSince(t0);
    {
      std::lock_guard lock(mutex_);
      std::swap(work, ready_);
      done_ = true;
      working_ = false;
    }
    idle_cv_.notify_all();
    WakeUiThread();
  }
}

}  // namespace drlf::viewer
