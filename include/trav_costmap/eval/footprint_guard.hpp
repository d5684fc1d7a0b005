// The navigation trials' local check: before a velocity command is sent, the robot's footprint is
// rolled out along it over a short horizon and checked against the lethal cells of the method's own
// costmap, the way move_base's local planners score trajectories (base_local_planner's footprint
// cost). A command whose rollout touches a lethal cell is replaced by the closest one that does not;
// with none left the robot turns in place where that is clear, and otherwise stops.
//
// Why the trials need it (launch_docs/evaluation.md, "Collisions near obstacles"): the global path
// keeps the centre 0.6 m from lethal cells, but pure pursuit with a 1 m lookahead cuts the inside of
// every bend around an obstacle, and the path is re-planned every 0.5 s on a map that grows while
// the robot moves, so the centre can pass well inside that margin.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "trav_costmap/eval/fused_costmap.hpp"

namespace trav_costmap::eval {

struct FootprintGuardConfig {
  double half_length = 0.5;   ///< footprint half extent along x [m] (the Husky: 0.4935 plus margin)
  double half_width = 0.3;    ///< along y [m] (0.2855 plus margin)
  double horizon = 1.2;       ///< rollout length [s]
  double step = 0.1;          ///< rollout time step [s]
  int yaw_samples = 11;       ///< candidate yaw rates over [−max_yaw_rate, max_yaw_rate]
  double max_yaw_rate = 1.0;  ///< [rad/s]
};

class FootprintGuard {
 public:
  /// @throw std::invalid_argument for non-positive sizes, horizon or step, or yaw_samples < 2.
  FootprintGuard(const WorldGrid& grid, const FootprintGuardConfig& config = {});
  /// The lethal cells to avoid (size of the grid); kept until the next call.
  void setLethal(const std::vector<std::uint8_t>& lethal);
  /// True when the footprint at (position, yaw) covers no lethal cell.
  bool footprintClear(const Eigen::Vector2d& position, double yaw) const;
  /// True when the rollout of (v, ω) from (position, yaw) stays clear over the horizon.
  bool rolloutClear(const Eigen::Vector2d& position, double yaw, double v, double w) const;
  /// The command to send: `wanted` when its rollout is clear, else the clear candidate nearest to
  /// it (speeds wanted, half of it; the yaw-rate samples), else turning in place towards
  /// `wanted`'s side where that is clear, else (0, 0). `replaced()` tells whether it changed it.
  std::pair<double, double> command(const Eigen::Vector2d& position, double yaw, std::pair<double, double> wanted);
  bool replaced() const { return replaced_; }

 private:
  WorldGrid grid_;
  FootprintGuardConfig config_;
  std::vector<std::uint8_t> lethal_;
  std::vector<Eigen::Vector2d> samples_;  // footprint points in the robot frame, one cell apart
  bool replaced_ = false;
};

}  // namespace trav_costmap::eval
