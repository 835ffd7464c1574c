// src/remesh/parallel.h: the calling thread is one of the threads, every
// index is visited once whatever the thread count, and an exception in any
// thread reaches the caller after every thread has finished.
#include "../../src/remesh/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace tetratree::detail {
namespace {

TEST(Parallel, RunThreadsRunsTheCallerAndThreadsMinusOneMore) {
  for (int threads : {1, 2, 3, 5}) {
    std::mutex m;
    std::vector<std::thread::id> ids;
    run_threads(threads, [&] {
      std::lock_guard<std::mutex> lock(m);
      ids.push_back(std::this_thread::get_id());
    });
    ASSERT_EQ(ids.size(), static_cast<std::size_t>(threads));
    EXPECT_EQ(std::set<std::thread::id>(ids.begin(), ids.end()).size(), ids.size());
    EXPECT_EQ(std::count(ids.begin(), ids.end(), std::this_thread::get_id()), 1) << threads << " threads";
  }
}

TEST(Parallel, ParallelForVisitsEveryIndexOnce) {
  for (int threads : {1, 2, 4})
    for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(100000)}) {
      std::vector<std::atomic<int>> seen(n);
      parallel_for(threads, n, [&](std::size_t i) { ++seen[i]; });
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(seen[i].load(), 1) << i << " of " << n << ", " << threads << " threads";
    }
}

TEST(Parallel, AnExceptionReachesTheCallerAfterEveryThreadFinished) {
  for (int threads : {1, 2, 3}) {
    std::atomic<int> finished{0};
    std::atomic<int> started{0};
    auto f = [&] {
      // The last thread to start throws; the others finish their work.
      if (++started == threads) throw std::runtime_error("boom");
      ++finished;
    };
    EXPECT_THROW(run_threads(threads, f), std::runtime_error) << threads << " threads";
    EXPECT_EQ(finished.load(), threads - 1);
  }
  // And from inside a parallel loop, whichever thread meets the failing
  // index: the caller gets the exception once every thread is done.
  std::atomic<std::size_t> visited{0};
  EXPECT_THROW(parallel_for(2, 50000,
                            [&](std::size_t i) {
                              ++visited;
                              if (i == 0) throw std::runtime_error("first");
                            }),
               std::runtime_error);
  EXPECT_GE(visited.load(), 1u);
}

TEST(Parallel, SideBySideRunsEveryTask) {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> a{0}, b{0}, c{0};
    side_by_side(threads, [&] { ++a; }, [&] { ++b; }, [&] { ++c; });
    EXPECT_EQ(a + b + c, 3);
    EXPECT_EQ(a * b * c, 1);
  }
}

}  // namespace
}  // namespace tetratree::detail
