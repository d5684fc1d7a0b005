// traversability_node / trav_costmap/TraversabilityNodelet: the costmap pipeline on the ROS graph.
// Predicts once per cloud and publishes the result for every consumer, so a local and a global
// costmap (TraversabilityLayer with a TraversabilityMap observation source), rviz and other planners
// share one network pass.
//
// Subscribes: the semantic cloud (~cloud_topic, sensor_msgs/PointCloud2) and odometry (~odom_topic,
// nav_msgs/Odometry, for v and ω). Publishes, in the odom frame with the cloud's stamp:
//   ~grid            trav_costmap/TraversabilityMap  float traversability, lossless
//   ~traversability  nav_msgs/OccupancyGrid           0–100, −1 unknown (rviz, simple planners)
//   ~cost_cloud      sensor_msgs/PointCloud2          known cells, intensity = traversability
//   ~timing          std_msgs/String                  one JSON line of stage times per frame
//   /diagnostics     diagnostic_msgs/DiagnosticArray  input counts (used, superseded, rejected by
//                                                     reason), 1 Hz
//
// Clouds are predicted on a worker thread, newest first: a cloud that arrives while another is
// predicted waits, and a newer one supersedes it (counted as superseded), so the grid is never more
// than one prediction behind the sensor and no cloud is dropped uncounted.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <ros/ros.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "trav_costmap/ros/cloud_predictor.hpp"

namespace trav_costmap::ros_adapter {

class TraversabilityNode {
 public:
  /// @throw std::invalid_argument for bad parameters (naming them) or weights that cannot be loaded.
  TraversabilityNode(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~TraversabilityNode();

 private:
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void workerLoop();
  void predictOne(const sensor_msgs::PointCloud2& msg, const Velocity& velocity, const ros::Time& received);
  void publishResult(const sensor_msgs::PointCloud2& msg, const Velocity& velocity);
  void warnRemovedParameters(const ros::NodeHandle& pnh) const;
  void publishDiagnostics(const ros::TimerEvent&);

  std::string name_;
  // Declared before the subscribers, so they outlive every callback (members die in reverse order).
  std::mutex mutex_;  ///< guards what follows up to predictor_
  std::condition_variable wake_;
  sensor_msgs::PointCloud2::ConstPtr waiting_;  ///< the newest cloud not yet taken by the worker
  ros::Time waiting_received_;                  ///< its receipt time
  bool stop_ = false;
  Velocity velocity_;
  bool have_odom_ = false;
  InputHealth health_;  ///< the cloud input: counts, staleness from receipt time, last rejection

  std::unique_ptr<CloudPredictor> predictor_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Publisher grid_pub_, occupancy_pub_, cloud_pub_, timing_pub_, diagnostics_pub_;
  ros::Timer diagnostics_timer_;
  ros::Subscriber cloud_sub_, odom_sub_;
  std::thread worker_;
};

}  // namespace trav_costmap::ros_adapter
