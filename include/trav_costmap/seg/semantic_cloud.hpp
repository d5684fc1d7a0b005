// RGB-D + labels -> the coloured semantic point cloud the traversability layer consumes
// (core/point_types.hpp: x, y, z, rgb, label). ROS-free; the segmentation node wraps it.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "trav_costmap/core/point_types.hpp"
#include "trav_costmap/seg/obstacle_spread.hpp"

namespace trav_costmap::seg {

/// Pinhole camera intrinsics of the (registered) depth and colour images [px].
struct PinholeIntrinsics {
  double fx = 0, fy = 0;  ///< focal lengths [px]
  double cx = 0, cy = 0;  ///< principal point [px]; the centre of pixel (u, v) is at (u, v), as in
                          ///< ROS camera_info (K) and OpenCV
};

/// Which colour the cloud's `rgb` field carries.
enum class CloudColor {
  kClassDisplay,  ///< the class's display colour (what the simulator publishes and the network's input)
  kCamera,        ///< the camera's colour of the pixel
};

struct SemanticCloudOptions {
  float min_depth = 0.1f;   ///< nearer returns are dropped [m]
  float max_depth = 8.0f;   ///< farther returns are dropped [m]
  double depth_scale = 0.001;  ///< metres per unit of a CV_16UC1 depth image (REP-118: millimetres)
  int stride = 1;           ///< use every stride-th pixel in x and y (>= 1) to thin the cloud
  CloudColor color = CloudColor::kClassDisplay;
  bool drop_unknown = false;  ///< drop pixels labelled 0 (unknown, e.g. sky misread as a surface)
};

/// What semanticCloudFromImages() skipped.
struct SemanticCloudStats {
  std::size_t pixels = 0;         ///< pixels visited (after the stride)
  std::size_t invalid_depth = 0;  ///< NaN, inf, zero or negative depth
  std::size_t out_of_range = 0;   ///< outside [min_depth, max_depth]
  std::size_t unknown_label = 0;  ///< dropped as unknown (drop_unknown) or label outside the table
};

/// Back-projects every pixel with a valid depth: p = z ((u - cx)/fx, (v - cy)/fy, 1) in the camera's
/// optical frame (z forward, x right, y down; the caller transforms it to the robot frame). Depth
/// is registered to the colour image (same size, same intrinsics): CV_32FC1 [m] or CV_16UC1 [units
/// of depth_scale]. `rgb`: CV_8UC3 in RGB order, or empty with CloudColor::kClassDisplay. `labels`:
/// CV_8UC1 class ids; ids outside the semantic table become 0 (unknown) and are counted.
/// The cloud is unorganised (height 1), dense (no NaN points).
/// @throw std::invalid_argument naming the problem: empty or wrong-type images, sizes that differ,
///        intrinsics that are not finite and positive (fx, fy), bad options
SemanticCloud semanticCloudFromImages(const cv::Mat& rgb, const cv::Mat& depth, const cv::Mat& labels,
                                      const PinholeIntrinsics& intrinsics, const SemanticCloudOptions& options = {},
                                      SemanticCloudStats* stats = nullptr);

class Segmenter;

/// The whole chain for one RGB-D frame: labels of `rgb` (CV_8UC3, RGB order) by `segmenter`, the
/// obstacle labels spread by the depth image (spreadObstacleLabels, `spread`; on by default), then
/// semanticCloudFromImages(). For the evaluation with predicted instead of simulated semantics:
/// a simulator CameraFrame gives rgb, depth and intrinsics (principal point cx - 0.5, cy - 0.5, see
/// launch_docs/segmentation.md); transform the result by base_from_camera * opticalToLink().
/// @param labels  optional: receives the label image (after the spreading)
/// @throw std::invalid_argument as Segmenter::segment(), spreadObstacleLabels() and semanticCloudFromImages()
SemanticCloud segmentToCloud(Segmenter& segmenter, const cv::Mat& rgb, const cv::Mat& depth,
                             const PinholeIntrinsics& intrinsics, const SemanticCloudOptions& options = {},
                             SemanticCloudStats* stats = nullptr, cv::Mat* labels = nullptr,
                             const ObstacleSpreadConfig& spread = {});

}  // namespace trav_costmap::seg
