#include "trav_costmap/costmap/traversability_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "trav_costmap/core/grid_image.hpp"

namespace trav_costmap {

TraversabilityGrid::TraversabilityGrid(const GridGeometry& geometry) : geometry_(geometry) {
  geometry_.validate();
  cols_ = geometry_.cols();
  rows_ = geometry_.rows();
  values_.resize(static_cast<std::size_t>(cols_) * rows_);
  states_.resize(values_.size());
  clear();
}

void TraversabilityGrid::setUnknown(std::size_t i) {
  values_[i] = std::numeric_limits<float>::quiet_NaN();
  states_[i] = static_cast<std::uint8_t>(cost::CellState::kUnknown);
}

void TraversabilityGrid::clear() {
  std::fill(values_.begin(), values_.end(), std::numeric_limits<float>::quiet_NaN());
  std::fill(states_.begin(), states_.end(), static_cast<std::uint8_t>(cost::CellState::kUnknown));
}

std::size_t TraversabilityGrid::numKnown() const {
  return static_cast<std::size_t>(std::count_if(states_.begin(), states_.end(), [](std::uint8_t s) {
    return s != static_cast<std::uint8_t>(cost::CellState::kUnknown);
  }));
}

std::size_t TraversabilityGrid::numLethal() const {
  return static_cast<std::size_t>(std::count(states_.begin(), states_.end(),
                                             static_cast<std::uint8_t>(cost::CellState::kLethal)));
}

std::vector<std::uint8_t> TraversabilityGrid::toCostmapCosts(float lethal_threshold) const {
  std::vector<std::uint8_t> out(values_.size());
  for (std::size_t i = 0; i < values_.size(); ++i) out[i] = cost::toCostmapCost(state(i), values_[i], lethal_threshold);
  return out;
}

std::vector<std::int8_t> TraversabilityGrid::toOccupancy(float lethal_threshold) const {
  std::vector<std::int8_t> out(values_.size());
  for (std::size_t i = 0; i < values_.size(); ++i) out[i] = cost::toOccupancy(state(i), values_[i], lethal_threshold);
  return out;
}

cv::Vec3b rainbowColor(float t) {
  // Hue from 0° (red) to 270° (purple); OpenCV's 8-bit hue is degrees / 2. Returned as BGR.
  const float c = std::isnan(t) ? 0.0f : std::clamp(t, 0.0f, 1.0f);
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(std::lround(c * 135.0f), 255, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

cv::Mat renderTraversability(const TraversabilityGrid& grid, const CostmapImageConfig& config) {
  const int ppc = std::max(1, config.pixels_per_cell);
  const int title_h = config.title.empty() ? 0 : 24;
  cv::Mat lut(1, 256, CV_8UC3);
  for (int i = 0; i < 256; ++i) lut.at<cv::Vec3b>(0, i) = rainbowColor(i / 255.0f);
  cv::Mat img(grid.cols() * ppc + title_h, grid.rows() * ppc, CV_8UC4, cv::Scalar(255, 255, 255, 255));
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      const std::size_t i = grid.index(ix, iy);
      cv::Vec4b c(128, 128, 128, config.transparent_unknown ? 0 : 255);
      if (grid.state(i) == cost::CellState::kLethal) {
        c = cv::Vec4b(kLethalBgr[0], kLethalBgr[1], kLethalBgr[2], 255);
      } else if (grid.state(i) == cost::CellState::kTraversable) {
        const cv::Vec3b b = lut.at<cv::Vec3b>(0, static_cast<int>(std::lround(std::clamp(grid.value(i), 0.0f, 1.0f) * 255)));
        c = cv::Vec4b(b[0], b[1], b[2], 255);
      }
      img(cv::Rect((grid.rows() - 1 - iy) * ppc, title_h + (grid.cols() - 1 - ix) * ppc, ppc, ppc)).setTo(c);
    }
  }
  if (title_h) {
    cv::putText(img, config.title, cv::Point(6, 17), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0, 255), 1,
                cv::LINE_AA);
  }
  return img;
}

void writeTraversabilityPng(const TraversabilityGrid& grid, const std::string& path,
                            const CostmapImageConfig& config) {
  writePng(renderTraversability(grid, config), path, "writeTraversabilityPng");
}

}  // namespace trav_costmap
