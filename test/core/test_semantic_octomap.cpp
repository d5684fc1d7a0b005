#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "trav_costmap/core/semantic_octomap.hpp"
#include "../common/clouds.hpp"

using namespace trav_costmap;

namespace {
using test::point;

const Eigen::Vector3d kSensor(0.0, 0.0, 1.0);

// Ground points (z = 0.05, inside the first row of 0.1 m cells) on rings of the given radii, one
// point per 2 degrees, as a lidar's rings on flat ground.
SemanticCloud groundRings(std::initializer_list<double> radii) {
  SemanticCloud cloud;
  for (double r : radii) {
    for (int a = 0; a < 180; ++a) {
      const double t = a * 2.0 * M_PI / 180.0;
      cloud.push_back(point(r * std::cos(t), r * std::sin(t), 0.05, semantic::kGround));
    }
  }
  return cloud;
}

// A scan of rays from kSensor over a fan of directions: each ray ends on a box face at x = 3.05
// (|y| <= 0.3, 0.5 <= z <= 1.3) when `with_box`, else on a wall at x = 6.05.
SemanticCloud boxScan(bool with_box) {
  SemanticCloud cloud;
  for (int iy = -20; iy <= 20; ++iy) {
    for (int iz = -20; iz <= 20; ++iz) {
      const Eigen::Vector3d dir(1.0, iy * 0.01, iz * 0.01);  // up to ±0.2 per metre
      const Eigen::Vector3d at_box = kSensor + dir * (3.05 / dir.x());
      const bool hits_box = with_box && std::abs(at_box.y()) <= 0.3 && at_box.z() >= 0.5 && at_box.z() <= 1.3;
      const Eigen::Vector3d end = hits_box ? at_box : Eigen::Vector3d(kSensor + dir * (6.05 / dir.x()));
      cloud.push_back(point(end.x(), end.y(), end.z(), hits_box ? semantic::kRock : semantic::kGround));
    }
  }
  return cloud;
}

std::size_t pointsNear(const SemanticCloud& cloud, double x, double tolerance) {
  std::size_t n = 0;
  for (const auto& p : cloud) n += std::abs(p.x - x) <= tolerance;
  return n;
}

const Eigen::Vector3d kWholeScene(10.0, 10.0, 5.0);
}  // namespace

TEST(SemanticOctoMap, TwoSparseScansGiveMoreKnownCellsThanOne) {
  SemanticOctoMap one, two;
  one.insertCloud(groundRings({2.0, 4.0, 6.0}), kSensor);
  two.insertCloud(groundRings({2.0, 4.0, 6.0}), kSensor);
  two.insertCloud(groundRings({3.0, 5.0, 7.0}), kSensor + Eigen::Vector3d(0.5, 0.0, 0.0));
  const auto cloud_one = one.extractCloud(Eigen::Vector3d::Zero(), kWholeScene);
  const auto cloud_two = two.extractCloud(Eigen::Vector3d::Zero(), kWholeScene);
  ASSERT_GT(cloud_one.size(), 100u);
  // The second scan's rings lie between the first's: its rays pass above the first rings' cells
  // and clear none of them, so the accumulated map keeps both.
  EXPECT_GT(cloud_two.size(), cloud_one.size() * 19 / 10);
  EXPECT_GT(pointsNear(cloud_two, 4.0, 0.1), 0u);
  EXPECT_GT(pointsNear(cloud_two, 5.0, 0.1), 0u);
  for (const auto& p : cloud_two) EXPECT_EQ(p.label, semantic::kGround);
}

TEST(SemanticOctoMap, ABoxRemovedFromLaterScansIsClearedByTheRays) {
  SemanticOctoMap map;
  map.insertCloud(boxScan(true), kSensor);
  const Eigen::Vector3d box_region(3.05, 0.0, 0.9), box_half(0.2, 0.4, 0.5);
  ASSERT_GT(map.extractCloud(box_region, box_half).size(), 10u) << "the box is in the map after its scan";
  for (int scan = 0; scan < 4; ++scan) map.insertCloud(boxScan(false), kSensor);
  EXPECT_EQ(map.extractCloud(box_region, box_half).size(), 0u) << "rays through the box's cells cleared it";
  EXPECT_GT(pointsNear(map.extractCloud(Eigen::Vector3d::Zero(), kWholeScene), 6.05, 0.1), 100u)
      << "the wall behind it is in the map";
}

TEST(SemanticOctoMap, ALeafTakesTheMajorityOfItsPointsClasses) {
  SemanticOctoMap map;
  SemanticCloud cloud;
  for (int i = 0; i < 3; ++i) cloud.push_back(point(2.01 + 0.01 * i, 0.02, 0.02, semantic::kRock, 0x102030));
  for (int i = 0; i < 2; ++i) cloud.push_back(point(2.02, 0.03, 0.03, semantic::kBush, 0x405060));
  for (int i = 0; i < 4; ++i) cloud.push_back(point(2.03, 0.04, 0.04, semantic::kUnknown));
  cloud.push_back(point(2.04, 0.05, 0.05, 99, 0));  // outside the table: votes unknown
  // A second leaf with a tie: the smaller id wins.
  cloud.push_back(point(-2.05, 0.05, 0.05, semantic::kTrunk));
  cloud.push_back(point(-2.05, 0.05, 0.05, semantic::kStone));
  const auto stats = map.insertCloud(cloud, kSensor);
  EXPECT_EQ(stats.inserted, cloud.size());
  const auto out = map.extractCloud(Eigen::Vector3d::Zero(), kWholeScene);
  ASSERT_EQ(out.size(), 2u);
  for (const auto& p : out) {
    const std::uint32_t expected = p.x > 0 ? semantic::kRock : semantic::kStone;
    EXPECT_EQ(p.label, expected);
    EXPECT_EQ(p.rgba & 0xffffffu, packedColor(expected)) << "colour from the class, not the points";
  }
  std::uint32_t rgb = 0, label = 0;
  bool occupied = false;
  ASSERT_TRUE(map.leafAt({2.05, 0.05, 0.05}, rgb, label, occupied));
  EXPECT_TRUE(occupied);
  EXPECT_EQ(label, semantic::kRock);
  EXPECT_NE(rgb, 0u) << "the leaf keeps the mean colour of its points";
}

TEST(SemanticOctoMap, RoundTripsThroughOtAndBtFiles) {
  SemanticOctoMapConfig config;
  config.resolution = 0.2;
  SemanticOctoMap map(config);
  map.insertCloud(boxScan(true), kSensor);
  const auto before = map.extractCloud(Eigen::Vector3d::Zero(), kWholeScene);
  ASSERT_GT(before.size(), 50u);
  const std::string ot = ::testing::TempDir() + "/semantic_octomap_roundtrip.ot";
  const std::string bt = ::testing::TempDir() + "/semantic_octomap_roundtrip.bt";
  map.write(ot);
  map.write(bt);

  const SemanticOctoMap from_ot = SemanticOctoMap::read(ot);
  EXPECT_DOUBLE_EQ(from_ot.config().resolution, 0.2) << "the resolution comes from the file";
  const auto after = from_ot.extractCloud(Eigen::Vector3d::Zero(), kWholeScene);
  ASSERT_EQ(after.size(), before.size());
  std::size_t rocks = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(after[i].label, before[i].label);
    EXPECT_FLOAT_EQ(after[i].x, before[i].x);
    rocks += after[i].label == semantic::kRock;
  }
  EXPECT_GT(rocks, 0u) << "the classes survive the .ot file";

  const SemanticOctoMap from_bt = SemanticOctoMap::read(bt);
  const auto occupancy_only = from_bt.extractCloud(Eigen::Vector3d::Zero(), kWholeScene);
  EXPECT_EQ(occupancy_only.size(), before.size());
  for (const auto& p : occupancy_only) EXPECT_EQ(p.label, semantic::kUnknown) << ".bt keeps no classes";
  std::remove(ot.c_str());
  std::remove(bt.c_str());
}

TEST(SemanticOctoMap, BadFilesGiveErrorsNamingThem) {
  SemanticOctoMap map;
  EXPECT_THROW(map.write(::testing::TempDir() + "/map.pcd"), std::runtime_error);
  EXPECT_THROW(SemanticOctoMap::read("/nonexistent/map.ot"), std::runtime_error);
  const std::string junk = ::testing::TempDir() + "/semantic_octomap_junk.ot";
  std::ofstream(junk) << "not an octree\n";
  try {
    SemanticOctoMap::read(junk);
    ADD_FAILURE() << "a junk file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(junk), std::string::npos) << e.what();
  }
  std::remove(junk.c_str());
}

TEST(SemanticOctoMap, BadInputIsRejectedOrSkippedAndCounted) {
  for (double bad : {0.0, -0.1, std::nan("")}) {
    SemanticOctoMapConfig config;
    config.resolution = bad;
    try {
      SemanticOctoMap map(config);
      ADD_FAILURE() << "resolution " << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
    }
  }
  SemanticOctoMapConfig miss;
  miss.prob_miss = 0.6;
  EXPECT_THROW(SemanticOctoMap{miss}, std::invalid_argument);

  SemanticOctoMapConfig config;
  config.max_range = 10.0;
  SemanticOctoMap map(config);
  SemanticCloud cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  cloud.push_back(point(nan, 0, 0, 1));
  cloud.push_back(point(0, inf, 0, 1));
  cloud.push_back(point(0, 0, -inf, 1));
  for (int i = 0; i < 5; ++i) cloud.push_back(point(1.0 + i, 0.0, 0.05, semantic::kGround));
  cloud.push_back(point(20.0, 0.0, 0.05, semantic::kGround));  // beyond max_range
  const auto stats = map.insertCloud(cloud, kSensor);
  EXPECT_EQ(stats.skipped_nonfinite, 3u);
  EXPECT_EQ(stats.beyond_range, 1u);
  EXPECT_EQ(stats.inserted, 5u);
  EXPECT_EQ(map.numOccupiedLeaves(), 5u);
  EXPECT_THROW(map.insertCloud(cloud, Eigen::Vector3d(nan, 0, 0)), std::invalid_argument);
  EXPECT_THROW(map.extractCloud(Eigen::Vector3d::Zero(), Eigen::Vector3d(-1, 1, 1)), std::invalid_argument);
}

TEST(SemanticOctoMap, AccumulateReturnsTheLocalCloudInTheLevelledFrame) {
  SemanticOctoMap map;
  Eigen::Isometry3d odom_from_levelled = Eigen::Isometry3d::Identity();
  odom_from_levelled.translation() = Eigen::Vector3d(10.0, -4.0, 0.0);
  odom_from_levelled.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  SemanticCloud near_and_far;
  near_and_far.push_back(point(2.05, 0.05, 0.05, semantic::kRock));   // inside the 3 m box
  near_and_far.push_back(point(8.05, 0.05, 0.05, semantic::kTrunk));  // outside it
  OctoMapInsertStats stats;
  const SemanticCloud local = map.accumulate(near_and_far, odom_from_levelled, Eigen::Vector3d(0, 0, 1),
                                             Eigen::Vector3d(3.0, 3.0, 2.0), &stats);
  EXPECT_EQ(stats.inserted, 2u);
  ASSERT_EQ(local.size(), 1u);
  EXPECT_NEAR(local[0].x, 2.05, 0.06);
  EXPECT_NEAR(local[0].y, 0.05, 0.06);
  EXPECT_EQ(local[0].label, semantic::kRock);
  // In odom the rock is at (10, -4) + R(90°)·(2.05, 0.05) = (9.95, -1.95).
  std::uint32_t rgb = 0, label = 0;
  bool occupied = false;
  EXPECT_TRUE(map.leafAt({9.95, -1.95, 0.05}, rgb, label, occupied));
  EXPECT_TRUE(occupied);
}
