// The costmap pipeline: cloud (robot frame) → local grid → traversability method → costmap, with a
// timer per stage. One object serves the layer plugin, the standalone node, the tools and the tests;
// the method (TNS, or the learned network) is chosen by configuration.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "trav_costmap/core/grid_features.hpp"
#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/costmap/safety_net.hpp"
#include "trav_costmap/costmap/tns.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"
#include "trav_costmap/nn/cost_net.hpp"

namespace trav_costmap {

/// The robot's motion, the network's second input: one type from the engine up
/// (speed ‖(v_x, v_y)‖ [m/s] and yaw rate [rad/s]).
using Velocity = nn::Velocity;

/// Wall time of each stage of one update [ms], in order.
struct StageTimes {
  std::vector<std::pair<std::string, double>> stages;
  void clear() { stages.clear(); }
  void add(std::string name, double ms) { stages.emplace_back(std::move(name), ms); }
  double total() const;
  /// {"<stage>_ms": ..., "total_ms": ...}
  std::string toJson() const;
};

/// Turns a LocalGrid into a TraversabilityGrid of the same geometry.
class TraversabilityMethod {
 public:
  virtual ~TraversabilityMethod() = default;
  virtual std::string name() const = 0;
  /// Adds its own stages to `times`. @throw std::invalid_argument on inputs it cannot use.
  virtual void predict(const LocalGrid& grid, const Velocity& velocity, TraversabilityGrid& out,
                       StageTimes& times) = 0;
  /// Checks, once and before any frame, that the method can run on grids of `geometry` (the
  /// network: its patch size in cells). @throw std::invalid_argument naming what does not match.
  virtual void checkGeometry(const GridGeometry& /*geometry*/) const {}
};

/// The TNS baseline as a method.
class TnsMethod : public TraversabilityMethod {
 public:
  explicit TnsMethod(const TnsConfig& config = {});
  std::string name() const override { return "tns"; }
  void predict(const LocalGrid& grid, const Velocity& velocity, TraversabilityGrid& out, StageTimes& times) override;

 private:
  TnsConfig config_;
};

/// The velocity the network is conditioned on: the odometry's (v, ω), or, with a cruise speed ≥ 0,
/// (cruise_speed, 0) whatever the robot does now. A global costmap holds ground the robot will
/// drive over later, at the speed it plans to drive, and straight; conditioned on the current
/// speed it would look easy whenever the robot stands (slower reads smoother) (launch_docs/ros.md,
/// "The speed the costmap is predicted for").
inline Velocity conditioningVelocity(const Velocity& odometry, double cruise_speed) {
  return cruise_speed >= 0.0 ? Velocity{cruise_speed, 0.0} : odometry;
}

struct PipelineConfig {
  GridGeometry geometry = GridGeometry::centered(10.0, 10.0, 0.1);
  GridFeatureConfig features;
  SafetyNetConfig safety_net;  ///< steps beyond the vehicle's reach are lethal after the method (on by default)
};

class CostmapPipeline {
 public:
  /// @throw std::invalid_argument for an invalid config (grid, features, safety net), a null method,
  ///        or a method that cannot run on the configured grid (TraversabilityMethod::checkGeometry).
  CostmapPipeline(const PipelineConfig& config, std::unique_ptr<TraversabilityMethod> method);

  /// One update; the result stays valid until the next call.
  const TraversabilityGrid& update(const SemanticCloud& cloud_in_robot_frame, const Velocity& velocity);

  const PipelineConfig& config() const { return config_; }
  TraversabilityMethod& method() { return *method_; }
  const LocalGrid& grid() const { return grid_; }
  const GridStats& gridStats() const { return stats_; }
  const StageTimes& times() const { return times_; }
  const TraversabilityGrid& result() const { return result_; }
  /// Cells the safety net made lethal in the last update (that the method had not).
  std::size_t safetyNetCells() const { return safety_net_cells_; }

 private:
  PipelineConfig config_;
  std::unique_ptr<TraversabilityMethod> method_;
  GridFeatureExtractor extractor_;
  LocalGrid grid_;
  GridStats stats_;
  StageTimes times_;
  TraversabilityGrid result_;
  std::size_t safety_net_cells_ = 0;
};

}  // namespace trav_costmap
