// Obstacle label spreading (see obstacle_spread.hpp).
#include "trav_costmap/seg/obstacle_spread.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::seg {

void ObstacleSpreadConfig::validate() const {
  const std::string where = "ObstacleSpreadConfig: ";
  if (!(std::isfinite(radius) && radius > 0.0)) throw std::invalid_argument(where + "radius must be finite and > 0");
  if (!(std::isfinite(depth_tolerance) && depth_tolerance > 0.0))
    throw std::invalid_argument(where + "depth_tolerance must be finite and > 0");
  if (!(min_share > 0.0 && min_share <= 1.0)) throw std::invalid_argument(where + "min_share must lie in (0, 1]");
  if (max_radius_px < 1) throw std::invalid_argument(where + "max_radius_px must be >= 1");
}

std::size_t spreadObstacleLabels(cv::Mat& labels, const cv::Mat& depth, double fx, const ObstacleSpreadConfig& config,
                                 double depth_scale) {
  const std::string where = "spreadObstacleLabels: ";
  config.validate();
  if (labels.type() != CV_8UC1) throw std::invalid_argument(where + "labels must be CV_8UC1");
  if (depth.type() != CV_32FC1 && depth.type() != CV_16UC1)
    throw std::invalid_argument(where + "depth must be CV_32FC1 [m] or CV_16UC1");
  if (depth.size() != labels.size()) throw std::invalid_argument(where + "depth and labels differ in size");
  if (!(std::isfinite(fx) && fx > 0.0)) throw std::invalid_argument(where + "fx must be finite and > 0");
  if (depth.type() == CV_16UC1 && !(std::isfinite(depth_scale) && depth_scale > 0.0))
    throw std::invalid_argument(where + "depth_scale must be positive");
  if (!config.enabled || labels.empty()) return 0;

  cv::Mat z;  // metres; 0 where there is no valid return
  if (depth.type() == CV_32FC1) {
    z = depth.clone();
    cv::patchNaNs(z, 0.0);
  } else {
    depth.convertTo(z, CV_32FC1, depth_scale);
  }
  cv::Mat obstacle(labels.size(), CV_8UC1);
  for (int v = 0; v < labels.rows; ++v) {
    const std::uint8_t* l = labels.ptr<std::uint8_t>(v);
    std::uint8_t* o = obstacle.ptr<std::uint8_t>(v);
    for (int u = 0; u < labels.cols; ++u) o[u] = isImpassable(l[u]) ? 255 : 0;
  }
  if (cv::countNonZero(obstacle) == 0) return 0;
  // Only a pixel with an obstacle pixel inside its own window can change: the chessboard distance
  // to the nearest obstacle pixel must be at most its half-width.
  cv::Mat to_obstacle;
  cv::distanceTransform(obstacle == 0, to_obstacle, cv::DIST_C, 3, CV_32F);
  const int rmax = config.max_radius_px;

  const cv::Mat in = labels.clone();
  const float tol = float(config.depth_tolerance);
  std::size_t changed = 0;
  for (int v = 0; v < in.rows; ++v) {
    const float* dist = to_obstacle.ptr<float>(v);
    const std::uint8_t* own = in.ptr<std::uint8_t>(v);
    const float* zv = z.ptr<float>(v);
    std::uint8_t* out = labels.ptr<std::uint8_t>(v);
    for (int u = 0; u < in.cols; ++u) {
      const float d = zv[u];
      if (dist[u] > float(rmax) || isImpassable(own[u]) || !(d > 0.0f && std::isfinite(d))) continue;
      const int r = std::clamp(int(std::lround(fx * config.radius / d)), 1, rmax);
      if (dist[u] > float(r)) continue;
      const int step = std::max(1, r / 4);  // at most 9 x 9 samples
      std::array<int, kNumSemanticClasses> votes{};
      int counted = 0;
      for (int y = std::max(0, v - r); y <= std::min(in.rows - 1, v + r); y += step) {
        const std::uint8_t* ly = in.ptr<std::uint8_t>(y);
        const float* zy = z.ptr<float>(y);
        for (int x = std::max(0, u - r); x <= std::min(in.cols - 1, u + r); x += step) {
          if (!(zy[x] > 0.0f) || std::abs(zy[x] - d) > tol) continue;
          ++counted;
          if (isImpassable(ly[x])) ++votes[ly[x]];
        }
      }
      const auto best = std::max_element(votes.begin(), votes.end());
      if (*best > 0 && double(*best) >= config.min_share * double(counted)) {
        out[u] = std::uint8_t(best - votes.begin());
        ++changed;
      }
    }
  }
  return changed;
}

}  // namespace trav_costmap::seg
