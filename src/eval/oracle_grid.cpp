#include "trav_costmap/eval/oracle_grid.hpp"

#include "trav_costmap/eval/experiments.hpp"

namespace trav_costmap::eval {

WorldOracle worldOracle(const sim::SimConfig& config, const sim::World& world, const sim::VehicleModel& vehicle) {
  const sim::GroundTruthGrid gt = sim::groundTruthGrid(world);
  WorldOracle o;
  o.grid = worldGridOf(gt);
  o.costmap = oracleCostmap(gt, groundSlopeDeg(world.terrain(), o.grid, kOracleSlopeRadius),
                            vehicleLimits(config.vehicle, vehicle, config.events));
  return o;
}

TraversabilityGrid oracleTraversabilityGrid(const WorldOracle& oracle) {
  const WorldGrid& w = oracle.grid;
  GridGeometry g;
  g.resolution = w.resolution;
  g.size_x = w.cols * w.resolution;
  g.size_y = w.rows * w.resolution;
  g.origin_x = w.x0;
  g.origin_y = w.y0;
  TraversabilityGrid grid(g);
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (oracle.costmap.lethal[i]) grid.setLethal(i);
    else grid.set(i, oracle.costmap.traversability[i]);
  }
  return grid;
}

}  // namespace trav_costmap::eval
