// Driving along routes: pure pursuit over waypoints at a set speed, and the scripted routes of a
// scene (its YAML `routes:`; a route with follow_trail drives the scene's trail).
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "trav_costmap/sim/sim_config.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::sim {

class PurePursuit {
 public:
  /// @throw std::invalid_argument for no waypoints, speed <= 0 or lookahead <= 0.
  PurePursuit(std::vector<Eigen::Vector2d> waypoints, double speed, double lookahead, double max_yaw_rate = 2.0);

  /// (v [m/s], ω [rad/s]) for the robot at `position` with heading `yaw` [rad]. Turns in place
  /// when the target lies more than 60° off the heading; stops at the last waypoint.
  std::pair<double, double> command(const Eigen::Vector2d& position, double yaw);
  bool done() const { return done_; }
  /// Index of the waypoint segment being followed.
  std::size_t segment() const { return seg_; }
  const std::vector<Eigen::Vector2d>& waypoints() const { return wp_; }
  /// Length of the whole route [m].
  double length() const;

 private:
  std::vector<Eigen::Vector2d> wp_;
  double speed_, lookahead_, max_w_;
  std::size_t seg_ = 0;
  bool done_ = false;
};

/// The waypoints of `route` in `world` (the trail's centre line for follow_trail routes, from the
/// trail point nearest `start` onward). @throw std::invalid_argument when there are none.
std::vector<Eigen::Vector2d> routeWaypoints(const RouteConfig& route, const World& world, const Eigen::Vector2d& start);

}  // namespace trav_costmap::sim
