#include "clearance.hpp"

#include <cstdint>

#include <opencv2/imgproc.hpp>

namespace trav_costmap::eval {

cv::Mat obstacleDistance(const sim::GroundTruthGrid& gt) {
  cv::Mat free(gt.rows, gt.cols, CV_8U);
  for (int r = 0; r < gt.rows; ++r)
    for (int c = 0; c < gt.cols; ++c) free.at<std::uint8_t>(r, c) = gt.traversable[std::size_t(r) * gt.cols + c] ? 255 : 0;
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, 5);
  return dist;
}

double clearanceAt(const WorldGrid& wg, const cv::Mat& dist, const Eigen::Vector2d& p) {
  int c, r;
  if (!wg.cellOf(p.x(), p.y(), c, r)) return 0.0;
  return double(dist.at<float>(r, c)) * wg.resolution;
}

}  // namespace trav_costmap::eval
