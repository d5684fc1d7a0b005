// The one reader of the pipeline's configuration (costmap/costmap_config.hpp): the node's shipped
// YAML is the defaults, unknown keys and wrong types are refused by name, and a file reproduces
// what the parameters set.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "trav_costmap/costmap/costmap_config_yaml.hpp"
#include "trav_costmap/costmap/patches.hpp"

using namespace trav_costmap;

namespace {

const ConfigOrigin kFile{"robot.yaml: ", ""};

CostmapConfig read(const std::string& yaml, const std::vector<std::string>& caller_keys = {}) {
  return readCostmapConfig(YAML::Load(yaml), kFile, CostmapConfig{}, caller_keys);
}

std::string refusal(const std::string& yaml, const std::vector<std::string>& caller_keys = {}) {
  try {
    read(yaml, caller_keys);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// The node's YAML says "every value shown is the default": read, it must be CostmapConfig{}.
TEST(CostmapConfig, TheNodesYamlIsTheDefaults) {
  const CostmapConfig shipped =
      loadCostmapConfigFile(TRAV_SOURCE_DIR "/launch_docs/config/traversability_node.yaml", CostmapConfig{});
  const CostmapConfig d;
  EXPECT_EQ(shipped.robot_frame, d.robot_frame);
  EXPECT_DOUBLE_EQ(shipped.transform_tolerance, d.transform_tolerance);
  EXPECT_DOUBLE_EQ(shipped.pipeline.geometry.size_x, d.pipeline.geometry.size_x);
  EXPECT_DOUBLE_EQ(shipped.pipeline.geometry.resolution, d.pipeline.geometry.resolution);
  EXPECT_DOUBLE_EQ(shipped.pipeline.features.overhang_height, d.pipeline.features.overhang_height);
  EXPECT_DOUBLE_EQ(shipped.pipeline.features.stack_max_gap, d.pipeline.features.stack_max_gap);
  EXPECT_DOUBLE_EQ(shipped.method.patches.stride, d.method.patches.stride);
  EXPECT_EQ(shipped.method.lethal_classes, d.method.lethal_classes);
  EXPECT_EQ(shipped.method.use_lstm, d.method.use_lstm);
  EXPECT_FLOAT_EQ(shipped.method.sparse_patch_traversability, d.method.sparse_patch_traversability);
  EXPECT_EQ(shipped.max_points, d.max_points);
  EXPECT_DOUBLE_EQ(shipped.cruise_speed, d.cruise_speed);
  EXPECT_EQ(shipped.accumulate, d.accumulate);
  EXPECT_DOUBLE_EQ(shipped.octomap.max_range, d.octomap.max_range);
  EXPECT_DOUBLE_EQ(shipped.method.tns.critical_slope_deg, d.method.tns.critical_slope_deg);
  const SafetyNetConfig &net = shipped.pipeline.safety_net, &dn = d.pipeline.safety_net;
  EXPECT_EQ(net.enabled, dn.enabled);
  EXPECT_DOUBLE_EQ(net.max_step, dn.max_step);
  EXPECT_EQ(net.pushable_classes, dn.pushable_classes);
  EXPECT_EQ(net.min_points, dn.min_points);
  EXPECT_DOUBLE_EQ(net.top_reach, dn.top_reach);
  EXPECT_DOUBLE_EQ(net.column_height, dn.column_height);
  EXPECT_EQ(net.column_min_points, dn.column_min_points);
}

TEST(CostmapConfig, ValuesReplaceTheDefaultsAndNestedKeysAreRead) {
  const CostmapConfig c = read(
      "map_size: 12\nmethod: tns\nimpassable_classes: [rock]\nsafety_net: {max_step: 0.2, enabled: false}\n"
      "accumulate: octomap\noctomap: {resolution: 0.2}\ntns: {critical_slope: 25}\nmax_points: 1000\n");
  EXPECT_DOUBLE_EQ(c.pipeline.geometry.size_x, 12.0);  // an integer where a number belongs: exact
  EXPECT_EQ(c.method.method, "tns");
  EXPECT_EQ(c.method.lethal_classes, classMaskFromNames({"rock"}));
  EXPECT_DOUBLE_EQ(c.pipeline.safety_net.max_step, 0.2);
  EXPECT_FALSE(c.pipeline.safety_net.enabled);
  EXPECT_EQ(c.accumulate, "octomap");
  EXPECT_DOUBLE_EQ(c.octomap.resolution, 0.2);
  EXPECT_DOUBLE_EQ(c.method.tns.critical_slope_deg, 25.0);
  EXPECT_EQ(c.max_points, 1000u);
  // Keys not given keep the defaults given to the reader.
  CostmapConfig defaults;
  defaults.method.weights_path = "/weights.safetensors";
  EXPECT_EQ(readCostmapConfig(YAML::Load("map_size: 12"), kFile, defaults).method.weights_path, "/weights.safetensors");
}

TEST(CostmapConfig, AnUnknownKeyIsRefusedWithTheNearestKnownOne) {
  std::string what = refusal("safety_net: {max_stp: 0.2}");
  EXPECT_NE(what.find("robot.yaml: unknown parameter safety_net/max_stp"), std::string::npos) << what;
  EXPECT_NE(what.find("did you mean safety_net/max_step?"), std::string::npos) << what;
  what = refusal("resolutoin: 0.1");
  EXPECT_NE(what.find("unknown parameter resolutoin"), std::string::npos) << what;
  EXPECT_NE(what.find("did you mean resolution?"), std::string::npos) << what;
  EXPECT_EQ(refusal("observation_sources: cloud\ncloud: {topic: /points}", {"observation_sources", "cloud"}), "");
  EXPECT_NE(refusal("safety_net: true").find("safety_net must be a dictionary, got a boolean"), std::string::npos);
}

TEST(CostmapConfig, EveryKindOfWrongTypeIsNamed) {
  const std::pair<const char*, const char*> cases[] = {
      {"map_size: ten", "map_size must be a number, got a string (ten)"},
      {"num_threads: 1.5", "num_threads must be an integer, got a floating-point number (1.5)"},
      {"max_points: '3'", "max_points must be an integer, got a string (3)"},  // quoted: a string
      {"use_lstm: 1", "use_lstm must be true or false, got an integer"},
      {"method: 3", "method must be a string, got an integer"},
      {"impassable_classes: rock", "impassable_classes must be a list of strings, got a string"},
      {"safety_net: {pushable_classes: [1, 2]}", "safety_net/pushable_classes must be a list of strings"},
      {"weights_path:", "weights_path must be a string, got nothing (null)"},
      {"impassable_classes: [rocks]", "impassable_classes: unknown semantic class name 'rocks'"},
      {"lethal_threshold: 2", "lethal_threshold must be in [0, 1]"},
      {"safety_net: {column_height: 0.1}", "parameters safety_net: "},
  };
  for (const auto& [yaml, expected] : cases) {
    const std::string what = refusal(yaml);
    EXPECT_NE(what.find(expected), std::string::npos) << yaml << " -> " << what;
  }
  EXPECT_TRUE(read("use_lstm: yes").method.use_lstm);  // rosparam's YAML reads yes as true
}

TEST(CostmapConfig, AFileThatCannotBeReadIsNamed) {
  const std::string missing = "/nonexistent/robot.yaml";
  try {
    loadCostmapConfigFile(missing, CostmapConfig{});
    FAIL() << "no refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(missing + ": cannot be read"), std::string::npos) << e.what();
  }
  const std::string list = testing::TempDir() + "/list.yaml";
  std::ofstream(list) << "- map_size\n";
  EXPECT_THROW(loadCostmapConfigFile(list, CostmapConfig{}), std::invalid_argument);
}
