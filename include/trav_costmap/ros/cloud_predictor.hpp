// One cloud message in, one traversability grid out: the message's conversion and tf, around the
// ROS-free CloudFrontEnd (checks, decimation, levelling, accumulation, the pipeline). Shared by the
// layer plugin and the standalone node. Never throws on bad input: it reports what went wrong and
// produces no result, so callers keep their previous output and do not count the cloud as fresh
// input.
#pragma once

#include <string>

#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include "trav_costmap/costmap/cloud_front_end.hpp"
#include "trav_costmap/ros/cloud_conversion.hpp"
#include "trav_costmap/ros/frames.hpp"

namespace trav_costmap::ros_adapter {

class CloudPredictor {
 public:
  /// @throw std::invalid_argument when the method cannot be built (e.g. a bad weights file).
  explicit CloudPredictor(const CostmapConfig& config) : front_end_(config) {}

  /// Runs one update. Anything but kPredicted comes with `error` saying why (naming the topic,
  /// frame or field) and leaves result() unusable until the next kPredicted. `topic` names the
  /// cloud's topic in messages (default: the cloud_topic parameter).
  CloudOutcome predict(const sensor_msgs::PointCloud2& msg, const tf2_ros::Buffer& tf, const Velocity& velocity,
                       std::string& error, const std::string& topic = {});

  const CostmapConfig& params() const { return front_end_.config(); }
  const TraversabilityGrid& result() const { return front_end_.result(); }
  const LocalGrid& grid() const { return front_end_.grid(); }
  /// The message's conversion is part of "prepare".
  const StageTimes& times() const { return times_; }
  const GridStats& gridStats() const { return front_end_.gridStats(); }
  /// The levelled prediction frame → odom frame, for the last result.
  const Eigen::Isometry3d& odomFromLevelled() const { return front_end_.poses().odom_from_levelled; }
  const ros::Time& stamp() const { return stamp_; }
  /// The accumulated map (accumulate == "octomap"), or null.
  const SemanticOctoMap* octomap() const { return front_end_.octomap(); }
  /// The newest one-time warning (a cloud without labels, a decimated cloud), cleared by the call;
  /// empty when nothing new.
  std::string takeOneTimeWarning() { return front_end_.takeOneTimeWarning(); }

 private:
  CloudFrontEnd front_end_;
  StageTimes times_;
  ros::Time stamp_;
};

}  // namespace trav_costmap::ros_adapter
