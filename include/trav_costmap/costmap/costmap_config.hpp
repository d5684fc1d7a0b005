// CostmapConfig: every setting of the costmap pipeline that the node, the layer, the offline runner
// and the evaluation share, and the one reader that fills it from YAML.
//
// The node's YAML (launch_docs/config/traversability_node.yaml) is the format: flat keys, with
// nested maps for `octomap`, `tns` and `safety_net` (rosparam's `safety_net/max_step`). The ROS
// adapter turns its parameter namespace into the same YAML tree, so a key means the same thing, has
// the same type and is checked the same way in a launch file and in `trav_costmap file --config`.
// The reader refuses unknown keys and values of the wrong type, naming them: a silent fallback to
// a default would run the robot on a configuration nobody wrote. The reader on a YAML tree, for the
// ROS adapter, is in costmap_config_yaml.hpp; this header names no yaml-cpp type.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/costmap/methods.hpp"
#include "trav_costmap/costmap/pipeline.hpp"

namespace trav_costmap {

/// The pipeline as configured (defaults: launch_docs/ros.md's table). The topics, frames and
/// transform_tolerance are what the ROS adapter subscribes to and looks up; offline they are read
/// and checked like the rest, so one file serves both.
struct CostmapConfig {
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
  /// From the `label_map` key (a YAML file, core/label_map.hpp); null: the cloud's labels are
  /// already class ids of the table.
  std::shared_ptr<const LabelMap> label_map;
  /// `accumulate`: "none" (each cloud alone) or "octomap" (clouds integrated over time into a
  /// SemanticOctoMap in the odom frame, the grid built from its occupied leaves around the robot).
  std::string accumulate = "none";
  SemanticOctoMapConfig octomap;  ///< `octomap/resolution`, `octomap/max_range`
};

/// Where a configuration comes from, for messages: a key is named `prefix + key` (a ROS namespace
/// such as "/traversability_node/", or "" for a file) and every message starts with `context`
/// (e.g. "robot.yaml: ").
struct ConfigOrigin {
  std::string context;
  std::string prefix;
  std::string name(const std::string& key) const { return prefix + key; }
};

/// readCostmapConfig on a YAML file (the node's YAML); messages start with the file's name.
/// @throw std::invalid_argument when the file cannot be read or parsed, or as readCostmapConfig.
CostmapConfig loadCostmapConfigFile(const std::string& path, const CostmapConfig& defaults);

/// Every key readCostmapConfig reads, nested ones as "safety_net/max_step" (for docs checks and
/// messages).
const std::vector<std::string>& costmapConfigKeys();

}  // namespace trav_costmap
