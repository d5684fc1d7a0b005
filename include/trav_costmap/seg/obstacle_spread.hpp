// Obstacle label spreading: a segmenter's labels made to agree with the depth image at obstacle edges.
// ROS-free; segmentToCloud() and the segmentation node run it between the segmenter and the cloud.
#pragma once

#include <cstddef>

#include <opencv2/core.hpp>

namespace trav_costmap::seg {

/// A pixel that the segmenter calls passable becomes an obstacle class when enough of the pixels
/// around it at about its depth carry that class (launch_docs/segmentation.md, "Obstacle label
/// spreading"). Fast-SCNN labels at an eighth of the image's resolution; at the rim of a rock or a
/// bush its labels bleed into the class behind or below, and the points of the rim reach the
/// costmap as ground or grass. The depth image still says that they belong to the obstacle.
struct ObstacleSpreadConfig {
  bool enabled = true;
  double radius = 0.15;           ///< sideways reach [m], turned into pixels at each pixel's depth (fx · radius / z)
  double depth_tolerance = 0.3;   ///< a neighbour counts when its depth is within this of the pixel's [m]
  double min_share = 0.2;         ///< share of the counted neighbours that must carry one obstacle class, in (0, 1]
  int max_radius_px = 20;         ///< cap on the window's half-width [px] (near pixels), >= 1

  /// @throw std::invalid_argument naming the field that is out of range
  void validate() const;
};

/// Relabels `labels` (CV_8UC1 class ids) in place and returns how many pixels changed. `depth`:
/// CV_32FC1 [m] or CV_16UC1 [units of depth_scale], the size of `labels`; pixels without a valid
/// depth neither change nor count. Obstacle pixels (semantic::isImpassable) never change; the votes
/// are read from the labels as they came in, so the result does not depend on the scan order.
/// @throw std::invalid_argument for wrong types or sizes, fx not finite and positive, a bad config
std::size_t spreadObstacleLabels(cv::Mat& labels, const cv::Mat& depth, double fx, const ObstacleSpreadConfig& config,
                                 double depth_scale = 0.001);

}  // namespace trav_costmap::seg
