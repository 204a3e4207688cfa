#include "bb/suites/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace bb {
namespace {

TEST(ParallelFor, EveryItemExactlyOnce) {
  for (int threads : {1, 3, 8}) {
    std::vector<std::atomic<int>> hits(1000);
    std::atomic<int> max_worker{0};
    ParallelFor(hits.size(), threads, [&](std::size_t item, int worker) {
      hits[item].fetch_add(1);
      int seen = max_worker.load();
      while (worker > seen && !max_worker.compare_exchange_weak(seen, worker)) {
      }
    });
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
    EXPECT_LT(max_worker.load(), threads);
  }
}

TEST(ParallelFor, NoItems) {
  int calls = 0;
  ParallelFor(0, 4, [&](std::size_t, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, RethrowsAfterJoining) {
  std::atomic<int> calls{0};
  EXPECT_THROW(ParallelFor(100, 3,
                           [&](std::size_t item, int) {
                             calls.fetch_add(1);
                             if (item == 5) throw std::runtime_error("boom");
                           }),
               std::runtime_error);
  EXPECT_GE(calls.load(), 6);
}

}  // namespace
}  // namespace bb
