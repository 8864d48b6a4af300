#include "common/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace tg {
namespace {

TEST(ParallelFor, EveryItemOnceOnAWorkerInRange) {
  for (int threads : {0, 1, 2, 7}) {
    for (size_t n : {size_t{0}, size_t{1}, size_t{3}, size_t{1000}}) {
      std::vector<std::atomic<int>> seen(n);
      std::atomic<int> bad_worker{0};
      parallel_for(n, threads, [&](size_t i, int worker) {
        seen[i].fetch_add(1);
        if (worker < 0 || worker >= std::max(1, threads)) bad_worker.fetch_add(1);
      });
      for (size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i].load(), 1) << "threads " << threads << " n " << n << " item " << i;
      EXPECT_EQ(bad_worker.load(), 0) << "threads " << threads;
    }
  }
}

TEST(ParallelFor, OneThreadRunsInOrderInTheCaller) {
  std::vector<size_t> order;
  parallel_for(5, 1, [&](size_t i, int worker) {
    EXPECT_EQ(worker, 0);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<size_t>{0, 1, 2, 3, 4}));
}

TEST(ParallelFor, AnExceptionReachesTheCallerAfterTheWorkersStop) {
  std::atomic<int> done{0};
  EXPECT_THROW(parallel_for(200, 3,
                            [&](size_t i, int) {
                              if (i == 17) throw std::runtime_error("item 17");
                              done.fetch_add(1);
                            }),
               std::runtime_error);
  EXPECT_LT(done.load(), 200);
}

}  // namespace
}  // namespace tg
