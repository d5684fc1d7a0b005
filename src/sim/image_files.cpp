// Camera frames and ground truth as PNG files (OpenCV through the core library's writePng).
#include "trav_costmap/sim/image_files.hpp"

#include <cstdio>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "trav_costmap/core/grid_image.hpp"
#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::sim {

namespace {
// The name write errors start with: these files are trav_sim's output.
const char* const kWriter = "trav_sim";
}  // namespace

ImagePairSink::ImagePairSink(SensorSink* next, std::string dir, std::string prefix)
    : next_(next), dir_(std::move(dir)), prefix_(std::move(prefix)) {}

void ImagePairSink::onImu(const ImuSample& s) {
  if (next_) next_->onImu(s);
}

void ImagePairSink::onOdometry(const OdometrySample& s) {
  if (next_) next_->onOdometry(s);
}

void ImagePairSink::onEvent(const SimEvent& e) {
  if (next_) next_->onEvent(e);
}

void ImagePairSink::onCamera(const CameraFrame& f) {
  if (next_) next_->onCamera(f);
  if (dir_.empty()) return;
  char frame[32];
  std::snprintf(frame, sizeof frame, "_%06llu", static_cast<unsigned long long>(f.index));
  const std::string stem = dir_ + "/" + prefix_ + frame;
  // cv::Mat headers over the frame's buffers: OpenCV only reads them.
  cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data())), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);  // imwrite takes BGR
  writePng(bgr, stem + "_rgb.png", kWriter);
  writePng(cv::Mat(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.semantic.data())), stem + "_label.png",
           kWriter);
  ++images_;
}

void writeGroundTruthImages(const GroundTruthGrid& g, const std::string& prefix) {
  cv::Mat label(g.rows, g.cols, CV_8UC1, const_cast<std::uint8_t*>(g.label.data()));
  cv::Mat trav(g.rows, g.cols, CV_8UC1), sem(g.rows, g.cols, CV_8UC3);
  for (int i = 0; i < g.rows * g.cols; ++i) {
    trav.data[i] = g.traversable[std::size_t(i)] ? 255 : 0;
    const auto& k = semanticClass(g.label[std::size_t(i)]);
    sem.at<cv::Vec3b>(i / g.cols, i % g.cols) = cv::Vec3b(k.b, k.g, k.r);
  }
  for (const auto& [name, img] : {std::pair<std::string, cv::Mat>{"_label.png", label}, {"_traversable.png", trav},
                                   {"_semantic.png", sem}})
    writePng(img, prefix + name, kWriter);
}

}  // namespace trav_costmap::sim
