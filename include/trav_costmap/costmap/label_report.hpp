// A costmap read back against the labels of the cloud it came from: per label id, the cells where
// that label holds most of the points, how many of them the costmap made lethal, and their mean t.
// For checking a costmap of real data class by class (launch_docs/real_robot.md): "are the trees
// lethal, is the concrete cheap?", with the data set's own labels even where the pipeline saw
// other classes (a label map that relabels obstacles as grass, to test the geometric safety net).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "trav_costmap/core/point_types.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"

namespace trav_costmap {

struct LabelCells {
  std::uint32_t label = 0;
  std::size_t cells = 0;    ///< cells of the grid where this label has most points (ties: the lower id)
  std::size_t known = 0;    ///< of them, the costmap's known cells (traversable or lethal)
  std::size_t lethal = 0;   ///< of them, lethal
  double mean_t = 0.0;      ///< mean t over the known ones (lethal as 0); NaN when none is known
  double lethalShare() const { return known ? double(lethal) / double(known) : 0.0; }
};

/// Per label id of `cloud` (its points in the grid's frame: the robot frame the costmap was
/// computed in), ascending by id, ids with no cell left out. Points outside the grid, above `max_z`
/// (the pipeline's max_height: what it dropped), or not finite are ignored; a cell needs
/// `min_points` points to count.
std::vector<LabelCells> costmapByLabel(const SemanticCloud& cloud, const TraversabilityGrid& costmap,
                                       std::size_t min_points = 1,
                                       double max_z = std::numeric_limits<double>::infinity());

}  // namespace trav_costmap
