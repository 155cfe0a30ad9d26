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

// Threads that a pool has no work left for, lent to the loops of the work
// still running: a batch's last inputs' simulations on the cores that the
// finished ones have left idle. Safe to use from any thread.
class SpareThreads {
 public:
  // Up to `most` of the spare threads (maybe none), at once, never waiting.
  int Take(int most) {
    int have = count_.load();
    while (have > 0) {
      const int taken = std::min(have, most);
      if (taken <= 0) return 0;
      if (count_.compare_exchange_weak(have, have - taken)) return taken;
    }
    return 0;
  }
  void Give(int n = 1) { count_ += n; }

 private:
  std::atomic<int> count_{0};
};

namespace internal {

// The loop of ParallelFor and its variants on `threads` threads (the calling
// one among them); `finished(thread)` is called by each thread when no index
// is left for it (thread 0 is the calling one).
template <typename Work, typename Finished>
void RunParallel(std::size_t count, std::size_t threads, Work&& work, Finished&& finished) {
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(count);
  auto run = [&](std::size_t thread) {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        work(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
    finished(thread);
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(run, t);
  run(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace internal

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
  internal::RunParallel(count, threads, work, [](std::size_t) {});
}

// ParallelFor on ThreadsFor(jobs) threads and as many more as `spare` has
// when it starts (up to one per index; none when `spare` is null), each
// borrowed one given back as soon as no index is left for it.
template <typename Work>
void ParallelFor(std::size_t count, int jobs, SpareThreads* spare, Work&& work) {
  const std::size_t own = std::min<std::size_t>(count, ThreadsFor(jobs));
  const std::size_t borrowed =
      spare != nullptr && count > own ? spare->Take(static_cast<int>(count - own)) : 0;
  if (own + borrowed <= 1) {
    for (std::size_t i = 0; i < count; ++i) work(i);
    return;
  }
  internal::RunParallel(count, own + borrowed, work, [&](std::size_t thread) {
    if (thread >= own) spare->Give();
  });
}

// ParallelFor where each of its threads, once no index is left for it, is
// lent to `lent_to` (the loops that work(i) runs with it borrow them) until
// the loop ends, which takes them back: `lent_to` is then as it was.
template <typename Work>
void ParallelForLending(std::size_t count, int jobs, SpareThreads& lent_to, Work&& work) {
  const std::size_t threads = std::min<std::size_t>(count, ThreadsFor(jobs));
  if (threads <= 1) {
    for (std::size_t i = 0; i < count; ++i) work(i);
    return;
  }
  // Every borrowed thread has been given back once all work is done.
  struct TakeBack {
    SpareThreads& spare;
    int n;
    ~TakeBack() { spare.Take(n); }
  } take_back{lent_to, static_cast<int>(threads)};
  internal::RunParallel(count, threads, work, [&](std::size_t) { lent_to.Give(); });
}

}  // namespace crashlab::core
