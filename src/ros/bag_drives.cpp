// Reading rosbags of drives into the data set builder (see bag_drives.hpp).
#include "trav_costmap/ros/bag_drives.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include "trav_costmap/core/labels.hpp"
#include "trav_costmap/core/point_types.hpp"
#include "trav_costmap/ros/cloud_conversion.hpp"
#include "trav_costmap/ros/image_conversion.hpp"
#include "trav_costmap/seg/frame_segmenter.hpp"

namespace trav_costmap::ros_adapter {
namespace {

// One IMU message as recorded, in the IMU's own frame.
struct RawImu {
  double t;
  Eigen::Vector3d a;     // specific force [m/s²]
  Eigen::Quaterniond q;  // world <- IMU frame
  bool has_orientation;
};

// An IMU without an orientation (covariance[0] = -1, REP-145) or with a degenerate quaternion is
// labelled as if level, and counted.
RawImu rawImu(const sensor_msgs::Imu& msg) {
  const auto& q = msg.orientation;
  const double n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  const bool ok = msg.orientation_covariance[0] >= 0.0 && std::isfinite(n2) && n2 >= 0.5 && n2 <= 1.5;
  const auto& a = msg.linear_acceleration;
  return {msg.header.stamp.toSec(), {a.x, a.y, a.z}, ok ? Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized()
                                                        : Eigen::Quaterniond::Identity(), ok};
}

// a_z: the specific force's component along the base frame's z; up: the base z axis' up component
// in the world (cos of the robot's tilt), from the IMU's orientation and its mounting.
ImuSample imuSample(const RawImu& r, const Eigen::Matrix3d& base_R_imu) {
  ImuSample s{r.t, (base_R_imu * r.a).z()};
  s.has_orientation = r.has_orientation;
  if (r.has_orientation) s.up = (r.q.toRotationMatrix() * base_R_imu.transpose())(2, 2);
  return s;
}

Eigen::Matrix3d rotationFromRpyDegrees(const std::string& text) {
  double rpy[3];
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? text.find(',', start) : text.size();
    try {
      if (end == std::string::npos) throw std::invalid_argument("");
      std::size_t used = 0;
      rpy[k] = std::stod(text.substr(start, end - start), &used) * M_PI / 180.0;
      if (used != end - start) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw std::invalid_argument("--imu-rotation: '" + text + "' is not ROLL,PITCH,YAW in degrees");
    }
    start = end + 1;
  }
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The IMU frame's rotation into the base frame: the given rotation (--imu-rotation), else the bag's
// tf, else (same frame) identity. @throw std::invalid_argument naming both frames when nothing gives it.
Eigen::Matrix3d imuMounting(const std::string& imu_frame, const std::string& base_frame, const tf2::BufferCore& tf,
                            const std::optional<std::string>& imu_rotation, std::string& how) {
  if (imu_rotation) {
    how = "--imu-rotation " + *imu_rotation;
    return rotationFromRpyDegrees(*imu_rotation);
  }
  if (imu_frame.empty() || imu_frame == base_frame) {
    how = imu_frame.empty() ? "no frame_id on the IMU messages: taken as " + base_frame : "the IMU reports in " + base_frame;
    return Eigen::Matrix3d::Identity();
  }
  try {
    const auto T = tf.lookupTransform(base_frame, imu_frame, ros::Time(0));
    how = "tf " + base_frame + " <- " + imu_frame;
    return tf2::transformToEigen(T).linear();
  } catch (const tf2::TransformException& e) {
    throw std::invalid_argument("no transform " + base_frame + " <- " + imu_frame + " (the IMU's frame) on /tf_static or /tf (" +
                                e.what() + "); give the IMU's mounting with --imu-rotation ROLL,PITCH,YAW or the base frame with --base-frame");
  }
}

// Rotates the drive's IMU samples into the base frame, checks that gravity is up there, and hands
// them to the builder in order.
void addImuSamples(const std::vector<RawImu>& raw, const std::string& imu_frame, const std::string& drive,
                   const tf2::BufferCore& tf, const BagReading& ctx, DatasetBuilder& builder, std::ostream& log) {
  if (raw.empty()) return;
  const std::string& base_frame = ctx.base_frame;
  std::string how;
  const Eigen::Matrix3d R = imuMounting(imu_frame, base_frame, tf, ctx.imu_rotation, how);
  std::vector<std::array<double, 3>> f;
  for (const RawImu& r : raw) {
    const Eigen::Vector3d a = R * r.a;
    f.push_back({a.x(), a.y(), a.z()});
  }
  try {
    const GravityCheck g = checkGravityUp(f, base_frame);
    char line[160];
    std::snprintf(line, sizeof line, "mean specific force (%.2f, %.2f, %.2f) m/s^2, %.1f deg from up", g.mean[0],
                  g.mean[1], g.mean[2], g.tilt_deg);
    log << "  " << drive << ": IMU frame '" << imu_frame << "' -> " << base_frame << " (" << how << "): " << line << "\n";
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(drive + ": IMU frame '" + imu_frame + "' (" + how + "): " + e.what() +
                                "; fix the IMU's transform to " + base_frame + " (or --imu-rotation)");
  }
  for (const RawImu& r : raw) builder.addImu(imuSample(r, R));
}

// The type each topic must have. @throw std::invalid_argument naming the topic and both types.
void checkTopicTypes(const rosbag::Bag& bag, const std::string& path,
                     const std::vector<std::pair<std::string, std::string>>& wanted) {
  rosbag::View all(bag);
  for (const auto* c : all.getConnections()) {
    for (const auto& [topic, type] : wanted) {
      if (c->topic == topic && c->datatype != type) {
        throw std::invalid_argument(path + ": topic " + topic + " carries " + c->datatype + ", but it is used as " +
                                    type + "; name the right topic with the --*-topic options");
      }
    }
  }
}

// A stamp as a reader finds it in `rosbag info` or rqt_bag: seconds with millisecond digits
// (the stream's default six significant digits print 1.43224e+09).
std::string stampText(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", t);
  return text;
}

// Watches one topic's stamps: names its gaps (the first few) and its out-of-order stamps, which the
// builder skips and counts.
struct StampWatch {
  std::string drive, topic;
  double max_gap;  // [s]
  std::ostream& log;
  double last = NAN;
  std::size_t gaps = 0;

  void check(double t) {
    if (!std::isnan(last) && t - last > max_gap && gaps++ < 5) {  // every gap counted, five named
      log << "\ntrav_dataset: " << drive << ": gap of " << t - last << " s on " << topic << " at t = " << stampText(last) << "\n";
    }
    if (!std::isnan(last) && !(t > last)) {
      log << "\ntrav_dataset: " << drive << ": out-of-order stamp on " << topic << " at t = " << stampText(t) << " (skipped)\n";
    }
    last = std::isnan(last) ? t : std::max(last, t);
  }
};

// Where one drive's messages go: the terminal, with progress, when bags are read one at a time;
// a buffer printed when the drive is done when they are read in parallel (so lines do not mix).
struct DriveLog {
  std::ostream& out;
  bool live;
};

void progress(const DriveLog& log, const std::string& bag, std::size_t i, std::size_t n, const char* phase) {
  if (!log.live || n == 0 || (i % 200 != 0 && i + 1 != n)) return;
  std::fprintf(stderr, "\r  %s: %s %3.0f%% (%zu/%zu messages)", bag.c_str(), phase, 100.0 * (i + 1) / n, i + 1, n);
  if (i + 1 == n) std::fprintf(stderr, "\n");
}

// Whether a bag opens and has every needed topic; else a message says why and the bag is skipped.
// @throw std::invalid_argument for a topic of the wrong type.
bool bagUsable(const std::string& path, const BagTopics& topics, SemanticsChoice semantics) {
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    std::vector<std::pair<std::string, std::string>> wanted = {{topics.imu, "sensor_msgs/Imu"},
                                                               {topics.odom, "nav_msgs/Odometry"}};
    if (semantics != SemanticsChoice::kSegmenter) wanted.push_back({topics.cloud, "sensor_msgs/PointCloud2"});
    if (needsSegmenter(semantics)) {
      wanted.insert(wanted.end(), {{topics.rgb, "sensor_msgs/Image"}, {topics.depth, "sensor_msgs/Image"},
                                   {topics.info, "sensor_msgs/CameraInfo"}});
    }
    checkTopicTypes(bag, path, wanted);
    rosbag::View all(bag);
    std::set<std::string> present;
    for (const auto* c : all.getConnections()) {
      present.insert(c->topic);
      if (c->topic == topics.reference && c->datatype != "geometry_msgs/Twist" &&
          c->datatype != "geometry_msgs/TwistStamped" && c->datatype != "nav_msgs/Odometry")
        throw std::invalid_argument(path + ": the reference speed's topic " + topics.reference + " carries " +
                                    c->datatype + ", not geometry_msgs/Twist, TwistStamped or nav_msgs/Odometry");
    }
    for (const auto& [needed, type] : wanted) {
      if (!present.count(needed)) {
        std::cerr << "trav_dataset: " << path << " has no messages on " << needed
                  << (type == "sensor_msgs/PointCloud2" || topics.cloud == needed
                          ? ""
                          : " (--semantics " + semanticsChoiceName(semantics) +
                                " reads the camera's images: record them, e.g. trav_sim without --no-images)")
                  << "; skipping this bag\n";
        return false;
      }
    }
    return true;
  } catch (const rosbag::BagException& e) {
    std::cerr << "trav_dataset: cannot read " << path << ": " << e.what() << "; skipping this bag\n";
    return false;
  }
}

void addTransforms(const rosbag::MessageInstance& m, const std::string& name, tf2::BufferCore& tf, std::ostream& log) {
  auto msg = m.instantiate<tf2_msgs::TFMessage>();
  if (!msg) return;
  for (const auto& t : msg->transforms) {
    try {
      tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
    } catch (const std::exception& e) {
      log << "\ntrav_dataset: " << name << ": bad transform on " << m.getTopic() << " at t = " << stampText(t.header.stamp.toSec())
          << ": " << e.what() << "\n";
    }
  }
}

// A reference speed message: (stamp, linear.x) of a command (Twist: the bag's receipt time, as it
// has no header; TwistStamped) or of wheel odometry; nullopt for another type.
std::optional<std::pair<double, double>> referenceSpeed(const rosbag::MessageInstance& m) {
  if (auto twist = m.instantiate<geometry_msgs::Twist>()) return std::make_pair(m.getTime().toSec(), twist->linear.x);
  if (auto stamped = m.instantiate<geometry_msgs::TwistStamped>())
    return std::make_pair(stamped->header.stamp.toSec(), stamped->twist.linear.x);
  if (auto odom = m.instantiate<nav_msgs::Odometry>())
    return std::make_pair(odom->header.stamp.toSec(), odom->twist.twist.linear.x);
  return std::nullopt;
}

// Pass 1: tf, odometry (into the builder) and the raw IMU messages (clouds need the whole tf
// history of the drive, the IMU its mounting from tf).
void readMotion(rosbag::Bag& bag, const BagTopics& topics, const std::string& name, tf2::BufferCore& tf,
                DatasetBuilder& builder, BagReport& r, const DriveLog& log, std::vector<RawImu>& raw_imu,
                std::string& imu_frame) {
  rosbag::View pass1(bag, rosbag::TopicQuery({"/tf", "/tf_static", topics.imu, topics.odom, topics.reference}));
  std::size_t i = 0;
  const std::size_t n1 = pass1.size();
  StampWatch imu_watch{name, topics.imu, 0.1, log.out}, odom_watch{name, topics.odom, 0.2, log.out};
  for (const rosbag::MessageInstance& m : pass1) {
    progress(log, name, i++, n1, "tf/odom/imu");
    if (m.getTopic() == "/tf" || m.getTopic() == "/tf_static") {
      addTransforms(m, name, tf, log.out);
    } else if (m.getTopic() == topics.imu) {
      if (auto msg = m.instantiate<sensor_msgs::Imu>()) {
        imu_watch.check(msg->header.stamp.toSec());
        if (raw_imu.empty()) imu_frame = msg->header.frame_id;
        raw_imu.push_back(rawImu(*msg));
        ++r.imu;
      }
    } else if (m.getTopic() == topics.reference) {
      if (auto speed = referenceSpeed(m)) {
        builder.addReferenceSpeed(speed->first, speed->second);
        ++r.reference;
      }
    } else if (auto msg = m.instantiate<nav_msgs::Odometry>()) {
      const double t = msg->header.stamp.toSec();
      odom_watch.check(t);
      Eigen::Isometry3d pose;
      tf2::fromMsg(msg->pose.pose, pose);
      builder.addOdometry({t, pose, std::hypot(msg->twist.twist.linear.x, msg->twist.twist.linear.y),
                           msg->twist.twist.angular.z, msg->twist.twist.linear.x});
      ++r.odom;
    }
  }
  r.imu_gaps = imu_watch.gaps;
  r.odom_gaps = odom_watch.gaps;
  if (r.reference == 0)
    log.out << "trav_dataset: " << name << ": no reference speed on " << topics.reference
            << ": no traction term for this drive (launch_docs/labels.md, \"Traction\")\n";
}

// One cloud message as the builder takes it (labels mapped, or from display colours); nullopt
// (with a message) for a malformed one.
std::optional<ros_adapter::ConvertedCloud> convertCloud(const sensor_msgs::PointCloud2& msg, const BagReading& ctx,
                                                     const std::string& name, BagReport& r, std::ostream& log) {
  ros_adapter::ConvertedCloud c;
  try {
    c = ros_adapter::fromPointCloud2(msg, ctx.label_map);
  } catch (const std::exception& e) {
    log << "\ntrav_dataset: " << name << ": malformed cloud on " << ctx.topics.cloud << " at t = "
        << stampText(msg.header.stamp.toSec()) << ": " << e.what() << " (skipped)\n";
    return std::nullopt;
  }
  if (c.unmapped_labels > 0 && r.unmapped_points == 0) {
    log << "\ntrav_dataset: " << name << ": the label map '" << ctx.label_map->name() << "' does not map the ids of "
        << c.unmapped_labels << " points of the cloud at t = " << stampText(msg.header.stamp.toSec())
        << " (taken as unknown; the summary counts them all)\n";
  }
  r.unmapped_points += c.unmapped_labels;
  if (!c.has_label) {
    if (r.unlabelled_clouds++ == 0) {
      log << "\ntrav_dataset: " << name << ": cloud on " << ctx.topics.cloud << " at t = " << stampText(msg.header.stamp.toSec())
          << (c.has_rgb ? " has no 'label' field: classes taken from exact display colours only, other points unknown\n"
                        : " has neither a 'label' nor an 'rgb' field: unknown semantics, geometry only\n");
    }
    if (c.has_rgb) labelFromDisplayColours(c.cloud);
  }
  return c;
}

// Pass 2: the clouds, placed in the odometry frame through tf.
void readClouds(rosbag::Bag& bag, const BagReading& ctx, const std::string& name, const tf2::BufferCore& tf,
                DatasetBuilder& builder, BagReport& r, const DriveLog& log) {
  rosbag::View pass2(bag, rosbag::TopicQuery(ctx.topics.cloud));
  std::size_t i = 0;
  const std::size_t n2 = pass2.size();
  const std::string& odom_frame = ctx.topics.odom_frame;
  for (const rosbag::MessageInstance& m : pass2) {
    progress(log, name, i++, n2, "clouds     ");
    auto msg = m.instantiate<sensor_msgs::PointCloud2>();
    if (!msg) continue;
    const std::optional<ros_adapter::ConvertedCloud> c = convertCloud(*msg, ctx, name, r, log.out);
    if (!c) continue;
    try {
      const auto T = tf.lookupTransform(odom_frame, msg->header.frame_id, msg->header.stamp);
      builder.addCloud(c->cloud, tf2::transformToEigen(T), msg->header.stamp.toSec());
      ++r.clouds;
    } catch (const tf2::TransformException& e) {
      if (r.tf_failures++ < 5) {
        log.out << "\ntrav_dataset: " << name << ": no transform " << odom_frame << " <- " << msg->header.frame_id
                << " for the cloud at t = " << stampText(msg->header.stamp.toSec()) << ": " << e.what() << " (skipped)\n";
      }
    }
  }
  if (r.clouds == 0 && r.tf_failures > 0) {
    log.out << "trav_dataset: " << name << ": none of the " << r.tf_failures << " clouds on " << ctx.topics.cloud
            << " could be placed: the bag has no transform from their frame to " << odom_frame
            << " (--odom-frame) on /tf or /tf_static\n";
  }
}

// A colour image's depth image and camera_info are looked for among the messages recorded up to
// this long before or after it (a recorder stamps messages on arrival, after the driver's stamp).
constexpr double kRecordWindow = 1.0;  // [s]

// One message as read from the bag, with the time it was recorded.
template <typename M>
struct Recorded {
  ros::Time recorded;
  boost::shared_ptr<M> msg;
};

// Of `queue`, the message whose header stamp is nearest to `stamp`, within kSyncSlop; null if none.
template <typename M>
boost::shared_ptr<M> nearestInStamp(const std::deque<Recorded<M>>& queue, double stamp) {
  boost::shared_ptr<M> best;
  double best_dt = kSyncSlop;
  for (const Recorded<M>& r : queue) {
    const double dt = std::abs(r.msg->header.stamp.toSec() - stamp);
    if (dt <= best_dt) {
      best = r.msg;
      best_dt = dt;
    }
  }
  return best;
}

template <typename M>
void dropRecordedBefore(std::deque<Recorded<M>>& queue, const ros::Time& t) {
  while (!queue.empty() && queue.front().recorded < t) queue.pop_front();
}

// A segmenter drive's camera streams, read in one pass (every message once): a colour image waits
// until everything recorded within kRecordWindow after it has been read, then takes the depth image
// and camera_info nearest to its stamp and becomes a semantic cloud with the segmenter's classes
// (seg::FrameSegmenter: as at run time), placed in the odometry frame through tf like the recorded
// clouds.
class CameraFrameReader {
 public:
  CameraFrameReader(const BagReading& ctx, const std::string& name, const tf2::BufferCore& tf, DatasetBuilder& builder,
                    BagReport& r, const DriveLog& log)
      : ctx_(ctx), name_(name), tf_(tf), builder_(builder), r_(r), log_(log),
        segmenter_(ctx.segmenter.weights, ctx.segmenter.threads) {}

  void read(rosbag::Bag& bag) {
    const BagTopics& t = ctx_.topics;
    rosbag::View view(bag, rosbag::TopicQuery({t.rgb, t.depth, t.info, t.truth_image}));
    std::size_t i = 0;
    const std::size_t n = view.size();
    for (const rosbag::MessageInstance& m : view) {
      progress(log_, name_, i++, n, "camera     ");
      const ros::Time now = m.getTime();
      if (m.getTopic() == t.rgb) {
        if (auto msg = m.instantiate<sensor_msgs::Image>()) colour_.push_back({now, msg});
      } else if (m.getTopic() == t.depth) {
        if (auto msg = m.instantiate<sensor_msgs::Image>()) depth_.push_back({now, msg});
      } else if (m.getTopic() == t.info) {
        if (auto msg = m.instantiate<sensor_msgs::CameraInfo>()) info_.push_back({now, msg});
      } else if (auto msg = m.instantiate<sensor_msgs::Image>()) {
        truth_.push_back({now, msg});
      }
      while (!colour_.empty() && (now - colour_.front().recorded).toSec() > kRecordWindow) processOldest();
      const ros::Time oldest = colour_.empty() ? now : colour_.front().recorded;
      const ros::Time keep_from = oldest.toSec() > kRecordWindow ? oldest - ros::Duration(kRecordWindow) : ros::Time(0);
      dropRecordedBefore(depth_, keep_from);
      dropRecordedBefore(info_, keep_from);
      dropRecordedBefore(truth_, keep_from);
    }
    while (!colour_.empty()) processOldest();
    r_.segmented_frames = segmenter_.frames();
    r_.segmenter_seconds = segmenter_.seconds();
    char line[200];
    std::snprintf(line, sizeof line, "  %s: segmenter on %zu camera frames, %.1f ms per frame", name_.c_str(),
                  r_.segmented_frames, r_.segmented_frames ? 1e3 * r_.segmenter_seconds / double(r_.segmented_frames) : 0.0);
    log_.out << line;
    if (r_.compared_pixels) {
      std::snprintf(line, sizeof line, "; its labels agree with %s on %.1f %% of the pixels with a depth return",
                    ctx_.topics.truth_image.c_str(), 100.0 * double(r_.agreeing_pixels) / double(r_.compared_pixels));
      log_.out << line;
    }
    log_.out << "\n";
  }

 private:
  void processOldest() {
    const sensor_msgs::Image& rgb = *colour_.front().msg;
    const double t = rgb.header.stamp.toSec();
    const auto depth = nearestInStamp(depth_, t);
    const auto info = nearestInStamp(info_, t);
    const auto truth = nearestInStamp(truth_, t);
    if (depth && info) addFrame(rgb, *depth, *info, truth.get());
    else if (r_.unmatched_frames++ < 5)
      log_.out << "\ntrav_dataset: " << name_ << ": no " << (depth ? ctx_.topics.info : ctx_.topics.depth) << " within "
               << kSyncSlop << " s of the colour image at t = " << stampText(t) << " (skipped)\n";
    colour_.pop_front();
  }

  void addFrame(const sensor_msgs::Image& rgb, const sensor_msgs::Image& depth, const sensor_msgs::CameraInfo& info,
                const sensor_msgs::Image* truth) {
    const double t = rgb.header.stamp.toSec();
    SemanticCloud cloud;
    try {
      bool bgr = false;
      const cv::Mat image = ros_adapter::colourImage(rgb, bgr);
      const double offset = ctx_.segmenter.principal_point_offset;
      const seg::PinholeIntrinsics k{info.K[0], info.K[4], info.K[2] + offset, info.K[5] + offset};
      const cv::Mat depth_image = ros_adapter::depthImage(depth);
      cloud = segmenter_.cloud(image, depth_image, k, bgr ? seg::ChannelOrder::kBgr : seg::ChannelOrder::kRgb);
      if (truth && truth->encoding == "mono8" && truth->width == rgb.width && truth->height == rgb.height) {
        seg::LabelAgreement agreement;
        agreement.add(segmenter_.labels(), ros_adapter::labelImage(*truth), depth_image);
        r_.compared_pixels += agreement.compared;
        r_.agreeing_pixels += agreement.agreeing;
      }
    } catch (const std::invalid_argument& e) {
      if (r_.bad_frames++ < 5)
        log_.out << "\ntrav_dataset: " << name_ << ": camera frame at t = " << stampText(t) << ": " << e.what() << " (skipped)\n";
      return;
    }
    try {
      const auto T = tf_.lookupTransform(ctx_.topics.odom_frame, rgb.header.frame_id, rgb.header.stamp);
      builder_.addCloud(cloud, tf2::transformToEigen(T), t);
      ++r_.clouds;
    } catch (const tf2::TransformException& e) {
      if (r_.tf_failures++ < 5) {
        log_.out << "\ntrav_dataset: " << name_ << ": no transform " << ctx_.topics.odom_frame << " <- "
                 << rgb.header.frame_id << " for the colour image at t = " << stampText(t) << ": " << e.what()
                 << " (skipped)\n";
      }
    }
  }

  const BagReading& ctx_;
  const std::string& name_;
  const tf2::BufferCore& tf_;
  DatasetBuilder& builder_;
  BagReport& r_;
  const DriveLog& log_;
  seg::FrameSegmenter segmenter_;
  std::deque<Recorded<sensor_msgs::Image>> colour_, depth_, truth_;
  std::deque<Recorded<sensor_msgs::CameraInfo>> info_;
};

// A bag opened for reading from any thread. rosbag::Bag loads and unloads its encryptor plugin
// through class_loader when it opens and closes, and class_loader's registry is not thread safe:
// two drives opening at once (jobs > 1) made one fail ("Could not create object of class type
// rosbag::NoEncryptor"). Opening and closing are serialised; reading runs in parallel.
class ReadBag {
 public:
  explicit ReadBag(const std::string& path) {
    const std::lock_guard<std::mutex> lock(mutex());
    bag_ = std::make_unique<rosbag::Bag>(path, rosbag::bagmode::Read);
  }
  ~ReadBag() {
    const std::lock_guard<std::mutex> lock(mutex());
    bag_.reset();
  }
  ReadBag(const ReadBag&) = delete;
  ReadBag& operator=(const ReadBag&) = delete;
  rosbag::Bag& get() { return *bag_; }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::unique_ptr<rosbag::Bag> bag_;
};

// Reads one bag (one drive, with the given semantics) into the builder and cuts its samples.
void readBag(const std::string& path, Semantics semantics, const BagReading& ctx, DatasetBuilder& builder, BagReport& r,
             const DriveLog& log) {
  const std::string name = std::filesystem::path(path).stem().string();
  ReadBag opened(path);
  rosbag::Bag& bag = opened.get();
  builder.beginTrajectory(name, semantics);
  tf2::BufferCore tf(ros::Duration(1e6));
  std::vector<RawImu> raw_imu;
  std::string imu_frame;
  readMotion(bag, ctx.topics, name, tf, builder, r, log, raw_imu, imu_frame);
  addImuSamples(raw_imu, imu_frame, name, tf, ctx, builder, log.out);
  if (semantics == Semantics::kSegmenter)
    CameraFrameReader(ctx, name, tf, builder, r, log).read(bag);
  else
    readClouds(bag, ctx, name, tf, builder, r, log);
  builder.endTrajectory();
}

// A usable bag, the index its drive gets in the data set (it seeds the drive's choice of views) and
// the drive's semantics (under SemanticsChoice::kMix a bag gives two drives).
struct DriveJob {
  std::string path;
  int trajectory;
  Semantics semantics;
};

// One drive, built in a builder of its own.
struct DriveResult {
  std::unique_ptr<DatasetBuilder> builder;
  BagReport report;
  bool read_failed = false;  // rosbag failed while reading: what was read is kept, the bag counts as skipped
  std::exception_ptr error;  // any other failure: readDrives rethrows it
  std::string log;           // the drive's messages when bags are read in parallel
  double seconds = 0.0;
};

DriveResult buildDrive(const DriveJob& job, const BagReading& ctx, bool live) {
  const auto start = std::chrono::steady_clock::now();
  DriveResult result;
  std::ostringstream buffer;
  const DriveLog log{live ? std::cerr : buffer, live};
  try {
    result.builder = std::make_unique<DatasetBuilder>(ctx.config, job.trajectory);
    readBag(job.path, job.semantics, ctx, *result.builder, result.report, log);
  } catch (const rosbag::BagException& e) {
    log.out << "trav_dataset: cannot read " << job.path << ": " << e.what() << "; skipping this bag\n";
    result.read_failed = true;
  } catch (...) {
    result.error = std::current_exception();
  }
  result.log = buffer.str();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

// The drives, `threads` at a time; results in bag order. After a failure no further bag is started.
std::vector<DriveResult> buildDrives(const std::vector<DriveJob>& jobs, const BagReading& ctx, std::size_t threads) {
  std::vector<DriveResult> results(jobs.size());
  if (threads <= 1) {
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      std::fprintf(stderr, "[%zu/%zu] %s (%s)\n", i + 1, jobs.size(), jobs[i].path.c_str(),
                   semanticsName(jobs[i].semantics).c_str());
      results[i] = buildDrive(jobs[i], ctx, true);
      if (results[i].error) break;
    }
    return results;
  }
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex print;
  auto work = [&] {
    for (std::size_t i; !failed && (i = next++) < jobs.size();) {
      results[i] = buildDrive(jobs[i], ctx, false);
      if (results[i].error) failed = true;
      const BagReport& r = results[i].report;
      std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "[%zu/%zu done] %s: %zu clouds, %zu IMU and %zu odometry messages (%.1f s)\n", ++done,
                   jobs.size(), jobs[i].path.c_str(), r.clouds, r.imu, r.odom, results[i].seconds);
      std::cerr << results[i].log << std::flush;
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 0; k < std::min(threads, jobs.size()); ++k) pool.emplace_back(work);
  for (std::thread& t : pool) t.join();
  return results;
}

// The drives appended in bag order (the first failure rethrown); the bags' reports summed.
BagReport mergeDrives(std::vector<DriveResult>& results, DatasetBuilder& builder, std::size_t& skipped) {
  BagReport total;
  for (DriveResult& d : results) {
    if (d.error) std::rethrow_exception(d.error);
    if (d.read_failed) ++skipped;
    if (d.builder) builder.appendDrives(std::move(*d.builder));
    total.tf_failures += d.report.tf_failures;
    total.unlabelled_clouds += d.report.unlabelled_clouds;
    total.unmapped_points += d.report.unmapped_points;
    total.imu_gaps += d.report.imu_gaps;
    total.odom_gaps += d.report.odom_gaps;
    total.segmented_frames += d.report.segmented_frames;
    total.unmatched_frames += d.report.unmatched_frames;
    total.bad_frames += d.report.bad_frames;
    total.segmenter_seconds += d.report.segmenter_seconds;
    total.compared_pixels += d.report.compared_pixels;
    total.agreeing_pixels += d.report.agreeing_pixels;
  }
  return total;
}

// The bags that can be read, numbered as drives (one per copy of driveCopies); the others counted
// in `skipped`.
std::vector<DriveJob> usableBags(const std::vector<std::string>& bags, const BagTopics& topics, SemanticsChoice semantics,
                                 std::size_t& skipped) {
  std::vector<DriveJob> jobs;
  for (const std::string& path : bags) {
    if (!bagUsable(path, topics, semantics)) {
      ++skipped;
      continue;
    }
    for (Semantics s : driveCopies(semantics)) jobs.push_back({path, static_cast<int>(jobs.size()), s});
  }
  return jobs;
}

}  // namespace

BagReport readDrives(const std::vector<std::string>& bags, const BagReading& how, DatasetBuilder& builder,
                     std::size_t& skipped) {
  std::vector<DriveResult> drives = buildDrives(usableBags(bags, how.topics, how.semantics, skipped), how, how.jobs);
  return mergeDrives(drives, builder, skipped);
}

}  // namespace trav_costmap::ros_adapter
