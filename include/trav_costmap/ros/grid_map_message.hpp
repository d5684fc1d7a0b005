// TraversabilityGrid → grid_map_msgs/GridMap: traversability_node's ~grid_map, for grid_map's tools
// (its rviz plugin, filters) and planners that read grid maps. Built where grid_map_msgs is found.
#pragma once

#include <string>

#include <Eigen/Geometry>
#include <grid_map_msgs/GridMap.h>
#include <ros/time.h>

#include "trav_costmap/costmap/traversability_grid.hpp"

namespace trav_costmap::ros_adapter {

/// Layer names: float t (NaN unknown, 0 lethal) and the cell state as a float (0 unknown,
/// 1 traversable, 2 lethal, the values of trav_costmap/TraversabilityMap's constants).
inline constexpr const char* kGridMapTraversabilityLayer = "traversability";
inline constexpr const char* kGridMapStateLayer = "state";

/// The grid (G's pose `frame_from_g`) as a grid map in `frame`, as grid_map_ros'
/// GridMapRosConverter::toMessage writes one: a grid map has no rotation (its converter ignores the
/// pose's orientation), so the result is axis-aligned with `frame`, the smallest such box around the
/// grid turned by G's yaw. Each of its cells takes the value of the grid cell under its centre (NaN,
/// state 0 outside the grid); at a yaw that is a multiple of 90° this is every cell exactly.
/// Layout: each layer a column-major Float32MultiArray (dim[0] "column_index" = along y, dim[1]
/// "row_index" = along x), start indices 0, so element 0 is the cell at maximum x and maximum y, and
/// element j * size_x + i has its centre at pose + ((size_x − 1) / 2 − i, (size_y − 1) / 2 − j) ×
/// resolution. info.pose: the centre of the map (z: G's height), identity orientation.
void toGridMapMessage(const TraversabilityGrid& grid, const Eigen::Isometry3d& frame_from_g, const std::string& frame,
                      const ros::Time& stamp, grid_map_msgs::GridMap& msg);

}  // namespace trav_costmap::ros_adapter
