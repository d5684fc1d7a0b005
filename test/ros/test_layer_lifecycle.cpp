// The layer inside a LayeredCostmap, driven directly (rostest provides the master): a fresh cloud
// makes it current and writes costs; a stale one makes it not current; reset() clears it.
#include <gtest/gtest.h>

#include <costmap_2d/cost_values.h>
#include <costmap_2d/layered_costmap.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/ros/cloud_conversion.hpp"
#include "trav_costmap/ros/traversability_layer.hpp"

using namespace trav_costmap;

namespace {

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child, const ros::Time& t) {
  geometry_msgs::TransformStamped ts;
  ts.header.stamp = t;
  ts.header.frame_id = parent;
  ts.child_frame_id = child;
  ts.transform.rotation.w = 1.0;
  return ts;
}

sensor_msgs::PointCloud2 groundCloud(const ros::Time& t) {
  SemanticCloud cloud;
  for (float x = 0.5f; x < 3.0f; x += 0.05f) {
    for (float y = -1.0f; y < 1.0f; y += 0.05f) {
      SemanticPoint p;
      p.x = x;
      p.y = y;
      p.z = -0.13f;
      p.label = semantic::kTrail;
      p.rgba = packedColor(p.label);
      cloud.push_back(p);
    }
  }
  sensor_msgs::PointCloud2 msg;
  ros_glue::toPointCloud2(cloud, msg);
  msg.header.stamp = t;
  msg.header.frame_id = "base_link";
  return msg;
}

}  // namespace

TEST(LayerLifecycle, CurrentStaleAndReset) {
  ros::NodeHandle nh("~/traversability");
  nh.setParam("method", "tns");
  nh.setParam("cloud_topic", "/lifecycle/points");
  nh.setParam("expected_update_rate", 0.5);
  tf2_ros::Buffer tf;
  costmap_2d::LayeredCostmap layered("odom", true, true);
  layered.resizeMap(60, 60, 0.1, -3.0, -3.0);
  auto layer = boost::make_shared<TraversabilityLayer>();
  layered.addPlugin(layer);
  layer->initialize(&layered, "traversability", &tf);

  ros::Publisher pub = ros::NodeHandle().advertise<sensor_msgs::PointCloud2>("/lifecycle/points", 1);
  for (int i = 0; i < 50 && pub.getNumSubscribers() == 0; ++i) ros::Duration(0.1).sleep();
  ASSERT_GT(pub.getNumSubscribers(), 0u);

  // Feed tf and clouds until the worker has placed a frame.
  bool placed = false;
  for (int i = 0; i < 50 && !placed; ++i) {
    const ros::Time now = ros::Time::now();
    tf.setTransform(transform("odom", "base_link", now), "test");
    pub.publish(groundCloud(now));
    ros::Duration(0.1).sleep();
    ros::spinOnce();
    layered.updateMap(0.0, 0.0, 0.0);
    unsigned mx, my;
    ASSERT_TRUE(layer->worldToMap(1.5, 0.0, mx, my));
    placed = layer->getCost(mx, my) != costmap_2d::NO_INFORMATION;
  }
  ASSERT_TRUE(placed) << "the layer never wrote the observed cells";
  EXPECT_TRUE(layer->isCurrent());
  unsigned mx, my;
  ASSERT_TRUE(layered.getCostmap()->worldToMap(1.5, 0.0, mx, my));
  EXPECT_LT(layered.getCostmap()->getCost(mx, my), costmap_2d::INSCRIBED_INFLATED_OBSTACLE);  // the trail
  ASSERT_TRUE(layer->worldToMap(-2.0, 0.0, mx, my));
  EXPECT_EQ(layer->getCost(mx, my), costmap_2d::NO_INFORMATION);  // behind the robot: never seen

  // No cloud for longer than expected_update_rate: not current.
  ros::Duration(0.8).sleep();
  layered.updateMap(0.0, 0.0, 0.0);
  EXPECT_FALSE(layer->isCurrent());

  layer->reset();
  ASSERT_TRUE(layer->worldToMap(1.5, 0.0, mx, my));
  EXPECT_EQ(layer->getCost(mx, my), costmap_2d::NO_INFORMATION);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_layer_lifecycle");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
