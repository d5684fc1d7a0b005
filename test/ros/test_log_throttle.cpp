// LogThrottle: the layer's worker, costmap_2d's update thread and dynamic_reconfigure's share its
// throttles, so ready() must be safe from several threads at once (scripts/tsan.sh runs this under
// ThreadSanitizer, which reports any unguarded access).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "trav_costmap/ros/log_text.hpp"

using trav_costmap::ros_adapter::LogThrottle;

TEST(LogThrottle, PassesOnceAPeriodFromTheFirstCall) {
  LogThrottle t;
  EXPECT_TRUE(t.ready(3600.0));
  EXPECT_FALSE(t.ready(3600.0));
  EXPECT_TRUE(t.ready(0.0));  // a zero period passes every call
}

TEST(LogThrottle, OneOfManyConcurrentCallsPasses) {
  for (int round = 0; round < 20; ++round) {
    LogThrottle t;
    std::atomic<int> passed{0};
    std::atomic<bool> go{false};
    std::vector<std::thread> threads;
    for (int k = 0; k < 4; ++k) {
      threads.emplace_back([&] {
        while (!go) std::this_thread::yield();
        for (int i = 0; i < 2000; ++i) passed += t.ready(3600.0) ? 1 : 0;
      });
    }
    go = true;
    for (auto& th : threads) th.join();
    ASSERT_EQ(passed.load(), 1) << "round " << round;
  }
}
