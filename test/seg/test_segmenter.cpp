// Segmenter: cv::Mat in, labels out — the engine's labels for the golden images, channel order,
// regions of interest, and bad images refused.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <set>

#include "trav_costmap/seg/segmenter.hpp"
#include "trav_costmap/seg/semantic_cloud.hpp"

using namespace trav_costmap;
using namespace trav_costmap::seg;

namespace {
std::string dataPath(const std::string& name) { return std::string(TRAV_TEST_DATA_DIR) + "/" + name; }

cv::Mat goldenImage(const nn::SafetensorsFile& g, const std::string& p) {
  const auto& s = g.info(p + ".image").shape;
  const auto v = g.ints(p + ".image");
  cv::Mat img(static_cast<int>(s[0]), static_cast<int>(s[1]), CV_8UC3);
  for (std::size_t i = 0; i < v.size(); ++i) img.data[i] = static_cast<std::uint8_t>(v[i]);
  return img;
}
}  // namespace

TEST(Segmenter, LabelsAreTheNetworksArgmaxInBothChannelOrders) {
  const auto g = nn::SafetensorsFile::load(dataPath("fastscnn_small_golden.safetensors"));
  Segmenter seg(dataPath("fastscnn_small.safetensors"), 2);
  const cv::Mat rgb = goldenImage(g, "case0");
  const cv::Mat labels = seg.segment(rgb);
  ASSERT_EQ(labels.type(), CV_8UC1);
  ASSERT_EQ(labels.size(), rgb.size());
  const auto want = g.ints("case0.labels");
  int same = 0;
  for (int i = 0; i < labels.rows * labels.cols; ++i) same += labels.data[i] == want[static_cast<std::size_t>(i)];
  EXPECT_GE(same, labels.rows * labels.cols - 3);  // only near-ties may differ (see test_nn)
  std::set<int> classes(want.begin(), want.end());
  EXPECT_GE(classes.size(), 2u) << "the fixture should show more than one class";
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  const cv::Mat from_bgr = seg.segment(bgr, ChannelOrder::kBgr);
  EXPECT_EQ(cv::countNonZero(from_bgr != labels), 0);
  // Reading BGR as RGB is a different image: some labels change.
  EXPECT_GT(cv::countNonZero(seg.segment(bgr, ChannelOrder::kRgb) != labels), 0);
}

TEST(Segmenter, RegionOfInterestAndReusedOutput) {
  Segmenter seg(dataPath("fastscnn_small.safetensors"));
  cv::Mat big(100, 120, CV_8UC3);
  cv::randu(big, 0, 255);
  const cv::Mat roi = big(cv::Rect(7, 5, 64, 48));  // not continuous
  ASSERT_FALSE(roi.isContinuous());
  cv::Mat labels(3, 3, CV_16UC1);
  seg.segment(roi, labels);
  EXPECT_EQ(labels.size(), roi.size());
  EXPECT_EQ(labels.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(labels != seg.segment(roi.clone())), 0);
}

TEST(Segmenter, RefusesBadImages) {
  Segmenter seg(dataPath("fastscnn_small.safetensors"));
  cv::Mat labels(1, 1, CV_8UC1, cv::Scalar(42));
  auto message = [&](const cv::Mat& img) {
    try {
      seg.segment(img, labels);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(cv::Mat()).find("empty"), std::string::npos);
  EXPECT_NE(message(cv::Mat(48, 64, CV_8UC1)).find("CV_8UC3"), std::string::npos);
  EXPECT_NE(message(cv::Mat(48, 64, CV_32FC3)).find("CV_8UC3"), std::string::npos);
  EXPECT_NE(message(cv::Mat(48, 64, CV_8UC4)).find("CV_8UC3"), std::string::npos);
  EXPECT_NE(message(cv::Mat(20, 64, CV_8UC3)).find("64 x 20"), std::string::npos);
  EXPECT_EQ(labels.at<std::uint8_t>(0, 0), 42) << "labels must stay untouched on error";
  EXPECT_THROW(Segmenter(dataPath("costnet_w8.safetensors")), nn::WeightsError);
  EXPECT_THROW(Segmenter("/nonexistent/fastscnn.safetensors"), nn::WeightsError);
}

TEST(Segmenter, SegmentToCloudLabelsEveryPointWithTheNetworksClass) {
  Segmenter seg(dataPath("fastscnn_small.safetensors"));
  cv::Mat rgb(48, 64, CV_8UC3);
  cv::randu(rgb, 0, 255);
  cv::Mat depth(48, 64, CV_32FC1, cv::Scalar(3.0f));
  depth.at<float>(0, 0) = NAN;
  cv::Mat labels;
  seg::SemanticCloudStats st;
  const SemanticCloud cloud = segmentToCloud(seg, rgb, depth, {40, 40, 31.5, 23.5}, {}, &st, &labels);
  ASSERT_EQ(cloud.size(), 64u * 48u - 1u);
  EXPECT_EQ(st.invalid_depth, 1u);
  // The segmenter's labels with the obstacle labels spread by the depth image (on by default).
  cv::Mat direct = seg.segment(rgb);
  const cv::Mat raw = direct.clone();
  spreadObstacleLabels(direct, depth, 40, {});
  ASSERT_GT(cv::countNonZero(raw != direct), 0) << "the fixture must have pixels the spreading changes";
  EXPECT_EQ(cv::countNonZero(labels != direct), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) ASSERT_EQ(cloud[i].label, direct.data[i + 1]) << i;  // pixel 0 dropped
  ObstacleSpreadConfig off;
  off.enabled = false;
  segmentToCloud(seg, rgb, depth, {40, 40, 31.5, 23.5}, {}, nullptr, &labels, off);
  EXPECT_EQ(cv::countNonZero(labels != raw), 0);
  EXPECT_THROW(segmentToCloud(seg, rgb, cv::Mat(24, 32, CV_32FC1), {40, 40, 1, 1}), std::invalid_argument);
}
