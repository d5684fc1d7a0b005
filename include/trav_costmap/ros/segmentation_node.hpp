// The segmentation node's logic, shared by the standalone node (segmentation_node) and the nodelet
// (trav_costmap/SegmentationNodelet): synchronized RGB, registered depth and camera_info in
// (message_filters), Fast-SCNN labels (seg::Segmenter), the coloured semantic PointCloud2 the
// traversability layer consumes out (x, y, z, rgb, label in the camera's optical frame).
//
// Parameters (private namespace), with defaults:
//   weights          Fast-SCNN weights file ($(find trav_costmap)/weights/fastscnn.safetensors)
//   threads          inference threads (2)
//   rgb_topic        /camera/color/image_raw      (rgb8, bgr8, rgba8 or bgra8)
//   depth_topic      /camera/depth/image_raw      (32FC1 [m] or 16UC1 [mm], registered to the colour image)
//   info_topic       /camera/color/camera_info
//   queue_size       5 (synchronizer queue per topic)
//   approximate_sync true: ApproximateTime (stamps within sync_slop [s]); false: ExactTime
//   sync_slop        0.05 [s]
//   min_depth, max_depth  0.1, 8.0 [m]: returns outside are dropped
//   stride           1: every stride-th pixel in x and y goes into the cloud
//   cloud_color      "class" (display colour of the label, as the simulator publishes) or "camera"
//   drop_unknown     false: drop pixels labelled unknown (0)
// Publishes ~cloud (sensor_msgs/PointCloud2), ~labels (mono8 class ids, when subscribed) and ~timing
// (std_msgs/String JSON: segmentation_ms, cloud_ms, points). Bad input (unsupported encoding, sizes
// that differ, camera_info without focal lengths) is reported with a throttled warning and the
// frame is skipped; a missing stream (e.g. no camera_info) is reported every 10 s.
#pragma once

#include <memory>

#include <ros/ros.h>

namespace trav_costmap::ros_adapter {

class SegmentationNode {
 public:
  /// @throw std::runtime_error (e.g. nn::WeightsError) when the weights cannot be loaded
  SegmentationNode(ros::NodeHandle& nh, ros::NodeHandle& pnh);
  ~SegmentationNode();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trav_costmap::ros_adapter
