// rosbag recording of the simulator (see sim_bag_writer.hpp).
#include "trav_costmap/ros/sim_bag_writer.hpp"

#include <cstring>
#include <stdexcept>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include "trav_costmap/ros/cloud_conversion.hpp"

namespace trav_costmap::ros_glue {
namespace {

constexpr const char* kOptical = "camera_color_optical_frame";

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

}  // namespace

struct SimBagWriter::Impl {
  rosbag::Bag bag;
  SimBagOptions options;
  Eigen::Isometry3d base_T_camera, base_T_imu;
  std::size_t count = 0;
  bool static_written = false, open = false;

  template <typename M>
  void write(const std::string& topic, const ros::Time& t, const M& msg) {
    bag.write(topic, t, msg);
    ++count;
  }

  void writeStatic(const ros::Time& t) {
    if (static_written) return;
    static_written = true;
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped a;
    a.header.stamp = t;
    a.header.frame_id = "base_link";
    a.child_frame_id = "camera_link";
    a.transform = toTransform(base_T_camera);
    tf.transforms.push_back(a);
    geometry_msgs::TransformStamped b;
    b.header.stamp = t;
    b.header.frame_id = "camera_link";
    b.child_frame_id = kOptical;
    Eigen::Isometry3d opt = Eigen::Isometry3d::Identity();
    opt.linear() = sim::opticalToLink();
    b.transform = toTransform(opt);
    tf.transforms.push_back(b);
    geometry_msgs::TransformStamped c;
    c.header.stamp = t;
    c.header.frame_id = "base_link";
    c.child_frame_id = "imu_link";
    c.transform = toTransform(base_T_imu);
    tf.transforms.push_back(c);
    write("/tf_static", t, tf);
  }
};

SimBagWriter::SimBagWriter(const std::string& path, const sim::VehicleModel& vehicle, const SimBagOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->base_T_camera = vehicle.base_T_camera;
  impl_->base_T_imu = vehicle.base_T_imu;
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
    impl_->bag.setCompression(rosbag::compression::LZ4);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write bag '" + path + "': " + e.what());
  }
  impl_->open = true;
}

SimBagWriter::~SimBagWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() explicitly to see errors.
  }
}

void SimBagWriter::close() {
  if (impl_->open) {
    impl_->bag.close();
    impl_->open = false;
  }
}

std::size_t SimBagWriter::messages() const { return impl_->count; }

void SimBagWriter::onImu(const sim::ImuSample& s) {
  const ros::Time t = stamp(s.stamp_ns);
  impl_->writeStatic(t);
  sensor_msgs::Imu m;
  m.header.stamp = t;
  m.header.frame_id = "imu_link";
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
  impl_->write("/imu/data", t, m);
}

void SimBagWriter::onOdometry(const sim::OdometrySample& s) {
  const ros::Time t = stamp(s.stamp_ns);
  impl_->writeStatic(t);
  nav_msgs::Odometry m;
  m.header.stamp = t;
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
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
  impl_->write("/odom", t, m);
  tf2_msgs::TFMessage tf;
  geometry_msgs::TransformStamped ts;
  ts.header = m.header;
  ts.child_frame_id = "base_link";
  ts.transform = tr;
  tf.transforms.push_back(ts);
  impl_->write("/tf", t, tf);
}

void SimBagWriter::onCamera(const sim::CameraFrame& f) {
  const ros::Time t = stamp(f.stamp_ns);
  impl_->writeStatic(t);
  if (impl_->options.images) {
    sensor_msgs::Image rgb;
    rgb.header.stamp = t;
    rgb.header.frame_id = kOptical;
    rgb.header.seq = std::uint32_t(f.index);
    rgb.width = std::uint32_t(f.width);
    rgb.height = std::uint32_t(f.height);
    rgb.encoding = "rgb8";
    rgb.step = std::uint32_t(3 * f.width);
    rgb.data = f.rgb;
    impl_->write("/camera/color/image_raw", t, rgb);
    sensor_msgs::Image depth = rgb;
    depth.encoding = "32FC1";
    depth.step = std::uint32_t(4 * f.width);
    depth.data.resize(f.depth.size() * 4);
    std::memcpy(depth.data.data(), f.depth.data(), depth.data.size());
    impl_->write("/camera/depth/image_raw", t, depth);
    sensor_msgs::Image sem = rgb;
    sem.encoding = "mono8";
    sem.step = std::uint32_t(f.width);
    sem.data = f.semantic;
    impl_->write("/camera/semantic/image_raw", t, sem);
    sensor_msgs::CameraInfo info;
    info.header = rgb.header;
    info.width = rgb.width;
    info.height = rgb.height;
    info.distortion_model = "plumb_bob";
    info.D.assign(5, 0.0);
    info.K = {f.fx, 0, f.cx, 0, f.fy, f.cy, 0, 0, 1};
    info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info.P = {f.fx, 0, f.cx, 0, 0, f.fy, f.cy, 0, 0, 0, 1, 0};
    impl_->write("/camera/color/camera_info", t, info);
  }
  if (impl_->options.cloud) {
    sensor_msgs::PointCloud2 pc;
    toPointCloud2(f.cloud, pc);
    pc.header.stamp = t;
    pc.header.frame_id = "base_link";
    pc.header.seq = std::uint32_t(f.index);
    impl_->write("/camera/depth/points", t, pc);
  }
}

void SimBagWriter::onEvent(const sim::SimEvent& e) {
  std_msgs::String m;
  m.data = e.describe();
  impl_->write("/sim/events", stamp(e.stamp_ns), m);
}

}  // namespace trav_costmap::ros_glue
