// segmentation_node: RGB-D camera -> Fast-SCNN -> semantic PointCloud2 (see segmentation_node.hpp).
#include <iostream>

#include <ros/ros.h>

#include "trav_costmap/ros/segmentation_node.hpp"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::cout << "usage: segmentation_node [ROS remappings and _param:=value]\n\n"
                   "Subscribes synchronized ~rgb_topic, ~depth_topic and ~info_topic, segments the colour image with\n"
                   "Fast-SCNN (~weights) and publishes the semantic cloud on ~cloud. Parameters: see\n"
                   "include/trav_costmap/ros/segmentation_node.hpp and launch_docs/segmentation.md.\n";
      return 0;
    }
  }
  ros::init(argc, argv, "segmentation_node");
  ros::NodeHandle nh, pnh("~");
  try {
    trav_costmap::ros_adapter::SegmentationNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("segmentation_node: %s", e.what());
    return 1;
  }
  return 0;
}
