// The oracle's costmap of a whole simulated world, in one piece: what the internal navigator's
// oracle plans on (runTrial), and what oracle_grid_node hands move_base's traversability layers as
// a trav_costmap/TraversabilityMap, so that both navigators run the same upper bound
// (launch_docs/evaluation.md, "The oracle").
#pragma once

#include "trav_costmap/costmap/traversability_grid.hpp"
#include "trav_costmap/eval/oracle.hpp"
#include "trav_costmap/eval/fused_costmap.hpp"
#include "trav_costmap/sim/sim_config.hpp"
#include "trav_costmap/sim/vehicle_model.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::eval {

/// The oracle judges a cell by the steepest ground its wheels can meet there: within about half
/// the Husky's track (0.55 m) of the cell centre [m].
inline constexpr double kOracleSlopeRadius = 0.3;

struct WorldOracle {
  WorldGrid grid;          ///< the ground truth's cells, world-aligned
  OracleCostmap costmap;   ///< per cell of `grid`
};

/// The oracle of `world` for the vehicle of `config` (its dynamics and rollover event) and `vehicle`
/// (its masses): the ground truth's obstacles, the slopes within kOracleSlopeRadius of each cell and
/// vehicleLimits().
WorldOracle worldOracle(const sim::SimConfig& config, const sim::World& world, const sim::VehicleModel& vehicle);

/// The same cells as a TraversabilityGrid whose frame is the world's: its corner (origin_x,
/// origin_y) is the world grid's corner, every cell known, lethal cells lethal.
TraversabilityGrid oracleTraversabilityGrid(const WorldOracle& oracle);

}  // namespace trav_costmap::eval
