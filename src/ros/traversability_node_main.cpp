// traversability_node: see include/trav_costmap/ros/traversability_node.hpp and launch_docs/ros.md.
#include <iostream>
#include <string>

#include <ros/ros.h>

#include "trav_costmap/ros/log_text.hpp"
#include "trav_costmap/ros/traversability_node.hpp"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::cout << "usage: rosrun trav_costmap traversability_node [_param:=value ...]\n\n"
                   "Predicts a traversability costmap from a semantic point cloud and odometry, once per cloud.\n"
                   "Publishes ~grid (trav_costmap/TraversabilityMap, for TraversabilityLayer's grid input),\n"
                   "~traversability (nav_msgs/OccupancyGrid), ~cost_cloud, ~timing and /diagnostics.\n"
                   "Also a nodelet: trav_costmap/TraversabilityNodelet. Parameters and topics: launch_docs/ros.md\n";
      return 0;
    }
  }
  ros::init(argc, argv, "traversability_node");
  ros::NodeHandle nh, pnh("~");
  try {
    trav_costmap::ros_adapter::TraversabilityNode node(nh, pnh, ros::this_node::getName());
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("traversability_node: %s", trav_costmap::ros_adapter::asciiLog(e.what()).c_str());
    return 1;
  }
  return 0;
}
