// ROS parameters of the costmap pipeline, shared by the layer plugin and the standalone node. The
// namespace becomes a YAML tree and goes through the one reader, readCostmapConfig
// (costmap/costmap_config.hpp), so a key has the same name, type, default and checks on the
// parameter server as in a YAML file given to the offline tools (launch_docs/ros.md lists them).
#pragma once

#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "trav_costmap/costmap/costmap_config.hpp"

namespace trav_costmap::ros_adapter {

/// Reads every pipeline parameter from `nh`; one that is not set takes its default, and
/// `weights_path` defaults to the package's shipped weights. `own_keys` are the caller's own
/// top-level keys (the layer's `enabled`, its sources, ...).
/// @throw std::invalid_argument naming the parameter: an unknown key, a value of the wrong type, an
///        invalid value (readCostmapConfig).
CostmapConfig loadCostmapConfig(const ros::NodeHandle& nh, const std::vector<std::string>& own_keys = {});

/// One parameter of the caller's own: `fallback` when it is not set. @throw std::invalid_argument
/// naming the parameter, the type expected and the type found when it is set but of another type.
bool readParam(const ros::NodeHandle& nh, const std::string& name, bool fallback);
int readParam(const ros::NodeHandle& nh, const std::string& name, int fallback);
double readParam(const ros::NodeHandle& nh, const std::string& name, double fallback);
std::string readParam(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback);

/// The keys of costmap_2d's obstacle layer that this layer does not read (observation_persistence,
/// marking, clearing, sensor_frame, obstacle_range, ...) set under `nh` or under one of the
/// observation `sources`, as resolved names: configurations copied from an obstacle layer carry
/// them, and a user should hear that they have no effect.
std::vector<std::string> obstacleLayerKeysIn(const ros::NodeHandle& nh, const std::vector<std::string>& sources);

/// The obstacle layer's keys obstacleLayerKeysIn looks for (top-level keys the layer accepts and
/// ignores, with a warning).
const std::vector<std::string>& obstacleLayerKeys();

}  // namespace trav_costmap::ros_adapter
