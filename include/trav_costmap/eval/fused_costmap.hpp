// Costmaps in the world frame for the evaluation: per-frame predictions fused into one world-aligned
// grid (the simulator's ground-truth geometry), and a grid planner over them.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "trav_costmap/costmap/traversability_grid.hpp"
#include "trav_costmap/costmap/world_costmap.hpp"

namespace trav_costmap::eval {

/// A world-aligned grid: cell (c, r) covers [x0 + c·res, x0 + (c+1)·res) × [y0 + r·res, …), row-major.
struct WorldGrid {
  int cols = 0, rows = 0;
  double resolution = 0.1, x0 = 0.0, y0 = 0.0;
  std::size_t size() const { return std::size_t(cols) * std::size_t(rows); }
  bool contains(int c, int r) const { return c >= 0 && r >= 0 && c < cols && r < rows; }
  /// Cell of a world point; false outside the grid.
  bool cellOf(double x, double y, int& c, int& r) const;
  Eigen::Vector2d centre(int c, int r) const { return {x0 + (c + 0.5) * resolution, y0 + (r + 0.5) * resolution}; }
};

/// Calls f(local index, world index) for each cell of `local` with a value (not NaN) whose centre,
/// placed by `world_from_level` (the robot's levelled pose), falls inside `world`.
template <typename F>
void forEachPlacedCell(const TraversabilityGrid& local, const WorldGrid& world, const Eigen::Isometry3d& world_from_level,
                       F&& f) {
  const GridGeometry& g = local.geometry();
  for (int iy = 0; iy < local.rows(); ++iy) {
    for (int ix = 0; ix < local.cols(); ++ix) {
      const std::size_t i = local.index(ix, iy);
      if (std::isnan(local.value(i))) continue;
      const Eigen::Vector3d p =
          world_from_level * Eigen::Vector3d(g.origin_x + (ix + 0.5) * g.resolution, g.origin_y + (iy + 0.5) * g.resolution, 0.0);
      int c, r;
      if (world.cellOf(p.x(), p.y(), c, r)) f(i, std::size_t(r) * world.cols + c);
    }
  }
}

/// Per-frame local costmaps fused into the world grid. Each world cell keeps the mean of every
/// prediction that fell on it (the costmap evaluation's fusion: a cell seen from many places and
/// distances is judged by all of them) and the latest one (what a planner on the current frame
/// sees). The latest map is the layer's own WorldCostmap, placed the same way, so the navigation
/// trials plan on what the costmap_2d layer would hold. Lethal cells enter as t = 0.
class FusedCostmap {
 public:
  explicit FusedCostmap(const WorldGrid& grid);
  /// Adds a local grid whose frame sits at `world_from_level` (the robot's levelled pose), seen at `stamp`.
  void add(const TraversabilityGrid& local, const Eigen::Isometry3d& world_from_level, double stamp = 0.0);
  const WorldGrid& grid() const { return grid_; }
  /// Mean traversability per cell; NaN where never observed.
  std::vector<float> mean() const;
  /// Latest traversability per cell; NaN where never observed, 0 where the latest was lethal.
  std::vector<float> latest() const;
  std::vector<std::uint8_t> latestLethal() const;
  /// The latest map itself (the layer's WorldCostmap).
  std::size_t observed() const;

 private:
  WorldGrid grid_;
  std::vector<double> sum_;
  std::vector<std::uint32_t> count_;
  WorldCostmap latest_;
};

struct PlannerConfig {
  double inscribed_radius = 0.6;    ///< [m] cells this close to a lethal cell are blocked (the Husky's circumscribed radius is 0.57 m)
  double inflation_radius = 1.0;    ///< [m] beyond inscribed, cost decays to 0 here
  double inflation_cost = 0.6;      ///< extra (1 − t) added next to the inscribed ring, decaying
  /// Cost per metre = 1 + cost_factor · (1 − t), like navfn's 50 + 3·cost. 5 for the calibrated t
  /// (its 5–7 times wider contrast than before made 15 detour far; the development study of
  /// results/experiments/2026-12-25_planner_for_the_calibrated_scale.md).
  double cost_factor = 5.0;
  /// t assumed for never-observed cells (navfn's allow_unknown): 0.8, between the calibrated t of
  /// easy ground (0.9–0.99) and of rough ground, so unseen ground is neither free nor a wall (the
  /// same study).
  double unknown_traversability = 0.8;
};

/// A* (8-connected, Euclidean heuristic, admissible) over a world costmap.
class GridPlanner {
 public:
  GridPlanner(const WorldGrid& grid, const PlannerConfig& config = {});
  /// Sets the map: traversability per cell (NaN unknown) and lethal flags (same size as the grid).
  /// Inflates the lethal cells. @throw std::invalid_argument for a size mismatch.
  void setMap(const std::vector<float>& traversability, const std::vector<std::uint8_t>& lethal);
  /// World path from start to goal (start and goal included), or empty when none exists. A start
  /// inside the inflated ring is allowed (the robot may already be there); the goal must be free.
  std::vector<Eigen::Vector2d> plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal);
  bool blocked(int c, int r) const { return cost_[std::size_t(r) * grid_.cols + c] < 0; }
  /// Cost per metre of a cell (negative: blocked).

 private:
  WorldGrid grid_;
  PlannerConfig config_;
  std::vector<float> cost_;
  std::vector<float> g_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint32_t> visit_;
  std::uint32_t stamp_ = 0;
};

/// Length of a polyline [m].
double pathLength(const std::vector<Eigen::Vector2d>& path);

}  // namespace trav_costmap::eval
