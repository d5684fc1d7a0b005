#include "trav_costmap/ros/cloud_predictor.hpp"

#include <chrono>
#include <exception>

#include <tf2/exceptions.h>

namespace trav_costmap::ros_adapter {

CloudOutcome CloudPredictor::predict(const sensor_msgs::PointCloud2& msg, const tf2_ros::Buffer& tf,
                                     const Velocity& velocity, std::string& error, const std::string& topic) {
  const CostmapConfig& c = params();
  const std::string source = topic.empty() ? c.cloud_topic : topic;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  ConvertedCloud converted;
  try {
    converted = fromPointCloud2(msg, c.label_map.get());
  } catch (const std::exception& e) {
    error = std::string("malformed cloud on ") + source + " (frame '" + msg.header.frame_id + "'): " + e.what();
    return CloudOutcome::kMalformed;
  }
  const double convert_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const CloudFields fields{converted.has_label, converted.has_rgb, converted.unmapped_labels};
  auto lookup = [&](CloudPoses& poses, std::string& why) {
    try {
      const PredictionFrames frames = lookupPredictionFrames(tf, msg.header.frame_id, c.robot_frame, c.odom_frame,
                                                             msg.header.stamp, ros::Duration(c.transform_tolerance));
      poses.levelled_from_cloud = frames.levelled_from_cloud;
      poses.odom_from_levelled = frames.odom_from_levelled;
      return true;
    } catch (const tf2::TransformException& e) {
      why = "no transform for the cloud on " + source + " at t = " + std::to_string(msg.header.stamp.toSec()) + ": " +
            e.what();
      return false;
    }
  };
  const CloudOutcome outcome = front_end_.process(std::move(converted.cloud), fields, lookup, velocity, source, error);
  if (outcome != CloudOutcome::kPredicted) return outcome;
  times_ = front_end_.times();
  times_.stages.front().second += convert_ms;  // "prepare"
  stamp_ = msg.header.stamp;
  return outcome;
}

}  // namespace trav_costmap::ros_adapter
