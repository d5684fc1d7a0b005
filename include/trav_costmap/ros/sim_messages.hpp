// The simulator's samples as the ROS messages a real robot publishes: one set of conversions, topic
// names and frame ids shared by the rosbag writer (sim_bag_writer) and the live node (trav_sim_node),
// so a recording and a running simulator look the same to rviz, the layer and the dataset tool.
// Stamps are the simulation clock (integer ns from 0; 0 becomes 1 ns, ROS treats 0 as "no time").
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>

#include "trav_costmap/sim/simulator.hpp"

namespace trav_costmap::ros_adapter::sim_ros {

// Topic names, relative (the node resolves them in its namespace; the bag writes them under "/").
inline constexpr const char* kRgbTopic = "camera/color/image_raw";
inline constexpr const char* kDepthTopic = "camera/depth/image_raw";
inline constexpr const char* kSemanticTopic = "camera/semantic/image_raw";
inline constexpr const char* kRgbInfoTopic = "camera/color/camera_info";
inline constexpr const char* kDepthInfoTopic = "camera/depth/camera_info";
inline constexpr const char* kSemanticInfoTopic = "camera/semantic/camera_info";
inline constexpr const char* kCloudTopic = "camera/depth/points";
inline constexpr const char* kImuTopic = "imu/data";
inline constexpr const char* kOdomTopic = "odom";
/// The command in force, as a robot's bag records it (geometry_msgs/Twist, at the odometry's rate).
inline constexpr const char* kCmdVelTopic = "cmd_vel";
inline constexpr const char* kEventsTopic = "sim/events";
inline constexpr const char* kGroundTruthTopic = "sim/ground_truth";

// Frame ids (REP-105; the camera's after realsense2_camera).
inline constexpr const char* kOdomFrame = "odom";
inline constexpr const char* kBaseFrame = "base_link";
inline constexpr const char* kCameraFrame = "camera_link";
inline constexpr const char* kOpticalFrame = "camera_color_optical_frame";
inline constexpr const char* kImuFrame = "imu_link";

/// Simulation clock [ns] → ROS time.
ros::Time stamp(std::int64_t ns);
geometry_msgs::Transform toTransform(const Eigen::Isometry3d& T);

/// imu_link, orientation = the true orientation of imu_link in odom.
void toImu(const sim::ImuSample& s, sensor_msgs::Imu& msg);
/// odom → base_link, twist in base_link.
void toOdometry(const sim::OdometrySample& s, nav_msgs::Odometry& msg);
/// The same pose as a tf transform odom → base_link.
geometry_msgs::TransformStamped toOdomTransform(const nav_msgs::Odometry& odom);
/// base_link → camera_link → camera_color_optical_frame and base_link → imu_link from the URDF's mounts.
std::vector<geometry_msgs::TransformStamped> staticTransforms(const sim::VehicleModel& vehicle,
                                                              const ros::Time& t);

/// RGB (rgb8), depth (32FC1 [m], 0 = no return), semantic (mono8 class ids), all in the optical
/// frame, and their one pinhole camera_info (registered images share it).
struct CameraMessages {
  sensor_msgs::Image rgb, depth, semantic;
  sensor_msgs::CameraInfo info;
};
void toCameraMessages(const sim::CameraFrame& f, CameraMessages& msgs);
/// The frame's semantic cloud in base_link: x, y, z, rgb (FLOAT32), label (UINT32).
void toCloud(const sim::CameraFrame& f, sensor_msgs::PointCloud2& msg);
/// One line: SimEvent::describe().
void toEvent(const sim::SimEvent& e, std_msgs::String& msg);
/// Ground truth in the odom frame: 0 traversable, 100 impassable (no unknown cells).
void toOccupancyGrid(const sim::GroundTruthGrid& g, const ros::Time& t, nav_msgs::OccupancyGrid& msg);

}  // namespace trav_costmap::ros_adapter::sim_ros
