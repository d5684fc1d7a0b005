#include "trav_costmap/ros/traversability_node.hpp"

#include <cmath>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <std_msgs/String.h>

#include "trav_costmap/ros/diagnostics.hpp"
#include "trav_costmap/ros/frames.hpp"
#include "trav_costmap/ros/grid_message.hpp"
#include "trav_costmap/ros/log_text.hpp"
#include "trav_costmap/ros/pipeline_params.hpp"

namespace trav_costmap::ros_adapter {

TraversabilityNode::TraversabilityNode(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name), listener_(tf_) {
  const CostmapConfig params = loadCostmapConfig(pnh, {"publish_grid_map"});
  predictor_ = std::make_unique<CloudPredictor>(params);
  health_ = InputHealth(params.expected_update_rate);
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
    health_.received(static_cast<bool>(waiting_));  // only the newest cloud matters
    waiting_ = msg;
    waiting_received_ = ros::Time::now();
  }
  wake_.notify_one();
}

void TraversabilityNode::workerLoop() {
  for (;;) {
    sensor_msgs::PointCloud2::ConstPtr msg;
    ros::Time received;
    Velocity v;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || waiting_; });
      if (stop_) return;
      msg.swap(waiting_);
      received = waiting_received_;
      v = conditioningVelocity(velocity_, predictor_->params().cruise_speed);
      if (!have_odom_ && predictor_->params().cruise_speed < 0.0) {
        ROS_WARN_THROTTLE(10.0, "%s: no odometry on %s yet, using v = 0, w = 0", name_.c_str(),
                          predictor_->params().odom_topic.c_str());
      }
    }
    try {
      predictOne(*msg, v, received);
    } catch (const std::exception& e) {  // never out of the thread: that would end the node
      std::lock_guard<std::mutex> lock(mutex_);
      health_.record(CloudOutcome::kFailed, received.toSec(), e.what());
      ROS_ERROR_THROTTLE(2.0, "%s: %s", name_.c_str(), asciiLog(e.what()).c_str());
    }
  }
}

void TraversabilityNode::predictOne(const sensor_msgs::PointCloud2& msg, const Velocity& v,
                                    const ros::Time& received) {
  std::string error;
  const CloudOutcome outcome = predictor_->predict(msg, tf_, v, error);
  const std::string warning = predictor_->takeOneTimeWarning();
  if (!warning.empty()) ROS_WARN("%s: %s", name_.c_str(), asciiLog(warning).c_str());
  std::string summary;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    health_.record(outcome, received.toSec(), error);
    summary = health_.counts().summary();
  }
  if (outcome != CloudOutcome::kPredicted) {
    ROS_WARN_THROTTLE(2.0, "%s: %s (%s)", name_.c_str(), asciiLog(error).c_str(), summary.c_str());
    return;
  }
  publishResult(msg, v);
}

void TraversabilityNode::publishResult(const sensor_msgs::PointCloud2& msg, const Velocity& velocity) {
  const CostmapConfig& params = predictor_->params();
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
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    array.status.push_back(
        inputStatus(health_, array.header.stamp.toSec(), name_ + ": input", predictor_->params().cloud_topic));
  }
  diagnostics_pub_.publish(array);
}

}  // namespace trav_costmap::ros_adapter
