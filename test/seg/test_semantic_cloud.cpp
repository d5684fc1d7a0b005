// semanticCloudFromImages: geometry on known planes, the simulator's own cloud reproduced from its
// images, skipped pixels counted, bad input refused.
#include <gtest/gtest.h>

#include <cmath>

#include "trav_costmap/seg/semantic_cloud.hpp"
#include "trav_costmap/sim/camera.hpp"
#include "trav_costmap/sim/simulator.hpp"

using namespace trav_costmap;
using namespace trav_costmap::seg;

namespace {
const PinholeIntrinsics kK{100.0, 120.0, 31.5, 23.5};

cv::Mat labelsOf(int w, int h, std::uint8_t id) { return cv::Mat(h, w, CV_8UC1, cv::Scalar(id)); }
}  // namespace

TEST(SemanticCloud, BackProjectsAPlaneWithLabelsAndColours) {
  const int w = 64, h = 48;
  cv::Mat depth(h, w, CV_32FC1, cv::Scalar(2.0f));
  cv::Mat labels = labelsOf(w, h, semantic::kTrail);
  labels.at<std::uint8_t>(10, 20) = semantic::kRock;
  cv::Mat rgb(h, w, CV_8UC3, cv::Scalar(10, 20, 30));
  SemanticCloudStats st;
  const SemanticCloud c = semanticCloudFromImages(rgb, depth, labels, kK, {}, &st);
  ASSERT_EQ(c.size(), static_cast<std::size_t>(w * h));
  EXPECT_EQ(c.width, c.size());
  EXPECT_EQ(c.height, 1u);
  EXPECT_EQ(st.pixels, static_cast<std::size_t>(w * h));
  // Pixel (u, v) = (20, 10) is point 10 * w + 20.
  const SemanticPoint& p = c[10 * w + 20];
  EXPECT_NEAR(p.x, (20 - 31.5) / 100.0 * 2.0, 1e-6);
  EXPECT_NEAR(p.y, (10 - 23.5) / 120.0 * 2.0, 1e-6);
  EXPECT_FLOAT_EQ(p.z, 2.0f);
  EXPECT_EQ(p.label, semantic::kRock);
  EXPECT_EQ(p.rgba & 0xFFFFFFu, packedColor(semantic::kRock));
  EXPECT_EQ(c[0].label, semantic::kTrail);
  // The principal point back-projects onto the optical axis.
  cv::Mat d2(h, w, CV_32FC1, cv::Scalar(3.0f));
  const SemanticCloud c2 = semanticCloudFromImages(cv::Mat(), d2, labels, {100, 100, 5, 7});
  EXPECT_FLOAT_EQ(c2[7 * w + 5].x, 0.f);
  EXPECT_FLOAT_EQ(c2[7 * w + 5].y, 0.f);
  // Camera colours on request (RGB order).
  SemanticCloudOptions o;
  o.color = CloudColor::kCamera;
  const SemanticCloud c3 = semanticCloudFromImages(rgb, depth, labels, kK, o);
  EXPECT_EQ(c3[0].rgba & 0xFFFFFFu, (10u << 16) | (20u << 8) | 30u);
}

TEST(SemanticCloud, SkipsAndCountsInvalidDepthAndOutOfRange) {
  const int w = 40, h = 32;
  cv::Mat depth(h, w, CV_32FC1, cv::Scalar(1.0f));
  depth.at<float>(0, 0) = NAN;
  depth.at<float>(0, 1) = INFINITY;
  depth.at<float>(0, 2) = 0.f;
  depth.at<float>(0, 3) = -1.f;
  depth.at<float>(1, 0) = 0.05f;  // nearer than min_depth
  depth.at<float>(1, 1) = 9.0f;   // farther than max_depth
  cv::Mat labels = labelsOf(w, h, semantic::kGround);
  labels.at<std::uint8_t>(2, 0) = 200;                 // outside the table -> unknown, kept
  labels.at<std::uint8_t>(2, 1) = semantic::kUnknown;  // kept unless drop_unknown
  SemanticCloudStats st;
  const SemanticCloud c = semanticCloudFromImages(cv::Mat(), depth, labels, kK, {}, &st);
  EXPECT_EQ(st.invalid_depth, 4u);
  EXPECT_EQ(st.out_of_range, 2u);
  EXPECT_EQ(st.unknown_label, 1u);
  EXPECT_EQ(c.size(), static_cast<std::size_t>(w * h - 6));
  for (const auto& p : c) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    ASSERT_TRUE(isValidClassId(p.label));
  }
  SemanticCloudOptions o;
  o.drop_unknown = true;
  const SemanticCloud d = semanticCloudFromImages(cv::Mat(), depth, labels, kK, o, &st);
  EXPECT_EQ(d.size(), static_cast<std::size_t>(w * h - 8));
  EXPECT_EQ(st.unknown_label, 2u);
}

TEST(SemanticCloud, MillimetreDepthAndStride) {
  const int w = 40, h = 32;
  cv::Mat mm(h, w, CV_16UC1, cv::Scalar(1500));
  mm.at<std::uint16_t>(4, 4) = 0;  // no return
  const cv::Mat labels = labelsOf(w, h, semantic::kLowGrass);
  const SemanticCloud c = semanticCloudFromImages(cv::Mat(), mm, labels, kK);
  ASSERT_EQ(c.size(), static_cast<std::size_t>(w * h - 1));
  EXPECT_NEAR(c[0].z, 1.5f, 1e-6);
  SemanticCloudOptions o;
  o.stride = 4;
  SemanticCloudStats st;
  const SemanticCloud s = semanticCloudFromImages(cv::Mat(), mm, labels, kK, o, &st);
  EXPECT_EQ(st.pixels, static_cast<std::size_t>((w / 4) * (h / 4)));
  EXPECT_EQ(s.size(), st.pixels - 1);  // (4, 4) is on the stride grid
  EXPECT_NEAR(s[1].x, (4 - 31.5) / 100.0 * 1.5, 1e-6);
}

TEST(SemanticCloud, RefusesBadInputWithAClearMessage) {
  const int w = 40, h = 32;
  const cv::Mat depth(h, w, CV_32FC1, cv::Scalar(1.0f)), labels = labelsOf(w, h, 1), rgb(h, w, CV_8UC3);
  auto message = [&](const cv::Mat& r, const cv::Mat& d, const cv::Mat& l, PinholeIntrinsics k, SemanticCloudOptions o) {
    try {
      semanticCloudFromImages(r, d, l, k, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(rgb, cv::Mat(), labels, kK, {}).find("empty depth"), std::string::npos);
  EXPECT_NE(message(rgb, depth, cv::Mat(), kK, {}).find("empty label"), std::string::npos);
  EXPECT_NE(message(rgb, cv::Mat(h, w, CV_64FC1), labels, kK, {}).find("depth must be"), std::string::npos);
  EXPECT_NE(message(rgb, depth, cv::Mat(h, w, CV_32SC1), labels.empty() ? kK : kK, {}).find("labels must be"),
            std::string::npos);
  EXPECT_NE(message(rgb, depth, labelsOf(w + 1, h, 1), kK, {}).find("differ in size"), std::string::npos);
  EXPECT_NE(message(cv::Mat(h, w - 2, CV_8UC3), depth, labels, kK, {}).find("differ in size"), std::string::npos);
  EXPECT_NE(message(cv::Mat(h, w, CV_8UC1), depth, labels, kK, {}).find("rgb must be"), std::string::npos);
  EXPECT_NE(message(rgb, depth, labels, {0, 0, 0, 0}, {}).find("intrinsics"), std::string::npos);
  EXPECT_NE(message(rgb, depth, labels, {NAN, 100, 1, 1}, {}).find("intrinsics"), std::string::npos);
  SemanticCloudOptions o;
  o.color = CloudColor::kCamera;
  EXPECT_NE(message(cv::Mat(), depth, labels, kK, o).find("needs the colour image"), std::string::npos);
  o = {};
  o.stride = 0;
  EXPECT_NE(message(rgb, depth, labels, kK, o).find("stride"), std::string::npos);
  o = {};
  o.max_depth = 0.f;
  EXPECT_NE(message(rgb, depth, labels, kK, o).find("min_depth"), std::string::npos);
}

// The simulator's camera renders depth, semantic image and its own semantic cloud from the same rays:
// the cloud rebuilt from its images must be its cloud (the simulator casts rays through pixel centres,
// (u + 0.5 - cx) / fx, so in the ROS convention its principal point is cx - 0.5).
TEST(SemanticCloud, ReproducesTheSimulatorsCloudFromItsImages) {
  sim::SimConfig c = sim::loadSimConfig("forest", 3, "", sim::defaultDataDir());
  c.camera.width = 160;
  c.camera.height = 120;
  c.validate();
  sim::Simulator simulator(c);
  struct Grab : sim::SensorSink {
    sim::CameraFrame frame;
    bool got = false;
    void onCamera(const sim::CameraFrame& f) override {
      if (!got) frame = f;
      got = true;
    }
  } grab;
  simulator.setSink(&grab);
  simulator.run(0.3);
  ASSERT_TRUE(grab.got);
  const sim::CameraFrame& f = grab.frame;
  cv::Mat depth(f.height, f.width, CV_32FC1, const_cast<float*>(f.depth.data()));
  cv::Mat labels(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.semantic.data()));
  cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
  SemanticCloudOptions o;
  o.min_depth = static_cast<float>(c.camera.min_range);
  o.max_depth = static_cast<float>(c.camera.max_range);
  const SemanticCloud ours = semanticCloudFromImages(rgb, depth, labels, {f.fx, f.fy, f.cx - 0.5, f.cy - 0.5}, o);
  ASSERT_GT(f.cloud.size(), 1000u);
  ASSERT_EQ(ours.size(), f.cloud.size());
  const Eigen::Isometry3f base_from_opt = (f.base_from_camera * Eigen::Isometry3d(sim::opticalToLink())).cast<float>();
  double worst = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const Eigen::Vector3f p = base_from_opt * Eigen::Vector3f(ours[i].x, ours[i].y, ours[i].z);
    worst = std::max(worst, static_cast<double>((p - f.cloud[i].getVector3fMap()).norm()));
    ASSERT_EQ(ours[i].label, f.cloud[i].label) << i;
    ASSERT_EQ(ours[i].rgba, f.cloud[i].rgba) << i;
  }
  EXPECT_LT(worst, 1e-4) << "largest distance between the two clouds' points [m]";
}
