// The one way work is spread over cores inside a pipeline stage. The host's heavy cycles (a change
// of cross-section: 150-300 clusters, 470,000 map points to sweep) are made of independent items;
// on the train the host computer has cores to spare, and a cycle that ends sooner gives the arm a
// fresher command. Results do not depend on the number of threads: each item is computed alone and
// written to its own place.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace tg {

// Runs body(i, worker) for every i in [0, n) on at most `threads` workers, worker in [0, threads)
// (0 is the calling thread). A free worker takes the next item, so a few large items among many
// small ones do not leave the others idle. threads <= 1, or one item: in the calling thread, in
// order. The first exception a body throws is rethrown here once every worker has stopped.
template <class Body>
void parallel_for(size_t n, int threads, Body&& body) {
  const size_t workers = std::min(n, static_cast<size_t>(std::max(1, threads)));
  if (workers <= 1) {
    for (size_t i = 0; i < n; ++i) body(i, 0);
    return;
  }
  std::atomic<size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto run = [&](int worker) {
    try {
      for (size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) body(i, worker);
    } catch (...) {
      next.store(n);  // the others stop at their next item
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> pool;
    pool.reserve(workers - 1);
    for (size_t w = 1; w < workers; ++w) pool.emplace_back(run, static_cast<int>(w));
    run(0);
  }  // joined here
  if (failure) std::rethrow_exception(failure);
}

}  // namespace tg
