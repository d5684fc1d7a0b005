// Timing helpers of the benchmark programs.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace trav_costmap::bench {

/// Median wall time of `repeats` calls of f [ms].
template <typename F>
double medianMs(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace trav_costmap::bench
