// The steepest slope the simulated vehicle climbs, measured in the simulator itself: an inclined
// plane (rising along +x) of one ground condition, the vehicle commanded straight uphill at a set
// speed, and a bisection on the plane's slope for the steepest one on which it still makes
// progress. Static bounds from friction alone (tan θ = μ) miss what binds first in the model: the
// load moving to the rear wheels on a slope (each wheel's drive force is the smaller of μ times its
// own load and the motor force), and in high grass the drag, which grows with speed.
//
// Only two ground conditions change the physics: high grass (drag on the chassis) and everything
// else (ground, trail and low grass differ in texture only; friction is one vehicle parameter).
// Stones are solid bumps on top of either and are not a ground condition of their own.
//
// Deterministic: a fresh Simulator per slope, no randomness (the camera is off). Bullet may differ
// in the last bits between CPUs, so a limit is only as exact as the bisection's step.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "trav_costmap/sim/sim_config.hpp"

namespace trav_costmap::sim {

/// A ground condition that changes the vehicle's physics.
enum class GroundCondition : std::uint8_t {
  kBare,       ///< ground, trail, low grass: friction only
  kHighGrass,  ///< the whole footprint in high grass: friction and the grass drag
};

/// "bare" / "high_grass".
std::string groundConditionName(GroundCondition condition);
/// @throw std::invalid_argument naming the accepted names.
GroundCondition parseGroundCondition(const std::string& name);
/// Comma-separated names, e.g. "bare,high_grass", in their order.
/// @throw std::invalid_argument like parseGroundCondition for any item, an empty one included.
std::vector<GroundCondition> parseGroundConditions(const std::string& names);

struct ClimbOptions {
  double speed = 0.8;              ///< commanded speed straight uphill [m/s] (the navigation trials' preset)
  double settle_s = 3.0;           ///< driving before the measuring window [s]
  double window_s = 3.0;           ///< the measuring window [s]
  /// Progress: the mean ground speed uphill over the window is at least this fraction of the
  /// commanded speed, and no 0.5 s part of the window moved downhill.
  double min_speed_fraction = 0.25;
  double max_deg = 45.0;           ///< upper end of the search [deg]
  double tolerance_deg = 0.25;     ///< bisection stops when the bracket is this narrow [deg]

  /// @throw std::invalid_argument naming the parameter.
  void validate() const;
};

/// One drive straight uphill at one slope.
struct SlopeRun {
  double slope_deg = 0.0;
  double mean_speed = 0.0;       ///< mean ground speed uphill over the window [m/s] (negative: sliding back)
  double slowest_speed = 0.0;    ///< the lowest 0.5 s mean of it within the window [m/s]
  double slip = 0.0;             ///< 1 − mean_speed / commanded speed (the wheels turn at the commanded speed)
  bool progress = false;         ///< met ClimbOptions' progress criterion (and no rollover, stayed on the plane)
};

/// The measured limit of one ground condition at one speed.
struct ClimbLimit {
  GroundCondition condition = GroundCondition::kBare;
  double speed = 0.0;            ///< commanded [m/s]
  /// The steepest slope that made progress [deg]: the true limit lies in [limit_deg, failed_deg].
  double limit_deg = 0.0;
  /// The gentlest slope that did not [deg]; equal to max_deg and `reached_max` true when even that made progress.
  double failed_deg = 0.0;
  bool reached_max = false;
  std::vector<SlopeRun> runs;    ///< every slope driven, in the order of the bisection
};

class World;

/// The plane the climbs are driven on: `length` [m] along x (from x = 0), 4 m wide (y from −2 to
/// 2), rising at `slope_deg` [deg] along +x; in high grass everywhere for kHighGrass.
World inclinedPlane(double length, double slope_deg, GroundCondition condition);

/// Drives the vehicle of `config` (its vehicle parameters, URDF, empty for the shipped one, and
/// physics rate; terrain, objects, camera and routes are ignored) straight up a plane of `slope_deg` [deg] of `condition`.
/// @throw std::invalid_argument for an invalid config or options, or a slope outside [0, 80] deg.
SlopeRun driveUphill(const SimConfig& config, GroundCondition condition, double slope_deg,
                     const ClimbOptions& options = {});

/// Bisection on the slope between 0 and options.max_deg (assumes that steeper never climbs
/// better). About 8 drives of settle_s + window_s each; milliseconds of physics per drive.
/// @throw std::invalid_argument like driveUphill.
ClimbLimit measureClimbLimit(const SimConfig& config, GroundCondition condition, const ClimbOptions& options = {});

/// measureClimbLimit, and besides each of `slopes` [deg] the bisection did not drive: `runs` holds
/// every slope driven once, sorted by slope (a table of speed and slip over the slope).
/// @throw std::invalid_argument like driveUphill, for a slope outside [0, 80] deg only once the
///        bisection has been driven.
ClimbLimit measureClimbTable(const SimConfig& config, GroundCondition condition, const ClimbOptions& options,
                             const std::vector<double>& slopes);

/// A set of climbing limits (trav_sim --climb): every condition at every speed, each as a
/// measureClimbTable with `slopes`.
struct ClimbSurvey {
  std::vector<GroundCondition> conditions{GroundCondition::kBare, GroundCondition::kHighGrass};
  std::vector<double> speeds{0.5, 0.8, 1.0};  ///< commanded speeds [m/s]
  std::vector<double> slopes;                 ///< slopes driven besides the bisection's [deg]
  ClimbOptions options;                       ///< the speed is replaced by each of `speeds`

  /// Every speed with the options, and every slope, so that nothing is driven before a bad value.
  /// @throw std::invalid_argument like ClimbOptions::validate, or for a slope outside [0, 80] deg.
  void validate() const;
};

/// Measures the survey, conditions in the outer loop and speeds in the inner, and hands each limit
/// to `each` as soon as it is measured (the whole survey takes seconds).
/// @throw std::invalid_argument like ClimbSurvey::validate, before anything is driven.
void measureClimbSurvey(const SimConfig& config, const ClimbSurvey& survey,
                        const std::function<void(const ClimbLimit&)>& each);

}  // namespace trav_costmap::sim
