// WorldCostmap: per-frame traversability grids kept in a world-aligned grid (fixed or rolling), the
// ROS-free core of the costmap_2d layer and of the evaluation's navigation, so what is evaluated is
// what ships.
//
// Each cell stores the traversability t as a float (so a changed lethal threshold applies to every
// cell at once), its state (unknown, traversable, lethal) and the time it was last observed. A frame
// overwrites the cells it observed and leaves the others as they were, the way costmap_2d's obstacle
// layer keeps its marks, because a camera sees a frustum, not the whole window. Unknown cells are
// never written into the costs below (see combineInto), whatever `track_unknown` says.
//
// Geometry follows costmap_2d: cell (i, j) covers [ox + i·res, ox + (i+1)·res) × [oy + j·res, …),
// row-major with i fastest; bounds are half-open cell ranges [min, max).
//
// Not thread-safe: the owner serialises access (the layer under its costmap mutex).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "trav_costmap/costmap/cost_conversion.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"

namespace trav_costmap {

/// How a layer's costs combine with the costs of the layers below it (costmap_2d's
/// `combination_method`: 0 overwrite, 1 maximum, 99 nothing).
enum class Combination : int { kOverwrite = 0, kMaximum = 1, kNothing = 99 };

/// @throw std::invalid_argument naming the accepted values for any other integer.
Combination combinationFromInt(int value);
/// "overwrite", "max" / "maximum", "nothing" (case-sensitive).
/// @throw std::invalid_argument naming the accepted values.
Combination combinationFromName(const std::string& name);
const char* combinationName(Combination combination);

/// A half-open range of cells [min_i, max_i) × [min_j, max_j); empty when min ≥ max.
struct CellBounds {
  int min_i = 0, min_j = 0, max_i = 0, max_j = 0;
  bool empty() const { return min_i >= max_i || min_j >= max_j; }
  /// Grows the range to hold cell (i, j).
  void include(int i, int j);
  void merge(const CellBounds& other);
};

class WorldCostmap {
 public:
  /// An empty grid (no cells): every operation is a no-op, as for a costmap not sized yet.
  WorldCostmap() = default;
  /// All cells unknown. @throw std::invalid_argument for a zero size or a resolution ≤ 0.
  WorldCostmap(unsigned cols, unsigned rows, double resolution, double origin_x, double origin_y);

  unsigned cols() const { return cols_; }
  unsigned rows() const { return rows_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  std::size_t numCells() const { return values_.size(); }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * cols_ + static_cast<std::size_t>(i); }
  CellBounds all() const { return {0, 0, static_cast<int>(cols_), static_cast<int>(rows_)}; }
  /// Cell holding a world point; false (and i, j unchanged) outside the grid.
  bool worldToCell(double x, double y, int& i, int& j) const;
  Eigen::Vector2d cellCentre(int i, int j) const;

  cost::CellState state(std::size_t k) const { return static_cast<cost::CellState>(states_[k]); }
  /// NaN when unknown, 0 when lethal.
  float value(std::size_t k) const { return values_[k]; }
  /// Time [s] the cell was last observed (or cleared by the footprint); 0 when unknown.
  double observedAt(std::size_t k) const { return observed_at_[k]; }
  std::size_t numKnown() const;

  /// Writes the known cells of `frame`, whose grid frame sits at `world_from_grid` (a levelled pose:
  /// only its heading and position are used). Each world cell takes the frame cell under its centre.
  /// A known frame cell whose t is not finite is written as lethal, so that no known cell of this
  /// costmap is without a number. Returns the cells written.
  CellBounds place(const TraversabilityGrid& frame, const Eigen::Isometry3d& world_from_grid, double stamp);

  /// Cells last observed before `now − decay_time` become unknown (decay_time ≤ 0: nothing happens).
  CellBounds decay(double now, double decay_time);

  /// costmap_2d's CostmapLayer::clearArea, cell for cell: cells strictly inside (start, end) are kept
  /// and the others become unknown; `invert` clears the inside instead.
  CellBounds clearArea(int start_i, int start_j, int end_i, int end_j, bool invert);

  /// Footprint clearing: of the cells whose centre lies inside the convex polygon (world x, y), or that
  /// its outline crosses, those that would render unknown or lethal at `lethal_threshold` (unknown,
  /// lethal, or t below the threshold) become traversable with t = 1, observed at `stamp`: the robot
  /// stands on them, so they are neither unseen nor an obstacle. Cells with an observed traversability
  /// at or above the threshold keep it (a rough patch stays rough after the robot has crossed it).
  CellBounds clearPolygon(const std::vector<Eigen::Vector2d>& polygon, double stamp, float lethal_threshold = 0.0f);

  /// Every cell unknown.
  void clear();

  /// Moves the origin by whole cells towards (new_origin_x, new_origin_y), as Costmap2D::updateOrigin
  /// does: the overlap keeps its content at its world place, cells new to the window are unknown.
  /// In place: no allocation.
  void moveOrigin(double new_origin_x, double new_origin_y);

  /// The costmap_2d cost of a cell (cost::toCostmapCost with `lethal_threshold`); an unknown cell is
  /// NO_INFORMATION, or FREE_SPACE when `track_unknown` is false.
  std::uint8_t cost(std::size_t k, float lethal_threshold, bool track_unknown = true) const;

  /// Writes this costmap's costs into `costs` (an array of the same geometry) within `bounds`.
  void renderCosts(std::uint8_t* costs, const CellBounds& bounds, float lethal_threshold, bool track_unknown) const;

  /// Combines this costmap's known cells into `master` (an array of the same geometry) within
  /// `bounds`, as costmap_2d's CostmapLayer does: overwrite writes every known cell; maximum keeps
  /// the higher cost and replaces NO_INFORMATION; nothing leaves `master` alone. Unknown cells never
  /// change `master`.
  void combineInto(std::uint8_t* master, const CellBounds& bounds, Combination combination,
                   float lethal_threshold) const;

 private:
  void setUnknown(std::size_t k);
  CellBounds clip(const CellBounds& b) const;
  /// The cells (clipped to the grid) of the bounding box of some world points.
  CellBounds cellsUnder(const std::vector<Eigen::Vector2d>& points) const;
  void shiftRows(int di, int dj);

  unsigned cols_ = 0, rows_ = 0;
  double resolution_ = 0.1, origin_x_ = 0.0, origin_y_ = 0.0;
  std::vector<float> values_;
  std::vector<std::uint8_t> states_;
  std::vector<double> observed_at_;
};

}  // namespace trav_costmap
