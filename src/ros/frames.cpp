#include "trav_costmap/ros/frames.hpp"

#include <cmath>
#include <cstring>

#include <tf2_eigen/tf2_eigen.h>

#include "trav_costmap/core/pose.hpp"

namespace trav_costmap::ros_adapter {

PredictionFrames lookupPredictionFrames(const tf2_ros::Buffer& tf, const std::string& cloud_frame,
                                        const std::string& robot_frame, const std::string& odom_frame,
                                        const ros::Time& stamp, const ros::Duration& timeout) {
  const Eigen::Isometry3d odom_from_cloud = tf2::transformToEigen(tf.lookupTransform(odom_frame, cloud_frame, stamp, timeout));
  const Eigen::Isometry3d odom_from_robot = tf2::transformToEigen(tf.lookupTransform(odom_frame, robot_frame, stamp, timeout));
  PredictionFrames f;
  f.odom_from_levelled = levelledPose(odom_from_robot);
  f.levelled_from_cloud = f.odom_from_levelled.inverse() * odom_from_cloud;
  return f;
}

void toMapMetaData(const TraversabilityGrid& grid, const Eigen::Isometry3d& frame_from_levelled, const ros::Time& stamp,
                   nav_msgs::MapMetaData& info) {
  info.map_load_time = stamp;
  info.resolution = static_cast<float>(grid.geometry().resolution);
  info.width = static_cast<std::uint32_t>(grid.cols());
  info.height = static_cast<std::uint32_t>(grid.rows());
  Eigen::Isometry3d corner = frame_from_levelled;
  corner.translate(Eigen::Vector3d(grid.geometry().origin_x, grid.geometry().origin_y, 0.0));
  info.origin = tf2::toMsg(corner);
}

void toOccupancyGrid(const TraversabilityGrid& grid, const Eigen::Isometry3d& frame_from_levelled, const std::string& frame,
                     const ros::Time& stamp, float lethal_threshold, nav_msgs::OccupancyGrid& msg) {
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  toMapMetaData(grid, frame_from_levelled, stamp, msg.info);
  const auto occ = grid.toOccupancy(lethal_threshold);
  msg.data.assign(occ.begin(), occ.end());
}

void toCostCloud(const TraversabilityGrid& grid, const LocalGrid& features, const Eigen::Isometry3d& frame_from_levelled,
                 const std::string& frame, const ros::Time& stamp, sensor_msgs::PointCloud2& msg) {
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  msg.height = 1;
  msg.fields.resize(4);
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (int i = 0; i < 4; ++i) {
    msg.fields[i].name = names[i];
    msg.fields[i].offset = 4 * i;
    msg.fields[i].datatype = sensor_msgs::PointField::FLOAT32;
    msg.fields[i].count = 1;
  }
  msg.point_step = 16;
  msg.is_bigendian = false;
  msg.is_dense = true;
  msg.data.clear();
  msg.data.reserve(grid.numKnown() * 16);
  const float* z = features.layer(GridLayer::kMeanZ);
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      const std::size_t i = grid.index(ix, iy);
      if (grid.state(i) == cost::CellState::kUnknown) continue;
      const Eigen::Vector2d c = features.cellCenter(ix, iy);
      const Eigen::Vector3f p = (frame_from_levelled * Eigen::Vector3d(c.x(), c.y(), z[i])).cast<float>();
      const float v[4] = {p.x(), p.y(), p.z(), grid.value(i)};
      const auto* bytes = reinterpret_cast<const std::uint8_t*>(v);
      msg.data.insert(msg.data.end(), bytes, bytes + 16);
    }
  }
  msg.width = static_cast<std::uint32_t>(msg.data.size() / 16);
  msg.row_step = static_cast<std::uint32_t>(msg.data.size());
}

}  // namespace trav_costmap::ros_adapter
