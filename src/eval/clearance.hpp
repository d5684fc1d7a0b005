// Clearance from the ground truth's solid obstacles (internal to the eval part): trial selection,
// and the closest approach of a trial's trajectory, for both navigators.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "trav_costmap/eval/fused_costmap.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::eval {

/// Distance of every ground-truth cell to the nearest solid obstacle [cells].
cv::Mat obstacleDistance(const sim::GroundTruthGrid& gt);

/// Clearance of a world point [m]; 0 outside the map.
double clearanceAt(const WorldGrid& wg, const cv::Mat& dist, const Eigen::Vector2d& p);

}  // namespace trav_costmap::eval
