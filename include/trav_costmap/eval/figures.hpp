// The evaluation's pictures (OpenCV, written as PNG by the caller through writePng).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "trav_costmap/eval/experiments.hpp"
#include "trav_costmap/eval/metrics.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::eval {

/// The paper's colours: ours red, TNS orange, HDIF blue; others grey. BGR.
cv::Scalar methodColour(const std::string& method);

/// ROC curves of several methods on one plot, the AUC in the legend.
cv::Mat plotRoc(const std::vector<std::pair<std::string, CostmapScores>>& curves, const std::string& title);

/// One method's trajectories of a set of trials.
struct TrajectorySet {
  std::string method;
  std::vector<std::vector<Eigen::Vector2d>> paths;
  std::vector<bool> success;
};

/// Trajectories of every method over the terrain's semantic map (north up), starts and goals in purple.
cv::Mat plotTrajectories(const sim::GroundTruthGrid& gt, const std::vector<Trial>& trials,
                         const std::vector<TrajectorySet>& sets, const std::string& title);

/// The camera frame beside each method's local costmap, all scaled to one height, with a caption.
cv::Mat sideBySide(const cv::Mat& camera, const std::vector<cv::Mat>& costmaps, const std::string& caption);

}  // namespace trav_costmap::eval
