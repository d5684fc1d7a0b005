// Why obstacle cells keep a traversability above 0 in a method that runs with the geometric safety
// net: Table 1's mean t on obstacle cells split by what each observation of a cell was.
//
// For every frame in which a method sees a cell (t not NaN), the observation is put under the first
// of these that applies:
//   lethal before the net  the method's own lethal rule (the impassable-class rule) already marked it;
//   made lethal by the net  the safety net marked it;
//   sparse                 fewer points than the net's min_points: the net did not judge it;
//   pushable class         its majority class is pushable (high grass): the net left it;
//   below the step         the net judged it and found no step above max_step.
// A cell's mean t (the fused mean of Table 1) is the sum over causes of (the t of its observations
// with that cause) / (its observations), so the causes' parts add up to the mean t on obstacle cells.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/costmap/safety_net.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"
#include "trav_costmap/eval/fused_costmap.hpp"

namespace trav_costmap::eval {

enum class ObstacleCause : std::uint8_t { kLethalBeforeNet, kSafetyNet, kSparse, kPushable, kBelowStep };
inline constexpr std::size_t kNumObstacleCauses = 5;
/// "lethal before the net", "made lethal by the net", "sparse", "pushable class", "below the step".
std::string_view obstacleCauseName(ObstacleCause cause);

/// The cause of one observation: the cell's state before and after the net, its point count and
/// majority class (the local grid's kCount and kSemantic layers).
ObstacleCause obstacleCauseOf(cost::CellState before_net, cost::CellState after_net, float count, float semantic,
                              const SafetyNetConfig& net);

/// The causes over a set of obstacle cells; add the shares of several drives with +=.
struct ObstacleCauseShares {
  std::size_t cells = 0;                                   ///< obstacle cells observed at least once
  std::array<double, kNumObstacleCauses> t_sum{};          ///< Σ over cells of (Σ t of the cause's observations / observations)
  std::array<std::size_t, kNumObstacleCauses> observations{};
  /// The cause's part of the mean t on obstacle cells; the parts add up to that mean (0 without cells).
  double part(ObstacleCause cause) const;
  /// The cause's share of all observations of the obstacle cells.
  double observationShare(ObstacleCause cause) const;
  ObstacleCauseShares& operator+=(const ObstacleCauseShares& other);
};

/// Per world cell, the causes of a method's observations: add the same frames, with the same pose,
/// as FusedCostmap::add, the after-the-net grid being the one fused.
class ObstacleCauseMap {
 public:
  explicit ObstacleCauseMap(const WorldGrid& grid);
  /// @throw std::invalid_argument when the three grids' geometries differ.
  void add(const LocalGrid& features, const TraversabilityGrid& before_net, const TraversabilityGrid& after_net,
           const SafetyNetConfig& net, const Eigen::Isometry3d& world_from_level);
  /// Over the observed cells whose `truth` (0/1 per world cell, as groundTruthGrid's) is 0.
  /// @throw std::invalid_argument when truth's size is not the grid's.
  ObstacleCauseShares summarise(const std::vector<std::uint8_t>& truth) const;

 private:
  WorldGrid grid_;
  std::vector<std::array<std::uint32_t, kNumObstacleCauses>> count_;  // per cell and cause
  std::vector<std::array<double, kNumObstacleCauses>> t_;             // per cell and cause
};

}  // namespace trav_costmap::eval
