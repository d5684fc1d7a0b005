// trav_costmap/SegmentationNodelet: the segmentation node in a nodelet manager (zero-copy images
// from a camera driver nodelet). Registration only; the logic is SegmentationNode.
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "trav_costmap/ros/segmentation_node.hpp"

namespace trav_costmap::ros_adapter {

class SegmentationNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<SegmentationNode>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("SegmentationNodelet: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<SegmentationNode> node_;
};

}  // namespace trav_costmap::ros_adapter

PLUGINLIB_EXPORT_CLASS(trav_costmap::ros_adapter::SegmentationNodelet, nodelet::Nodelet)
