#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/core/synthetic_scene.hpp"

using namespace trav_costmap;

TEST(SyntheticScene, SameSeedSameCloud) {
  SyntheticSceneConfig c;
  c.num_points = 5000;
  const SemanticCloud a = makeSyntheticScene(c), b = makeSyntheticScene(c);
  ASSERT_EQ(a.size(), 5000u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i].x)) {
      EXPECT_TRUE(std::isnan(b[i].x));
      continue;
    }
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].z, b[i].z);
    EXPECT_EQ(a[i].label, b[i].label);
  }
  c.seed = 2;
  const SemanticCloud d = makeSyntheticScene(c);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i].x != d[i].x;
  EXPECT_GT(differ, 4000u);
}

TEST(SyntheticScene, HoldsTheAdvertisedContent) {
  SyntheticSceneConfig c;
  c.num_points = 50000;
  const SemanticCloud cloud = makeSyntheticScene(c);
  std::set<std::uint32_t> classes;
  std::size_t nan = 0;
  for (const auto& p : cloud) {
    if (std::isnan(p.x)) {
      ++nan;
      continue;
    }
    EXPECT_TRUE(isValidClassId(p.label));
    EXPECT_EQ(p.rgba & 0xffffffu, packedColor(p.label));
    classes.insert(p.label);
  }
  EXPECT_GT(nan, 0u);
  EXPECT_LE(nan, static_cast<std::size_t>(c.invalid_fraction * cloud.size()));
  for (auto k : {semantic::kGround, semantic::kTrail, semantic::kLowGrass, semantic::kHighGrass, semantic::kStone,
                 semantic::kRock, semantic::kBush, semantic::kTrunk, semantic::kCanopy})
    EXPECT_TRUE(classes.count(k)) << int(k);
}

TEST(SyntheticScene, RejectsBadParameters) {
  SyntheticSceneConfig c;
  c.size = -1;
  EXPECT_THROW(makeSyntheticScene(c), std::invalid_argument);
  c = SyntheticSceneConfig{};
  c.invalid_fraction = 1.5;
  EXPECT_THROW(makeSyntheticScene(c), std::invalid_argument);
}
