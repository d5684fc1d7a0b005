// Recorded RGB-D frames -> semantic clouds with a segmenter's classes (see frame_segmenter.hpp).
#include "trav_costmap/seg/frame_segmenter.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace trav_costmap::seg {

void LabelAgreement::add(const cv::Mat& labels, const cv::Mat& truth, const cv::Mat& depth) {
  if (labels.type() != CV_8UC1 || truth.type() != CV_8UC1 || (depth.type() != CV_32FC1 && depth.type() != CV_16UC1))
    throw std::invalid_argument("LabelAgreement: labels and truth must be CV_8UC1, depth CV_32FC1 or CV_16UC1");
  if (labels.size() != truth.size() || labels.size() != depth.size())
    throw std::invalid_argument("LabelAgreement: the label, truth and depth images differ in size");
  for (int v = 0; v < labels.rows; ++v) {
    const std::uint8_t* ours = labels.ptr<std::uint8_t>(v);
    const std::uint8_t* theirs = truth.ptr<std::uint8_t>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const double z = depth.type() == CV_32FC1 ? double(depth.ptr<float>(v)[u]) : double(depth.ptr<std::uint16_t>(v)[u]);
      if (!(z > 0.0) || !std::isfinite(z)) continue;
      ++compared;
      agreeing += ours[u] == theirs[u];
    }
  }
}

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
