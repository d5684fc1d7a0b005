#include "trav_costmap/ros/cloud_predictor.hpp"

#include <chrono>
#include <exception>

#include <tf2/exceptions.h>

#include "trav_costmap/ros/cloud_conversion.hpp"

namespace trav_costmap::ros_glue {

CloudPredictor::CloudPredictor(const PipelineParams& params)
    : params_(params), pipeline_(std::make_unique<CostmapPipeline>(params.pipeline, makeMethod(params.method))) {}

std::string CloudPredictor::takeNotice() {
  std::string n;
  n.swap(notice_);
  return n;
}

bool CloudPredictor::predict(const sensor_msgs::PointCloud2& msg, const tf2_ros::Buffer& tf,
                             const Velocity& velocity, std::string& error) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  ConvertedCloud converted;
  try {
    converted = fromPointCloud2(msg);
  } catch (const std::exception& e) {
    error = std::string("malformed cloud on ") + params_.cloud_topic + " (frame '" + msg.header.frame_id +
            "'): " + e.what();
    return false;
  }
  if (converted.cloud.empty()) {
    error = "empty cloud on " + params_.cloud_topic;
    return false;
  }
  if (!converted.has_label) {
    // A cloud without labels: recover classes from exact display colours where possible.
    const std::size_t recovered = labelFromDisplayColours(converted.cloud);
    if (!warned_labels_) {
      warned_labels_ = true;
      notice_ = "cloud on " + params_.cloud_topic + " has no 'label' field: falling back to colour only (" +
                std::to_string(recovered) + " of " + std::to_string(converted.cloud.size()) +
                " points carry a class display colour); impassable classes cannot be detected otherwise";
    }
  }
  cloud_.swap(converted.cloud);
  if (cloud_.size() > params_.max_points) {
    const std::size_t step = (cloud_.size() + params_.max_points - 1) / params_.max_points;
    if (!warned_decimation_) {
      warned_decimation_ = true;
      notice_ = "cloud on " + params_.cloud_topic + " has " + std::to_string(cloud_.size()) +
                " points, more than max_points = " + std::to_string(params_.max_points) + ": keeping one point in " +
                std::to_string(step);
    }
    std::size_t k = 0;
    for (std::size_t i = 0; i < cloud_.size(); i += step) cloud_[k++] = cloud_[i];
    cloud_.resize(k);
  }
  PredictionFrames frames;
  try {
    frames = lookupPredictionFrames(tf, msg.header.frame_id, params_.robot_frame, params_.odom_frame,
                                    msg.header.stamp, ros::Duration(params_.transform_tolerance));
  } catch (const tf2::TransformException& e) {
    error = "no transform for the cloud on " + params_.cloud_topic + " at t = " +
            std::to_string(msg.header.stamp.toSec()) + ": " + e.what();
    return false;
  }
  transformCloud(cloud_, frames.g_from_cloud.cast<float>());
  const double prepare_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  try {
    pipeline_->update(cloud_, velocity);
  } catch (const std::exception& e) {
    error = std::string("prediction failed: ") + e.what();
    return false;
  }
  times_.clear();
  times_.add("prepare", prepare_ms);
  for (const auto& s : pipeline_->times().stages) times_.add(s.first, s.second);
  odom_from_g_ = frames.odom_from_g;
  stamp_ = msg.header.stamp;
  return true;
}

}  // namespace trav_costmap::ros_glue
