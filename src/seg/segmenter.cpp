// Segmenter: cv::Mat checks and channel order around nn::FastScnn (see segmenter.hpp).
#include "trav_costmap/seg/segmenter.hpp"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace trav_costmap::seg {

Segmenter::Segmenter(const std::string& weights_path, int threads) : net_(nn::FastScnn::fromFile(weights_path, threads)) {}

Segmenter::Segmenter(nn::FastScnn network) : net_(std::move(network)) {}

void Segmenter::segment(const cv::Mat& image, cv::Mat& labels, ChannelOrder order) {
  if (image.empty()) throw std::invalid_argument("Segmenter: empty image");
  if (image.type() != CV_8UC3)
    throw std::invalid_argument("Segmenter: the image must be 8-bit with 3 channels (CV_8UC3), got type " +
                                cv::typeToString(image.type()));
  const int w = image.cols, h = image.rows;
  if (w < nn::FastScnn::kMinSide || h < nn::FastScnn::kMinSide || w > nn::FastScnn::kMaxSide || h > nn::FastScnn::kMaxSide)
    throw std::invalid_argument("Segmenter: image of " + std::to_string(w) + " x " + std::to_string(h) +
                                " px; each side must be in [" + std::to_string(nn::FastScnn::kMinSide) + ", " +
                                std::to_string(nn::FastScnn::kMaxSide) + "]");
  const cv::Mat* src = &image;
  if (order == ChannelOrder::kBgr) {
    cv::cvtColor(image, rgb_, cv::COLOR_BGR2RGB);
    src = &rgb_;
  }
  if (labels.rows != h || labels.cols != w || labels.type() != CV_8UC1 || !labels.isContinuous()) labels.create(h, w, CV_8UC1);
  net_.labels(src->ptr<std::uint8_t>(0), w, h, src->step[0], labels.ptr<std::uint8_t>(0));
}

cv::Mat Segmenter::segment(const cv::Mat& image, ChannelOrder order) {
  cv::Mat labels;
  segment(image, labels, order);
  return labels;
}

}  // namespace trav_costmap::seg
