// The navigation experiments' upper bound: what the simulated vehicle can physically do, and a
// costmap made from the simulator's ground truth with those limits (the "oracle" method). A method's
// success beside the oracle's says how much of a failure belongs to the costmap (evaluation.md).
//
// The limits come from the vehicle's dynamics in the simulator (sim::VehicleConfig: the drive
// force per wheel, the longitudinal friction, the acceleration limit; sim::VehicleModel: the
// masses) and the simulator's rollover event (sim::EventConfig::rollover_deg). On a slope θ the
// four driven wheels must hold m·g·sin θ (+ m·a to accelerate) with at most
// min(μ_long·m·g·cos θ, 4·F_motor): friction or the motors, whichever gives out first.
#pragma once

#include <cstdint>
#include <vector>

#include "trav_costmap/eval/world_costmap.hpp"
#include "trav_costmap/sim/sim_config.hpp"
#include "trav_costmap/sim/vehicle_model.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::eval {

struct VehicleLimits {
  /// Steepest ground the vehicle climbs straight up at constant speed [deg] (acceleration 0).
  double climb_deg = 0.0;
  /// Steepest ground on which it can still accelerate uphill at its full acceleration limit [deg]:
  /// where it can start, stop and turn in place in any heading.
  double start_deg = 0.0;
  /// The simulator's rollover limit (roll or pitch) [deg].
  double rollover_deg = 0.0;
};

/// The limits of `vehicle` / `model` under `events`. @throw std::invalid_argument for non-positive
/// masses, forces, friction or rollover limit.
VehicleLimits vehicleLimits(const sim::VehicleConfig& vehicle, const sim::VehicleModel& model,
                            const sim::EventConfig& events);

/// The steepest terrain slope [deg] at points 0.1 m apart within `radius` of `p`.
double steepestSlopeNear(const sim::Terrain& terrain, const Eigen::Vector2d& p, double radius);

/// The steepest ground slope [deg] within `radius` of each cell centre of `grid` (terrain normals
/// sampled 0.1 m apart): the tilt a vehicle standing there can meet.
std::vector<float> groundSlopeDeg(const sim::Terrain& terrain, const WorldGrid& grid, double radius);

/// The oracle's costmap over `grid` (the ground truth's cells): lethal where the ground truth has a
/// solid obstacle or the slope exceeds the vehicle's climbing limit; elsewhere t = 1 − slope /
/// climb_deg, so that ground near the limit is dear and flat ground free.
struct OracleCostmap {
  std::vector<float> traversability;
  std::vector<std::uint8_t> lethal;
};
OracleCostmap oracleCostmap(const sim::GroundTruthGrid& gt, const std::vector<float>& slope_deg,
                            const VehicleLimits& limits);

}  // namespace trav_costmap::eval
