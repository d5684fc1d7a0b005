// rosbag recording of the simulator (see sim_bag_writer.hpp).
#include "trav_costmap/ros/sim_bag_writer.hpp"

#include <geometry_msgs/Twist.h>
#include <stdexcept>

#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include "trav_costmap/ros/sim_messages.hpp"

namespace trav_costmap::ros_adapter {

struct SimBagWriter::Impl {
  rosbag::Bag bag;
  SimBagOptions options;
  sim::VehicleModel vehicle;
  std::size_t count = 0;
  bool static_written = false, open = false;

  template <typename M>
  void write(const char* topic, const ros::Time& t, const M& msg) {
    bag.write(std::string("/") + topic, t, msg);
    ++count;
  }

  void writeStatic(const ros::Time& t) {
    if (static_written) return;
    static_written = true;
    tf2_msgs::TFMessage tf;
    tf.transforms = sim_ros::staticTransforms(vehicle, t);
    write("tf_static", t, tf);
  }
};

SimBagWriter::SimBagWriter(const std::string& path, const sim::VehicleModel& vehicle,
                           const SimBagOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->vehicle = vehicle;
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
  sensor_msgs::Imu m;
  sim_ros::toImu(s, m);
  impl_->writeStatic(m.header.stamp);
  impl_->write(sim_ros::kImuTopic, m.header.stamp, m);
}

void SimBagWriter::onOdometry(const sim::OdometrySample& s) {
  nav_msgs::Odometry m;
  sim_ros::toOdometry(s, m);
  impl_->writeStatic(m.header.stamp);
  impl_->write(sim_ros::kOdomTopic, m.header.stamp, m);
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(sim_ros::toOdomTransform(m));
  impl_->write("tf", m.header.stamp, tf);
  geometry_msgs::Twist cmd;
  cmd.linear.x = s.command.x();
  cmd.angular.z = s.command.y();
  impl_->write(sim_ros::kCmdVelTopic, m.header.stamp, cmd);
}

void SimBagWriter::onCamera(const sim::CameraFrame& f) {
  const ros::Time t = sim_ros::stamp(f.stamp_ns);
  impl_->writeStatic(t);
  if (impl_->options.images) {
    sim_ros::CameraMessages m;
    sim_ros::toCameraMessages(f, m);
    impl_->write(sim_ros::kRgbTopic, t, m.rgb);
    impl_->write(sim_ros::kDepthTopic, t, m.depth);
    impl_->write(sim_ros::kSemanticTopic, t, m.semantic);
    impl_->write(sim_ros::kRgbInfoTopic, t, m.info);
  }
  if (impl_->options.cloud) {
    sensor_msgs::PointCloud2 pc;
    sim_ros::toCloud(f, pc);
    impl_->write(sim_ros::kCloudTopic, t, pc);
  }
}

void SimBagWriter::onEvent(const sim::SimEvent& e) {
  std_msgs::String m;
  sim_ros::toEvent(e, m);
  impl_->write(sim_ros::kEventsTopic, sim_ros::stamp(e.stamp_ns), m);
}

}  // namespace trav_costmap::ros_adapter
