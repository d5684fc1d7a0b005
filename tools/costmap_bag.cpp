#include "costmap_bag.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>

#include "trav_costmap/ros/cloud_predictor.hpp"
#include "trav_costmap/ros/frames.hpp"
#include "trav_costmap/ros/grid_message.hpp"

namespace trav_costmap::tools {
namespace {


struct BagOptions {
  std::string cloud_topic, odom_topic, occupancy_topic, grid_topic;
  std::optional<Velocity> fixed_velocity;  ///< --velocity: instead of odometry
  long every = 1;
  double start = 0.0, end = INFINITY;       ///< [s] from the bag's first message
  bool pictures = true;
};

BagOptions bagOptions(const cli::Options& opt) {
  BagOptions b;
  b.cloud_topic = opt.get("cloud-topic", "/camera/depth/points");
  b.odom_topic = opt.get("odom-topic", "/odom");
  b.occupancy_topic = opt.get("occupancy-topic", "/traversability_node/traversability");
  b.grid_topic = opt.get("grid-topic", "/traversability_node/grid");
  if (opt.has("velocity")) b.fixed_velocity = parseVelocity(opt.get("velocity", ""), "--velocity");
  b.every = opt.getInt("every", 1);
  if (b.every < 1) throw std::invalid_argument("--every must be >= 1");
  b.start = opt.getDouble("start", 0.0);
  b.end = opt.getDouble("end", INFINITY);
  if (!(b.start >= 0.0) || !(b.end > b.start)) throw std::invalid_argument("--start and --end need 0 <= start < end [s]");
  b.pictures = !opt.has("no-pictures");
  return b;
}

// The topics of the bag by name → type.
std::map<std::string, std::string> topicTypes(const rosbag::Bag& bag) {
  std::map<std::string, std::string> types;
  rosbag::View all(bag);
  for (const auto* c : all.getConnections()) types[c->topic] = c->datatype;
  return types;
}

// @throw std::invalid_argument naming the topic: absent (with the topics of that type the bag has)
// or of another type.
void requireTopic(const std::map<std::string, std::string>& types, const std::string& path, const std::string& topic,
                  const std::string& type, const std::string& option) {
  const auto it = types.find(topic);
  if (it != types.end() && it->second == type) return;
  if (it != types.end()) {
    throw std::invalid_argument(path + ": topic " + topic + " carries " + it->second + ", but it is used as " + type +
                                "; name the right topic with " + option);
  }
  std::string others;
  for (const auto& [t, ty] : types)
    if (ty == type) others += (others.empty() ? "" : ", ") + t;
  throw std::invalid_argument(path + ": no messages on " + topic + " (" + option + "); its " + type + " topics: " +
                              (others.empty() ? "none" : others));
}

// Every transform of /tf and /tf_static into `tf`; returns how many.
std::size_t loadTransforms(const rosbag::Bag& bag, tf2_ros::Buffer& tf) {
  std::size_t n = 0;
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  for (const rosbag::MessageInstance& m : view) {
    const auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    for (const auto& t : msg->transforms) {
      try {
        tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
        ++n;
      } catch (const std::exception& e) {
        std::cerr << "\ntrav_costmap: bad transform on " << m.getTopic() << " at t = " << t.header.stamp.toSec()
                  << ": " << e.what() << "\n";
      }
    }
  }
  return n;
}

// The clouds that will be processed: in [start, end] and every Nth of those.
struct CloudSelection {
  ros::Time begin;
  BagOptions b;
  std::size_t seen = 0;
  bool inRange(const ros::Time& t) const {
    const double s = (t - begin).toSec();
    return s >= b.start && s <= b.end;
  }
  bool take(const ros::Time& t) { return inRange(t) && (seen++ % static_cast<std::size_t>(b.every)) == 0; }
};

std::size_t countSelected(const rosbag::Bag& bag, CloudSelection selection) {
  rosbag::View view(bag, rosbag::TopicQuery(selection.b.cloud_topic));
  std::size_t n = 0;
  for (const rosbag::MessageInstance& m : view) n += selection.take(m.getTime());
  return n;
}

// Where the results go, and what was written.
class Outputs {
 public:
  Outputs(const std::filesystem::path& dir, const cli::Options& opt, const BagOptions& b, const CostmapConfig& c)
      : dir_(dir), b_(b), config_(c) {
    std::filesystem::create_directories(dir);
    if (opt.has("occupancy-bag")) {
      bag_path_ = opt.get("occupancy-bag", "");
      bag_ = std::make_unique<rosbag::Bag>(bag_path_, rosbag::bagmode::Write);
    }
  }

  void add(const ros_adapter::CloudPredictor& p, const Velocity& v, const ros::Time& record_time) {
    const TraversabilityGrid& grid = p.result();
    const ros::Time stamp = p.stamp();
    const Eigen::Isometry3d& pose = p.odomFromLevelled();
    const double yaw = std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
    stack_.add(grid, {static_cast<std::int32_t>(stamp.sec), static_cast<std::int32_t>(stamp.nsec),
                      float(pose.translation().x()), float(pose.translation().y()), float(yaw), v});
    if (b_.pictures) {
      CostmapImageConfig image;
      char title[64];
      std::snprintf(title, sizeof title, " t = %.3f s", stamp.toSec());
      image.title = config_.method.method + title;
      writeTraversabilityPng(grid, (dir_ / ("costmap_" + stampName(stamp.sec, stamp.nsec) + ".png")).string(), image);
    }
    if (bag_) writeMessages(p, v, record_time);
  }

  void close(const std::string& source, const std::string& frame) {
    const std::string grids = (dir_ / "grids.safetensors").string();
    stack_.save(grids, {{"method", config_.method.method}, {"frame", frame}, {"bag", source},
                        {"cloud_topic", b_.cloud_topic}});
    if (stack_.size()) std::printf("  grids: %s (%zu)\n", grids.c_str(), stack_.size());
    if (b_.pictures && stack_.size()) std::printf("  pictures: %s/costmap_<stamp>.png (%zu)\n", dir_.c_str(), stack_.size());
    if (bag_) {
      bag_->close();
      std::printf("  occupancy bag: %s (%zu on %s, %zu on %s)\n", bag_path_.c_str(), stack_.size(),
                  b_.occupancy_topic.c_str(), stack_.size(), b_.grid_topic.c_str());
    }
  }

 private:
  void writeMessages(const ros_adapter::CloudPredictor& p, const Velocity& v, const ros::Time& record_time) {
    const std::string& frame = p.params().odom_frame;
    nav_msgs::OccupancyGrid occupancy;
    ros_adapter::toOccupancyGrid(p.result(), p.odomFromLevelled(), frame, p.stamp(), config_.lethal_threshold, occupancy);
    bag_->write(b_.occupancy_topic, record_time, occupancy);
    trav_costmap::TraversabilityMap map;
    ros_adapter::toGridMessage(p.result(), p.odomFromLevelled(), frame, p.stamp(), v, config_.method.method, map);
    bag_->write(b_.grid_topic, record_time, map);
  }

  std::filesystem::path dir_;
  BagOptions b_;
  const CostmapConfig& config_;
  GridStack stack_;
  std::string bag_path_;
  std::unique_ptr<rosbag::Bag> bag_;
};

CostmapConfig predictorParams(const cli::Options& opt, const CostmapConfig& c, const BagOptions& b) {
  CostmapConfig p = c;
  p.cloud_topic = b.cloud_topic;
  p.odom_topic = b.odom_topic;
  p.robot_frame = opt.get("robot-frame", p.robot_frame);
  p.odom_frame = opt.get("odom-frame", p.odom_frame);
  // The whole tf of the bag is loaded before the first cloud: nothing to wait for.
  p.transform_tolerance = 1e-3;
  const long max_points = opt.getInt("max-points", static_cast<long>(p.max_points));
  if (max_points < 1) throw std::invalid_argument("--max-points must be >= 1");
  p.max_points = static_cast<std::size_t>(max_points);
  return p;
}

// Counts and names (the first few) clouds that gave no grid.
struct Rejections {
  CloudCounts counts;
  std::size_t before_odom = 0;
  void report(CloudOutcome outcome, const std::string& error) {
    counts.add(outcome);
    if (outcome != CloudOutcome::kPredicted && counts.rejected() <= 5) std::cerr << "\ntrav_costmap: " << error << "\n";
  }
};

int finish(const Rejections& r, const CostmapConfig& p, const std::string& path) {
  std::printf("trav_costmap: %s: %s\n", path.c_str(), r.counts.summary().c_str());
  if (r.before_odom > 0) {
    std::printf("  %zu clouds came before the first odometry on %s: computed with v = 0, omega = 0\n", r.before_odom,
                p.odom_topic.c_str());
  }
  if (r.counts.count(CloudOutcome::kPredicted) > 0) return 0;
  if (r.counts.received == 0) {
    std::cerr << "trav_costmap: " << path << ": no cloud on " << p.cloud_topic << " in the chosen time range\n";
  } else if (r.counts.count(CloudOutcome::kNoTransform) == r.counts.received) {
    std::cerr << "trav_costmap: " << path << ": none of the " << r.counts.received << " clouds could be placed: "
              << "the bag's /tf and /tf_static have no transform from their frame to " << p.robot_frame
              << " (--robot-frame) and " << p.odom_frame << " (--odom-frame)\n";
  } else {
    std::cerr << "trav_costmap: " << path << ": no cloud gave a grid (reasons above)\n";
  }
  return 1;
}

}  // namespace

int runCostmapBag(const std::string& path, const cli::Options& opt, const CostmapConfig& config) {
  const BagOptions b = bagOptions(opt);
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::invalid_argument(path + ": cannot read the bag (" + e.what() + ")");
  }
  const auto types = topicTypes(bag);
  requireTopic(types, path, b.cloud_topic, "sensor_msgs/PointCloud2", "--cloud-topic");
  if (!b.fixed_velocity) requireTopic(types, path, b.odom_topic, "nav_msgs/Odometry", "--odom-topic (or --velocity V,W)");
  const CostmapConfig params = predictorParams(opt, config, b);
  ros_adapter::CloudPredictor predictor(params);
  tf2_ros::Buffer tf(ros::Duration(1e6));
  tf.setUsingDedicatedThread(true);  // all of the bag's tf is in before the first lookup
  const std::size_t transforms = loadTransforms(bag, tf);
  CloudSelection selection{rosbag::View(bag).getBeginTime(), b};
  const std::size_t total = countSelected(bag, selection);
  std::printf("trav_costmap: %s: %zu transforms; %zu clouds on %s to process; method '%s'\n", path.c_str(), transforms,
              total, b.cloud_topic.c_str(), config.method.method.c_str());
  Outputs out(opt.get("out", "trav_costmap_out"), opt, b, config);
  Rejections rejections;
  Progress progress(total);
  std::optional<Velocity> odom_velocity;
  std::vector<std::string> topics{b.cloud_topic};
  if (!b.fixed_velocity) topics.push_back(b.odom_topic);
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(topics))) {
    if (m.getTopic() != b.cloud_topic) {
      if (const auto o = m.instantiate<nav_msgs::Odometry>())
        odom_velocity = Velocity{std::hypot(o->twist.twist.linear.x, o->twist.twist.linear.y), o->twist.twist.angular.z};
      continue;
    }
    if (!selection.take(m.getTime())) continue;
    const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    if (!cloud) continue;
    const Velocity v = b.fixed_velocity ? *b.fixed_velocity : odom_velocity.value_or(Velocity{0.0, 0.0});
    rejections.before_odom += !b.fixed_velocity && !odom_velocity;
    ++rejections.counts.received;
    std::string error;
    const CloudOutcome outcome = predictor.predict(*cloud, tf, v, error, b.cloud_topic);
    if (const std::string notice = predictor.takeOneTimeWarning(); !notice.empty()) std::cerr << "\ntrav_costmap: " << notice << "\n";
    rejections.report(outcome, error);
    if (outcome == CloudOutcome::kPredicted) out.add(predictor, v, m.getTime());
    progress.update(rejections.counts.received, "t = " + std::to_string(cloud->header.stamp.toSec()) + " s: " +
                                                    cloudOutcomeName(outcome));
  }
  progress.finish();
  const int rc = finish(rejections, params, path);
  out.close(path, params.odom_frame);
  return rc;
}

}  // namespace trav_costmap::tools
