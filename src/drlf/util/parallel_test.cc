#include "drlf/util/parallel.h"

#include <gtest/gtest.h>

#include <atomic>

namespace drlf {

TEST(Parallel, ACancelStopsTheLoopsBetweenIndicesUntilCleared) {
  std::atomic<int64_t> calls{0};
  RequestCancel();
  EXPECT_THROW(ParallelFor(0, 1000, [&](int64_t) { ++calls; }), Cancelled);
  EXPECT_THROW(ParallelFor2D(16, 16, [&](int, int) { ++calls; }), Cancelled);
  EXPECT_EQ(calls.load(), 0);
  ClearCancel();
  ParallelFor(0, 1000, [&](int64_t) { ++calls; });
  ParallelFor2D(16, 16, [&](int, int) { ++calls; });
  EXPECT_EQ(calls.load(), 1000 + 16 * 16);
}

TEST(Parallel, ACancelDuringALoopStopsItEarly) {
  // Index 10 asks for the cancellation (as a signal handler would); the loop stops long before
  // its end and throws on the calling thread.
  std::atomic<int64_t> calls{0};
  EXPECT_THROW(ParallelFor(0, 1'000'000,
                           [&](int64_t i) {
                             ++calls;
                             if (i == 10) RequestCancel();
                           },
                           {.grain = 100}),
               Cancelled);
  ClearCancel();
  EXPECT_LT(calls.load(), 1'000'000);
}

}  // namespace drlf
