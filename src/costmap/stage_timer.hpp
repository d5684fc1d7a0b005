// Wall time of a pipeline stage. Internal header of the costmap part.
#pragma once

#include <chrono>

namespace trav_costmap::detail {

using Clock = std::chrono::steady_clock;

/// Milliseconds since t0.
inline double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace trav_costmap::detail
