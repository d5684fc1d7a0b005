// trav_costmap/TraversabilityMap ⇄ TraversabilityGrid: how traversability_node hands one frame's
// prediction to the layers (and anyone else) without losing the float traversability.
#pragma once

#include <string>

#include <Eigen/Geometry>
#include <ros/time.h>

#include "trav_costmap/TraversabilityMap.h"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"

namespace trav_costmap::ros_adapter {

/// The grid in `frame` (the levelled frame's pose `frame_from_levelled` goes into info.origin with the grid's corner).
void toGridMessage(const TraversabilityGrid& grid, const Eigen::Isometry3d& frame_from_levelled, const std::string& frame,
                   const ros::Time& stamp, const Velocity& velocity, const std::string& method,
                   trav_costmap::TraversabilityMap& msg);

/// A message read back: the grid with its corner at the origin of its own frame, and that frame's
/// pose in msg.header.frame_id.
struct ReceivedGrid {
  TraversabilityGrid grid;
  Eigen::Isometry3d frame_from_grid = Eigen::Isometry3d::Identity();
};

/// @throw std::invalid_argument naming what is wrong: a resolution that is not positive, no cells,
///        array lengths that do not match width × height, an unknown state, a traversability outside
///        [0, 1] or NaN in a known cell, or an origin that is not a finite pose.
ReceivedGrid fromGridMessage(const trav_costmap::TraversabilityMap& msg);

}  // namespace trav_costmap::ros_adapter
