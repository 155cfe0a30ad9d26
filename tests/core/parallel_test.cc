// core/parallel.h: every index run once whatever the threads, and spare
// threads lent by a finished pool to the loops of the work still running.
#include "core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace crashlab::core {
namespace {

TEST(Parallel, SpareThreadsAreTakenAtMostAsManyAsThereAre) {
  SpareThreads spare;
  EXPECT_EQ(spare.Take(3), 0);
  spare.Give(2);
  EXPECT_EQ(spare.Take(0), 0);
  EXPECT_EQ(spare.Take(3), 2);
  EXPECT_EQ(spare.Take(1), 0);
  spare.Give();
  EXPECT_EQ(spare.Take(1), 1);
}

TEST(Parallel, BorrowingLoopRunsEveryIndexOnceAndGivesTheThreadsBack) {
  SpareThreads spare;
  spare.Give(3);
  std::vector<std::atomic<int>> runs(50);
  std::mutex mutex;
  std::set<std::thread::id> threads;
  ParallelFor(runs.size(), 1, &spare, [&](std::size_t i) {
    ++runs[i];
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::lock_guard<std::mutex> lock(mutex);
    threads.insert(std::this_thread::get_id());
  });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  EXPECT_GT(threads.size(), 1u);  // one own thread and the borrowed ones
  EXPECT_LE(threads.size(), 4u);
  EXPECT_EQ(spare.Take(10), 3);  // every borrowed one given back
  // Without spare threads (or none given): on the calling thread alone.
  threads.clear();
  ParallelFor(runs.size(), 1, nullptr, [&](std::size_t) {
    std::lock_guard<std::mutex> lock(mutex);
    threads.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(threads.size(), 1u);
}

// A pool of two on three items: the thread that finds no item left lends
// itself to the loop of the item still running, which borrows it; when the
// pool ends the lent threads are taken back.
TEST(Parallel, LendingPoolLendsItsIdleThreadsToTheWorkStillRunning) {
  SpareThreads spare;
  std::atomic<int> borrowed_by_last{0};
  ParallelForLending(3, 2, spare, [&](std::size_t i) {
    if (i < 2) return;  // two quick items: one thread finds nothing more to do
    // The last item waits (briefly) for a thread to be lent, then borrows it.
    for (int k = 0; k < 2000 && borrowed_by_last == 0; ++k) {
      const int got = spare.Take(1);
      if (got > 0) {
        borrowed_by_last = got;
        spare.Give(got);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
  });
  EXPECT_EQ(borrowed_by_last.load(), 1);
  EXPECT_EQ(spare.Take(10), 0);  // taken back at the end of the pool
}

TEST(Parallel, ExceptionOfTheLowestIndexIsRethrownAfterAll) {
  SpareThreads spare;
  spare.Give();
  std::atomic<int> ran{0};
  try {
    ParallelFor(10, 1, &spare, [&](std::size_t i) {
      ++ran;
      if (i == 3 || i == 7) throw std::runtime_error(std::to_string(i));
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "3");
  }
  EXPECT_EQ(ran.load(), 10);
  EXPECT_EQ(spare.Take(5), 1);
}

}  // namespace
}  // namespace crashlab::core
