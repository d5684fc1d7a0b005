// Poses shared by the parts: the gravity-aligned robot frame every prediction works in.
#pragma once

#include <cmath>

#include <Eigen/Geometry>

namespace trav_costmap {

/// The level frame at a pose: its position and heading (yaw of its x axis) in a frame whose z axis
/// is up, without roll and pitch, so grids built in it stay level when the robot pitches on a slope.
inline Eigen::Isometry3d levelledPose(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d x = pose.linear().col(0);
  Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
  g.translation() = pose.translation();
  g.linear() = Eigen::AngleAxisd(std::atan2(x.y(), x.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return g;
}

}  // namespace trav_costmap
