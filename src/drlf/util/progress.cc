#include "drlf/util/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace drlf {
namespace {
std::atomic<int> g_enabled{-1};  // -1: decide from isatty
std::atomic<Progress::Observer> g_observer{nullptr};
}  // namespace

void Progress::SetEnabled(bool enabled) { g_enabled = enabled ? 1 : 0; }
void Progress::SetObserver(Observer observer) { g_observer = observer; }

Progress::Progress(std::string label, int64_t total)
    : label_(std::move(label)), total_(std::max<int64_t>(total, 1)) {
  const int e = g_enabled.load();
  enabled_ = e < 0 ? isatty(fileno(stderr)) != 0 : e == 1;
  start_ = std::chrono::steady_clock::now();
  last_draw_ = start_ - std::chrono::seconds(1);
  if (const Observer o = g_observer.load()) o(label_, 0, total_);
}

Progress::~Progress() { Finish(); }

std::string Progress::FormatBar(const std::string& label, int64_t done, int64_t total, int width) {
  total = std::max<int64_t>(total, 1);
  done = std::clamp<int64_t>(done, 0, total);
  const int filled = static_cast<int>(width * done / total);
  return fmt::format("{} [{}{}] {:3d}% {}/{}", label, std::string(filled, '#'),
                     std::string(width - filled, ' '), static_cast<int>(100 * done / total), done,
                     total);
}

void Progress::Advance(int64_t n) {
  const int64_t done = done_ += n;
  if (const Observer o = g_observer.load()) o(label_, done, total_);
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || now - last_draw_ < std::chrono::milliseconds(50)) return;
  last_draw_ = now;
  Draw(false);
}

void Progress::Finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (const Observer o = g_observer.load()) o(label_, total_, total_);
  if (enabled_) Draw(true);
}

void Progress::Draw(bool final) {
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r%s %.1fs%s", FormatBar(label_, done_.load(), total_, 30).c_str(), secs,
               final ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace drlf
