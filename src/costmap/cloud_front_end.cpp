#include "trav_costmap/costmap/cloud_front_end.hpp"

#include <chrono>
#include <cmath>
#include <exception>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// With accumulation every point of the grid's cloud is one OctoMap leaf standing for all of its
// hits, so the safety net judges cells from one point on.
CostmapConfig withAccumulation(CostmapConfig c) {
  if (c.accumulate == "octomap") useMapCloud(c.pipeline.safety_net);
  return c;
}

}  // namespace

CloudFrontEnd::CloudFrontEnd(const CostmapConfig& config)
    : config_(withAccumulation(config)),
      pipeline_(std::make_unique<CostmapPipeline>(config_.pipeline, makeMethod(config_.method))) {
  if (config_.accumulate == "octomap") octomap_ = std::make_unique<SemanticOctoMap>(config_.octomap);
}

std::string CloudFrontEnd::takeOneTimeWarning() {
  std::string n;
  n.swap(one_time_warning_);
  return n;
}

CloudOutcome CloudFrontEnd::checkPoints(const std::string& source, bool has_label, std::string& error) const {
  std::size_t finite = 0, labelled = 0;
  for (const SemanticPoint& p : cloud_) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    ++finite;
    labelled += p.label != semantic::kUnknown;
  }
  if (finite == 0) {
    error = "cloud on " + source + " has " + std::to_string(cloud_.size()) +
            " points and none with finite x, y, z: ignored";
    return CloudOutcome::kNoFinitePoints;
  }
  if (has_label && labelled == 0) {
    error = "cloud on " + source + " has a label field but all " + std::to_string(finite) +
            " finite points are unknown (0): ignored (is the segmentation running?)";
    return CloudOutcome::kUnlabelled;
  }
  return CloudOutcome::kPredicted;
}

void CloudFrontEnd::noteSemantics(const CloudFields& fields, const std::string& source) {
  const std::string n = std::to_string(cloud_.size());
  if (!fields.has_label && fields.has_rgb) {
    // Classes from exact display colours where possible (a cloud coloured by its segmentation).
    const std::size_t recovered = labelFromDisplayColours(cloud_);
    if (!warned_labels_) {
      warned_labels_ = true;
      one_time_warning_ = "cloud on " + source + " has no 'label' field: classes taken from exact display colours (" +
                          std::to_string(recovered) + " of " + n +
                          " points), the others are unknown (geometry only; no class can make them lethal)";
    }
  } else if (!fields.has_label && !warned_labels_) {
    warned_labels_ = true;
    one_time_warning_ = "cloud on " + source + " has neither a 'label' nor an 'rgb' field: unknown semantics, geometry "
                        "only (slope, flatness, step); no cell is lethal by class";
  }
  if (fields.unmapped_labels > 0 && !warned_unmapped_) {
    warned_unmapped_ = true;
    one_time_warning_ = "label map '" + (config_.label_map ? config_.label_map->name() : std::string("?")) +
                        "' does not map the ids of " + std::to_string(fields.unmapped_labels) + " of " + n +
                        " points on " + source + " (taken as unknown)";
  }
}

void CloudFrontEnd::decimate(const std::string& source) {
  if (cloud_.size() <= config_.max_points) return;
  const std::size_t step = (cloud_.size() + config_.max_points - 1) / config_.max_points;
  if (!warned_decimation_) {
    warned_decimation_ = true;
    one_time_warning_ = "cloud on " + source + " has " + std::to_string(cloud_.size()) +
                        " points, more than max_points = " + std::to_string(config_.max_points) +
                        ": keeping one point in " + std::to_string(step);
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < cloud_.size(); i += step) cloud_[k++] = cloud_[i];
  cloud_.resize(k);
}

CloudOutcome CloudFrontEnd::process(SemanticCloud cloud, const CloudFields& fields, const CloudPoses& poses,
                                    const Velocity& velocity, const std::string& source, std::string& error) {
  return process(std::move(cloud), fields, [&poses](CloudPoses& out, std::string&) { return out = poses, true; },
                 velocity, source, error);
}

CloudOutcome CloudFrontEnd::process(SemanticCloud cloud, const CloudFields& fields, const PoseLookup& lookup,
                                    const Velocity& velocity, const std::string& source, std::string& error) {
  const auto t0 = Clock::now();
  cloud_.swap(cloud);
  if (const CloudOutcome o = checkPoints(source, fields.has_label, error); o != CloudOutcome::kPredicted) return o;
  noteSemantics(fields, source);
  decimate(source);
  CloudPoses poses;
  if (!lookup(poses, error)) return CloudOutcome::kNoTransform;
  const Eigen::Isometry3f levelled_from_cloud = poses.levelled_from_cloud.cast<float>();
  for (auto& p : cloud_) p.getVector3fMap() = levelled_from_cloud * p.getVector3fMap();
  const double prepare_ms = msSince(t0);
  double octomap_ms = 0.0;
  if (octomap_) {
    const auto t1 = Clock::now();
    cloud_ = octomap_->accumulate(cloud_, poses.odom_from_levelled, poses.sensor(),
                                  gridHalfExtent(config_.pipeline.geometry));
    octomap_ms = msSince(t1);
  }
  try {
    pipeline_->update(cloud_, velocity);
  } catch (const std::exception& e) {
    error = std::string("prediction failed: ") + e.what();
    return CloudOutcome::kFailed;
  }
  if (pipeline_->result().numKnown() == 0) {
    error = "no point of the cloud on " + source + " fell into the " +
            std::to_string(config_.pipeline.geometry.size_x) + " m grid (all too high or too far): ignored";
    return CloudOutcome::kNothingObserved;
  }
  times_.clear();
  times_.add("prepare", prepare_ms);
  if (octomap_) times_.add("octomap", octomap_ms);
  for (const auto& s : pipeline_->times().stages) times_.add(s.first, s.second);
  poses_ = poses;
  return CloudOutcome::kPredicted;
}

}  // namespace trav_costmap
