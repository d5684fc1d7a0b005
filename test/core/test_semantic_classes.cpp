#include <gtest/gtest.h>

#include <set>
#include <string>

#include "trav_costmap/core/semantic_classes.hpp"

using namespace trav_costmap;

TEST(SemanticClasses, TableMatchesDesign) {
  ASSERT_EQ(kSemanticClasses.size(), 11u);
  const char* names[] = {"unknown", "ground", "trail", "low_grass", "high_grass", "stone",
                         "rock", "bush", "trunk", "fallen_trunk", "canopy"};
  for (std::size_t i = 0; i < kSemanticClasses.size(); ++i) {
    EXPECT_EQ(kSemanticClasses[i].id, i);
    EXPECT_EQ(kSemanticClasses[i].name, names[i]);
  }
}

TEST(SemanticClasses, ImpassableAreTheSolidObstacles) {
  std::set<std::string> impassable;
  for (const auto& c : kSemanticClasses)
    if (isImpassable(c.id)) impassable.insert(std::string(c.name));
  EXPECT_EQ(impassable, (std::set<std::string>{"rock", "bush", "trunk", "fallen_trunk"}));
  EXPECT_FALSE(isImpassable(99));
}

TEST(SemanticClasses, GroundTruthTraversability) {
  EXPECT_EQ(groundTruthTraversability(semantic::kGround), 1.0f);
  EXPECT_EQ(groundTruthTraversability(semantic::kTrail), 1.0f);
  EXPECT_EQ(groundTruthTraversability(semantic::kHighGrass), 1.0f);
  EXPECT_EQ(groundTruthTraversability(semantic::kTrunk), 0.0f);
  EXPECT_EQ(groundTruthTraversability(semantic::kRock), 0.0f);
  EXPECT_FALSE(groundTruthTraversability(semantic::kCanopy).has_value());
  EXPECT_FALSE(groundTruthTraversability(semantic::kUnknown).has_value());
  EXPECT_FALSE(groundTruthTraversability(11).has_value());
}

TEST(SemanticClasses, ColoursAreDistinctAndPacked) {
  std::set<std::uint32_t> colours;
  for (const auto& c : kSemanticClasses) colours.insert(packedColor(c.id));
  EXPECT_EQ(colours.size(), kSemanticClasses.size());
  EXPECT_EQ(packedColor(semantic::kTrunk), (200u << 16) | (30u << 8) | 30u);
}

TEST(SemanticClasses, LookupByNameAndBadIds) {
  EXPECT_EQ(semanticClassByName("fallen_trunk"), semantic::kFallenTrunk);
  EXPECT_FALSE(semanticClassByName("lava").has_value());
  EXPECT_EQ(semanticClass(semantic::kBush).name, "bush");
  try {
    semanticClass(42);
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("42"), std::string::npos);
  }
}

TEST(SemanticClasses, ClassFromDisplayColour) {
  for (const auto& c : kSemanticClasses) EXPECT_EQ(classFromDisplayColor(packedColor(c.id) | 0xff000000u), c.id);
  EXPECT_FALSE(classFromDisplayColor(0x00123456u).has_value());
}
