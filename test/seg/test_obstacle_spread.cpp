// spreadObstacleLabels: the rim of an obstacle that the segmenter labelled as the ground behind it
// takes the obstacle's class; ground at another depth, a lone obstacle pixel's surroundings and
// pixels without depth keep theirs; bad input is refused.
#include <gtest/gtest.h>

#include <string>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/seg/obstacle_spread.hpp"

using namespace trav_costmap;
using namespace trav_costmap::seg;

namespace {

constexpr int kW = 200, kH = 150;
constexpr double kFx = 200.0;  // at 5 m the default 0.15 m reach is 6 px
constexpr float kRockDepth = 5.0f;

// Ground seen by a forward camera: the depth grows towards the top of the image (2 m in the bottom
// row, 0.047 m more per row up: whole millimetres, and no row exactly 0.3 m from the rock). A rock face at 5 m covers columns 80..119, rows 60..99; the
// segmenter labelled its outer 2 px as ground.
struct Scene {
  cv::Mat labels = cv::Mat(kH, kW, CV_8UC1, cv::Scalar(semantic::kGround));
  cv::Mat depth = cv::Mat(kH, kW, CV_32FC1);

  Scene() {
    for (int v = 0; v < kH; ++v)
      for (int u = 0; u < kW; ++u) depth.at<float>(v, u) = 2.0f + 0.047f * float(kH - 1 - v);
    cv::Rect rock(80, 60, 40, 40);
    depth(rock).setTo(kRockDepth);
    labels(cv::Rect(82, 62, 36, 36)).setTo(semantic::kRock);
  }
  static bool inRim(int u, int v) {
    const bool in_rock = u >= 80 && u < 120 && v >= 60 && v < 100;
    const bool in_core = u >= 82 && u < 118 && v >= 62 && v < 98;
    return in_rock && !in_core;
  }
};

std::string errorOf(cv::Mat labels, const cv::Mat& depth, double fx, const ObstacleSpreadConfig& c = {}) {
  try {
    spreadObstacleLabels(labels, depth, fx, c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(ObstacleSpread, TheRimOfARockTakesItsClassAndTheGroundBehindItDoesNot) {
  Scene s;
  const cv::Mat before = s.labels.clone();
  const std::size_t changed = spreadObstacleLabels(s.labels, s.depth, kFx, {});
  EXPECT_EQ(changed, std::size_t(cv::countNonZero(s.labels != before)));
  int rim = 0;
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const std::uint8_t got = s.labels.at<std::uint8_t>(v, u);
      if (Scene::inRim(u, v)) {
        ++rim;
        EXPECT_EQ(got, semantic::kRock) << "rim pixel " << u << ", " << v;
      } else if (before.at<std::uint8_t>(v, u) == semantic::kRock) {
        EXPECT_EQ(got, semantic::kRock);
      } else if (std::abs(s.depth.at<float>(v, u) - kRockDepth) > 0.3f) {
        // The ground above the rock in the image is farther away, that below it nearer: not the rock.
        EXPECT_EQ(got, semantic::kGround) << "ground pixel " << u << ", " << v << " at another depth";
      }
    }
  }
  EXPECT_EQ(rim, 2 * 40 * 2 + 2 * 36 * 2);
  // Ground at the rock's depth but beyond the reach (7 px left of the face) keeps its label.
  for (int v = 60; v < 100; ++v) EXPECT_EQ(s.labels.at<std::uint8_t>(v, 73), semantic::kGround) << v;
}

TEST(ObstacleSpread, ALoneObstaclePixelDoesNotSpreadAndObstaclesNeverChange) {
  Scene s;
  s.labels.at<std::uint8_t>(20, 20) = semantic::kBush;  // one stray pixel in the ground
  cv::Mat labels = s.labels.clone();
  spreadObstacleLabels(labels, s.depth, kFx, {});
  for (int v = 10; v < 30; ++v)
    for (int u = 10; u < 30; ++u)
      EXPECT_EQ(labels.at<std::uint8_t>(v, u), s.labels.at<std::uint8_t>(v, u)) << u << ", " << v;

  // With min_share small enough a single vote among the counted neighbours is enough; the rock's
  // own pixels still keep their class.
  ObstacleSpreadConfig eager;
  eager.min_share = 0.01;
  labels = s.labels.clone();
  spreadObstacleLabels(labels, s.depth, kFx, eager);
  EXPECT_EQ(labels.at<std::uint8_t>(20, 21), semantic::kBush);
  EXPECT_EQ(labels.at<std::uint8_t>(80, 100), semantic::kRock);
}

TEST(ObstacleSpread, PixelsWithoutDepthNeitherChangeNorVote) {
  Scene s;
  s.depth.at<float>(60, 100) = 0.0f;  // a rim pixel without a return
  s.depth.at<float>(61, 100) = NAN;
  cv::Mat labels = s.labels.clone();
  spreadObstacleLabels(labels, s.depth, kFx, {});
  EXPECT_EQ(labels.at<std::uint8_t>(60, 100), semantic::kGround);
  EXPECT_EQ(labels.at<std::uint8_t>(61, 100), semantic::kGround);
  EXPECT_EQ(labels.at<std::uint8_t>(60, 101), semantic::kRock);

  // A rock whose depth is missing cannot claim its rim.
  Scene blind;
  blind.depth(cv::Rect(82, 62, 36, 36)).setTo(0.0f);
  labels = blind.labels.clone();
  EXPECT_EQ(spreadObstacleLabels(labels, blind.depth, kFx, {}), 0u);
}

TEST(ObstacleSpread, MillimetreDepthGivesTheSameLabelsAndDisabledChangesNothing) {
  Scene s;
  cv::Mat mm;
  s.depth.convertTo(mm, CV_16UC1, 1000.0);
  cv::Mat a = s.labels.clone(), b = s.labels.clone();
  spreadObstacleLabels(a, s.depth, kFx, {});
  spreadObstacleLabels(b, mm, kFx, {}, 0.001);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  EXPECT_GT(cv::countNonZero(a != s.labels), 0);

  ObstacleSpreadConfig off;
  off.enabled = false;
  cv::Mat c = s.labels.clone();
  EXPECT_EQ(spreadObstacleLabels(c, s.depth, kFx, off), 0u);
  EXPECT_EQ(cv::countNonZero(c != s.labels), 0);
}

TEST(ObstacleSpread, RefusesBadInputNamingIt) {
  const Scene s;
  EXPECT_NE(errorOf(cv::Mat(kH, kW, CV_16UC1), s.depth, kFx).find("CV_8UC1"), std::string::npos);
  EXPECT_NE(errorOf(s.labels, cv::Mat(kH, kW, CV_8UC1), kFx).find("depth must be"), std::string::npos);
  EXPECT_NE(errorOf(s.labels, cv::Mat(kH - 1, kW, CV_32FC1), kFx).find("differ in size"), std::string::npos);
  EXPECT_NE(errorOf(s.labels, s.depth, 0.0).find("fx"), std::string::npos);
  EXPECT_NE(errorOf(s.labels, s.depth, NAN).find("fx"), std::string::npos);
  auto bad = [&](auto edit) {
    ObstacleSpreadConfig c;
    edit(c);
    return errorOf(s.labels, s.depth, kFx, c);
  };
  EXPECT_NE(bad([](auto& c) { c.radius = 0; }).find("radius"), std::string::npos);
  EXPECT_NE(bad([](auto& c) { c.depth_tolerance = -1; }).find("depth_tolerance"), std::string::npos);
  EXPECT_NE(bad([](auto& c) { c.min_share = 0; }).find("min_share"), std::string::npos);
  EXPECT_NE(bad([](auto& c) { c.min_share = 1.5; }).find("min_share"), std::string::npos);
  EXPECT_NE(bad([](auto& c) { c.max_radius_px = 0; }).find("max_radius_px"), std::string::npos);
}
