// The engine's ThreadPool (src/nn/thread_pool.hpp): every task runs exactly once per run, for runs
// that follow each other at once (the workers still polling) and after pauses longer than the poll
// (the workers asleep on the condition variable, and woken to take part); a task's exception reaches the caller and the pool
// keeps working; parallelRanges covers [0, n) exactly.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../../src/nn/thread_pool.hpp"

using trav_costmap::nn::ThreadPool;
using trav_costmap::nn::parallelRanges;

TEST(ThreadPool, EveryTaskRunsOnceBackToBackAndAfterPauses) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    ASSERT_EQ(pool.size(), threads);
    std::vector<std::atomic<int>> hits(64);
    std::atomic<int> bad_worker{0};
    for (int run = 0; run < 600; ++run) {
      const int tasks = 1 + run % 64;
      for (auto& h : hits) h.store(0);
      auto fn = [&](int t, int w) {
        hits[static_cast<std::size_t>(t)].fetch_add(1);
        if (w < 0 || w >= threads) bad_worker.fetch_add(1);
      };
      pool.run(tasks, fn);
      for (int t = 0; t < 64; ++t) ASSERT_EQ(hits[static_cast<std::size_t>(t)].load(), t < tasks ? 1 : 0) << threads << " threads, run " << run;
      // Every 100th run after a pause past the workers' poll, so they sleep and must be woken.
      if (run % 100 == 99) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_EQ(bad_worker.load(), 0);
  }
}

TEST(ThreadPool, TheWorkersTakePartAfterBeingAsleep) {
  ThreadPool pool(3);
  for (int round = 0; round < 3; ++round) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the workers are asleep now
    std::vector<std::atomic<int>> by_worker(3);
    auto slow = [&](int, int w) {
      by_worker[static_cast<std::size_t>(w)].fetch_add(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    };
    pool.run(12, slow);
    int active = 0;
    for (auto& n : by_worker) active += n.load() > 0;
    EXPECT_GE(active, 2) << "round " << round << ": the workers were not woken";
  }
}

TEST(ThreadPool, ATasksExceptionReachesTheCallerAndThePoolGoesOn) {
  ThreadPool pool(2);
  auto throwing = [](int t, int) {
    if (t == 3) throw std::runtime_error("task 3 failed");
  };
  EXPECT_THROW(pool.run(8, throwing), std::runtime_error);
  std::atomic<int> sum{0};
  auto add = [&](int t, int) { sum.fetch_add(t); };
  pool.run(10, add);
  EXPECT_EQ(sum.load(), 45);
}

TEST(ThreadPool, ParallelRangesCoverEveryIndexOnce) {
  ThreadPool pool(3);
  for (int n : {1, 2, 7, 12, 13, 100}) {
    std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
    parallelRanges(&pool, n, [&](int a, int b, int) {
      for (int i = a; i < b; ++i) hits[static_cast<std::size_t>(i)].fetch_add(1);
    });
    for (int i = 0; i < n; ++i) EXPECT_EQ(hits[static_cast<std::size_t>(i)].load(), 1) << "n " << n << ", index " << i;
  }
}
