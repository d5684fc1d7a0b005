// The simulator's bag: every topic present at its rate, the cloud with x, y, z, rgb and label that
// fromPointCloud2 reads back, images of the right encodings.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include <geometry_msgs/Twist.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/ros/cloud_conversion.hpp"
#include "trav_costmap/ros/sim_bag_writer.hpp"

using namespace trav_costmap;

TEST(SimBag, WritesTheTopicsARobotWould) {
  sim::SimConfig c = sim::loadSimConfig("forest", 2);
  c.camera.width = 64;
  c.camera.height = 48;
  sim::Simulator simulator(c);
  const std::string path = (std::filesystem::temp_directory_path() / "trav_sim_test.bag").string();
  {
    ros_adapter::SimBagWriter bag(path, simulator.vehicle());
    simulator.setSink(&bag);
    simulator.setCommand(0.5, 0.0);
    simulator.run(1.0);
    simulator.setSink(nullptr);
  }
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::map<std::string, int> count;
  bool cloud_ok = false, depth_ok = false;
  double fz_sum = 0;
  for (const rosbag::MessageInstance& m : view) {
    ++count[m.getTopic()];
    if (m.getTopic() == "/camera/depth/points" && !cloud_ok) {
      const auto pc = m.instantiate<sensor_msgs::PointCloud2>();
      ASSERT_TRUE(pc);
      EXPECT_EQ(pc->header.frame_id, "base_link");
      const auto conv = ros_adapter::fromPointCloud2(*pc);
      EXPECT_TRUE(conv.has_rgb);
      EXPECT_TRUE(conv.has_label);
      EXPECT_GT(conv.cloud.size(), 1000u);
      for (const auto& p : conv.cloud) EXPECT_TRUE(isValidClassId(p.label) && p.label != semantic::kUnknown);
      cloud_ok = true;
    }
    if (m.getTopic() == "/camera/depth/image_raw" && !depth_ok) {
      const auto im = m.instantiate<sensor_msgs::Image>();
      ASSERT_TRUE(im);
      EXPECT_EQ(im->encoding, "32FC1");
      EXPECT_EQ(im->data.size(), 64u * 48u * 4u);
      depth_ok = true;
    }
    if (m.getTopic() == "/cmd_vel") {
      const auto cmd = m.instantiate<geometry_msgs::Twist>();
      ASSERT_TRUE(cmd);
      EXPECT_DOUBLE_EQ(cmd->linear.x, 0.5);  // the command in force
      EXPECT_DOUBLE_EQ(cmd->angular.z, 0.0);
    }
    if (m.getTopic() == "/imu/data") {
      const auto imu = m.instantiate<sensor_msgs::Imu>();
      ASSERT_TRUE(imu);
      fz_sum += imu->linear_acceleration.z;
    }
  }
  EXPECT_TRUE(cloud_ok);
  EXPECT_TRUE(depth_ok);
  EXPECT_EQ(count["/imu/data"], 200);
  EXPECT_NEAR(fz_sum / 200, 9.81, 0.5);
  EXPECT_EQ(count["/odom"], 50);
  EXPECT_EQ(count["/tf"], 50);
  EXPECT_EQ(count["/cmd_vel"], 50);
  EXPECT_EQ(count["/tf_static"], 1);
  EXPECT_EQ(count["/camera/color/image_raw"], 10);
  EXPECT_EQ(count["/camera/semantic/image_raw"], 10);
  EXPECT_EQ(count["/camera/color/camera_info"], 10);
  EXPECT_EQ(count["/camera/depth/points"], 10);
  bag.close();
  std::filesystem::remove(path);
}
