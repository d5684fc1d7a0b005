// trav_costmap/TraversabilityLayer: the learned traversability costmap as a costmap_2d layer.
//
// A thin adapter around the ROS-free WorldCostmap (placement, decay, clearing, combination), so the
// logic is unit-tested without the navigation stack and is the same code the evaluation runs.
//
// Input comes from `observation_sources`, as in costmap_2d's obstacle layer: each source is a
// semantic cloud (data_type PointCloud2: the layer runs the network itself, on a worker thread so
// updateCosts never waits for it) or a grid that traversability_node already predicted (data_type
// TraversabilityMap: no network here, so a local and a global costmap share one prediction).
//
// The contract with costmap_2d, as its own layers keep it:
//  - not current while broken (bad parameters or weights) or while any source has given no usable
//    frame for longer than its expected_update_rate, measured from receipt time; a cloud that gives
//    no frame (all NaN, all unknown labels, malformed, no tf) does not count as input;
//  - combination_method 0 overwrite, 1 maximum (the default), 99 nothing; unknown cells are never
//    written below; any other value is an error that disables the layer;
//  - clear-costmap recovery (clearArea + extra bounds) and footprint clearing work;
//  - deactivate() and `enabled: false` stop inference; reset() drops the frame being predicted;
//  - nothing throws into costmap_2d, and destruction waits for callbacks in flight.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <costmap_2d/costmap_layer.h>
#include <dynamic_reconfigure/server.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "trav_costmap/TraversabilityMap.h"
#include "trav_costmap/TraversabilityLayerConfig.h"
#include "trav_costmap/costmap/world_costmap.hpp"
#include "trav_costmap/ros/cloud_predictor.hpp"
#include "trav_costmap/ros/log_text.hpp"

namespace trav_costmap {

class TraversabilityLayer : public costmap_2d::CostmapLayer {
 public:
  TraversabilityLayer() = default;
  ~TraversabilityLayer() override;

  void onInitialize() override;
  void updateBounds(double robot_x, double robot_y, double robot_yaw, double* min_x, double* min_y, double* max_x,
                    double* max_y) override;
  void updateCosts(costmap_2d::Costmap2D& master, int min_i, int min_j, int max_i, int max_j) override;
  void reset() override;
  void activate() override;
  void deactivate() override;
  void matchSize() override;
  void updateOrigin(double new_origin_x, double new_origin_y) override;
  void clearArea(int start_x, int start_y, int end_x, int end_y, bool invert_area) override;

  /// False when the parameters or the weights could not be used (the layer then writes nothing).
  bool usable() const { return usable_; }
  /// Input counts over all sources (a snapshot).
  CloudCounts inputCounts() const;
  /// The traversability the layer holds, for tests and tools (a copy, under the costmap's lock).
  WorldCostmap worldCostmap();

 private:
  enum class SourceType { kCloud, kGrid };
  /// One observation source and what waits from it for the worker (guarded by mutex_).
  struct Source {
    std::string name, topic;
    SourceType type = SourceType::kCloud;
    ros::Subscriber subscriber;
    sensor_msgs::PointCloud2::ConstPtr cloud;
    trav_costmap::TraversabilityMap::ConstPtr grid;
    ros::Time waiting_received;  ///< receipt time of the waiting message
    InputHealth health;          ///< counts, staleness against its expected_update_rate (ROS time)
  };
  /// One grid (predicted from a cloud or received) with its pose, ready to be placed in the world costmap.
  struct GridToPlace {
    TraversabilityGrid grid;
    Eigen::Isometry3d world_from_grid = Eigen::Isometry3d::Identity();
    double stamp = 0.0;
  };
  using Throttle = ros_adapter::LogThrottle;

  void setUp();
  void readParameters(const ros::NodeHandle& nh);
  /// The names in `observation_sources` (empty: one cloud source from cloud_topic).
  static std::vector<std::string> sourceNames(const ros::NodeHandle& nh);
  void readSources(const ros::NodeHandle& nh, const std::vector<std::string>& names, const CostmapConfig& params);
  void warnIgnoredKeys(const ros::NodeHandle& nh) const;
  void subscribe();
  void unsubscribe();
  void onCloud(Source* source, const sensor_msgs::PointCloud2::ConstPtr& msg);
  void onGrid(Source* source, const trav_costmap::TraversabilityMap::ConstPtr& msg);
  bool admit(Source* source);
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onReconfigure(TraversabilityLayerConfig& config, std::uint32_t level);
  void startWorker();
  void stopWorker();
  void workerLoop();
  bool takeWaiting(Source*& source, sensor_msgs::PointCloud2::ConstPtr& cloud,
                   trav_costmap::TraversabilityMap::ConstPtr& grid, ros::Time& received, Velocity& velocity,
                   std::uint64_t& generation);
  CloudOutcome predictCloud(const Source& source, const sensor_msgs::PointCloud2& msg,
                                      const Velocity& velocity, GridToPlace& out, std::string& error);
  CloudOutcome readGrid(const trav_costmap::TraversabilityMap& msg, GridToPlace& out,
                                  std::string& error);
  Eigen::Isometry3d globalFrom(const std::string& frame, const ros::Time& stamp) const;
  void dropWaiting();
  void touchCells(const CellBounds& cells, double* min_x, double* min_y, double* max_x, double* max_y);
  void placePendingGrids(double* min_x, double* min_y, double* max_x, double* max_y);
  void clearFootprint(double robot_x, double robot_y, double robot_yaw, double* min_x, double* min_y,
                      double* max_x, double* max_y);
  bool sourcesCurrent(const ros::Time& now);
  void reportInput(const ros::Time& now);
  void requestFullUpdate();

  // Declared first, so they outlive everything that uses them (members die in reverse order).
  mutable std::mutex mutex_;  ///< guards the sources' waiting messages, pending_, velocity_, generation_
  std::condition_variable wake_;

  // Set once in onInitialize.
  bool usable_ = false;
  bool broken_is_current_ = false;
  bool track_unknown_ = true;      ///< how the layer's own grid (getCost) shows unobserved cells
  std::string global_frame_;
  std::string diagnostics_prefix_;  ///< "<layer namespace>: ", each source's status name
  std::unique_ptr<ros_adapter::CloudPredictor> predictor_;  // only with a cloud source
  CostmapConfig params_;
  std::vector<std::unique_ptr<Source>> sources_;

  // Guarded by mutex_.
  std::deque<GridToPlace> pending_;
  Velocity velocity_;
  bool have_odom_ = false;
  std::uint64_t generation_ = 0;  ///< bumped by reset(): a frame predicted before it is dropped

  // Run-time parameters (dynamic_reconfigure).
  std::atomic<float> lethal_threshold_{0.0f};
  std::atomic<double> decay_time_{0.0};
  std::atomic<int> combination_{static_cast<int>(Combination::kMaximum)};
  std::atomic<bool> footprint_clearing_{true};

  // Guarded by the costmap mutex (getMutex()).
  WorldCostmap world_;
  ros::Time started_;  ///< when the sources were subscribed: no staleness warning before a grace period
  Throttle stale_log_, input_log_, broken_log_, odom_log_;
  Throttle frame_log_;  ///< the worker's: frames that gave no grid
  Throttle cycle_log_;  ///< costmap_2d's update thread: updateBounds / updateCosts failures
  std::uint64_t reported_rejections_ = 0;
  ros::Time last_diagnostics_;
  ros::Publisher diagnostics_pub_, timing_pub_;

  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::unique_ptr<dynamic_reconfigure::Server<TraversabilityLayerConfig>> reconfigure_;
  ros::Subscriber odom_sub_;
};

}  // namespace trav_costmap
