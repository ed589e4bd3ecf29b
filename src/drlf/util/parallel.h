#pragma once
// Parallel loops on top of oneTBB (no hand-rolled thread pools). Results of the loops in drlf never
// depend on the thread count: each index writes only its own output, and reductions are done in
// a fixed order by the caller.

#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>

namespace drlf {

struct ParallelOptions {
  int64_t grain = 1;  // minimum number of indices handed to one task
};

// Cancellation, for a front end that lets its user stop a long call (Python's Ctrl-C): once
// RequestCancel() is called the parallel loops below stop between indices (a render's tiles, a
// sweep's rows) and throw Cancelled out of the loop, on the calling thread, until
// ClearCancel(). The flag is process-wide and only read with a relaxed load per index.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};
inline std::atomic<bool>& CancelFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}
inline void RequestCancel() { CancelFlag().store(true, std::memory_order_relaxed); }  // signal-safe
inline void ClearCancel() { CancelFlag().store(false, std::memory_order_relaxed); }
inline void ThrowIfCancelled() {
  if (CancelFlag().load(std::memory_order_relaxed)) throw Cancelled();
}

// Calls fn(i) for every i in [begin, end), in parallel.
template <typename Fn>
void ParallelFor(int64_t begin, int64_t end, Fn&& fn, ParallelOptions options = {}) {
  if (end <= begin) return;
  tbb::parallel_for(tbb::blocked_range<int64_t>(begin, end, options.grain),
                    [&](const tbb::blocked_range<int64_t>& r) {
                      for (int64_t i = r.begin(); i != r.end(); ++i) {
                        ThrowIfCancelled();
                        fn(i);
                      }
                    });
}

// Calls fn(x, y) for every pixel of a width x height image, in parallel over tiles of rows.
template <typename Fn>
void ParallelFor2D(int width, int height, Fn&& fn, ParallelOptions options = {}) {
  if (width <= 0 || height <= 0) return;
  tbb::parallel_for(tbb::blocked_range<int>(0, height, static_cast<int>(options.grain)),
                    [&](const tbb::blocked_range<int>& r) {
                      for (int y = r.begin(); y != r.end(); ++y) {
                        ThrowIfCancelled();
                        for (int x = 0; x < width; ++x) fn(x, y);
                      }
                    });
}

// Limits oneTBB to n threads while alive (n <= 0: no limit). Used by --threads and by tests that
// check that results do not depend on the thread count.
class ThreadLimit {
 public:
  explicit ThreadLimit(int n) {
    if (n > 0)
      control_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                       static_cast<size_t>(n));
  }

 private:
  std::unique_ptr<tbb::global_control> control_;
};

}  // namespace drlf
