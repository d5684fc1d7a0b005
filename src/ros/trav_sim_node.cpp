// trav_sim_node: the Bullet off-road simulator on the ROS graph, the way Gazebo would be. It owns the
// clock (/clock, for use_sim_time), publishes the robot's sensors (camera images, camera_info, the
// semantic cloud, IMU, odometry, tf, wheel joint states), the world's ground truth and the
// simulator's events, and drives the robot from /cmd_vel. Parameters, topics and the event format:
// launch_docs/navigation.md.
//
// One thread steps the simulator (it is not thread-safe) and paces it against the wall clock; ROS
// callbacks (cmd_vel, poses, the reset service) run on a spinner thread and reach the simulator
// only under the simulator's mutex.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "trav_costmap/ros/sim_messages.hpp"
#include "trav_costmap/sim/simulator.hpp"

namespace trav_costmap::ros_adapter {
namespace {

constexpr const char* kUsage = R"(usage: rosrun trav_costmap trav_sim_node [_param:=value ...]

Runs the trav_costmap off-road simulator as a ROS node (a Gazebo stand-in): publishes /clock
(set /use_sim_time true in the other nodes), camera/{color,depth,semantic}/image_raw and
camera_info, camera/depth/points (semantic PointCloud2), imu/data, odom, tf, joint_states,
sim/ground_truth (latched OccupancyGrid) and sim/events; drives the robot from cmd_vel.

Private parameters (defaults in brackets):
  ~scene             scene preset: forest, hill [forest]
  ~seed              scene seed [1]
  ~override          YAML override file applied over the preset [none]
  ~urdf              robot URDF [the scene's, urdf/husky_like.urdf]
  ~real_time_factor  target simulated seconds per wall second; <= 0: as fast as possible [1.0]
  ~cmd_timeout       [s, simulated] stop when no cmd_vel arrives for this long [0.5]
  ~camera_width, ~camera_height [px], ~camera_rate [Hz], ~camera_threads: override the scene's
  ~start_x, ~start_y [m], ~start_yaw [rad]: start pose (read again by each sim/reset call)
  ~ground_truth_resolution  [m] cell of sim/ground_truth [0.1]
  ~set_robot_description    put the URDF on /robot_description if it is not set [true]
Services: sim/reset (std_srvs/Trigger): back to the start pose (or refused, with the reason).
Topics in: cmd_vel (geometry_msgs/Twist), sim/set_pose (geometry_msgs/PoseStamped),
  initialpose (geometry_msgs/PoseWithCovarianceStamped, rviz's "2D Pose Estimate").
Details: launch_docs/navigation.md
)";

/// [s of wall time] the pacing catches up on a delay up to this long; beyond it, it starts afresh.
constexpr double kMaxDebt = 1.0;

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct NodeParams {
  double real_time_factor = 1.0;
  double cmd_timeout = 0.5;
  double ground_truth_resolution = 0.1;
  bool set_robot_description = true;
};

/// Reads the scene and the node's parameters. @throw std::invalid_argument naming the parameter.
sim::SimConfig loadConfig(const ros::NodeHandle& pnh, NodeParams& p) {
  const std::string scene = pnh.param<std::string>("scene", "forest");
  const int seed = pnh.param("seed", 1);
  if (seed < 0) throw std::invalid_argument("~seed must be >= 0, got " + std::to_string(seed));
  sim::SimConfig c = sim::loadSimConfig(scene, std::uint64_t(seed), pnh.param<std::string>("override", ""));
  const std::string urdf = pnh.param<std::string>("urdf", "");
  if (!urdf.empty()) c.vehicle.urdf = urdf;
  const int width = pnh.param("camera_width", 0), height = pnh.param("camera_height", 0);
  const int threads = pnh.param("camera_threads", 0);
  const double rate = pnh.param("camera_rate", 0.0);
  if (width > 0) c.camera.width = width;
  if (height > 0) c.camera.height = height;
  if (threads > 0) c.camera.threads = threads;
  if (rate > 0) c.camera.rate = rate;
  c.start_x = pnh.param("start_x", c.start_x);
  c.start_y = pnh.param("start_y", c.start_y);
  c.start_yaw = pnh.param("start_yaw", c.start_yaw);
  c.validate();
  p.real_time_factor = pnh.param("real_time_factor", p.real_time_factor);
  p.cmd_timeout = pnh.param("cmd_timeout", p.cmd_timeout);
  p.ground_truth_resolution = pnh.param("ground_truth_resolution", p.ground_truth_resolution);
  p.set_robot_description = pnh.param("set_robot_description", p.set_robot_description);
  if (!std::isfinite(p.real_time_factor))
    throw std::invalid_argument("~real_time_factor must be a number (<= 0: as fast as possible)");
  if (!(p.cmd_timeout > 0)) throw std::invalid_argument("~cmd_timeout must be > 0 s");
  if (!(p.ground_truth_resolution >= 0.02 && p.ground_truth_resolution <= 5.0))
    throw std::invalid_argument("~ground_truth_resolution must be in [0.02, 5] m");
  return c;
}

}  // namespace

class SimNode : public sim::SensorSink {
 public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const sim::SimConfig& config, const NodeParams& params)
      : nh_(nh), pnh_(pnh), params_(params), sim_(config) {
    const std::string start_problem = sim_.placementProblem(config.start_x, config.start_y);
    if (!start_problem.empty())
      throw std::invalid_argument("the start pose (~start_x, ~start_y) is unusable: " + start_problem);
    sim_.setSink(this);
    namespace t = sim_ros;
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    rgb_pub_ = nh.advertise<sensor_msgs::Image>(t::kRgbTopic, 2);
    depth_pub_ = nh.advertise<sensor_msgs::Image>(t::kDepthTopic, 2);
    semantic_pub_ = nh.advertise<sensor_msgs::Image>(t::kSemanticTopic, 2);
    rgb_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(t::kRgbInfoTopic, 2);
    depth_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(t::kDepthInfoTopic, 2);
    semantic_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(t::kSemanticInfoTopic, 2);
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>(t::kCloudTopic, 2);
    imu_pub_ = nh.advertise<sensor_msgs::Imu>(t::kImuTopic, 50);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>(t::kOdomTopic, 20);
    joint_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 20);
    events_pub_ = nh.advertise<std_msgs::String>(t::kEventsTopic, 20);
    // Computed before advertising: a subscriber that connects while the publisher has no message
    // yet can miss a latched message published a moment later.
    nav_msgs::OccupancyGrid truth;
    sim_ros::toOccupancyGrid(sim::groundTruthGrid(sim_.world(), params_.ground_truth_resolution),
                             sim_ros::stamp(0), truth);
    truth_pub_ = nh.advertise<nav_msgs::OccupancyGrid>(t::kGroundTruthTopic, 1, /*latch=*/true);
    truth_pub_.publish(truth);

    static_tf_.sendTransform(t::staticTransforms(sim_.vehicle(), t::stamp(0)));
    if (params_.set_robot_description && !nh.hasParam("robot_description")) {
      nh.setParam("robot_description", readFile(sim_.config().vehicle.urdf));
    }

    cmd_sub_ = nh.subscribe("cmd_vel", 10, &SimNode::onCmdVel, this);
    pose_sub_ = nh.subscribe("sim/set_pose", 2, &SimNode::onSetPose, this);
    initial_pose_sub_ = nh.subscribe("initialpose", 2, &SimNode::onInitialPose, this);
    reset_srv_ = nh.advertiseService("sim/reset", &SimNode::onReset, this);

    const auto& c = sim_.config();
    ROS_INFO(
        "trav_sim_node: scene '%s' seed %llu, camera %dx%d at %.1f Hz, physics %.0f Hz, real-time factor %s, "
        "start (%.2f, %.2f, yaw %.2f)",
        c.preset.c_str(), static_cast<unsigned long long>(c.seed), c.camera.width, c.camera.height,
        c.camera.rate, c.physics_rate,
        params_.real_time_factor > 0 ? std::to_string(params_.real_time_factor).c_str()
                                     : "as fast as possible",
        c.start_x, c.start_y, c.start_yaw);
  }

  /// Steps the simulator until ROS shuts down.
  void run() {
    using Clock = std::chrono::steady_clock;
    const double rtf = params_.real_time_factor;
    auto wall_ref = Clock::now();
    std::int64_t sim_ref = sim_.timeNs();
    auto report_wall = wall_ref;
    std::int64_t report_sim = sim_ref;
    const std::int64_t timeout_ns = std::int64_t(params_.cmd_timeout * 1e9);
    while (ros::ok()) {
      {
        std::lock_guard<std::mutex> lock(sim_mutex_);
        const std::int64_t now = sim_.timeNs();
        Command cmd;
        {
          std::lock_guard<std::mutex> c(cmd_mutex_);
          cmd = cmd_;
        }
        if (cmd.active && now - cmd.stamp_ns > timeout_ns) {
          std::lock_guard<std::mutex> c(cmd_mutex_);
          cmd_.active = false;
          cmd.active = false;
          ROS_DEBUG("trav_sim_node: no cmd_vel for %.2f s, stopping", params_.cmd_timeout);
        }
        sim_.setCommand(cmd.active ? cmd.v : 0.0, cmd.active ? cmd.w : 0.0);
        sim_.step();
        sim_now_ns_ = sim_.timeNs();
      }
      rosgraph_msgs::Clock clock;
      clock.clock = sim_ros::stamp(sim_now_ns_);
      clock_pub_.publish(clock);

      const auto wall = Clock::now();
      if (rtf > 0) {
        const double ahead = double(sim_now_ns_ - sim_ref) * 1e-9 / rtf -
                             std::chrono::duration<double>(wall - wall_ref).count();
        if (ahead > 0) {
          std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
        } else if (ahead < -kMaxDebt) {
          // Far behind (the CPU was taken away): do not race through a long burst of simulated
          // time, start pacing afresh. Smaller debts are caught up by not sleeping.
          ROS_WARN_THROTTLE(10.0,
                            "trav_sim_node: cannot keep the real-time factor %.2f (%.2f s behind); a smaller "
                            "camera or a lower camera_rate helps",
                            rtf, -ahead);
          wall_ref = wall;
          sim_ref = sim_now_ns_;
        }
      }
      const double since = std::chrono::duration<double>(wall - report_wall).count();
      if (since >= 30.0) {
        const VehicleStateLog s = stateLog();
        ROS_INFO(
            "trav_sim_node: t = %.1f s, real-time factor %.2f over the last %.0f s, robot at (%.2f, %.2f)",
            double(sim_now_ns_) * 1e-9, double(sim_now_ns_ - report_sim) * 1e-9 / since, since, s.x, s.y);
        report_wall = wall;
        report_sim = sim_now_ns_;
      }
    }
  }

  // --- SensorSink: called from run()'s sim_.step(), under sim_mutex_ ---------------------------------
  void onImu(const sim::ImuSample& s) override { publishAs<sensor_msgs::Imu>(imu_pub_, s, sim_ros::toImu); }

  void onOdometry(const sim::OdometrySample& s) override {
    const auto m = publishAs<nav_msgs::Odometry>(odom_pub_, s, sim_ros::toOdometry);
    tf_.sendTransform(sim_ros::toOdomTransform(m));
    last_pose_ = s.pose;
    publishJoints(s);
  }

  void onCamera(const sim::CameraFrame& f) override {
    if (rgb_pub_.getNumSubscribers() + depth_pub_.getNumSubscribers() + semantic_pub_.getNumSubscribers() +
            rgb_info_pub_.getNumSubscribers() + depth_info_pub_.getNumSubscribers() +
            semantic_info_pub_.getNumSubscribers() >
        0) {
      sim_ros::CameraMessages m;
      sim_ros::toCameraMessages(f, m);
      rgb_pub_.publish(m.rgb);
      depth_pub_.publish(m.depth);
      semantic_pub_.publish(m.semantic);
      rgb_info_pub_.publish(m.info);
      depth_info_pub_.publish(m.info);
      semantic_info_pub_.publish(m.info);
    }
    if (cloud_pub_.getNumSubscribers() > 0) {
      sensor_msgs::PointCloud2 pc;
      sim_ros::toCloud(f, pc);
      cloud_pub_.publish(pc);
    }
  }

  void onEvent(const sim::SimEvent& e) override {
    const auto m = publishAs<std_msgs::String>(events_pub_, e, sim_ros::toEvent);
    ROS_WARN("trav_sim_node: event: %s", m.data.c_str());
  }

 private:
  /// Converts `sample` with `convert(sample, msg)`, publishes it and returns it.
  template <typename Msg, typename Sample, typename Convert>
  static Msg publishAs(ros::Publisher& pub, const Sample& sample, Convert convert) {
    Msg m;
    convert(sample, m);
    pub.publish(m);
    return m;
  }

  struct Command {
    double v = 0, w = 0;
    std::int64_t stamp_ns = 0;
    bool active = false;
  };
  struct VehicleStateLog {
    double x, y;
  };

  VehicleStateLog stateLog() {
    std::lock_guard<std::mutex> lock(sim_mutex_);
    return {last_pose_.translation().x(), last_pose_.translation().y()};
  }

  void publishJoints(const sim::OdometrySample& s) {
    // Wheel angles from the body's speed and yaw rate (skid steer: no slip modelled here); they only
    // turn the wheels in rviz.
    const auto& m = sim_.vehicle();
    const double dt = last_joint_ns_ > 0 ? double(s.stamp_ns - last_joint_ns_) * 1e-9 : 0.0;
    last_joint_ns_ = s.stamp_ns;
    const double half_track = 0.5 * m.track;
    const double left = s.linear_velocity.x() - s.angular_velocity.z() * half_track;
    const double right = s.linear_velocity.x() + s.angular_velocity.z() * half_track;
    wheel_angle_[0] += left / m.wheel_radius * dt;
    wheel_angle_[1] += right / m.wheel_radius * dt;
    sensor_msgs::JointState js;
    js.header.stamp = sim_ros::stamp(s.stamp_ns);
    js.name = {"front_left_wheel_joint", "front_right_wheel_joint", "rear_left_wheel_joint",
               "rear_right_wheel_joint"};
    js.position = {wheel_angle_[0], wheel_angle_[1], wheel_angle_[0], wheel_angle_[1]};
    js.velocity = {left / m.wheel_radius, right / m.wheel_radius, left / m.wheel_radius,
                   right / m.wheel_radius};
    joint_pub_.publish(js);
  }

  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
    const geometry_msgs::Twist& t = *msg;
    const double all[6] = {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
    Command cmd;
    cmd.stamp_ns = sim_now_ns_;
    for (double x : all) {
      if (!std::isfinite(x)) {
        ROS_WARN_THROTTLE(
            2.0,
            "trav_sim_node: refused cmd_vel with a non-finite value (linear %g %g %g, angular %g %g "
            "%g); the robot brakes",
            all[0], all[1], all[2], all[3], all[4], all[5]);
        std::lock_guard<std::mutex> lock(cmd_mutex_);
        cmd_ = cmd;  // inactive: stop now
        return;
      }
    }
    // Planners leave small numerical residues in the unused axes; only warn about real requests.
    if (std::abs(t.linear.y) > 0.01 || std::abs(t.linear.z) > 0.01 || std::abs(t.angular.x) > 0.01 ||
        std::abs(t.angular.y) > 0.01) {
      ROS_WARN_THROTTLE(
          10.0,
          "trav_sim_node: cmd_vel: a skid-steer robot uses linear.x and angular.z only; ignoring "
          "linear.y = %g, linear.z = %g, angular.x = %g, angular.y = %g",
          t.linear.y, t.linear.z, t.angular.x, t.angular.y);
    }
    const auto& vc = sim_.config().vehicle;
    cmd.v = std::clamp(t.linear.x, -vc.max_speed, vc.max_speed);
    cmd.w = std::clamp(t.angular.z, -vc.max_yaw_rate, vc.max_yaw_rate);
    if (cmd.v != t.linear.x || cmd.w != t.angular.z) {
      ROS_WARN_THROTTLE(
          5.0,
          "trav_sim_node: cmd_vel (%.3f m/s, %.3f rad/s) beyond the robot's limits (%.1f m/s, %.1f "
          "rad/s); clamped to (%.3f, %.3f)",
          t.linear.x, t.angular.z, vc.max_speed, vc.max_yaw_rate, cmd.v, cmd.w);
    }
    cmd.active = true;
    std::lock_guard<std::mutex> lock(cmd_mutex_);
    cmd_ = cmd;
  }

  /// Moves the robot to (x, y, yaw) or says why not (empty when done).
  std::string teleport(double x, double y, double yaw) {
    if (!std::isfinite(yaw)) return "the heading is not finite";
    std::lock_guard<std::mutex> lock(sim_mutex_);
    std::string problem = sim_.placementProblem(x, y);
    if (!problem.empty()) return problem;
    {
      std::lock_guard<std::mutex> c(cmd_mutex_);
      cmd_ = Command{};
    }
    sim_.setCommand(0, 0);
    sim_.resetPose(x, y, yaw);
    ROS_INFO("trav_sim_node: robot placed at (%.2f, %.2f), yaw %.2f", x, y, yaw);
    return {};
  }

  void onPose(const std::string& source, const std::string& frame, const geometry_msgs::Pose& p) {
    if (!frame.empty() && frame != sim_ros::kOdomFrame && frame != "map") {
      ROS_WARN("trav_sim_node: refused %s: poses are in 'odom' (or 'map', the same here), got '%s'",
               source.c_str(), frame.c_str());
      return;
    }
    const std::string problem = teleport(p.position.x, p.position.y, yawOf(p.orientation));
    if (!problem.empty()) ROS_WARN("trav_sim_node: refused %s: %s", source.c_str(), problem.c_str());
  }
  void onSetPose(const geometry_msgs::PoseStamped::ConstPtr& m) {
    onPose("sim/set_pose", m->header.frame_id, m->pose);
  }
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) {
    onPose("initialpose", m->header.frame_id, m->pose.pose);
  }

  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    const auto& c = sim_.config();
    const double x = pnh_.param("start_x", c.start_x), y = pnh_.param("start_y", c.start_y);
    const double yaw = pnh_.param("start_yaw", c.start_yaw);
    const std::string problem = teleport(x, y, yaw);
    res.success = problem.empty();
    std::ostringstream msg;
    if (res.success) {
      msg << "robot placed at (" << x << ", " << y << "), yaw " << yaw;
    } else {
      msg << "refused: " << problem;
      ROS_WARN("trav_sim_node: sim/reset %s", msg.str().c_str());
    }
    res.message = msg.str();
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  NodeParams params_;
  sim::Simulator sim_;
  std::mutex sim_mutex_;  // sim_ and what the sink callbacks touch
  std::mutex cmd_mutex_;
  Command cmd_;
  std::atomic<std::int64_t> sim_now_ns_{0};
  Eigen::Isometry3d last_pose_ = Eigen::Isometry3d::Identity();
  std::int64_t last_joint_ns_ = 0;
  double wheel_angle_[2] = {0, 0};

  ros::Publisher clock_pub_, rgb_pub_, depth_pub_, semantic_pub_, rgb_info_pub_, depth_info_pub_,
      semantic_info_pub_, cloud_pub_, imu_pub_, odom_pub_, joint_pub_, events_pub_, truth_pub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::Subscriber cmd_sub_, pose_sub_, initial_pose_sub_;
  ros::ServiceServer reset_srv_;
};

}  // namespace trav_costmap::ros_adapter

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << trav_costmap::ros_adapter::kUsage;
      return 0;
    }
  }
  ros::init(argc, argv, "trav_sim_node");
  ros::NodeHandle nh, pnh("~");
  try {
    trav_costmap::ros_adapter::NodeParams params;
    const auto config = trav_costmap::ros_adapter::loadConfig(pnh, params);
    trav_costmap::ros_adapter::SimNode node(nh, pnh, config, params);
    ros::AsyncSpinner spinner(1);
    spinner.start();
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("trav_sim_node: %s", e.what());
    return 1;
  }
  return 0;
}
