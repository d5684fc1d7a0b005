// Segmenter: semantic segmentation of a camera image (cv::Mat) with Fast-SCNN on the Eigen engine
// (nn/fast_scnn.hpp). The labels are the ids of the semantic table (core/semantic_classes.hpp).
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "trav_costmap/nn/fast_scnn.hpp"

namespace trav_costmap::seg {

/// Channel order of an 8-bit colour image: ROS `rgb8` is kRgb; OpenCV's imread and ROS `bgr8` kBgr.
enum class ChannelOrder { kRgb, kBgr };

class Segmenter {
 public:
  /// Loads a Fast-SCNN weights file (training/trav_costmap/fastscnn.py export()).
  /// @param threads  inference threads (>= 1)
  /// @throw nn::WeightsError naming the file; std::invalid_argument for threads < 1
  explicit Segmenter(const std::string& weights_path, int threads = 1);
  explicit Segmenter(nn::FastScnn network);

  /// Labels of `image`: CV_8UC1 of the image's size, class ids. `image` must be CV_8UC3 in `order`
  /// (any row stride; a region of interest is fine), each side in [nn::FastScnn::kMinSide,
  /// nn::FastScnn::kMaxSide]. `labels` is reallocated only when its size or type differs.
  /// Not re-entrant (one call at a time per Segmenter).
  /// @throw std::invalid_argument naming the problem (empty image, wrong type or channel count,
  ///        size out of range); `labels` is left untouched then
  void segment(const cv::Mat& image, cv::Mat& labels, ChannelOrder order = ChannelOrder::kRgb);
  /// Convenience: returns a new label image.
  cv::Mat segment(const cv::Mat& image, ChannelOrder order = ChannelOrder::kRgb);

  nn::FastScnn& network() { return net_; }
  const nn::FastScnn& network() const { return net_; }

 private:
  nn::FastScnn net_;
  cv::Mat rgb_;  ///< BGR -> RGB conversion buffer
};

}  // namespace trav_costmap::seg
