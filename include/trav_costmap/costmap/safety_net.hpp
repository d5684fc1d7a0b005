// The geometric safety net: cells that rise above a neighbour by more than the vehicle can climb,
// and cells whose points stand from the ground up past the vehicle's height (the column rule,
// below), are lethal whatever their class and whatever the method predicted
// (launch_docs/method.md §8a). It catches obstacles the semantics miss: a rock that the segmentation
// calls ground is still a 0.4 m step. Applied by CostmapPipeline after the method, on by default.
//
// Per known cell i (at least min_points points), with z̄ the mean point height and d_ij the distance
// between cell centres:
//
//   step_i = max over the known cells j within reach of (z̄_i − z̄_j − d_ij · tan(slope))
//   lethal   if step_i > max_step and the cell's class is not pushable
//
// With cell_height_difference, step_i is also at least h_i, the height difference of the cell's own
// points (grid_features.hpp). It is off by default: h is the spread of the points, which grows with
// the sensor's range noise (a depth camera's σ is about 0.08 m at 4 m); on the development seeds
// the term cost traversable cells about as much as it gave obstacle cells, nearly all of it beyond
// 4 m (launch_docs/method.md §8a).
//
// "Within reach" is the square of cells up to `reach` metres away along x and y (0.1 m: the 8
// neighbours). A longer reach sees the middle of an obstacle, not only its rim: the top of a 0.4 m
// rock is flat, but it is still 0.4 m above the ground 0.3 m away. The slope allowance takes off
// the rise a climbable slope explains over that distance, so a hillside is not a step.
//
// Only the upper side of a step is marked (z̄_i − z̄_j is signed), so the ground beside a rock keeps
// its prediction and obstacles do not grow by a cell; a drop-off marks its upper edge.
//
// The top of an obstacle: a step marks only the rim of a rock or a bush, since the cells inside rise
// little over each other. From each step the net therefore follows the obstacle's top across the
// 8-neighbours: a cell k within top_reach of the step's foot f (the cell j it rose over) is lethal
// too when
//
//   z̄_k − z̄_f − d_kf · tan(top_slope) > max_step
//
// and the search goes on from k with the same foot. Cells of top_min_points points are followed
// (default 1: a cell next to a step and as high is the obstacle's, not a stray return), pushable
// classes are not. The top slope keeps a hillside from being followed uphill from a false step.
//
// max_step is derived from the vehicle: the smaller of its wheel radius (a wheel cannot roll onto a
// step higher than its axle) and its ground clearance (a higher step between the axles hits the
// belly). The Husky-like vehicle of urdf/husky_like.urdf has a 0.1651 m wheel radius and a 0.132 m
// clearance, hence 0.13 m; sim::VehicleModel::climbableStep() computes it from a URDF.
//
// Pushable classes (high grass by default) are tall and porous: their points spread over the grass
// height, which is not a step the wheels must climb. They keep the method's prediction; a rock that
// the segmentation labels high grass is therefore not caught (the net's known gap).
//
// The column rule: vertical structure that the step rule misses (a trunk seen by a sparse lidar has
// too few points per cell, or neighbours as high as itself). The grid gives each cell its ground g,
// its lowest point zmin and the top of its stack, the points above zmin without a vertical gap
// wider than stack_max_gap (grid_features.hpp, "Vertical structure"). A cell with at least
// column_min_points points is lethal, whatever its class unless pushable, when
//
//   zmin − g ≤ column_base   and   stack_top − g ≥ column_height
//
// its points stand from near the ground up past the vehicle's height: a trunk, a pole, a wall.
// column_height (0.6 m) is the vehicle's height: the Husky-like vehicle's highest part, its camera,
// is about 0.56 m above the ground (urdf/husky_like.urdf: base_link 0.132 m above the ground, the
// camera 0.42 m above base_link); what stands higher in its way hits it. column_base (0.3 m) allows
// for a trunk's foot hidden by grass or between two lidar rings. column_min_points is 2, not the
// step rule's 3: a column needs two points by its geometry, so one stray return cannot make one,
// and a sparse lidar gives a trunk one point per ring; an accumulated map's cloud (one point per
// 0.1 m leaf) gives a 0.6 m column six or more. Overhangs (canopy the vehicle passes under, with
// free space below it) never reach the net: the grid build drops them (overhang_height, same 0.6 m),
// so they neither make a cell lethal nor raise the heights the step rule compares.
#pragma once

#include <cstdint>

#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"

namespace trav_costmap {

/// High grass only: the class table's one deformable class.
ClassMask pushableClassesDefault();

struct SafetyNetConfig {
  bool enabled = true;
  double max_step = 0.13;   ///< highest step the vehicle can climb [m] (see above)
  int min_points = 3;       ///< cells with fewer points are not judged (a lone point's height is noise)
  double reach = 0.1;       ///< cells up to this far along x and y are compared [m] (0.1: the 8 neighbours)
  double slope_allowance_deg = 0.0;  ///< slope whose rise over d_ij is not a step [deg]
  bool cell_height_difference = false;  ///< also judge the height difference of a cell's own points
  double top_reach = 1.0;      ///< how far from a step's foot its obstacle's top is followed [m]; 0: not at all
  double top_slope_deg = 15.0; ///< slope whose rise from the foot is not the obstacle's top [deg]
  int top_min_points = 1;      ///< the top's cells need this many points
  /// The column rule (see above): a stack reaching this high above the ground is lethal [m]; 0: off.
  double column_height = 0.6;
  double column_base = 0.3;    ///< the stack's lowest point may lie this high above the ground [m]
  int column_min_points = 2;   ///< cells with fewer points are not judged by the column rule
  ClassMask pushable_classes = pushableClassesDefault();

  /// @throw std::invalid_argument naming the parameter: max_step not finite and > 0, min_points < 1,
  ///        reach not finite or outside [0, 2] m, slope_allowance_deg outside [0, 60], top_reach not
  ///        finite or outside [0, 3] m, top_slope_deg outside [0, 60], top_min_points < 1,
  ///        column_height outside {0} ∪ [0.2, 5] m, column_base outside [0, 1] m or not below
  ///        column_height, column_min_points < 1.
  void validate() const;
};

/// The net for a cloud drawn from an accumulated map (the node's `accumulate: octomap`, an OctoMap
/// file): each point stands for every hit of its leaf, so the step rule judges cells from one point
/// on (min_points = kMapCloudMinPoints); the column rule keeps its own minimum. The one place this
/// rule is written: the node, the evaluation and the offline runner call it.
void useMapCloud(SafetyNetConfig& config);

/// Why the net leaves a cell unjudged: fewer than min_points points, or a pushable majority class
/// (in that order); kJudged when the step rule applies to it.
enum class SafetyNetExemption : std::uint8_t { kJudged, kSparse, kPushable };
/// `count` and `semantic` are the cell's kCount and kSemantic layer values.
SafetyNetExemption safetyNetExemption(float count, float semantic, const SafetyNetConfig& config);

/// True when the column rule calls the cell (index i of `grid`) an obstacle, whatever its class:
/// at least column_min_points points, a stack from within column_base of the ground up to at least
/// column_height above it (grid_features.hpp, "Vertical structure"); false when the rule is off.
bool isColumn(const LocalGrid& grid, std::size_t i, const SafetyNetConfig& config);

/// Marks the cells of `out` (same geometry as `grid`) that fail the step rule or the column rule as
/// lethal (pushable classes excepted). Returns how
/// many cells it made lethal that were not before. Does nothing when disabled.
/// @throw std::invalid_argument when the geometries differ.
std::size_t applySafetyNet(const LocalGrid& grid, const SafetyNetConfig& config, TraversabilityGrid& out);

}  // namespace trav_costmap
