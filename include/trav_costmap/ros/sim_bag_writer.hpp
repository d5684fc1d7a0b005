// Records the simulator's sensor streams into a rosbag (rosbag_storage: no ROS master needed), in
// the message types a real robot publishes, so rviz, rqt_bag and the dataset tool read simulated
// and real data alike. Topics and frames (stamps are the simulation clock):
//   /camera/color/image_raw      sensor_msgs/Image rgb8            frame camera_color_optical_frame
//   /camera/depth/image_raw      sensor_msgs/Image 32FC1 [m], 0 = no return
//   /camera/semantic/image_raw   sensor_msgs/Image mono8 class ids
//   /camera/color/camera_info    sensor_msgs/CameraInfo (pinhole, no distortion)
//   /camera/depth/points         sensor_msgs/PointCloud2 x y z rgb label, frame base_link
//   /imu/data                    sensor_msgs/Imu, frame imu_link
//   /odom                        nav_msgs/Odometry odom → base_link (twist in base_link)
//   /tf                          odom → base_link at the odometry rate
//   /cmd_vel                     geometry_msgs/Twist, the command in force, at the odometry rate
//   /tf_static                   base_link → camera_link → camera_color_optical_frame, base_link → imu_link
//   /sim/events                  std_msgs/String, one line per collision / rollover / stuck
#pragma once

#include <memory>
#include <string>

#include "trav_costmap/sim/simulator.hpp"

namespace trav_costmap::ros_adapter {

struct SimBagOptions {
  bool images = true;   ///< write the three images and camera_info
  bool cloud = true;    ///< write the point cloud
};

class SimBagWriter : public sim::SensorSink {
 public:
  /// Opens `path` for writing. @throw std::runtime_error naming the path when it cannot.
  /// The static transforms (camera and IMU mounts) come from `vehicle`.
  SimBagWriter(const std::string& path, const sim::VehicleModel& vehicle, const SimBagOptions& options = {});
  ~SimBagWriter() override;

  void onImu(const sim::ImuSample& s) override;
  void onOdometry(const sim::OdometrySample& s) override;
  void onCamera(const sim::CameraFrame& f) override;
  void onEvent(const sim::SimEvent& e) override;

  /// Messages written so far.
  std::size_t messages() const;
  /// Flushes and closes the bag (also done by the destructor).
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trav_costmap::ros_adapter
