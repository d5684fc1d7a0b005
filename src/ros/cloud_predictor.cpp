#include "trav_costmap/ros/cloud_predictor.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <exception>

#include <tf2/exceptions.h>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::ros_adapter {

const char* cloudOutcomeName(CloudOutcome outcome) {
  switch (outcome) {
    case CloudOutcome::kPredicted: return "predicted";
    case CloudOutcome::kMalformed: return "malformed";
    case CloudOutcome::kNoFinitePoints: return "no_finite_points";
    case CloudOutcome::kUnlabelled: return "unlabelled";
    case CloudOutcome::kNoTransform: return "no_transform";
    case CloudOutcome::kNothingObserved: return "nothing_observed";
    case CloudOutcome::kFailed: return "failed";
  }
  return "?";
}

std::uint64_t CloudCounts::rejected() const {
  std::uint64_t n = 0;
  for (int i = 1; i < kNumCloudOutcomes; ++i) n += by_outcome[i];
  return n;
}

std::string CloudCounts::summary() const {
  std::string s = "received " + std::to_string(received);
  auto item = [&s](const char* name, std::uint64_t n) {
    if (n > 0) s += std::string(", ") + name + " " + std::to_string(n);
  };
  item("predicted", by_outcome[0]);
  item("superseded", superseded);
  item("disabled", disabled);
  for (int i = 1; i < kNumCloudOutcomes; ++i) item(cloudOutcomeName(static_cast<CloudOutcome>(i)), by_outcome[i]);
  return s;
}

namespace {
// With accumulation every point of the grid's cloud is one OctoMap leaf standing for all of its
// hits, so the safety net judges cells from one point on.
PipelineParams withAccumulation(PipelineParams p) {
  if (p.accumulate == "octomap") useMapCloud(p.pipeline.safety_net);
  return p;
}
}  // namespace

CloudPredictor::CloudPredictor(const PipelineParams& params)
    : params_(withAccumulation(params)),
      pipeline_(std::make_unique<CostmapPipeline>(params_.pipeline, makeMethod(params_.method))) {
  if (params_.accumulate == "octomap") octomap_ = std::make_unique<SemanticOctoMap>(params_.octomap);
}

void CloudPredictor::accumulate(const PredictionFrames& frames) {
  cloud_ = octomap_->accumulate(cloud_, frames.odom_from_levelled, frames.levelled_from_cloud.translation(),
                                  gridHalfExtent(params_.pipeline.geometry));
}

std::string CloudPredictor::takeOneTimeWarning() {
  std::string n;
  n.swap(one_time_warning_);
  return n;
}

CloudOutcome CloudPredictor::checkPoints(const ConvertedCloud& converted, const std::string& frame,
                                         std::string& error) {
  std::size_t finite = 0, labelled = 0;
  for (const SemanticPoint& p : converted.cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    ++finite;
    labelled += p.label != semantic::kUnknown;
  }
  if (finite == 0) {
    error = "cloud on " + topic_ + " (frame '" + frame + "') has " +
            std::to_string(converted.cloud.size()) + " points and none with finite x, y, z: ignored";
    return CloudOutcome::kNoFinitePoints;
  }
  if (converted.has_label && labelled == 0) {
    error = "cloud on " + topic_ + " has a label field but all " + std::to_string(finite) +
            " finite points are unknown (0): ignored (is the segmentation running?)";
    return CloudOutcome::kUnlabelled;
  }
  return CloudOutcome::kPredicted;
}

void CloudPredictor::noteSemantics(ConvertedCloud& converted) {
  const std::string n = std::to_string(converted.cloud.size());
  if (!converted.has_label && converted.has_rgb) {
    // Classes from exact display colours where possible (a cloud coloured by its segmentation).
    const std::size_t recovered = labelFromDisplayColours(converted.cloud);
    if (!warned_labels_) {
      warned_labels_ = true;
      one_time_warning_ = "cloud on " + topic_ + " has no 'label' field: classes taken from exact display colours (" +
                std::to_string(recovered) + " of " + n +
                " points), the others are unknown (geometry only; no class can make them lethal)";
    }
  } else if (!converted.has_label && !warned_labels_) {
    warned_labels_ = true;
    one_time_warning_ = "cloud on " + topic_ + " has neither a 'label' nor an 'rgb' field: unknown semantics, geometry only "
              "(slope, flatness, step); no cell is lethal by class";
  }
  if (converted.unmapped_labels > 0 && !warned_unmapped_) {
    warned_unmapped_ = true;
    one_time_warning_ = "label map '" + params_.label_map->name() + "' does not map the ids of " +
              std::to_string(converted.unmapped_labels) + " of " + n + " points on " + topic_ + " (taken as unknown)";
  }
}

CloudOutcome CloudPredictor::predict(const sensor_msgs::PointCloud2& msg, const tf2_ros::Buffer& tf,
                                     const Velocity& velocity, std::string& error, const std::string& topic) {
  topic_ = topic.empty() ? params_.cloud_topic : topic;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  ConvertedCloud converted;
  try {
    converted = fromPointCloud2(msg, params_.label_map.get());
  } catch (const std::exception& e) {
    error = std::string("malformed cloud on ") + topic_ + " (frame '" + msg.header.frame_id +
            "'): " + e.what();
    return CloudOutcome::kMalformed;
  }
  if (const CloudOutcome o = checkPoints(converted, msg.header.frame_id, error); o != CloudOutcome::kPredicted) return o;
  noteSemantics(converted);
  cloud_.swap(converted.cloud);
  if (cloud_.size() > params_.max_points) {
    const std::size_t step = (cloud_.size() + params_.max_points - 1) / params_.max_points;
    if (!warned_decimation_) {
      warned_decimation_ = true;
      one_time_warning_ = "cloud on " + topic_ + " has " + std::to_string(cloud_.size()) +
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
    error = "no transform for the cloud on " + topic_ + " at t = " +
            std::to_string(msg.header.stamp.toSec()) + ": " + e.what();
    return CloudOutcome::kNoTransform;
  }
  transformCloud(cloud_, frames.levelled_from_cloud.cast<float>());
  const double prepare_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  double octomap_ms = 0.0;
  if (octomap_) {
    const auto t1 = Clock::now();
    accumulate(frames);
    octomap_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
  }
  try {
    pipeline_->update(cloud_, velocity);
  } catch (const std::exception& e) {
    error = std::string("prediction failed: ") + e.what();
    return CloudOutcome::kFailed;
  }
  if (pipeline_->result().numKnown() == 0) {
    error = "no point of the cloud on " + topic_ + " fell into the " +
            std::to_string(params_.pipeline.geometry.size_x) + " m grid (all too high or too far): ignored";
    return CloudOutcome::kNothingObserved;
  }
  times_.clear();
  times_.add("prepare", prepare_ms);
  if (octomap_) times_.add("octomap", octomap_ms);
  for (const auto& s : pipeline_->times().stages) times_.add(s.first, s.second);
  odom_from_levelled_ = frames.odom_from_levelled;
  stamp_ = msg.header.stamp;
  return CloudOutcome::kPredicted;
}

}  // namespace trav_costmap::ros_adapter
