#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "trav_costmap/core/global_map.hpp"

using namespace trav_costmap;

namespace {
SemanticPoint point(double x, double y, double z, std::uint32_t label, std::uint32_t rgb = 0) {
  SemanticPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z);
  p.rgba = rgb;
  p.label = label;
  return p;
}

Eigen::Isometry3d pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}
}  // namespace

TEST(GlobalMap, FramesInsertedAreQueriedBackInTheMapFrame) {
  GlobalMap map;
  SemanticCloud frame;
  frame.push_back(point(1.0, 0.0, 0.0, 1));   // 1 m ahead of the robot
  frame.push_back(point(0.0, 2.0, 0.5, 8));   // 2 m to its left, 0.5 m up
  EXPECT_EQ(map.insert(frame, pose(10.0, 5.0, M_PI / 2)), 2u);  // robot at (10, 5) facing +y
  SemanticCloud second;
  second.push_back(point(0.0, 0.0, 0.0, 6));
  map.insert(second, pose(-3.0, -3.0, 0.0));

  const SemanticCloud near = map.queryBox({9.5, 5.5, -1.0}, {10.5, 6.5, 1.0});
  ASSERT_EQ(near.size(), 1u);
  EXPECT_NEAR(near[0].x, 10.0, 1e-5);
  EXPECT_NEAR(near[0].y, 6.0, 1e-5);
  EXPECT_EQ(near[0].label, 1u);
  const SemanticCloud left = map.queryBox({7.0, 4.0, 0.0}, {9.0, 6.0, 1.0});
  ASSERT_EQ(left.size(), 1u);
  EXPECT_NEAR(left[0].x, 8.0, 1e-5);
  EXPECT_NEAR(left[0].z, 0.5, 1e-5);
  EXPECT_EQ(left[0].label, 8u);
  EXPECT_EQ(map.queryBox({-100, -100, -100}, {100, 100, 100}).size(), 3u);
  EXPECT_EQ(map.queryBox({-2.0, -2.0, -1.0}, {0.0, 0.0, 1.0}).size(), 0u);
  EXPECT_EQ(map.numInsertedPoints(), 3u);
}

TEST(GlobalMap, PointsOfOneVoxelMergeIntoCentroidColourAndMajority) {
  GlobalMapConfig cfg;
  cfg.voxel_size = 0.1;
  GlobalMap map(cfg);
  SemanticCloud frame;
  frame.push_back(point(0.01, 0.01, 0.01, 3, 0x00100000));
  frame.push_back(point(0.03, 0.05, 0.07, 3, 0x00300000));
  frame.push_back(point(0.05, 0.03, 0.02, 7, 0x00200000));
  map.insert(frame, Eigen::Isometry3d::Identity());
  map.insert(frame, Eigen::Isometry3d::Identity());  // a second frame seeing the same voxel
  EXPECT_EQ(map.numVoxels(), 1u);
  const SemanticCloud out = map.queryBox({0, 0, 0}, {0.1, 0.1, 0.1});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].x, 0.03, 1e-6);
  EXPECT_NEAR(out[0].y, 0.03, 1e-6);
  EXPECT_NEAR(out[0].z, 0.1 / 3, 1e-6);
  EXPECT_EQ(out[0].label, 3u);
  EXPECT_EQ(out[0].rgba, 0x00200000u);
}

TEST(GlobalMap, SkipsBadAndHighPointsAndHandlesEmptyQueries) {
  GlobalMapConfig cfg;
  cfg.max_height = 2.0;
  GlobalMap map(cfg);
  SemanticCloud frame;
  frame.push_back(point(std::numeric_limits<double>::quiet_NaN(), 0, 0, 1));
  frame.push_back(point(0, 0, 3.0, 10));  // canopy above the limit (robot frame)
  frame.push_back(point(0, 0, 0, 1));
  EXPECT_EQ(map.insert(frame, pose(0, 0, 0.3)), 1u);
  EXPECT_TRUE(map.queryBox({1, 1, 1}, {-1, -1, -1}).empty());  // inverted box
  EXPECT_TRUE(map.queryBox({-1, -1, -std::numeric_limits<double>::infinity()}, {1, 1, 1}).empty());
  map.clear();
  EXPECT_EQ(map.numVoxels(), 0u);
}

TEST(GlobalMap, LargeAndSmallQueriesAgree) {
  GlobalMap map;
  SemanticCloud frame;
  for (int i = 0; i < 2000; ++i) {
    const double a = i * 0.013;
    frame.push_back(point(3.0 * std::cos(a), 2.0 * std::sin(1.7 * a), 0.1 * std::sin(a), i % 11));
  }
  map.insert(frame, pose(1.0, -2.0, 0.7));
  // A box covering everything is answered by a scan of all voxels, a small one by columns; both must
  // return the same voxels where they overlap.
  const SemanticCloud all = map.queryBox({-50, -50, -5}, {50, 50, 5});
  EXPECT_EQ(all.size(), map.numVoxels());
  const Eigen::Vector3d lo(0.0, -3.0, -1.0), hi(1.5, -1.0, 1.0);
  std::size_t inside = 0;
  for (const auto& p : all)
    inside += p.x >= lo.x() && p.x <= hi.x() && p.y >= lo.y() && p.y <= hi.y() && p.z >= lo.z() && p.z <= hi.z();
  EXPECT_GT(inside, 0u);
  EXPECT_EQ(map.queryBox(lo, hi).size(), inside);
}

TEST(GlobalMap, InvalidConfig) {
  GlobalMapConfig cfg;
  cfg.voxel_size = 0.0;
  try {
    GlobalMap map(cfg);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("voxel_size"), std::string::npos);
  }
}
