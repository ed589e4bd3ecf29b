#pragma once
// drlf-view's worker threads: the render worker (one thread, one pending request, the newest
// wins, one finished frame) and the jobs the UI thread polls (loading, focus searches, depth
// from focus, camera path export). Each wakes the UI thread with an empty GLFW event when done.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "drlf/analysis/multifocal.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/image/image.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/render/render.h"
#include "drlf/view/view.h"

namespace drlf::viewer {

using Clock = std::chrono::steady_clock;

// Milliseconds from t0 to now.
double MsSince(Clock::time_point t0);

// Wakes the UI thread's event wait (GLFW allows this from any thread).
void WakeUiThread();

// The frame as RGBA8 sRGB codes (what the window shows; a quarter of the float upload), through
// image/color.h's table encoder LinearToSrgbU8ViaTable.
void EncodeFrame(const Image& color, std::vector<uint8_t>* rgba);

struct RenderRequest {
  std::shared_ptr<const LightField> lf;
  View view;  // its camera given explicitly (the frame's camera, possibly reduced)
  uint64_t generation = 0;
  double scale = 1;
  int camera_stride = 1;  // a preview with every camera_stride-th camera of the grid in s and t
};

struct RenderResult {
  RenderOutput out;
  std::vector<uint8_t> rgba;  // out.color as sRGB codes
  uint64_t generation = 0;
  double scale = 1;
  int camera_stride = 1;
  int cameras = 0;  // cameras in the aperture at the frame's central pixel
  double ms = 0;
  std::string error;
  std::string path;  // the coherent path taken
  // A plane set's scores (Section 4.3), when the view's focus is one: the same set while the
  // focus is unchanged.
  std::shared_ptr<const ScoredPlaneSet> scores;
  std::shared_ptr<const FocalSurface> focal;  // the frame's focal surface
};

// The memory-coherent CPU renderer on its own thread.
class RenderWorker {
 public:
  RenderWorker();
  ~RenderWorker();
  // Replaces the pending request, if any.
  void Submit(RenderRequest r);
  bool busy() const;
  // Takes the finished frame, if any, swapping buffers with *into (whose images are reused).
  bool Take(RenderResult* into);
  // Blocks until no request is pending or rendering (the benchmark's frame loop).
  void Wait();

 private:
  void Loop();

  mutable std::mutex mutex_;
  std::condition_variable cv_, idle_cv_;
  std::optional<RenderRequest> pending_;
  RenderResult ready_;
  bool done_ = false, working_ = false, stop_ = false;
  std::thread thread_;
};

// A job on its own thread whose result the UI thread polls (loading, focus searches).
template <typename T>
class Job {
 public:
  ~Job() {
    if (thread_.joinable()) thread_.join();
  }
  bool running() const { return running_; }
  void Join() {
    if (thread_.joinable()) thread_.join();
  }
  void Start(std::function<T()> fn) {
    if (thread_.joinable()) thread_.join();
    running_ = true;
    ready_ = false;
    thread_ = std::thread([this, fn = std::move(fn)] {
      T result;
      std::string error;
      try {
        result = fn();
      } catch (const std::exception& e) {
        error = e.what();
      }
      std::lock_guard lock(mutex_);
      result_ = std::move(result);
      error_ = std::move(error);
      ready_ = true;
      WakeUiThread();
    });
  }
  // The finished result, once: true with *result or *error set.
  bool Poll(T* result, std::string* error) {
    std::lock_guard lock(mutex_);
    if (!ready_) return false;
    ready_ = false;
    running_ = false;
    *result = std::move(result_);
    *error = std::move(error_);
    return true;
  }

 private:
  std::thread thread_;
  std::mutex mutex_;
  std::atomic<bool> running_{false};
  bool ready_ = false;
  T result_{};
  std::string error_;
};

}  // namespace drlf::viewer
