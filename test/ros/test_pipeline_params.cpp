// loadCostmapConfig and readParam against a real parameter server (rostest provides the master):
// a set parameter of the wrong type is an error naming it, never a silent fallback to the default;
// obstacle_layer keys a user copied in are found by name.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <ros/ros.h>

#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/ros/pipeline_params.hpp"

using namespace trav_costmap;
using namespace trav_costmap::ros_adapter;

namespace {

/// The message of loadCostmapConfig' refusal, or "" when it accepts the parameters.
std::string refusal(const ros::NodeHandle& nh) {
  try {
    loadCostmapConfig(nh);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CostmapConfig, TheDefaultsLoad) {
  ros::NodeHandle nh("~/defaults");
  const CostmapConfig p = loadCostmapConfig(nh);
  EXPECT_EQ(p.method.lethal_classes, impassableClassesFromTable());
  EXPECT_EQ(p.cloud_topic, "points");
}

TEST(CostmapConfig, AListGivenAsAStringIsAnErrorNamingTheKey) {
  ros::NodeHandle nh("~/string_list");
  nh.setParam("impassable_classes", std::string("rock"));
  const std::string what = refusal(nh);
  EXPECT_NE(what.find("string_list/impassable_classes must be a list of strings, got a string"), std::string::npos)
      << what;
  // The list form is read, and is not the default.
  nh.setParam("impassable_classes", std::vector<std::string>{"rock"});
  const CostmapConfig p = loadCostmapConfig(nh);
  EXPECT_EQ(p.method.lethal_classes, classMaskFromNames({"rock"}));
  EXPECT_NE(p.method.lethal_classes, impassableClassesFromTable());
}

TEST(CostmapConfig, EveryKindOfWrongTypeIsNamed) {
  struct Case {
    const char* key;
    XmlRpc::XmlRpcValue value;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"map_size", XmlRpc::XmlRpcValue("ten"), "map_size must be a number, got a string"},
      {"num_threads", XmlRpc::XmlRpcValue(1.5), "num_threads must be an integer, got a floating-point number"},
      {"use_lstm", XmlRpc::XmlRpcValue("yes"), "use_lstm must be true or false, got a string"},
      {"method", XmlRpc::XmlRpcValue(3), "method must be a string, got an integer"},
      {"safety_net/enabled", XmlRpc::XmlRpcValue(1), "safety_net/enabled must be true or false, got an integer"},
      {"safety_net/pushable_classes", XmlRpc::XmlRpcValue("high_grass"),
       "safety_net/pushable_classes must be a list of strings, got a string"},
      {"safety_net/top_min_points", XmlRpc::XmlRpcValue(2.5),
       "safety_net/top_min_points must be an integer, got a floating-point number (2.5)"},
  };
  for (const Case& c : cases) {
    ros::NodeHandle nh("~/wrong_" + std::string(c.key).substr(0, std::string(c.key).find('/')));
    nh.deleteParam("");
    XmlRpc::XmlRpcValue v = c.value;
    nh.setParam(c.key, v);
    const std::string what = refusal(nh);
    EXPECT_NE(what.find(c.expected), std::string::npos) << c.key << ": " << what;
    nh.deleteParam(c.key);
  }
  // An integer where a real number belongs is that number; a whole real number is an integer.
  ros::NodeHandle nh("~/int_for_double");
  nh.setParam("map_size", 12);
  nh.setParam("safety_net/top_min_points", 2.0);
  const CostmapConfig p = loadCostmapConfig(nh);
  EXPECT_DOUBLE_EQ(p.pipeline.geometry.size_x, 12.0);  // an integer read as double: exact
  EXPECT_EQ(p.pipeline.safety_net.top_min_points, 2);
}

TEST(CostmapConfig, ACruiseSpeedReplacesTheOdometrysVelocity) {
  ros::NodeHandle nh("~/cruise");
  EXPECT_LT(loadCostmapConfig(nh).cruise_speed, 0.0);  // by default: the odometry's
  const Velocity odometry{0.1, 0.7};
  EXPECT_DOUBLE_EQ(conditioningVelocity(odometry, loadCostmapConfig(nh).cruise_speed).v, 0.1);
  nh.setParam("cruise_speed", 0.8);
  const Velocity used = conditioningVelocity(odometry, loadCostmapConfig(nh).cruise_speed);
  EXPECT_DOUBLE_EQ(used.v, 0.8);
  EXPECT_DOUBLE_EQ(used.omega, 0.0);
  nh.setParam("cruise_speed", 0.0);  // a standing robot's costmap is a valid request
  EXPECT_DOUBLE_EQ(conditioningVelocity(odometry, loadCostmapConfig(nh).cruise_speed).v, 0.0);
  nh.setParam("cruise_speed", 40.0);
  EXPECT_NE(refusal(nh).find("cruise/cruise_speed must be a speed up to 5 m/s"), std::string::npos) << refusal(nh);
  nh.setParam("cruise_speed", std::string("fast"));
  EXPECT_NE(refusal(nh).find("cruise_speed must be a number, got a string"), std::string::npos) << refusal(nh);
}

TEST(CostmapConfig, ReadParamFallsBackOnlyWhenUnset) {
  ros::NodeHandle nh("~/read_param");
  EXPECT_EQ(readParam(nh, "missing", 7), 7);
  nh.setParam("flag", std::string("true"));
  EXPECT_THROW(readParam(nh, "flag", false), std::invalid_argument);
  nh.setParam("flag", true);
  EXPECT_TRUE(readParam(nh, "flag", false));
}

TEST(CostmapConfig, ObstacleLayerKeysAreFoundByName) {
  ros::NodeHandle nh("~/copied");
  nh.setParam("observation_persistence", 0.0);
  nh.setParam("cloud/marking", true);
  nh.setParam("cloud/clearing", true);
  nh.setParam("cloud/sensor_frame", std::string("camera"));
  nh.setParam("cloud/topic", std::string("/points"));  // a key the layer reads
  const std::vector<std::string> found = obstacleLayerKeysIn(nh, {"cloud"});
  const std::string ns = nh.getNamespace();
  const std::vector<std::string> expected = {ns + "/observation_persistence", ns + "/cloud/marking",
                                             ns + "/cloud/clearing", ns + "/cloud/sensor_frame"};
  EXPECT_EQ(found, expected);
  EXPECT_TRUE(obstacleLayerKeysIn(ros::NodeHandle("~/clean"), {"cloud"}).empty());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_pipeline_params");
  ros::NodeHandle keep_alive;
  return RUN_ALL_TESTS();
}
