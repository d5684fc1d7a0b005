// sensor_msgs/Image -> cv::Mat (see image_conversion.hpp).
#include "trav_costmap/ros/image_conversion.hpp"

#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>
#include <sensor_msgs/image_encodings.h>

namespace trav_costmap::ros_adapter {
namespace {

namespace enc = sensor_msgs::image_encodings;

cv::Mat view(const sensor_msgs::Image& msg, int type, std::size_t pixel_bytes) {
  if (msg.width == 0 || msg.height == 0)
    throw std::invalid_argument("image '" + msg.encoding + "' of " + std::to_string(msg.width) + " x " +
                                std::to_string(msg.height) + " px");
  if (msg.step < msg.width * pixel_bytes || std::size_t(msg.step) * msg.height > msg.data.size())
    throw std::invalid_argument("image '" + msg.encoding + "' of " + std::to_string(msg.width) + " x " +
                                std::to_string(msg.height) + " px: step " + std::to_string(msg.step) + " and " +
                                std::to_string(msg.data.size()) + " bytes of data do not fit");
  if (msg.is_bigendian && CV_ELEM_SIZE1(type) > 1)
    throw std::invalid_argument("image '" + msg.encoding + "': big-endian data is not supported");
  return cv::Mat(int(msg.height), int(msg.width), type, const_cast<std::uint8_t*>(msg.data.data()), msg.step);
}

}  // namespace

cv::Mat colourImage(const sensor_msgs::Image& msg, bool& bgr) {
  if (msg.encoding == enc::RGB8 || msg.encoding == enc::BGR8) {
    bgr = msg.encoding == enc::BGR8;
    return view(msg, CV_8UC3, 3);
  }
  if (msg.encoding == enc::RGBA8 || msg.encoding == enc::BGRA8) {
    cv::Mat rgb;
    cv::cvtColor(view(msg, CV_8UC4, 4), rgb, msg.encoding == enc::RGBA8 ? cv::COLOR_RGBA2RGB : cv::COLOR_BGRA2RGB);
    bgr = false;
    return rgb;
  }
  throw std::invalid_argument("colour encoding '" + msg.encoding + "' is not supported (rgb8, bgr8, rgba8, bgra8)");
}

cv::Mat depthImage(const sensor_msgs::Image& msg) {
  if (msg.encoding == enc::TYPE_32FC1) return view(msg, CV_32FC1, 4);
  if (msg.encoding == enc::TYPE_16UC1 || msg.encoding == enc::MONO16) return view(msg, CV_16UC1, 2);
  throw std::invalid_argument("depth encoding '" + msg.encoding + "' is not supported (32FC1 [m], 16UC1 [mm])");
}

cv::Mat labelImage(const sensor_msgs::Image& msg) {
  if (msg.encoding == enc::MONO8 || msg.encoding == enc::TYPE_8UC1) return view(msg, CV_8UC1, 1);
  throw std::invalid_argument("label encoding '" + msg.encoding + "' is not supported (mono8)");
}

}  // namespace trav_costmap::ros_adapter
