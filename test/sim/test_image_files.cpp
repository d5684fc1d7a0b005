// trav_sim's image files (sim/image_files.hpp): camera frames as RGB / class-id PNG pairs with the
// streams passed on, and the ground truth's three pictures, read back pixel by pixel.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/sim/image_files.hpp"

using namespace trav_costmap;
using namespace trav_costmap::sim;

namespace {

std::string freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("trav_image_files_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

struct Counter : SensorSink {
  int imu = 0, odom = 0, camera = 0, events = 0;
  void onImu(const ImuSample&) override { ++imu; }
  void onOdometry(const OdometrySample&) override { ++odom; }
  void onCamera(const CameraFrame&) override { ++camera; }
  void onEvent(const SimEvent&) override { ++events; }
};

/// A 3 x 2 frame, every pixel's colour and class different.
CameraFrame smallFrame() {
  CameraFrame f;
  f.index = 42;
  f.width = 3;
  f.height = 2;
  for (int i = 0; i < 6; ++i) {
    f.rgb.insert(f.rgb.end(), {std::uint8_t(10 + i), std::uint8_t(100 + i), std::uint8_t(200 + i)});
    f.semantic.push_back(std::uint8_t(i + 1));
  }
  return f;
}

}  // namespace

TEST(SimImageFiles, CameraFramesBecomeRgbAndLabelPngsAndStreamsPassOn) {
  const std::string dir = freshDir("pairs");
  Counter next;
  ImagePairSink sink(&next, dir, "forest_s1_trail");
  sink.onImu({});
  sink.onOdometry({});
  sink.onEvent({});
  const CameraFrame f = smallFrame();
  sink.onCamera(f);
  EXPECT_EQ(next.imu + next.odom + next.events + next.camera, 4);
  EXPECT_EQ(sink.images(), 1u);
  const cv::Mat bgr = cv::imread(dir + "/forest_s1_trail_000042_rgb.png", cv::IMREAD_UNCHANGED);
  const cv::Mat label = cv::imread(dir + "/forest_s1_trail_000042_label.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  ASSERT_EQ(label.type(), CV_8UC1);
  ASSERT_EQ(bgr.cols, 3);
  ASSERT_EQ(bgr.rows, 2);
  for (int i = 0; i < 6; ++i) {
    const cv::Vec3b p = bgr.at<cv::Vec3b>(i / 3, i % 3);  // the file holds RGB: OpenCV reads it as BGR
    EXPECT_EQ(p[2], f.rgb[3 * i]) << i;
    EXPECT_EQ(p[1], f.rgb[3 * i + 1]) << i;
    EXPECT_EQ(p[0], f.rgb[3 * i + 2]) << i;
    EXPECT_EQ(label.at<std::uint8_t>(i / 3, i % 3), f.semantic[i]) << i;
  }
}

TEST(SimImageFiles, WithoutADirectoryNothingIsWritten) {
  Counter next;
  ImagePairSink sink(&next, "", "x");
  sink.onCamera(smallFrame());
  EXPECT_EQ(next.camera, 1);
  EXPECT_EQ(sink.images(), 0u);
  ImagePairSink alone(nullptr, "", "x");  // no sink behind it
  alone.onImu({});
  alone.onCamera(smallFrame());
}

TEST(SimImageFiles, GroundTruthPicturesHoldClassesTraversabilityAndColours) {
  GroundTruthGrid g;
  g.cols = 3;
  g.rows = 2;
  g.label = {1, 2, 3, 4, 5, 6};
  g.traversable = {1, 0, 1, 1, 0, 0};
  const std::string prefix = freshDir("truth") + "/gt";
  writeGroundTruthImages(g, prefix);
  const cv::Mat label = cv::imread(prefix + "_label.png", cv::IMREAD_UNCHANGED);
  const cv::Mat trav = cv::imread(prefix + "_traversable.png", cv::IMREAD_UNCHANGED);
  const cv::Mat sem = cv::imread(prefix + "_semantic.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(label.type(), CV_8UC1);
  ASSERT_EQ(trav.type(), CV_8UC1);
  ASSERT_EQ(sem.type(), CV_8UC3);
  ASSERT_EQ(label.size(), cv::Size(3, 2));
  for (int i = 0; i < 6; ++i) {
    const int r = i / 3, c = i % 3;  // row 0 of the image is the grid's row 0
    EXPECT_EQ(label.at<std::uint8_t>(r, c), g.label[i]) << i;
    EXPECT_EQ(trav.at<std::uint8_t>(r, c), g.traversable[i] ? 255 : 0) << i;
    const SemanticClass& k = semanticClass(g.label[i]);
    EXPECT_EQ(sem.at<cv::Vec3b>(r, c), cv::Vec3b(k.b, k.g, k.r)) << i;
  }
  try {
    writeGroundTruthImages(g, "/nonexistent/dir/gt");
    FAIL() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("trav_sim: cannot write '/nonexistent/dir/gt_label.png'", 0), 0u) << e.what();
  }
}
