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

/// One failed trial (north up): the method's costmap under the path (the rainbow of t, lethal
/// black, never observed grey), the ground truth's obstacles the costmap did not hold lethal in
/// magenta, the path in white, the start as a ring, the goal as a disc and where the robot stopped
/// as a red cross; `caption` above (two lines at most, split at "; ").
cv::Mat plotFailure(const CostmapWindow& window, const sim::GroundTruthGrid& gt, const std::vector<Eigen::Vector2d>& path,
                    const Trial& trial, const std::string& caption);

/// Pictures tiled `per_row` to a row under `title` (one line per '\n'), each row as high as its
/// highest picture.
cv::Mat tilePictures(const std::vector<cv::Mat>& pictures, const std::string& title, int per_row = 3);

}  // namespace trav_costmap::eval
