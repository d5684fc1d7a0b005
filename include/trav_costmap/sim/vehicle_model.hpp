// The vehicle's geometry and masses, read from a URDF with urdfdom: the chassis (link base_link with
// a box collision and an inertial), four wheels (links front_left_wheel, front_right_wheel,
// rear_left_wheel, rear_right_wheel with a cylinder collision, joined to base_link by continuous
// joints whose origins give wheelbase and track), and optional fixed joints to camera_link and
// imu_link for the sensor mounts.
#pragma once

#include <algorithm>

#include <array>
#include <string>

#include <Eigen/Geometry>

#include "trav_costmap/core/rollover_risk.hpp"

namespace trav_costmap::sim {

struct VehicleModel {
  Eigen::Vector3d chassis_size{0.987, 0.571, 0.248};  ///< collision box [m]
  Eigen::Vector3d chassis_offset{0, 0, 0.124};        ///< box centre in base_link [m]
  double chassis_mass = 46.0;                          ///< [kg]
  double wheel_mass = 2.637;                           ///< each [kg]
  double wheel_radius = 0.1651;                        ///< [m]
  double wheel_width = 0.1143;                         ///< [m]
  /// Wheel centres in base_link [m]: front-left, front-right, rear-left, rear-right.
  std::array<Eigen::Vector3d, 4> wheel_pos;
  double wheelbase = 0.512;  ///< [m]
  double track = 0.571;      ///< [m]
  double chassis_com_z = 0.062;  ///< the chassis's centre of mass (URDF <inertial> origin) above base_link [m]
  double base_height = 0.132;  ///< base_link above the ground at rest [m] (= wheel_radius - wheel z)
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();  ///< camera_link in base_link
  Eigen::Isometry3d base_from_imu = Eigen::Isometry3d::Identity();     ///< imu_link in base_link

  double totalMass() const { return chassis_mass + 4 * wheel_mass; }
  /// Centre of mass of chassis and wheels above the ground at rest [m] (from the URDF's masses and
  /// origins; the simulator's rigid body itself has its centre of mass at base_link, lower).
  double comHeight() const;
  /// The chassis's lowest point above the ground at rest [m].
  double groundClearance() const { return base_height + chassis_offset.z() - 0.5 * chassis_size.z(); }
  /// The highest step it can climb [m]: the smaller of the wheel radius and the ground clearance
  /// (the safety net's max_step, costmap/safety_net.hpp).
  double climbableStep() const { return std::min(wheel_radius, groundClearance()); }
  /// Track, wheelbase and centre-of-mass height for the static stability angle (labels).
  StabilityGeometry stability() const;
};

/// Reads `path`. @throw std::invalid_argument naming the file and the missing or invalid link/joint.
VehicleModel loadVehicleModel(const std::string& path);
/// Same from URDF text; `source` names it in errors.
VehicleModel parseVehicleModel(const std::string& urdf_xml, const std::string& source);

}  // namespace trav_costmap::sim
