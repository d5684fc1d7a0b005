// TraversabilityGrid: the output of every costmap method (ours, TNS, HDIF): per cell a
// traversability t ∈ [0, 1] (1 = easy), or unknown, or lethal (an impassable class), on the same
// geometry as the LocalGrid it came from. Plus its conversion to costmap_2d values and a picture.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/costmap/cost_conversion.hpp"

namespace trav_costmap {

class TraversabilityGrid {
 public:
  TraversabilityGrid() : TraversabilityGrid(GridGeometry{}) {}
  /// All cells unknown. @throw std::invalid_argument for an invalid geometry.
  explicit TraversabilityGrid(const GridGeometry& geometry);

  const GridGeometry& geometry() const { return geometry_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  std::size_t numCells() const { return values_.size(); }
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * cols_ + ix; }

  /// Traversability of a cell: NaN when unknown, 0 when lethal.
  float value(std::size_t i) const { return values_[i]; }
  cost::CellState state(std::size_t i) const { return static_cast<cost::CellState>(states_[i]); }
  void set(std::size_t i, float t) {
    values_[i] = t;
    states_[i] = static_cast<std::uint8_t>(cost::CellState::kTraversable);
  }
  void setLethal(std::size_t i) {
    values_[i] = 0.0f;
    states_[i] = static_cast<std::uint8_t>(cost::CellState::kLethal);
  }
  void setUnknown(std::size_t i);
  void clear();

  std::size_t numKnown() const;
  std::size_t numLethal() const;

  /// costmap_2d costs, row-major like the grid (see cost::toCostmapCost).
  std::vector<std::uint8_t> toCostmapCosts(float lethal_threshold = 0.0f) const;
  /// nav_msgs/OccupancyGrid data, 0–100 and −1 (see cost::toOccupancy).
  std::vector<std::int8_t> toOccupancy(float lethal_threshold = 0.0f) const;

 private:
  GridGeometry geometry_;
  int cols_ = 0, rows_ = 0;
  std::vector<float> values_;
  std::vector<std::uint8_t> states_;
};

struct CostmapImageConfig {
  int pixels_per_cell = 4;
  bool transparent_unknown = false;  ///< RGBA with unknown cells transparent, else grey
  std::string title;                 ///< drawn above the map when not empty
};

/// The paper's rainbow colour map: red = 0 (impassable) through yellow, green, blue to purple = 1.
cv::Vec3b rainbowColor(float traversability);

/// Lethal cells' colour (BGR) in the pictures: black, apart from the rainbow, so that a lethal cell
/// never looks like traversable ground at t = 0 (red), which the planner may still cross.
inline const cv::Vec3b kLethalBgr(0, 0, 0);

/// Robot-centred picture (x up, y left, like the grid pictures): traversable cells in the rainbow
/// of their t, lethal cells black (kLethalBgr), unknown cells grey (or transparent).
cv::Mat renderTraversability(const TraversabilityGrid& grid, const CostmapImageConfig& config = {});

/// @throw std::runtime_error naming the path when writing fails.
void writeTraversabilityPng(const TraversabilityGrid& grid, const std::string& path,
                            const CostmapImageConfig& config = {});

}  // namespace trav_costmap
