// ROS parameters of the costmap pipeline, shared by the layer plugin and the standalone node, read
// in one place so both accept the same names, defaults and units (launch_docs/ros.md lists them).
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/costmap/methods.hpp"
#include "trav_costmap/costmap/pipeline.hpp"

namespace trav_costmap::ros_adapter {

struct PipelineParams {
  PipelineConfig pipeline;
  MethodConfig method;
  std::string cloud_topic = "points";   ///< sensor_msgs/PointCloud2: x, y, z, rgb, label
  std::string odom_topic = "odom";      ///< nav_msgs/Odometry, for (v, ω)
  std::string robot_frame = "base_link";
  std::string odom_frame = "odom";      ///< gravity-aligned (z up) frame used to level the robot frame
  double transform_tolerance = 0.2;     ///< [s] how long to wait for tf
  std::size_t max_points = 3000000;     ///< larger clouds are decimated (with a warning)
  float lethal_threshold = 0.0f;        ///< traversability below this is lethal (0 disables)
  double expected_update_rate = 1.0;    ///< [s] a cloud older than this makes the output stale (0 off)
  /// [m/s] `cruise_speed`: ≥ 0 conditions every prediction on (cruise_speed, 0) instead of the
  /// odometry's (v, ω) (conditioningVelocity; for a global costmap); negative: the odometry's.
  double cruise_speed = -1.0;
  /// From the `label_map` parameter (a YAML file, core/label_map.hpp); null: the cloud's labels are
  /// already class ids of the table. Pass it to fromPointCloud2.
  std::shared_ptr<const LabelMap> label_map;
  /// `accumulate`: "none" (each cloud alone) or "octomap" (clouds integrated over time into a
  /// SemanticOctoMap in the odom frame, the grid built from its occupied leaves around the robot).
  std::string accumulate = "none";
  SemanticOctoMapConfig octomap;  ///< `octomap/resolution`, `octomap/max_range`
};

/// Reads every parameter from `nh` (a private or layer namespace); a parameter that is not set takes
/// its default.
/// @throw std::invalid_argument naming the parameter for a value of the wrong type (a string where a
///        list of class names belongs, a number given as a string, ...) and for invalid values
///        (negative sizes, a patch that is not a whole number of cells, an unknown class name, an
///        unknown method, ...).
PipelineParams loadPipelineParams(const ros::NodeHandle& nh);

/// One parameter: `fallback` when it is not set. @throw std::invalid_argument naming the parameter,
/// the type expected and the type found when it is set but of another type.
bool readParam(const ros::NodeHandle& nh, const std::string& name, bool fallback);
int readParam(const ros::NodeHandle& nh, const std::string& name, int fallback);
double readParam(const ros::NodeHandle& nh, const std::string& name, double fallback);
std::string readParam(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback);

/// The keys of costmap_2d's obstacle layer that this layer does not read (observation_persistence,
/// marking, clearing, sensor_frame, obstacle_range, ...) set under `nh` or under one of the
/// observation `sources`, as resolved names: configurations copied from an obstacle layer carry
/// them, and a user should hear that they have no effect.
std::vector<std::string> obstacleLayerKeysIn(const ros::NodeHandle& nh, const std::vector<std::string>& sources);

}  // namespace trav_costmap::ros_adapter
