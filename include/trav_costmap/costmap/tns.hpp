// The TNS baseline (Guan et al., "TNS: Terrain Traversability Mapping and Navigation System", RSS
// 2022), non-learned: a per-class score combined with geometric traversability from slope, step
// height and flatness against the robot's limits. Per cell of a LocalGrid:
//
//   step   = max(height difference of the cell, max |z̄_cell − z̄_neighbour| over its 8 neighbours)
//   lethal   if the class is impassable, or slope ≥ critical_slope, or step ≥ critical_step,
//            or flatness ≥ critical_flatness
//   t_geo  = 1 − (w_slope·slope/critical_slope + w_step·step/critical_step
//                 + w_flatness·flatness/critical_flatness)          (weights sum to 1)
//   t      = class_score[class] · t_geo
//
// It judges high grass by its geometry like every geometric method: grass that is tall against
// critical_step is lethal even though the vehicle can push through it. That is the baseline's known
// weakness the learned costmap addresses, kept here on purpose.
#pragma once

#include <array>

#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"

namespace trav_costmap {

struct TnsConfig {
  double critical_slope_deg = 30.0;  ///< steepest slope the robot can climb [deg]
  double critical_step = 0.15;       ///< highest step it can climb [m] (about the wheel radius)
  double critical_flatness = 0.10;   ///< roughest cell it can cross [m]
  double w_slope = 0.5, w_step = 0.3, w_flatness = 0.2;
  /// Per-class score in [0, 1] (semantic traversability); unknown class: geometry only.
  std::array<float, kNumSemanticClasses> class_score{1.0f, 1.0f, 1.0f, 0.9f, 0.7f, 0.8f, 0.0f,
                                                     0.0f, 0.0f, 0.0f, 1.0f};
  ClassMask lethal_classes = impassableClassesFromTable();

  /// @throw std::invalid_argument naming the parameter: non-positive critical values, negative
  ///        weights or weights not summing to 1, class scores outside [0, 1].
  void validate() const;
};

/// TNS traversability of every cell; cells without points unknown.
void computeTns(const LocalGrid& grid, const TnsConfig& config, TraversabilityGrid& out);

}  // namespace trav_costmap
