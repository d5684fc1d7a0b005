// Recorded RGB-D frames -> semantic clouds with a segmenter's classes, as a robot builds them at run
// time; what trav_dataset --semantics segmenter trains on (launch_docs/labels.md, "The patches'
// semantics"). ROS-free: the caller reads the frames (a rosbag in trav_dataset).
#pragma once

#include <cstddef>
#include <string>

#include <opencv2/core.hpp>

#include "trav_costmap/core/point_types.hpp"
#include "trav_costmap/seg/segmenter.hpp"
#include "trav_costmap/seg/semantic_cloud.hpp"

namespace trav_costmap::seg {

/// Pixels with a depth return (finite, > 0) and how many of them `labels` and `truth` (CV_8UC1 class
/// ids, e.g. the simulator's semantic image) agree on. @throw std::invalid_argument for other types
/// or sizes that differ
struct LabelAgreement {
  std::size_t compared = 0, agreeing = 0;
  void add(const cv::Mat& labels, const cv::Mat& truth, const cv::Mat& depth);
  double share() const { return compared ? double(agreeing) / double(compared) : 0.0; }
};

class FrameSegmenter {
 public:
  /// Loads a Fast-SCNN weights file (as Segmenter). @throw nn::WeightsError naming the file;
  /// std::invalid_argument for threads < 1
  explicit FrameSegmenter(const std::string& weights_path, int threads = 1);

  /// The semantic cloud of one frame in the camera's optical frame: segmentToCloud() with its
  /// defaults, the same call as trav_eval's ours_seg, so the same obstacle-label spreading
  /// (ObstacleSpreadConfig{}, also the segmentation node's default parameters) and cloud options
  /// (SemanticCloudOptions{}: returns 0.1-8 m, class display colours). `image`: CV_8UC3 in `order`;
  /// `depth`: registered, CV_32FC1 [m] or CV_16UC1 [mm]; `k`: in the ROS convention (pixel centres
  /// at integer coordinates; trav_sim's camera_info needs cx, cy - 0.5, see segmentation.md).
  /// Not re-entrant. @throw std::invalid_argument as segmentToCloud()
  SemanticCloud cloud(const cv::Mat& image, const cv::Mat& depth, const PinholeIntrinsics& k,
                      ChannelOrder order = ChannelOrder::kRgb);

  /// The last frame's labels (CV_8UC1 class ids, after the spreading).
  const cv::Mat& labels() const { return labels_; }
  /// Frames turned into clouds so far, and the wall time that took [s] (segmenter, spreading, cloud).
  std::size_t frames() const { return frames_; }
  double seconds() const { return seconds_; }

 private:
  Segmenter segmenter_;
  cv::Mat labels_, rgb_;
  std::size_t frames_ = 0;
  double seconds_ = 0.0;
};

}  // namespace trav_costmap::seg
