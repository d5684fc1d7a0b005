// One cloud message in, one traversability grid out: conversion, decimation, levelling through tf,
// and the pipeline. Shared by the layer plugin and the standalone node. Never throws on bad input:
// it reports what went wrong and produces no result, so callers keep their previous output and do
// not count the cloud as fresh input.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/ros/cloud_conversion.hpp"
#include "trav_costmap/ros/frames.hpp"
#include "trav_costmap/ros/pipeline_params.hpp"

namespace trav_costmap::ros_adapter {

/// What became of one cloud. Everything but kPredicted leaves the previous result in place.
enum class CloudOutcome : int {
  kPredicted = 0,    ///< a result with at least one observed cell
  kMalformed,        ///< the message's layout or fields cannot be read
  kNoFinitePoints,   ///< no point has finite x, y, z (e.g. a driver's all-NaN cloud)
  kUnlabelled,       ///< a label field, but every finite point is unknown (0): the segmentation failed
  kNoTransform,      ///< tf could not place the cloud
  kNothingObserved,  ///< no point fell into the grid (all too high, too far, or filtered)
  kFailed,           ///< the prediction itself threw
};
inline constexpr int kNumCloudOutcomes = 7;
/// Short snake_case name, for logs and diagnostics ("predicted", "no_finite_points", ...).
const char* cloudOutcomeName(CloudOutcome outcome);

/// How many clouds met each outcome, plus those replaced by a newer cloud before they were used
/// (`superseded`) and those dropped while the consumer was disabled.
struct CloudCounts {
  std::array<std::uint64_t, kNumCloudOutcomes> by_outcome{};
  std::uint64_t received = 0, superseded = 0, disabled = 0;
  void add(CloudOutcome o) { ++by_outcome[static_cast<int>(o)]; }
  std::uint64_t count(CloudOutcome o) const { return by_outcome[static_cast<int>(o)]; }
  /// Clouds that produced no result (every outcome but kPredicted).
  std::uint64_t rejected() const;
  /// "received 12, predicted 9, superseded 1, no_finite_points 2" (zero counts left out).
  std::string summary() const;
};

class CloudPredictor {
 public:
  /// @throw std::invalid_argument when the method cannot be built (e.g. a bad weights file).
  explicit CloudPredictor(const PipelineParams& params);

  /// Runs one update. Anything but kPredicted comes with `error` saying why (naming the topic,
  /// frame or field).
  /// `topic` names the cloud's topic in messages (default: the cloud_topic parameter). Anything but
  /// kPredicted leaves result() unusable until the next kPredicted.
  CloudOutcome predict(const sensor_msgs::PointCloud2& msg, const tf2_ros::Buffer& tf, const Velocity& velocity,
                       std::string& error, const std::string& topic = {});

  const PipelineParams& params() const { return params_; }
  const TraversabilityGrid& result() const { return pipeline_->result(); }
  const LocalGrid& grid() const { return pipeline_->grid(); }
  const StageTimes& times() const { return times_; }
  const GridStats& gridStats() const { return pipeline_->gridStats(); }
  /// The levelled prediction frame → odom frame, for the last result.
  const Eigen::Isometry3d& odomFromLevelled() const { return odom_from_levelled_; }
  const ros::Time& stamp() const { return stamp_; }
  /// The accumulated map (params.accumulate == "octomap"), or null.
  const SemanticOctoMap* octomap() const { return octomap_.get(); }
  /// The newest one-time warning (a cloud without labels, a decimated cloud), cleared by the call;
  /// empty when nothing new.
  std::string takeOneTimeWarning();

 private:
  PipelineParams params_;
  std::unique_ptr<CostmapPipeline> pipeline_;
  std::unique_ptr<SemanticOctoMap> octomap_;  ///< params.accumulate == "octomap"; else null
  SemanticCloud cloud_;
  StageTimes times_;
  Eigen::Isometry3d odom_from_levelled_ = Eigen::Isometry3d::Identity();
  ros::Time stamp_;
  std::string topic_;
  CloudOutcome checkPoints(const ConvertedCloud& converted, const std::string& frame, std::string& error);
  /// Recovers classes from display colours for label-less clouds; one-time warnings about semantics.
  void noteSemantics(ConvertedCloud& converted);
  /// With accumulation: cloud_ (levelled) into the map, then cloud_ = the map's local cloud.
  void accumulate(const PredictionFrames& frames);

  bool warned_labels_ = false, warned_decimation_ = false, warned_unmapped_ = false;
  std::string one_time_warning_;
};

}  // namespace trav_costmap::ros_adapter
