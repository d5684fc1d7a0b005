// Simulator samples → ROS messages (see sim_messages.hpp).
#include "trav_costmap/ros/sim_messages.hpp"

#include <algorithm>
#include <cstring>

#include "trav_costmap/ros/cloud_conversion.hpp"

namespace trav_costmap::ros_adapter::sim_ros {

ros::Time stamp(std::int64_t ns) {
  ros::Time t;
  t.fromNSec(std::uint64_t(std::max<std::int64_t>(ns, 1)));
  return t;
}

geometry_msgs::Transform toTransform(const Eigen::Isometry3d& T) {
  geometry_msgs::Transform m;
  m.translation.x = T.translation().x();
  m.translation.y = T.translation().y();
  m.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  m.rotation.w = q.w();
  m.rotation.x = q.x();
  m.rotation.y = q.y();
  m.rotation.z = q.z();
  return m;
}

void toImu(const sim::ImuSample& s, sensor_msgs::Imu& m) {
  m.header.stamp = stamp(s.stamp_ns);
  m.header.frame_id = kImuFrame;
  m.orientation.w = s.orientation.w();
  m.orientation.x = s.orientation.x();
  m.orientation.y = s.orientation.y();
  m.orientation.z = s.orientation.z();
  m.angular_velocity.x = s.angular_velocity.x();
  m.angular_velocity.y = s.angular_velocity.y();
  m.angular_velocity.z = s.angular_velocity.z();
  m.linear_acceleration.x = s.linear_acceleration.x();
  m.linear_acceleration.y = s.linear_acceleration.y();
  m.linear_acceleration.z = s.linear_acceleration.z();
}

void toOdometry(const sim::OdometrySample& s, nav_msgs::Odometry& m) {
  m.header.stamp = stamp(s.stamp_ns);
  m.header.frame_id = kOdomFrame;
  m.child_frame_id = kBaseFrame;
  const geometry_msgs::Transform tr = toTransform(s.pose);
  m.pose.pose.position.x = tr.translation.x;
  m.pose.pose.position.y = tr.translation.y;
  m.pose.pose.position.z = tr.translation.z;
  m.pose.pose.orientation = tr.rotation;
  m.twist.twist.linear.x = s.linear_velocity.x();
  m.twist.twist.linear.y = s.linear_velocity.y();
  m.twist.twist.linear.z = s.linear_velocity.z();
  m.twist.twist.angular.x = s.angular_velocity.x();
  m.twist.twist.angular.y = s.angular_velocity.y();
  m.twist.twist.angular.z = s.angular_velocity.z();
}

geometry_msgs::TransformStamped toOdomTransform(const nav_msgs::Odometry& odom) {
  geometry_msgs::TransformStamped ts;
  ts.header = odom.header;
  ts.child_frame_id = odom.child_frame_id;
  ts.transform.translation.x = odom.pose.pose.position.x;
  ts.transform.translation.y = odom.pose.pose.position.y;
  ts.transform.translation.z = odom.pose.pose.position.z;
  ts.transform.rotation = odom.pose.pose.orientation;
  return ts;
}

std::vector<geometry_msgs::TransformStamped> staticTransforms(const sim::VehicleModel& vehicle,
                                                              const ros::Time& t) {
  auto make = [&t](const char* parent, const char* child, const Eigen::Isometry3d& T) {
    geometry_msgs::TransformStamped ts;
    ts.header.stamp = t;
    ts.header.frame_id = parent;
    ts.child_frame_id = child;
    ts.transform = toTransform(T);
    return ts;
  };
  Eigen::Isometry3d optical = Eigen::Isometry3d::Identity();
  optical.linear() = sim::opticalToLink();
  return {make(kBaseFrame, kCameraFrame, vehicle.base_from_camera), make(kCameraFrame, kOpticalFrame, optical),
          make(kBaseFrame, kImuFrame, vehicle.base_from_imu)};
}

namespace {

/// Header and geometry of a `width` × `height` image in the optical frame.
void imageHeader(const sim::CameraFrame& f, const char* encoding, int bytes_per_pixel,
                 sensor_msgs::Image& im) {
  im.header.stamp = stamp(f.stamp_ns);
  im.header.frame_id = kOpticalFrame;
  im.header.seq = std::uint32_t(f.index);
  im.width = std::uint32_t(f.width);
  im.height = std::uint32_t(f.height);
  im.is_bigendian = 0;
  im.encoding = encoding;
  im.step = std::uint32_t(bytes_per_pixel * f.width);
}

}  // namespace

void toCameraMessages(const sim::CameraFrame& f, CameraMessages& msgs) {
  imageHeader(f, "rgb8", 3, msgs.rgb);
  msgs.rgb.data = f.rgb;
  imageHeader(f, "32FC1", 4, msgs.depth);
  msgs.depth.data.resize(f.depth.size() * 4);
  std::memcpy(msgs.depth.data.data(), f.depth.data(), msgs.depth.data.size());
  imageHeader(f, "mono8", 1, msgs.semantic);
  msgs.semantic.data = f.semantic;
  const sensor_msgs::Image& rgb = msgs.rgb;
  sensor_msgs::CameraInfo& info = msgs.info;
  info.header = rgb.header;
  info.width = rgb.width;
  info.height = rgb.height;
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {f.fx, 0, f.cx, 0, f.fy, f.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {f.fx, 0, f.cx, 0, 0, f.fy, f.cy, 0, 0, 0, 1, 0};
}

void toCloud(const sim::CameraFrame& f, sensor_msgs::PointCloud2& msg) {
  toPointCloud2(f.cloud, msg);
  msg.header.stamp = stamp(f.stamp_ns);
  msg.header.frame_id = kBaseFrame;
  msg.header.seq = std::uint32_t(f.index);
}

void toEvent(const sim::SimEvent& e, std_msgs::String& msg) { msg.data = e.describe(); }

void toOccupancyGrid(const sim::GroundTruthGrid& g, const ros::Time& t, nav_msgs::OccupancyGrid& msg) {
  msg.header.stamp = t;
  msg.header.frame_id = kOdomFrame;
  msg.info.map_load_time = t;
  msg.info.resolution = float(g.resolution);
  msg.info.width = std::uint32_t(g.cols);
  msg.info.height = std::uint32_t(g.rows);
  msg.info.origin.position.x = g.x0;
  msg.info.origin.position.y = g.y0;
  msg.info.origin.position.z = 0;
  msg.info.origin.orientation.w = 1;
  msg.data.resize(g.traversable.size());
  // Row 0 at y0, column 0 at x0: the same layout as OccupancyGrid.
  for (std::size_t k = 0; k < g.traversable.size(); ++k) msg.data[k] = g.traversable[k] ? 0 : 100;
}

}  // namespace trav_costmap::ros_adapter::sim_ros
