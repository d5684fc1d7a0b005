// The gravity-aligned robot frame the pipeline works in, and moving results into a global frame.
//
// The grid must be level even when the robot pitches on a slope, so the prediction frame, the
// levelled frame, has the robot's position and yaw in `odom_frame` (whose z axis is up) but no roll
// or pitch (launch_docs/method.md §1). It is not a tf frame: results carry its pose in the global
// frame with them.
#pragma once

#include <string>

#include <Eigen/Geometry>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/core/point_types.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"

namespace trav_costmap::ros_adapter {

/// Poses needed to predict from one cloud.
struct PredictionFrames {
  Eigen::Isometry3d levelled_from_cloud;  ///< points of the cloud → the levelled frame
  Eigen::Isometry3d odom_from_levelled;   ///< the levelled frame → odom frame
};

/// Looks both transforms up at `stamp`. @throw tf2::TransformException (from tf2) on failure.
PredictionFrames lookupPredictionFrames(const tf2_ros::Buffer& tf, const std::string& cloud_frame,
                                        const std::string& robot_frame, const std::string& odom_frame,
                                        const ros::Time& stamp, const ros::Duration& timeout);

/// The grid's geometry as map metadata in `frame`: resolution, size and the pose of cell (0, 0)'s
/// outer corner (the levelled frame's pose `frame_from_levelled` moved to the grid's corner).
void toMapMetaData(const TraversabilityGrid& grid, const Eigen::Isometry3d& frame_from_levelled, const ros::Time& stamp,
                   nav_msgs::MapMetaData& info);

/// The grid as an OccupancyGrid in `frame` (values 0–100, −1 unknown), rotated by the levelled frame's yaw.
void toOccupancyGrid(const TraversabilityGrid& grid, const Eigen::Isometry3d& frame_from_levelled, const std::string& frame,
                     const ros::Time& stamp, float lethal_threshold, nav_msgs::OccupancyGrid& msg);

/// Known cells as points (x, y, z = the cell's mean height, intensity = traversability) in `frame`.
void toCostCloud(const TraversabilityGrid& grid, const LocalGrid& features, const Eigen::Isometry3d& frame_from_levelled,
                 const std::string& frame, const ros::Time& stamp, sensor_msgs::PointCloud2& msg);

}  // namespace trav_costmap::ros_adapter
