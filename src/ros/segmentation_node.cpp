// SegmentationNode (see segmentation_node.hpp): message_filters synchronisation, cv_bridge
// conversion and the checks of the inputs around the ROS-free seg::Segmenter and
// seg::semanticCloudFromImages.
#include "trav_costmap/ros/segmentation_node.hpp"

#include <chrono>
#include <cmath>
#include <mutex>

#include <cv_bridge/cv_bridge.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <ros/package.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/String.h>

#include <opencv2/imgproc.hpp>

#include "trav_costmap/ros/cloud_conversion.hpp"
#include "trav_costmap/seg/segmenter.hpp"
#include "trav_costmap/seg/semantic_cloud.hpp"

namespace trav_costmap::ros_adapter {

namespace enc = sensor_msgs::image_encodings;
using sensor_msgs::CameraInfo;
using sensor_msgs::Image;

struct SegmentationNode::Impl {
  using Approx = message_filters::sync_policies::ApproximateTime<Image, Image, CameraInfo>;
  using Exact = message_filters::sync_policies::ExactTime<Image, Image, CameraInfo>;

  std::unique_ptr<seg::Segmenter> segmenter;
  seg::SemanticCloudOptions options;
  seg::ObstacleSpreadConfig spread;
  message_filters::Subscriber<Image> rgb_sub, depth_sub;
  message_filters::Subscriber<CameraInfo> info_sub;
  std::unique_ptr<message_filters::Synchronizer<Approx>> approx;
  std::unique_ptr<message_filters::Synchronizer<Exact>> exact;
  ros::Publisher cloud_pub, labels_pub, timing_pub;
  ros::WallTimer watchdog;
  std::mutex mutex;  ///< one frame at a time (the segmenter is not re-entrant)
  cv::Mat labels, rgb_buf;
  // Last arrival per stream and of a synchronized frame (the watchdog names a missing stream).
  ros::WallTime last_rgb, last_depth, last_info, last_frame;

  void onFrame(const Image::ConstPtr& rgb, const Image::ConstPtr& depth, const CameraInfo::ConstPtr& info) {
    std::lock_guard<std::mutex> lock(mutex);
    last_frame = ros::WallTime::now();
    try {
      process(*rgb, *depth, *info);
    } catch (const std::exception& e) {  // bad input of one frame must not end the node
      ROS_WARN_THROTTLE(2.0, "segmentation_node: frame skipped: %s", e.what());
    }
  }

  void process(const Image& rgb, const Image& depth, const CameraInfo& info) {
    if (rgb.width != depth.width || rgb.height != depth.height)
      throw std::invalid_argument("colour image " + std::to_string(rgb.width) + " x " + std::to_string(rgb.height) +
                                  " and depth image " + std::to_string(depth.width) + " x " + std::to_string(depth.height) +
                                  " differ in size (registered depth expected)");
    if (info.width != 0 && (info.width != rgb.width || info.height != rgb.height))
      throw std::invalid_argument("camera_info is for " + std::to_string(info.width) + " x " + std::to_string(info.height) +
                                  ", the images are " + std::to_string(rgb.width) + " x " + std::to_string(rgb.height));
    const seg::PinholeIntrinsics k{info.K[0], info.K[4], info.K[2], info.K[5]};
    seg::ChannelOrder order = seg::ChannelOrder::kRgb;
    cv_bridge::CvImageConstPtr colour;
    if (rgb.encoding == enc::RGB8 || rgb.encoding == enc::BGR8) {
      colour = cv_bridge::toCvShare(rgb, nullptr, rgb.encoding);
      order = rgb.encoding == enc::BGR8 ? seg::ChannelOrder::kBgr : seg::ChannelOrder::kRgb;
    } else if (rgb.encoding == enc::RGBA8 || rgb.encoding == enc::BGRA8) {
      colour = cv_bridge::toCvShare(rgb, nullptr, enc::RGB8);  // converts
    } else {
      throw std::invalid_argument("colour encoding '" + rgb.encoding + "' is not supported (rgb8, bgr8, rgba8, bgra8)");
    }
    if (depth.encoding != enc::TYPE_32FC1 && depth.encoding != enc::TYPE_16UC1 && depth.encoding != enc::MONO16)
      throw std::invalid_argument("depth encoding '" + depth.encoding + "' is not supported (32FC1 [m], 16UC1 [mm])");
    const cv_bridge::CvImageConstPtr d = cv_bridge::toCvShare(depth, nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    segmenter->segment(colour->image, labels, order);
    const std::size_t spread_pixels = seg::spreadObstacleLabels(labels, d->image, k.fx, spread, options.depth_scale);
    const auto t1 = std::chrono::steady_clock::now();
    // The cloud's colour needs RGB order; only convert when the camera's colours are published.
    const cv::Mat* rgb_img = &colour->image;
    if (options.color == seg::CloudColor::kCamera && order == seg::ChannelOrder::kBgr) {
      cv::cvtColor(colour->image, rgb_buf, cv::COLOR_BGR2RGB);
      rgb_img = &rgb_buf;
    }
    seg::SemanticCloudStats stats;
    const SemanticCloud cloud = seg::semanticCloudFromImages(
        options.color == seg::CloudColor::kCamera ? *rgb_img : cv::Mat(), d->image, labels, k, options, &stats);
    sensor_msgs::PointCloud2 msg;
    toPointCloud2(cloud, msg);
    msg.header = rgb.header;
    cloud_pub.publish(msg);
    const auto t2 = std::chrono::steady_clock::now();
    if (labels_pub.getNumSubscribers() > 0) labels_pub.publish(cv_bridge::CvImage(rgb.header, enc::MONO8, labels).toImageMsg());
    std_msgs::String timing;
    const auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "{\"segmentation_ms\": %.2f, \"cloud_ms\": %.2f, \"points\": %zu, \"invalid_depth\": %zu, "
                  "\"out_of_range\": %zu, \"spread_pixels\": %zu}",
                  ms(t0, t1), ms(t1, t2), cloud.size(), stats.invalid_depth, stats.out_of_range, spread_pixels);
    timing.data = buf;
    timing_pub.publish(timing);
  }

  void checkStreams() {
    const ros::WallTime now = ros::WallTime::now();
    auto stale = [&](const ros::WallTime& t) { return t.isZero() || (now - t).toSec() > 5.0; };
    if (!stale(last_frame)) return;
    const bool rgb_ok = !stale(last_rgb), depth_ok = !stale(last_depth), info_ok = !stale(last_info);
    if (!rgb_ok && !depth_ok && !info_ok) {
      ROS_WARN("segmentation_node: waiting for %s, %s and %s", rgb_sub.getTopic().c_str(), depth_sub.getTopic().c_str(),
               info_sub.getTopic().c_str());
      return;
    }
    std::string missing;
    if (!rgb_ok) missing += " " + rgb_sub.getTopic();
    if (!depth_ok) missing += " " + depth_sub.getTopic();
    if (!info_ok) missing += " " + info_sub.getTopic();
    if (missing.empty())
      ROS_WARN("segmentation_node: all three streams arrive but no synchronized frame for 5 s (stamps further apart "
               "than sync_slop?)");
    else
      ROS_WARN("segmentation_node: no cloud for 5 s: nothing received on%s", missing.c_str());
  }
};

SegmentationNode::SegmentationNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const std::string weights =
      pnh.param<std::string>("weights", ros::package::getPath("trav_costmap") + "/weights/fastscnn.safetensors");
  const int threads = pnh.param("threads", 2);
  m.segmenter = std::make_unique<seg::Segmenter>(weights, threads);
  m.options.min_depth = static_cast<float>(pnh.param("min_depth", 0.1));
  m.options.max_depth = static_cast<float>(pnh.param("max_depth", 8.0));
  m.options.stride = pnh.param("stride", 1);
  m.options.drop_unknown = pnh.param("drop_unknown", false);
  m.spread.enabled = pnh.param("obstacle_spread/enabled", m.spread.enabled);
  m.spread.radius = pnh.param("obstacle_spread/radius", m.spread.radius);
  m.spread.depth_tolerance = pnh.param("obstacle_spread/depth_tolerance", m.spread.depth_tolerance);
  m.spread.min_share = pnh.param("obstacle_spread/min_share", m.spread.min_share);
  m.spread.max_radius_px = pnh.param("obstacle_spread/max_radius_px", m.spread.max_radius_px);
  try {
    m.spread.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("segmentation_node: ~obstacle_spread: ") + e.what());
  }
  const std::string color = pnh.param<std::string>("cloud_color", "class");
  if (color != "class" && color != "camera")
    throw std::invalid_argument("segmentation_node: ~cloud_color must be 'class' or 'camera', got '" + color + "'");
  m.options.color = color == "camera" ? seg::CloudColor::kCamera : seg::CloudColor::kClassDisplay;
  if (m.options.stride < 1) throw std::invalid_argument("segmentation_node: ~stride must be >= 1");
  if (!(m.options.min_depth >= 0 && m.options.max_depth > m.options.min_depth))
    throw std::invalid_argument("segmentation_node: needs 0 <= ~min_depth < ~max_depth");
  const int queue = std::max(1, pnh.param("queue_size", 5));
  m.cloud_pub = pnh.advertise<sensor_msgs::PointCloud2>("cloud", 1);
  m.labels_pub = pnh.advertise<Image>("labels", 1);
  m.timing_pub = pnh.advertise<std_msgs::String>("timing", 5);
  m.rgb_sub.subscribe(nh, pnh.param<std::string>("rgb_topic", "/camera/color/image_raw"), queue);
  m.depth_sub.subscribe(nh, pnh.param<std::string>("depth_topic", "/camera/depth/image_raw"), queue);
  m.info_sub.subscribe(nh, pnh.param<std::string>("info_topic", "/camera/color/camera_info"), queue);
  m.rgb_sub.registerCallback([&m](const Image::ConstPtr&) { m.last_rgb = ros::WallTime::now(); });
  m.depth_sub.registerCallback([&m](const Image::ConstPtr&) { m.last_depth = ros::WallTime::now(); });
  m.info_sub.registerCallback([&m](const CameraInfo::ConstPtr&) { m.last_info = ros::WallTime::now(); });
  if (pnh.param("approximate_sync", true)) {
    m.approx = std::make_unique<message_filters::Synchronizer<Impl::Approx>>(Impl::Approx(queue), m.rgb_sub, m.depth_sub, m.info_sub);
    m.approx->setMaxIntervalDuration(ros::Duration(pnh.param("sync_slop", 0.05)));
    m.approx->registerCallback(&Impl::onFrame, &m);
  } else {
    m.exact = std::make_unique<message_filters::Synchronizer<Impl::Exact>>(Impl::Exact(queue), m.rgb_sub, m.depth_sub, m.info_sub);
    m.exact->registerCallback(&Impl::onFrame, &m);
  }
  m.watchdog = nh.createWallTimer(ros::WallDuration(10.0), [&m](const ros::WallTimerEvent&) { m.checkStreams(); });
  ROS_INFO("segmentation_node: %s (%d threads); %s + %s + %s -> %s", weights.c_str(), threads,
           m.rgb_sub.getTopic().c_str(), m.depth_sub.getTopic().c_str(), m.info_sub.getTopic().c_str(),
           m.cloud_pub.getTopic().c_str());
}

SegmentationNode::~SegmentationNode() = default;

}  // namespace trav_costmap::ros_adapter
