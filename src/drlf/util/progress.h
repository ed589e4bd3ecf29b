#pragma once
// A thread-safe progress bar on stderr for long work (loading hundreds of views, sweeps). It draws
// only when stderr is a terminal, or when forced, and never more than ~20 times a second.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace drlf {

class Progress {
 public:
  // total: number of steps; label: shown before the bar ("loading views").
  Progress(std::string label, int64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Advances by n steps. Safe to call from worker threads.
  void Advance(int64_t n = 1);
  // Draws the final state and ends the line.
  void Finish();
  int64_t done() const { return done_.load(); }

  // Globally enables or disables drawing (the CLI's --quiet; tests). Default: draw if a terminal.
  static void SetEnabled(bool enabled);

  // A front end that draws its own bar (the viewer's window) sees every bar's state: observer is
  // called from whichever thread advances a bar, with its label, steps done and total (when it
  // starts, on each Advance and when it finishes). It must be cheap and thread-safe. nullptr:
  // none (the default).
  using Observer = void (*)(const std::string& label, int64_t done, int64_t total);
  static void SetObserver(Observer observer);

  // Renders the bar text for a state, without drawing: "label [#####     ] 50% 5/10".
  static std::string FormatBar(const std::string& label, int64_t done, int64_t total, int width);

 private:
  void Draw(bool final);

  std::string label_;
  int64_t total_;
  std::atomic<int64_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_draw_;
  std::chrono::steady_clock::time_point start_;
  bool finished_ = false;
  bool enabled_;
};

}  // namespace drlf
