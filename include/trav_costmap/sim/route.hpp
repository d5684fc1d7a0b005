// Driving along routes: pure pursuit over waypoints at a set speed, and the scripted routes of a
// scene (its YAML `routes:`; a route with follow_trail drives the scene's trail).
#pragma once

#include <cstdint>
#include <string>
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
  /// Changes the cruise speed from the next command on. @throw std::invalid_argument unless > 0.
  void setSpeed(double speed);
  double speed() const { return speed_; }

 private:
  std::vector<Eigen::Vector2d> wp_;
  double speed_, lookahead_, max_w_;
  std::size_t seg_ = 0;
  bool done_ = false;
};

/// Seeded variation of a drive for training data: the cruise speed jumps to a new value drawn
/// uniformly from [min_speed, max_speed] every hold_min..hold_max seconds, and sharp turns (a
/// yaw-rate pulse of turn_yaw_rate_min..turn_yaw_rate_max rad/s, either sign, for
/// turn_duration_min..turn_duration_max s) start at random times, turns_per_minute on average;
/// the route follower steers back afterwards.
struct DriveVariationConfig {
  double min_speed = 0.2;          ///< [m/s]
  double max_speed = 1.0;          ///< [m/s]
  double hold_min = 2.0;           ///< shortest time at one speed [s]
  double hold_max = 6.0;           ///< longest time at one speed [s]
  double turns_per_minute = 6.0;   ///< mean rate of sharp turns; 0: none
  double turn_yaw_rate_min = 1.0;  ///< [rad/s]
  double turn_yaw_rate_max = 2.0;  ///< [rad/s] (clamped to the vehicle's limit by the simulator)
  double turn_duration_min = 0.3;  ///< [s]
  double turn_duration_max = 0.6;  ///< [s]

  /// @throw std::invalid_argument naming the first impossible field.
  void validate() const;
};

/// A speed range "LO:HI" [m/s] (trav_sim --vary-speed) as a DriveVariationConfig, its other fields
/// at their defaults. @throw std::invalid_argument naming --vary-speed for text that is not two
/// numbers around a colon, or unless 0 < LO <= HI <= `max_speed` (the vehicle's).
DriveVariationConfig parseSpeedRange(const std::string& text, double max_speed);

/// The seed of a route's drive variation: `scene_seed` mixed with a hash of the route's name (FNV-1a's
/// steps, a non-standard offset basis), so that each route of one seed gets its own variation.
std::uint64_t driveVariationSeed(std::uint64_t scene_seed, const std::string& route);

class DriveVariation {
 public:
  /// @throw std::invalid_argument for an invalid config.
  DriveVariation(const DriveVariationConfig& config, std::uint64_t seed);
  /// The cruise speed at simulated time t [s]; t must not decrease between calls.
  double speed(double t);
  /// The yaw-rate added to the follower's command at time t [rad/s] (0 outside a sharp turn).
  double turnRate(double t);

 private:
  DriveVariationConfig cfg_;
  std::uint64_t state_;
  double speed_ = 0, next_change_ = 0;
  double turn_start_ = 0, turn_end_ = 0, turn_rate_ = 0;
  double uniform(double lo, double hi);
  void scheduleTurn(double after);
};

/// The waypoints of `route` in `world` (the trail's centre line for follow_trail routes, from the
/// trail point nearest `start` onward). @throw std::invalid_argument when there are none.
std::vector<Eigen::Vector2d> routeWaypoints(const RouteConfig& route, const World& world, const Eigen::Vector2d& start);

}  // namespace trav_costmap::sim
