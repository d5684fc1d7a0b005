// The reference implementation of the grid features, for the tests and the geometry benchmark only:
// the paper's procedure taken literally (a PCL octree answers a box query per cell and per window;
// PCA and the per-cell sums run on the retrieved points). Not part of the library: no production
// target links trav_costmap_core_testing, and it is not installed.
#pragma once

#include "trav_costmap/core/grid_features.hpp"

namespace trav_costmap {

/// Same conventions and output as GridFeatureExtractor::compute, within floating-point rounding.
/// @throw std::invalid_argument for an invalid geometry or config.
GridStats computeGridFeaturesReference(const SemanticCloud& cloud, const GridGeometry& geometry,
                                       const GridFeatureConfig& config, LocalGrid& grid);

}  // namespace trav_costmap
