// LabelMap: external label sets onto the class table, from YAML, with clear errors.
#include <gtest/gtest.h>

#include <string>

#include "trav_costmap/core/label_map.hpp"

using namespace trav_costmap;

namespace {

const std::string kMaps = std::string(TRAV_SOURCE_DIR) + "/config/label_maps/";

std::string errorOf(const std::string& yaml) {
  try {
    LabelMap::fromYamlText(yaml, "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

SemanticPoint labelled(std::uint32_t label) {
  SemanticPoint p;
  p.x = p.y = p.z = 0.0f;
  p.rgba = 0;
  p.label = label;
  return p;
}

}  // namespace

TEST(LabelMap, IdsAndNamesMapOntoTheTable) {
  const LabelMap m = LabelMap::fromYamlText(
      "name: mine\nlabels:\n  7: boulder\n  9: meadow\nmap:\n  boulder: rock\n  9: high_grass\n  200: trail\n");
  EXPECT_EQ(m.name(), "mine");
  EXPECT_EQ(m.size(), 3u);
  EXPECT_EQ(m.classOf(7), semantic::kRock);
  EXPECT_EQ(m.classOf(9), semantic::kHighGrass);
  EXPECT_EQ(m.classOf(200), semantic::kTrail);
  EXPECT_FALSE(m.find(8).has_value());
  EXPECT_EQ(m.classOf(8), semantic::kUnknown);
  EXPECT_FALSE(m.find(100000).has_value());
}

TEST(LabelMap, ApplyRemapsAndCountsTheUnmapped) {
  const LabelMap m = LabelMap::fromYamlText("map:\n  3: ground\n  4: bush\n");
  SemanticCloud cloud;
  for (std::uint32_t l : {3u, 4u, 5u, 3u, 255u, 5u}) cloud.push_back(labelled(l));
  const LabelMapStats s = m.apply(cloud);
  EXPECT_EQ(s.points, 6u);
  EXPECT_EQ(s.unmapped, 3u);
  EXPECT_EQ(s.unmapped_ids, (std::vector<std::uint32_t>{5u, 255u}));
  const std::uint32_t expected[] = {semantic::kGround, semantic::kBush, semantic::kUnknown,
                                    semantic::kGround, semantic::kUnknown, semantic::kUnknown};
  for (std::size_t i = 0; i < cloud.size(); ++i) EXPECT_EQ(cloud[i].label, expected[i]) << i;
}

TEST(LabelMap, RoundTripThroughTheClassNames) {
  // A map that sends each class's own id to its own name is the identity on the table.
  std::string yaml = "map:\n";
  for (const auto& c : kSemanticClasses) yaml += "  " + std::to_string(c.id) + ": " + std::string(c.name) + "\n";
  const LabelMap m = LabelMap::fromYamlText(yaml);
  SemanticCloud cloud;
  for (const auto& c : kSemanticClasses) cloud.push_back(labelled(c.id));
  EXPECT_EQ(m.apply(cloud).unmapped, 0u);
  for (const auto& c : kSemanticClasses) EXPECT_EQ(cloud[c.id].label, c.id) << c.name;
}

TEST(LabelMap, ErrorsNameTheLineAndKey) {
  // Unknown target class: the line of the value and the key.
  std::string e = errorOf("map:\n  1: ground\n  2: gras\n");
  EXPECT_NE(e.find("test.yaml' line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("key '2'"), std::string::npos) << e;
  EXPECT_NE(e.find("'gras'"), std::string::npos) << e;
  EXPECT_NE(e.find("low_grass"), std::string::npos) << e;  // the accepted names are listed
  // A name that `labels` does not define.
  e = errorOf("labels:\n  1: dirt\nmap:\n  dirt: ground\n  mud: ground\n");
  EXPECT_NE(e.find("line 5"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'mud'"), std::string::npos) << e;
  // YAML syntax.
  e = errorOf("map:\n  1: ground\n  2: [rock\n");
  EXPECT_NE(e.find("test.yaml' line"), std::string::npos) << e;
  // The same id twice, by id and by name.
  e = errorOf("labels:\n  4: tree\nmap:\n  tree: trunk\n  4: bush\n");
  EXPECT_NE(e.find("line 5"), std::string::npos) << e;
  EXPECT_NE(e.find("mapped twice"), std::string::npos) << e;
  // Ids out of range, a missing section, a missing file.
  EXPECT_NE(errorOf("map:\n  70000: rock\n").find("'70000' is not an id"), std::string::npos);
  EXPECT_NE(errorOf("labels:\n  1: dirt\n").find("no 'map' section"), std::string::npos);
  EXPECT_NE(errorOf("map: [1, 2]\n").find("no 'map' section"), std::string::npos);
  try {
    LabelMap::fromYamlFile("/nonexistent/map.yaml");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("/nonexistent/map.yaml"), std::string::npos);
  }
}

TEST(LabelMap, ShippedRellis3dMap) {
  const LabelMap m = LabelMap::fromYamlFile(kMaps + "rellis3d.yaml");
  EXPECT_EQ(m.name(), "rellis3d");
  EXPECT_EQ(m.size(), 20u);  // the published ontology: void + 19 classes
  EXPECT_EQ(m.classOf(0), semantic::kUnknown);    // void
  EXPECT_EQ(m.classOf(1), semantic::kGround);     // dirt
  EXPECT_EQ(m.classOf(3), semantic::kLowGrass);   // grass
  EXPECT_EQ(m.classOf(4), semantic::kTrunk);      // tree
  EXPECT_EQ(m.classOf(15), semantic::kFallenTrunk);  // log
  EXPECT_EQ(m.classOf(19), semantic::kBush);
  EXPECT_EQ(m.classOf(34), semantic::kStone);     // rubble
  EXPECT_FALSE(m.find(2).has_value());            // not in the ontology
}

TEST(LabelMap, ShippedRugdMap) {
  const LabelMap m = LabelMap::fromYamlFile(kMaps + "rugd.yaml");
  EXPECT_EQ(m.name(), "rugd");
  EXPECT_EQ(m.size(), 25u);  // ids 0-24
  for (std::uint32_t id = 0; id <= 24; ++id) EXPECT_TRUE(m.find(id).has_value()) << id;
  EXPECT_EQ(m.classOf(11), semantic::kStone);  // gravel
  EXPECT_EQ(m.classOf(21), semantic::kRock);
  EXPECT_EQ(m.classOf(19), semantic::kBush);
  EXPECT_EQ(m.classOf(7), semantic::kUnknown);  // sky
}
