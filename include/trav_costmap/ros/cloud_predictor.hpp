// One cloud message in, one traversability grid out: conversion, decimation, levelling through tf,
// and the pipeline. Shared by the layer plugin and the standalone node. Never throws on bad input:
// it reports what went wrong and produces no result, so callers keep their previous output.
#pragma once

#include <memory>
#include <string>

#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/ros/frames.hpp"
#include "trav_costmap/ros/pipeline_params.hpp"

namespace trav_costmap::ros_glue {

class CloudPredictor {
 public:
  /// @throw std::invalid_argument when the method cannot be built (e.g. a bad weights file).
  explicit CloudPredictor(const PipelineParams& params);

  /// Runs one update. Returns false, with `error` saying why (naming the topic, frame or field),
  /// when the cloud cannot be used; the previous result is then kept.
  bool predict(const sensor_msgs::PointCloud2& msg, const tf2_ros::Buffer& tf, const Velocity& velocity,
               std::string& error);

  const PipelineParams& params() const { return params_; }
  const TraversabilityGrid& result() const { return pipeline_->result(); }
  const LocalGrid& grid() const { return pipeline_->grid(); }
  const StageTimes& times() const { return times_; }
  const GridStats& gridStats() const { return pipeline_->gridStats(); }
  /// G → odom frame for the last result.
  const Eigen::Isometry3d& odomFromG() const { return odom_from_g_; }
  const ros::Time& stamp() const { return stamp_; }
  /// One-time notices (a cloud without labels, a decimated cloud); empty when nothing new.
  std::string takeNotice();

 private:
  PipelineParams params_;
  std::unique_ptr<CostmapPipeline> pipeline_;
  SemanticCloud cloud_;
  StageTimes times_;
  Eigen::Isometry3d odom_from_g_ = Eigen::Isometry3d::Identity();
  ros::Time stamp_;
  bool warned_labels_ = false, warned_decimation_ = false;
  std::string notice_;
};

}  // namespace trav_costmap::ros_glue
