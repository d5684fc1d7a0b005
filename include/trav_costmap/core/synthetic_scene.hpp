// A synthetic off-road point cloud with known content, in the robot frame: the embedded default of
// the quick-start demo and the workload of `trav_bench geometry`. It stands in for one RGB-D frame
// until the simulator provides real ones, and is generated from a seed (same seed, same cloud).
//
// Content over the area (default 10 m × 10 m centred on the robot): gently rolling ground with a
// trail, a 15° ramp, a 0.3 m step, a rock, a tree trunk with canopy above 2 m, a bush, a patch of
// high grass (points spread through the grass volume), scattered stones, depth-like noise, and a few
// invalid (NaN) points as a real camera produces.
#pragma once

#include <cstdint>

#include "trav_costmap/core/point_types.hpp"

namespace trav_costmap {

struct SyntheticSceneConfig {
  std::size_t num_points = 300000;  ///< points in the cloud (including the invalid ones)
  double size = 10.0;               ///< edge of the square area [m], centred on the robot
  double noise_sigma = 0.005;       ///< Gaussian noise added to z [m]
  double invalid_fraction = 0.002;  ///< share of points set to NaN
  std::uint32_t seed = 1;
};

/// @throw std::invalid_argument naming the parameter for a non-positive size, negative noise or an
///        invalid_fraction outside [0, 1].
SemanticCloud makeSyntheticScene(const SyntheticSceneConfig& config = {});

}  // namespace trav_costmap
