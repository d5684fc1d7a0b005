// traversability_node: the costmap pipeline as a ROS node, for rviz and for planners that read an
// OccupancyGrid. Subscribes a semantic cloud and odometry; publishes ~traversability
// (nav_msgs/OccupancyGrid in the odom frame, 0–100, −1 unknown), ~cost_cloud (PointCloud2, intensity
// = traversability) and ~timing (std_msgs/String, one JSON line per update).
#include <iostream>
#include <memory>
#include <mutex>
#include <string>

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_listener.h>

#include "trav_costmap/ros/cloud_predictor.hpp"

namespace trav_costmap::ros_glue {

class TraversabilityNode {
 public:
  TraversabilityNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const PipelineParams& params)
      : predictor_(params), listener_(tf_) {
    grid_pub_ = pnh.advertise<nav_msgs::OccupancyGrid>("traversability", 1);
    cloud_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("cost_cloud", 1);
    timing_pub_ = pnh.advertise<std_msgs::String>("timing", 5);
    cloud_sub_ = nh.subscribe(params.cloud_topic, 1, &TraversabilityNode::onCloud, this);
    odom_sub_ = nh.subscribe(params.odom_topic, 10, &TraversabilityNode::onOdom, this);
    ROS_INFO("traversability_node: method '%s', cloud '%s', odom '%s', %.1f m grid at %.2f m",
             params.method.method.c_str(), cloud_sub_.getTopic().c_str(), odom_sub_.getTopic().c_str(),
             params.pipeline.geometry.size_x, params.pipeline.geometry.resolution);
  }

 private:
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(velocity_mutex_);
    velocity_.v = std::hypot(msg->twist.twist.linear.x, msg->twist.twist.linear.y);
    velocity_.omega = msg->twist.twist.angular.z;
    have_odom_ = true;
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    Velocity v;
    {
      std::lock_guard<std::mutex> lock(velocity_mutex_);
      v = velocity_;
      if (!have_odom_) ROS_WARN_THROTTLE(10.0, "traversability_node: no odometry on %s yet, using v = ω = 0",
                                         odom_sub_.getTopic().c_str());
    }
    std::string error;
    const bool ok = predictor_.predict(*msg, tf_, v, error);
    const std::string notice = predictor_.takeNotice();
    if (!notice.empty()) ROS_WARN("traversability_node: %s", notice.c_str());
    if (!ok) {
      ROS_WARN_THROTTLE(2.0, "traversability_node: %s", error.c_str());
      return;
    }
    const auto& params = predictor_.params();
    nav_msgs::OccupancyGrid grid;
    toOccupancyGrid(predictor_.result(), predictor_.odomFromG(), params.odom_frame, msg->header.stamp,
                    params.lethal_threshold, grid);
    grid_pub_.publish(grid);
    if (cloud_pub_.getNumSubscribers() > 0) {
      sensor_msgs::PointCloud2 cloud;
      toCostCloud(predictor_.result(), predictor_.grid(), predictor_.odomFromG(), params.odom_frame,
                  msg->header.stamp, cloud);
      cloud_pub_.publish(cloud);
    }
    std_msgs::String timing;
    timing.data = predictor_.times().toJson();
    timing_pub_.publish(timing);
  }

  CloudPredictor predictor_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Publisher grid_pub_, cloud_pub_, timing_pub_;
  ros::Subscriber cloud_sub_, odom_sub_;
  std::mutex velocity_mutex_;
  Velocity velocity_;
  bool have_odom_ = false;
};

}  // namespace trav_costmap::ros_glue

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::cout << "usage: rosrun trav_costmap traversability_node [_param:=value ...]\n\n"
                   "Predicts a traversability costmap from a semantic point cloud and odometry.\n"
                   "Publishes ~traversability (nav_msgs/OccupancyGrid), ~cost_cloud, ~timing.\n"
                   "Parameters and topics: launch_docs/ros.md\n";
      return 0;
    }
  }
  ros::init(argc, argv, "traversability_node");
  ros::NodeHandle nh, pnh("~");
  try {
    const auto params = trav_costmap::ros_glue::loadPipelineParams(pnh);
    trav_costmap::ros_glue::TraversabilityNode node(nh, pnh, params);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("traversability_node: %s", e.what());
    return 1;
  }
  return 0;
}
