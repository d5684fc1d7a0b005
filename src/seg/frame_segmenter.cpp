// Recorded RGB-D frames -> semantic clouds with a segmenter's classes (see frame_segmenter.hpp).
#include "trav_costmap/seg/frame_segmenter.hpp"

#include <chrono>

#include <opencv2/imgproc.hpp>

namespace trav_costmap::seg {

FrameSegmenter::FrameSegmenter(const std::string& weights_path, int threads) : segmenter_(weights_path, threads) {}

SemanticCloud FrameSegmenter::cloud(const cv::Mat& image, const cv::Mat& depth, const PinholeIntrinsics& k,
                                    ChannelOrder order) {
  const auto start = std::chrono::steady_clock::now();
  const cv::Mat* rgb = &image;
  if (order == ChannelOrder::kBgr && !image.empty()) {
    cv::cvtColor(image, rgb_, cv::COLOR_BGR2RGB);
    rgb = &rgb_;
  }
  SemanticCloud cloud = segmentToCloud(segmenter_, *rgb, depth, k, {}, nullptr, &labels_);
  ++frames_;
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return cloud;
}

}  // namespace trav_costmap::seg
