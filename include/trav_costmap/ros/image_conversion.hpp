// sensor_msgs/Image -> cv::Mat for the recorded camera streams trav_dataset reads (colour and
// registered depth), without cv_bridge: a view of the message's buffer where the layout allows it.
#pragma once

#include <opencv2/core.hpp>
#include <sensor_msgs/Image.h>

namespace trav_costmap::ros_adapter {

/// A colour image as CV_8UC3: rgb8 and bgr8 as views of the message's data (valid while the message
/// lives), rgba8 and bgra8 converted (to RGB order). `bgr` says whether the result is in BGR order.
/// @throw std::invalid_argument naming the encoding, or a step or size that does not fit the data
cv::Mat colourImage(const sensor_msgs::Image& msg, bool& bgr);

/// A depth image: 32FC1 [m] as CV_32FC1, 16UC1 / mono16 [mm] as CV_16UC1, views of the message's
/// data. @throw std::invalid_argument naming the encoding, big-endian data, or a step or size that
/// does not fit the data
cv::Mat depthImage(const sensor_msgs::Image& msg);

/// A mono8 image (class ids) as CV_8UC1, a view of the message's data.
/// @throw std::invalid_argument naming the encoding, or a step or size that does not fit the data
cv::Mat labelImage(const sensor_msgs::Image& msg);

}  // namespace trav_costmap::ros_adapter
