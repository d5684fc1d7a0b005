// CloudFrontEnd: one semantic cloud in, one traversability grid out, without ROS. It does what
// every caller of the pipeline must do the same way: check the points, recover classes from
// display colours, decimate, level the cloud, accumulate it in a semantic OctoMap when configured
// (with the safety net's rule for map clouds), and run the pipeline. The ROS CloudPredictor (node
// and layer), the offline runner and the evaluation all go through it.
//
// It never throws on bad input: it reports what went wrong and produces no result, so callers keep
// their previous output and do not count the cloud as fresh input.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "trav_costmap/core/point_types.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/costmap/costmap_config.hpp"
#include "trav_costmap/costmap/input_health.hpp"
#include "trav_costmap/costmap/pipeline.hpp"

namespace trav_costmap {

/// What the cloud's reader found among its fields.
struct CloudFields {
  bool has_label = true;            ///< a class per point (else: from colours, or unknown)
  bool has_rgb = false;             ///< display colours, from which exact class colours are recovered
  std::size_t unmapped_labels = 0;  ///< points whose label id the label map does not map
};

/// Where the cloud was taken: its frame → the levelled robot frame (robot at the origin, z up,
/// heading kept), and the levelled frame → the odom frame (for accumulation and placement).
struct CloudPoses {
  Eigen::Isometry3d levelled_from_cloud = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d odom_from_levelled = Eigen::Isometry3d::Identity();
  /// The sensor in the levelled frame, where the OctoMap's rays start; unset: the cloud frame's
  /// origin (a cloud in its sensor's frame). Set it for a cloud given already levelled.
  std::optional<Eigen::Vector3d> sensor_origin;
  Eigen::Vector3d sensor() const { return sensor_origin ? *sensor_origin : levelled_from_cloud.translation(); }
};

/// Looks the poses up once the cloud's points have passed their checks; false (with `error`) when
/// the cloud cannot be placed.
using PoseLookup = std::function<bool(CloudPoses& poses, std::string& error)>;

class CloudFrontEnd {
 public:
  /// @throw std::invalid_argument when the method cannot be built (e.g. a bad weights file).
  explicit CloudFrontEnd(const CostmapConfig& config);

  /// One update. `source` names the cloud in messages (a topic, a file). Anything but kPredicted
  /// comes with `error` saying why, and leaves result() unusable until the next kPredicted.
  CloudOutcome process(SemanticCloud cloud, const CloudFields& fields, const PoseLookup& poses,
                       const Velocity& velocity, const std::string& source, std::string& error);
  /// process() for a cloud whose poses are known.
  CloudOutcome process(SemanticCloud cloud, const CloudFields& fields, const CloudPoses& poses,
                       const Velocity& velocity, const std::string& source, std::string& error);

  /// The configuration in use (with accumulation, the safety net's min_points for map clouds).
  const CostmapConfig& config() const { return config_; }
  const TraversabilityGrid& result() const { return pipeline_->result(); }
  const LocalGrid& grid() const { return pipeline_->grid(); }
  const GridStats& gridStats() const { return pipeline_->gridStats(); }
  CostmapPipeline& pipeline() { return *pipeline_; }
  /// "prepare" (checks, decimation, levelling), "octomap" with accumulation, then the pipeline's.
  const StageTimes& times() const { return times_; }
  /// The poses of the last result.
  const CloudPoses& poses() const { return poses_; }
  /// The accumulated map (accumulate == "octomap"), or null.
  const SemanticOctoMap* octomap() const { return octomap_.get(); }
  /// The newest one-time warning (a cloud without labels, a decimated cloud, unmapped label ids),
  /// cleared by the call; empty when nothing new.
  std::string takeOneTimeWarning();

 private:
  CostmapConfig config_;
  std::unique_ptr<CostmapPipeline> pipeline_;
  std::unique_ptr<SemanticOctoMap> octomap_;  ///< accumulate == "octomap"; else null
  SemanticCloud cloud_;
  StageTimes times_;
  CloudPoses poses_;
  bool warned_labels_ = false, warned_decimation_ = false, warned_unmapped_ = false;
  std::string one_time_warning_;

  CloudOutcome checkPoints(const std::string& source, bool has_label, std::string& error) const;
  /// Recovers classes from display colours for label-less clouds; one-time warnings about semantics.
  void noteSemantics(const CloudFields& fields, const std::string& source);
  void decimate(const std::string& source);
};

}  // namespace trav_costmap
