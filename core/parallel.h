// Independent pieces of work spread over threads: each index is run exactly
// once, the results go wherever `work` writes them (one slot per index), so
// the outcome does not depend on the number of threads or their timing.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace crashlab::core {

// The threads to use for `jobs`: 0 means one per core.
inline int ThreadsFor(int jobs) {
  if (jobs > 0) return jobs;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Calls work(i) for i in [0, count) on up to ThreadsFor(jobs) threads (the
// calling one among them), indices handed out in order. If calls throw, the
// exception of the lowest index is rethrown once all have finished.
template <typename Work>
void ParallelFor(std::size_t count, int jobs, Work&& work) {
  const std::size_t threads = std::min<std::size_t>(count, ThreadsFor(jobs));
  if (threads <= 1) {
    for (std::size_t i = 0; i < count; ++i) work(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(count);
  auto run = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        work(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(run);
  run();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace crashlab::core
