// Pictures of a LocalGrid for people: the semantic, slope, flatness and height-difference layers side
// by side, robot-centred with x (forward) up and y (left) to the left, unknown cells grey.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "trav_costmap/core/local_grid.hpp"

namespace trav_costmap {

struct GridImageConfig {
  int pixels_per_cell = 4;
  double max_slope_deg = 45.0;     ///< slope colour scale [0, max] [deg]
  double max_flatness = 0.05;      ///< [m]
  double max_height_diff = 0.30;   ///< [m]
};

/// One panel per layer (semantic, slope, flatness, height_diff), each with a title and its scale.
cv::Mat renderFeaturePanels(const LocalGrid& grid, const GridImageConfig& config = {});

/// Writes any picture as PNG. @throw std::runtime_error naming `what` and the path when it fails.
void writePng(const cv::Mat& image, const std::string& path, const std::string& what);

/// Writes renderFeaturePanels as PNG. @throw std::runtime_error naming the path when writing fails.
void writeFeaturePng(const LocalGrid& grid, const std::string& path, const GridImageConfig& config = {});

}  // namespace trav_costmap
