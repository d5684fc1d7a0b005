// The navigation experiments' upper bound: what the simulated vehicle can physically do, and a
// costmap made from the simulator's ground truth with those limits (the "oracle" method). A method's
// success beside the oracle's says how much of a failure belongs to the costmap (evaluation.md).
//
// The climbing limits are measured in the simulator itself (sim::measureClimbLimit): the vehicle
// driven straight up an inclined plane of bare ground and of high grass at the navigation speed,
// bisecting on the slope. They are below the static bound from friction (tan θ = μ), because on a
// slope the load moves to the rear wheels and the front wheels' grip gives out first, and in high
// grass far below it, because the drag takes most of the motors' force. The start limit and the
// static bound come from the vehicle's parameters (sim::VehicleConfig: the drive force per wheel,
// the longitudinal friction, the acceleration limit; sim::VehicleModel: the masses): on a slope θ
// the four driven wheels must hold m·g·sin θ (+ m·a to accelerate) with at most
// min(μ_long·m·g·cos θ, 4·F_motor). The rollover limit is the simulator's event
// (sim::EventConfig::rollover_deg).
#pragma once

#include <cstdint>
#include <vector>

#include "trav_costmap/eval/fused_costmap.hpp"
#include "trav_costmap/sim/climb.hpp"
#include "trav_costmap/sim/sim_config.hpp"
#include "trav_costmap/sim/vehicle_model.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::eval {

struct VehicleLimits {
  /// Steepest ground without high grass (ground, trail, low grass, stones) the vehicle climbs
  /// straight up at the navigation speed [deg], measured (sim::measureClimbLimit, kBare).
  double climb_deg = 0.0;
  /// Steepest ground on which it can still accelerate uphill at its full acceleration limit [deg]:
  /// where it can start, stop and turn in place in any heading (static, from friction and motors).
  double start_deg = 0.0;
  /// The simulator's rollover limit (roll or pitch) [deg].
  double rollover_deg = 0.0;
  /// The same as climb_deg in high grass [deg], measured (kHighGrass); 0: as climb_deg (limits
  /// assembled by hand, e.g. the trial draw's).
  double climb_grass_deg = 0.0;
  /// The static bound from friction and motors alone, at constant speed [deg]: m·g·sin θ ≤
  /// min(μ·m·g·cos θ, 4·F_motor). Both measured limits lie below it; for reference only.
  double static_climb_deg = 0.0;

  /// The climbing limit of ground with or without high grass [deg].
  double climbDeg(bool high_grass) const {
    return high_grass && climb_grass_deg > 0.0 ? climb_grass_deg : climb_deg;
  }
};

/// The limits of `vehicle` / `model` under `events`. The climbing limits are measured in the
/// simulator on the vehicle of `vehicle` (its URDF, the default 200 Hz physics) with `climb`'s speed
/// (default 0.8 m/s, the navigation trials' preset speed), windows and bisection step; progress
/// means moving faster than the stuck rule of `events` (stuck_distance in stuck_time: 0.2 m in 5 s,
/// 0.04 m/s), which replaces climb.min_speed_fraction: on steeper ground a trial ends "stuck".
/// Measured once per distinct (vehicle, options) in the process and cached (about 0.3 s for both
/// conditions; thread-safe).
/// @throw std::invalid_argument for non-positive masses, forces, friction, rollover limit or stuck
/// rule, or invalid climb options.
VehicleLimits vehicleLimits(const sim::VehicleConfig& vehicle, const sim::VehicleModel& model,
                            const sim::EventConfig& events, const sim::ClimbOptions& climb = {});

/// The steepest terrain slope [deg] at points 0.1 m apart within `radius` of `p`.
double steepestSlopeNear(const sim::Terrain& terrain, const Eigen::Vector2d& p, double radius);

/// The steepest ground slope [deg] within `radius` of each cell centre of `grid` (terrain normals
/// sampled 0.1 m apart): the tilt a vehicle standing there can meet.
std::vector<float> groundSlopeDeg(const sim::Terrain& terrain, const WorldGrid& grid, double radius);

/// The oracle's costmap over `grid` (the ground truth's cells): lethal where the ground truth has a
/// solid obstacle or the slope exceeds the vehicle's climbing limit on that cell's ground
/// (VehicleLimits::climbDeg: the high-grass limit where the ground truth has high grass within
/// `grass_radius` [m] of the cell's centre, since the drag acts as soon as part of the footprint is
/// in grass; the bare-ground one elsewhere); elsewhere t = 1 − slope / that limit, so that ground
/// near the limit is dear and flat ground free. The default radius is the slope sampler's 0.3 m.
struct OracleCostmap {
  std::vector<float> traversability;
  std::vector<std::uint8_t> lethal;
};
OracleCostmap oracleCostmap(const sim::GroundTruthGrid& gt, const std::vector<float>& slope_deg,
                            const VehicleLimits& limits, double grass_radius = 0.3);

}  // namespace trav_costmap::eval
