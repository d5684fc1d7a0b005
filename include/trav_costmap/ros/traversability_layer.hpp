// trav_costmap/TraversabilityLayer: the learned traversability costmap as a costmap_2d layer.
//
// A worker thread turns each new cloud into a traversability grid (CloudPredictor) so updateCosts
// never waits for the network. The layer keeps its own grid in the costmap's global frame: each
// frame overwrites the cells it observed and leaves the others as they were (optionally returning
// them to unknown after decay_time), the way the obstacle layer keeps its marks, because the camera
// sees a frustum, not the whole window. Nothing here throws into costmap_2d: every failure (weights,
// tf, malformed cloud) is logged, throttled, and leaves the rest of the costmap working.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <costmap_2d/costmap_layer.h>
#include <dynamic_reconfigure/server.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "trav_costmap/TraversabilityLayerConfig.h"
#include "trav_costmap/ros/cloud_predictor.hpp"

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

 private:
  /// One predicted frame, placed in the costmap's global frame.
  struct Frame {
    TraversabilityGrid grid;
    Eigen::Isometry3d global_from_g = Eigen::Isometry3d::Identity();
    ros::Time stamp;
  };

  void subscribe();
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onReconfigure(TraversabilityLayerConfig& config, std::uint32_t level);
  void workerLoop();
  void stopWorker();
  void applyFrame(const Frame& frame, double* min_x, double* min_y, double* max_x, double* max_y);
  void decay(const ros::Time& now, double* min_x, double* min_y, double* max_x, double* max_y);

  std::unique_ptr<ros_glue::CloudPredictor> predictor_;  // null when the pipeline could not be built
  std::unique_ptr<dynamic_reconfigure::Server<TraversabilityLayerConfig>> reconfigure_;
  ros::Subscriber cloud_sub_, odom_sub_;
  ros::Publisher timing_pub_;  // one JSON line per predicted frame, as traversability_node's ~timing
  std::string cloud_topic_;

  // Guarded by mutex_: the newest cloud waiting for the worker, the newest result waiting for
  // updateBounds, the velocity.
  std::mutex mutex_;
  std::condition_variable wake_;
  sensor_msgs::PointCloud2::ConstPtr waiting_cloud_;
  std::optional<Frame> pending_;
  Velocity velocity_;
  bool have_odom_ = false;
  std::thread worker_;
  std::atomic<bool> stop_{false};

  std::atomic<float> lethal_threshold_{0.0f};
  std::atomic<double> decay_time_{0.0};
  std::atomic<int> combination_method_{0};
  double expected_update_rate_ = 1.0;
  ros::Time last_frame_stamp_;
  std::vector<double> observed_at_;  // per cell, the stamp [s] of the frame that last observed it
};

}  // namespace trav_costmap
