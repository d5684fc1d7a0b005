// trav_costmap/TraversabilityNodelet: traversability_node in a nodelet manager, e.g. beside
// trav_costmap/SegmentationNodelet so the semantic cloud is passed without serialisation.
// Registration only; the logic is TraversabilityNode.
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "trav_costmap/ros/traversability_node.hpp"

namespace trav_costmap::ros_adapter {

class TraversabilityNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<TraversabilityNode>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const std::exception& e) {
      NODELET_FATAL("TraversabilityNodelet: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<TraversabilityNode> node_;
};

}  // namespace trav_costmap::ros_adapter

PLUGINLIB_EXPORT_CLASS(trav_costmap::ros_adapter::TraversabilityNodelet, nodelet::Nodelet)
