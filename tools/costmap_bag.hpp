// trav_costmap bag: the costmap of every cloud of a rosbag, computed as traversability_node computes
// it (CloudPredictor: the cloud placed through the bag's tf and levelled, v and omega from the
// latest odometry), written as pictures, one stacked grid file and optionally a bag of grids.
// Only in builds with ROS (rosbag).
#pragma once

#include <string>

#include "cli.hpp"
#include "offline_runner.hpp"

namespace trav_costmap::tools {

/// Runs over `bag_path`. Returns the exit code: 0 when at least one cloud gave a grid, 1 when none
/// did (the reasons printed). @throw std::invalid_argument naming the bag, topic or option for an
/// unreadable bag, a missing or wrong-type topic or a bad option.
int runCostmapBag(const std::string& bag_path, const cli::Options& opt, const CostmapConfig& config);

}  // namespace trav_costmap::tools
