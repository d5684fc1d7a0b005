// Driving a Simulator along one of its scene's routes (trav_sim's recordings): the robot placed on
// the route's start and the route followed by pure pursuit to its end, optionally with a seeded
// DriveVariation for training data; and the real-time benchmark, a fixed drive timed on the wall
// clock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "trav_costmap/sim/route.hpp"
#include "trav_costmap/sim/sim_config.hpp"
#include "trav_costmap/sim/simulator.hpp"

namespace trav_costmap::sim {

/// Places the robot on `route`'s first waypoint in `sim`'s world, facing the second (where the route
/// has one), and returns the route's follower at its speed and lookahead, turning at most at the
/// vehicle's max_yaw_rate. Follow-trail routes start at the trail point nearest the config's start.
/// @throw std::invalid_argument like routeWaypoints and PurePursuit.
PurePursuit startOnRoute(Simulator& sim, const RouteConfig& route);

/// Why driveRoute stopped.
enum class DriveEnd : std::uint8_t {
  kRouteDone,  ///< the follower reached the route's end
  kDuration,   ///< the simulated time ran out
  kLeftMap,    ///< the robot drove off the map
};

/// Follows the route of `follower` until its end, `duration` [s] of simulated time, or the robot
/// leaves the map. With a `variation` (may be null) the cruise speed follows it, and its sharp
/// turns are added to the follower's yaw rate only while it drives forward (not while it turns in
/// place or has stopped at the end). `on_second` (may be empty) is called after the first step and
/// then once per simulated second, with the robot's state before that step (progress reports).
DriveEnd driveRoute(Simulator& sim, PurePursuit& follower, DriveVariation* variation, double duration,
                    const std::function<void(const VehicleState&)>& on_second = {});

/// One timed drive of the real-time benchmark.
struct BenchmarkRun {
  double sim_seconds = 0.0;   ///< simulated time driven [s]
  double wall_seconds = 0.0;  ///< wall-clock time it took [s], the scene's generation not included
  std::uint64_t frames = 0;   ///< camera frames rendered
  std::size_t points = 0;     ///< points in all those frames' clouds

  double realTimeFactor() const { return sim_seconds / wall_seconds; }
  double pointsPerFrame() const { return frames ? double(points) / double(frames) : 0.0; }
};

/// The benchmark's scene: the forest preset, seed 1, `override_file` (may be empty) over it, the
/// camera at `width` x `height` and 10 Hz, physics and IMU at 200 Hz.
/// @throw std::invalid_argument like loadSimConfig and SimConfig::validate.
SimConfig benchmarkConfig(const std::string& override_file, const std::string& data_dir, int width, int height);

/// Drives `config`'s route "loop" by pure pursuit from the config's start pose for `seconds` of
/// simulated time, timed on the wall clock.
/// @throw std::out_of_range when the config has no route "loop"; std::invalid_argument like Simulator.
BenchmarkRun runBenchmark(const SimConfig& config, double seconds);

}  // namespace trav_costmap::sim
