#include "trav_costmap/ros/traversability_node.hpp"

#include <cmath>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <std_msgs/String.h>

#include "trav_costmap/ros/frames.hpp"
#include "trav_costmap/ros/grid_message.hpp"
#include "trav_costmap/ros/log_text.hpp"

namespace trav_costmap::ros_adapter {

TraversabilityNode::TraversabilityNode(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name), listener_(tf_) {
  const PipelineParams params = loadPipelineParams(pnh);
  predictor_ = std::make_unique<CloudPredictor>(params);
  grid_pub_ = pnh.advertise<trav_costmap::TraversabilityMap>("grid", 2);
  occupancy_pub_ = pnh.advertise<nav_msgs::OccupancyGrid>("traversability", 1);
  cloud_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("cost_cloud", 1);
  timing_pub_ = pnh.advertise<std_msgs::String>("timing", 5);
  warnRemovedParameters(pnh);
  diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 2);
  diagnostics_timer_ = nh.createTimer(ros::Duration(1.0), &TraversabilityNode::publishDiagnostics, this);
  // The callback only keeps the newest cloud (the worker predicts), so roscpp's own queue fills only
  // when clouds arrive faster than they are deserialised (it then drops the oldest, uncounted).
  cloud_sub_ = nh.subscribe(params.cloud_topic, 10, &TraversabilityNode::onCloud, this);
  odom_sub_ = nh.subscribe(params.odom_topic, 10, &TraversabilityNode::onOdom, this);
  ROS_INFO("%s: method '%s', cloud '%s', odom '%s', %.1f m grid at %.2f m; publishing %s", name_.c_str(),
           params.method.method.c_str(), cloud_sub_.getTopic().c_str(), odom_sub_.getTopic().c_str(),
           params.pipeline.geometry.size_x, params.pipeline.geometry.resolution, grid_pub_.getTopic().c_str());
  worker_ = std::thread(&TraversabilityNode::workerLoop, this);  // last: a cloud received before waits
}

void TraversabilityNode::warnRemovedParameters(const ros::NodeHandle& pnh) const {
  if (pnh.hasParam("publish_grid_map")) {
    ROS_WARN("%s: publish_grid_map is set, but traversability_node publishes no grid_map_msgs/GridMap: "
             "convert ~traversability (nav_msgs/OccupancyGrid) with grid_map_ros' GridMapRosConverter::"
             "fromOccupancyGrid, or read ~grid (launch_docs/ros.md)", name_.c_str());
  }
}

TraversabilityNode::~TraversabilityNode() {
  // Stop the callbacks and the worker before the members they use go.
  cloud_sub_.shutdown();
  odom_sub_.shutdown();
  diagnostics_timer_.stop();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void TraversabilityNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  velocity_.v = std::hypot(msg->twist.twist.linear.x, msg->twist.twist.linear.y);
  velocity_.omega = msg->twist.twist.angular.z;
  have_odom_ = true;
}

void TraversabilityNode::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_.received;
    if (waiting_) ++counts_.superseded;  // only the newest cloud matters
    waiting_ = msg;
  }
  wake_.notify_one();
}

void TraversabilityNode::workerLoop() {
  for (;;) {
    sensor_msgs::PointCloud2::ConstPtr msg;
    Velocity v;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || waiting_; });
      if (stop_) return;
      msg.swap(waiting_);
      v = conditioningVelocity(velocity_, predictor_->params().cruise_speed);
      if (!have_odom_ && predictor_->params().cruise_speed < 0.0) {
        ROS_WARN_THROTTLE(10.0, "%s: no odometry on %s yet, using v = 0, w = 0", name_.c_str(),
                          predictor_->params().odom_topic.c_str());
      }
    }
    try {
      predictOne(*msg, v);
    } catch (const std::exception& e) {  // never out of the thread: that would end the node
      std::lock_guard<std::mutex> lock(mutex_);
      counts_.add(CloudOutcome::kFailed);
      last_error_ = e.what();
      ROS_ERROR_THROTTLE(2.0, "%s: %s", name_.c_str(), asciiLog(last_error_).c_str());
    }
  }
}

void TraversabilityNode::predictOne(const sensor_msgs::PointCloud2& msg, const Velocity& v) {
  std::string error;
  const CloudOutcome outcome = predictor_->predict(msg, tf_, v, error);
  const std::string warning = predictor_->takeOneTimeWarning();
  if (!warning.empty()) ROS_WARN("%s: %s", name_.c_str(), asciiLog(warning).c_str());
  std::string summary;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    counts_.add(outcome);
    if (outcome != CloudOutcome::kPredicted) last_error_ = error;
    summary = counts_.summary();
  }
  if (outcome != CloudOutcome::kPredicted) {
    ROS_WARN_THROTTLE(2.0, "%s: %s (%s)", name_.c_str(), asciiLog(error).c_str(), summary.c_str());
    return;
  }
  publishResult(msg, v);
}

void TraversabilityNode::publishResult(const sensor_msgs::PointCloud2& msg, const Velocity& velocity) {
  const PipelineParams& params = predictor_->params();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_predicted_ = ros::Time::now();
  }
  trav_costmap::TraversabilityMap grid;
  toGridMessage(predictor_->result(), predictor_->odomFromLevelled(), params.odom_frame, msg.header.stamp, velocity,
                params.method.method, grid);
  grid_pub_.publish(grid);
  if (occupancy_pub_.getNumSubscribers() > 0) {
    nav_msgs::OccupancyGrid occupancy;
    toOccupancyGrid(predictor_->result(), predictor_->odomFromLevelled(), params.odom_frame, msg.header.stamp,
                    params.lethal_threshold, occupancy);
    occupancy_pub_.publish(occupancy);
  }
  if (cloud_pub_.getNumSubscribers() > 0) {
    sensor_msgs::PointCloud2 cloud;
    toCostCloud(predictor_->result(), predictor_->grid(), predictor_->odomFromLevelled(), params.odom_frame,
                msg.header.stamp, cloud);
    cloud_pub_.publish(cloud);
  }
  std_msgs::String timing;
  timing.data = predictor_->times().toJson();
  timing_pub_.publish(timing);
}

void TraversabilityNode::publishDiagnostics(const ros::TimerEvent&) {
  diagnostic_msgs::DiagnosticStatus status;
  status.name = name_ + ": input";
  status.hardware_id = predictor_->params().cloud_topic;
  CloudCounts counts;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    counts = counts_;
    status.message = counts.summary();
    const double age = last_predicted_.isZero() ? -1.0 : (ros::Time::now() - last_predicted_).toSec();
    const double limit = predictor_->params().expected_update_rate;
    const bool stale = limit > 0.0 && (age < 0.0 || age > limit);
    status.level = stale ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
    if (stale) status.message = "no usable cloud for more than " + std::to_string(limit) + " s; " + status.message;
    if (!last_error_.empty()) {
      diagnostic_msgs::KeyValue kv;
      kv.key = "last_rejection";
      kv.value = asciiLog(last_error_);
      status.values.push_back(kv);
    }
  }
  auto value = [&status](const std::string& key, std::uint64_t n) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key;
    kv.value = std::to_string(n);
    status.values.push_back(kv);
  };
  value("received", counts.received);
  value("superseded", counts.superseded);
  for (int i = 0; i < kNumCloudOutcomes; ++i) value(cloudOutcomeName(static_cast<CloudOutcome>(i)), counts.by_outcome[i]);
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  array.status.push_back(status);
  diagnostics_pub_.publish(array);
}

}  // namespace trav_costmap::ros_adapter
