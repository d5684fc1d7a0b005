// trav_dataset: rosbags of drives → the training data set (launch_docs/method.md §3–§7). One bag is one drive.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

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

#include "cli.hpp"
#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/core/labels.hpp"
#include "trav_costmap/core/rollover_risk.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/dataset/dataset_builder.hpp"
#include "trav_costmap/dataset/dataset_io.hpp"
#include "trav_costmap/dataset/semantics.hpp"
#include "trav_costmap/ros/cloud_conversion.hpp"
#include "trav_costmap/ros/image_conversion.hpp"
#include "trav_costmap/seg/frame_segmenter.hpp"
#include "trav_costmap/sim/sim_config.hpp"
#include "trav_costmap/sim/vehicle_model.hpp"

using namespace trav_costmap;

namespace {

const char* kUsage = R"(usage: trav_dataset [options] BAG [BAG ...]

Builds the training data set from rosbags of drives (a robot's recordings or trav_sim's), one bag per
drive: odometry sampled every --sample-period; the 1 m x 1 m patch under the robot, as one earlier
frame saw it from 0.5-7 m away (--patch-view frame, the costmap's own view of a cell) or from the
drive's global map (--patch-view map); (v, omega), the risk label (mean alpha of
the IMU samples in --label-window, tilt-compensated with the IMU's orientation; mu from level steady motion, sigma
from all steady driving; launch_docs/labels.md) and the HDIF label (1-30 Hz band power of a_z over
1 s), and sequences of T consecutive samples. Writes one safetensors file (format:
include/trav_costmap/dataset/dataset_io.hpp) and prints a summary.

options:
  --out FILE            output file (default: dataset.safetensors)
  --cloud-topic T       sensor_msgs/PointCloud2 with x, y, z, rgb, label (default: /camera/depth/points)
  --semantics S         where the patches' classes come from (launch_docs/labels.md, "The patches'
                        semantics"): truth (default): the clouds of --cloud-topic (trav_sim's: the
                        simulator's true classes); segmenter: Fast-SCNN (--segmenter-weights) on
                        every colour image of --rgb-topic, the cloud built from its labels and the
                        depth image of --depth-topic as trav_eval's ours_seg and the segmentation
                        node build it at run time (obstacle labels spread by depth, returns 0.1-8 m);
                        mix: every bag twice, first as truth, then as segmenter (two drives with the
                        same name and labels, each bag read once per drive; each drive's semantics
                        is stored in the file). Keep the bags' seeds apart from the segmenter's own
                        training seeds, or the segmenter's classes are better than on new ground
  --segmenter-weights F Fast-SCNN weights for segmenter/mix (default: the shipped
                        weights/fastscnn.safetensors, trained on the simulator's seeds 1-4)
  --segmenter-threads N inference threads per bag being read (default: 1; the labels do not depend on it)
  --rgb-topic T         segmenter/mix: sensor_msgs/Image rgb8, bgr8, rgba8 or bgra8 (default:
                        /camera/color/image_raw)
  --depth-topic T       segmenter/mix: registered depth, sensor_msgs/Image 32FC1 [m] or 16UC1 [mm]
                        (default: /camera/depth/image_raw); the one nearest in stamp within 0.05 s
  --camera-info-topic T segmenter/mix: sensor_msgs/CameraInfo of the colour image (default:
                        /camera/color/camera_info); the one nearest in stamp within 0.05 s
  --principal-point-offset PX  segmenter/mix: added to camera_info's cx and cy (default: 0).
                        trav_sim's bags need -0.5: its rays pass through pixel centres at
                        u + 0.5 - cx (launch_docs/segmentation.md); scripts/make_dataset.sh passes it
  --truth-image-topic T segmenter/mix, where the bag has it: a mono8 image of true classes (default:
                        trav_sim's /camera/semantic/image_raw); only to report how often the
                        segmenter's labels agree with it (per drive and in the summary)
  --imu-topic T         sensor_msgs/Imu (default: /imu/data)
  --odom-topic T        nav_msgs/Odometry, pose in the odom frame, twist in base_link (default: /odom)
  --odom-frame F        frame clouds are placed in through /tf (default: odom)
  --base-frame F        the robot's base frame, z up (default: base_link). The IMU's specific force
                        is rotated from its own frame (the messages' frame_id) into this one with
                        the bag's /tf_static (or /tf), and a_z is the vertical component there
  --imu-rotation R,P,Y  the IMU frame's orientation in the base frame [deg, roll-pitch-yaw, fixed
                        axes x-y-z] when the bag has no transform for it; overrides the bag's tf
  --hdif-band A,B       HDIF's band [Hz] (default: 1,30); B must not exceed half the IMU rate
  --label-window S      span of IMU samples averaged into one risk label [s] (default: 0.025, five
                        samples at the simulator's 200 Hz; the paper's five at 100 Hz are 0.05);
                        the summary gives each drive's IMU rate and the sample count
  --label-map FILE      the clouds' label field holds another label set's ids: map them onto the
                        class table with FILE (config/label_maps/rellis3d.yaml, rugd.yaml, or your
                        own; launch_docs/real_robot.md); unmapped ids become unknown and are counted
  --sample-period S     odometry sampling [s] (default: 0.1)
  --sequence-length T   steps per sequence (default: 5)
  --reference FILE      label like FILE (the training split): its IMU calibration and HDIF
                        normalisation instead of fitting new ones (use for validation and test)
  --patch-view V        frame (default): from one earlier frame, in its levelled robot frame;
                        map: from the voxel map of the whole drive, along the heading at the sample
  --view-distance A,B   frame: robot positions the view may be taken from, A..B m away from the
                        patch (default: 0.5,7)
  --view-seed N         frame: seed of the random choice among the frames in range (default: 1)
  --high-cost-below A   labels below this count as high cost (summary, --balance) (default: 0.5)
  --balance P=R,...     per scene, keep every high-cost sequence and a seeded random subset of the
                        low-cost ones so that low:high <= R, for the drives whose bag name contains
                        P, e.g. hill=2,forest=5 (the paper's ratios); other drives are kept whole
  --vehicle URDF         the robot's URDF for the side-slope / rollover term of the label: its
                        static stability angle from track, wheelbase and centre-of-mass height
                        (default: the shipped urdf/husky_like.urdf; launch_docs/labels.md)
  --no-rollover         bumpiness alpha alone, without the rollover term
  --reference-topic T   the speed the wheels were asked for, for the slip of the traction term
                        (launch_docs/labels.md, "Traction"): geometry_msgs/Twist or TwistStamped,
                        linear.x, the command in force (default: /cmd_vel, which trav_sim records).
                        A command counts only once it has held for 1 s (the speed controller's lag
                        is not slip). A bag without the topic gets no traction term (said per bag)
  --wheel-odom-topic T  instead of the command: the wheels' own speed, nav_msgs/Odometry twist
                        linear.x of the wheel encoders; --odom-topic must then be a localisation
                        that does not come from the wheels (GPS, lidar or visual odometry)
  --no-traction         the label without the traction term (the slip is still stored)
  --unbalanced-out FILE also write the data set before --balance to FILE (label statistics:
                        training/label_stats.py)
  --jobs N              read and cut N bags at once, one thread each (default: 1); the data set is
                        the same for every N. Each bag being read holds its drive's clouds in memory
                        (--patch-view frame: about 0.7 GB for a 40 s drive of trav_sim's), so N bags
                        need N times that. With N > 1 a line reports each finished bag, followed by
                        its messages
  --help                this text
)";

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

// The IMU frame's rotation into the base frame: --imu-rotation, else the bag's tf, else (same
// frame) identity. @throw std::invalid_argument naming both frames when nothing gives it.
Eigen::Matrix3d imuMounting(const std::string& imu_frame, const std::string& base_frame, const tf2::BufferCore& tf,
                            const cli::Options& opt, std::string& how) {
  if (opt.has("imu-rotation")) {
    how = "--imu-rotation " + opt.get("imu-rotation", "");
    return rotationFromRpyDegrees(opt.get("imu-rotation", ""));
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
                   const tf2::BufferCore& tf, const cli::Options& opt, DatasetBuilder& builder, std::ostream& log) {
  if (raw.empty()) return;
  const std::string base_frame = opt.get("base-frame", "base_link");
  std::string how;
  const Eigen::Matrix3d R = imuMounting(imu_frame, base_frame, tf, opt, how);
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

std::vector<BalanceRule> parseBalance(const std::string& text) {
  std::vector<BalanceRule> rules;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw std::invalid_argument("--balance: '" + item + "' is not PATTERN=RATIO");
    std::size_t used = 0;
    const double ratio = std::stod(item.substr(eq + 1), &used);
    if (used != item.size() - eq - 1) throw std::invalid_argument("--balance: '" + item + "' has a bad ratio");
    rules.push_back({item.substr(0, eq), ratio});
    start = end + 1;
  }
  return rules;
}

struct BagReport {
  std::size_t clouds = 0, imu = 0, odom = 0, tf_failures = 0, unlabelled_clouds = 0, unmapped_points = 0;
  std::size_t imu_gaps = 0, odom_gaps = 0;
  std::size_t reference = 0;  // reference speed samples (--reference-topic / --wheel-odom-topic)
  // Segmenter drives: colour images turned into clouds, the time that took, and the images skipped
  // (no depth image or camera_info near their stamp, or a frame the segmenter refused).
  std::size_t segmented_frames = 0, unmatched_frames = 0, bad_frames = 0;
  double segmenter_seconds = 0.0;
  // Where the recording has a semantic image (trav_sim's true classes): pixels with a depth return
  // compared with the segmenter's labels, and how many agree.
  std::size_t compared_pixels = 0, agreeing_pixels = 0;
};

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

struct Topics {
  std::string cloud, imu, odom, odom_frame;
  std::string rgb, depth, info;  // the camera's, for the segmenter
  std::string truth_image;       // a semantic image of true classes, only to report the segmenter's agreement
  std::string reference;         // the slip's reference speed: a command (Twist) or wheel odometry
};

Topics topicsFrom(const cli::Options& opt) {
  return {opt.get("cloud-topic", "/camera/depth/points"), opt.get("imu-topic", "/imu/data"), opt.get("odom-topic", "/odom"),
          opt.get("odom-frame", "odom"), opt.get("rgb-topic", "/camera/color/image_raw"),
          opt.get("depth-topic", "/camera/depth/image_raw"), opt.get("camera-info-topic", "/camera/color/camera_info"),
          opt.get("truth-image-topic", "/camera/semantic/image_raw"),
          opt.has("wheel-odom-topic") ? opt.get("wheel-odom-topic", "") : opt.get("reference-topic", "/cmd_vel")};
}

// The segmenter drives' settings (--semantics segmenter or mix).
struct SegmenterSettings {
  std::string weights;
  int threads = 1;
  double principal_point_offset = 0.0;  // [px] added to camera_info's cx and cy
};

SegmenterSettings segmenterSettings(const cli::Options& opt) {
  SegmenterSettings s;
  s.weights = opt.get("segmenter-weights", sim::defaultDataDir() + "/weights/fastscnn.safetensors");
  s.threads = static_cast<int>(opt.getInt("segmenter-threads", 1));
  if (s.threads < 1) throw std::invalid_argument("--segmenter-threads must be at least 1, got " + std::to_string(s.threads));
  s.principal_point_offset = opt.getDouble("principal-point-offset", 0.0);
  if (!std::isfinite(s.principal_point_offset)) throw std::invalid_argument("--principal-point-offset must be finite");
  return s;
}

// What every drive is read with.
struct Context {
  const cli::Options& opt;
  Topics topics;
  DatasetConfig config;
  const LabelMap* label_map;
  SemanticsChoice semantics;
  SegmenterSettings segmenter;
};

// Whether a bag opens and has every needed topic; else a message says why and the bag is skipped.
// @throw std::invalid_argument for a topic of the wrong type.
bool bagUsable(const std::string& path, const Topics& topics, SemanticsChoice semantics) {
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
void readMotion(rosbag::Bag& bag, const Topics& topics, const std::string& name, tf2::BufferCore& tf,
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
std::optional<ros_adapter::ConvertedCloud> convertCloud(const sensor_msgs::PointCloud2& msg, const Context& ctx,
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
void readClouds(rosbag::Bag& bag, const Context& ctx, const std::string& name, const tf2::BufferCore& tf,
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

// Frames of the camera's streams are matched by stamp: the depth image and camera_info nearest to
// the colour image's, within this (the segmentation node's default sync_slop).
constexpr double kSyncSlop = 0.05;  // [s]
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
  CameraFrameReader(const Context& ctx, const std::string& name, const tf2::BufferCore& tf, DatasetBuilder& builder,
                    BagReport& r, const DriveLog& log)
      : ctx_(ctx), name_(name), tf_(tf), builder_(builder), r_(r), log_(log),
        segmenter_(ctx.segmenter.weights, ctx.segmenter.threads) {}

  void read(rosbag::Bag& bag) {
    const Topics& t = ctx_.topics;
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

  const Context& ctx_;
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
// two drives opening at once (--jobs) made one fail ("Could not create object of class type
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
void readBag(const std::string& path, Semantics semantics, const Context& ctx, DatasetBuilder& builder, BagReport& r,
             const DriveLog& log) {
  const std::string name = std::filesystem::path(path).stem().string();
  ReadBag opened(path);
  rosbag::Bag& bag = opened.get();
  builder.beginTrajectory(name, semantics);
  tf2::BufferCore tf(ros::Duration(1e6));
  std::vector<RawImu> raw_imu;
  std::string imu_frame;
  readMotion(bag, ctx.topics, name, tf, builder, r, log, raw_imu, imu_frame);
  addImuSamples(raw_imu, imu_frame, name, tf, ctx.opt, builder, log.out);
  if (semantics == Semantics::kSegmenter)
    CameraFrameReader(ctx, name, tf, builder, r, log).read(bag);
  else
    readClouds(bag, ctx, name, tf, builder, r, log);
  builder.endTrajectory();
}

// A usable bag, the index its drive gets in the data set (it seeds the drive's choice of views) and
// the drive's semantics (under --semantics mix a bag gives two drives).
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
  std::exception_ptr error;  // any other failure: the program stops with it
  std::string log;           // the drive's messages when bags are read in parallel
  double seconds = 0.0;
};

DriveResult buildDrive(const DriveJob& job, const Context& ctx, bool live) {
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

// The drives, --jobs at a time; results in bag order. After a failure no further bag is started.
std::vector<DriveResult> buildDrives(const std::vector<DriveJob>& jobs, const Context& ctx, std::size_t threads) {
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
std::vector<DriveJob> usableBags(const std::vector<std::string>& bags, const Topics& topics, SemanticsChoice semantics,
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

// "A,B": two numbers. @throw std::invalid_argument "--<option>: '<text>' is not MIN,MAX in <unit>".
std::pair<double, double> parsePair(const std::string& text, const std::string& option, const std::string& unit) {
  const std::invalid_argument bad("--" + option + ": '" + text + "' is not MIN,MAX in " + unit);
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw bad;
  std::size_t used_a = 0, used_b = 0;
  std::pair<double, double> v;
  try {
    v = {std::stod(text.substr(0, comma), &used_a), std::stod(text.substr(comma + 1), &used_b)};
  } catch (const std::exception&) {
    throw bad;
  }
  if (used_a != comma || used_b != text.size() - comma - 1) throw bad;
  return v;
}

// The vehicle's static stability angle for the rollover term (--vehicle), unless --no-rollover.
void setRollover(const cli::Options& opt, DatasetConfig& config) {
  if (opt.has("no-rollover")) return;
  const std::string urdf = opt.get("vehicle", sim::defaultDataDir() + "/urdf/husky_like.urdf");
  config.rollover_stability_angle = staticStabilityAngle(sim::loadVehicleModel(urdf).stability());
  std::fprintf(stderr, "rollover term: static stability angle %.1f deg (%s)\n",
               *config.rollover_stability_angle * 180.0 / M_PI, urdf.c_str());
}

// --reference: label like the training split (its IMU calibration and HDIF normalisation).
void setReference(const cli::Options& opt, DatasetConfig& config) {
  if (!opt.has("reference")) return;
  const Dataset ref = readDataset(opt.get("reference", ""));
  config.fixed_calibration = ref.calibration;
  config.fixed_hdif_normalization = ref.hdif_normalization;
  std::fprintf(stderr, "labelling like %s: mu = %.4f, sigma = %.4f, HDIF band power %.4g..%.4g\n",
               opt.get("reference", "").c_str(), ref.calibration.mu, ref.calibration.sigma, ref.hdif_normalization.min,
               ref.hdif_normalization.max);
}

DatasetConfig datasetConfig(const cli::Options& opt) {
  DatasetConfig config;
  config.sample_period = opt.getDouble("sample-period", config.sample_period);
  config.label_window = opt.getDouble("label-window", config.label_window);
  config.sequence_length = static_cast<int>(opt.getInt("sequence-length", config.sequence_length));
  config.patch_view = parsePatchView(opt.get("patch-view", patchViewName(config.patch_view)));
  if (opt.has("view-distance"))
    std::tie(config.view_min_distance, config.view_max_distance) = parsePair(opt.get("view-distance", ""), "view-distance", "metres");
  if (opt.has("hdif-band"))
    std::tie(config.bandpower.f_min, config.bandpower.f_max) = parsePair(opt.get("hdif-band", ""), "hdif-band", "Hz");
  config.view_seed = static_cast<std::uint64_t>(opt.getInt("view-seed", static_cast<long>(config.view_seed)));
  setRollover(opt, config);
  config.traction = !opt.has("no-traction");
  if (opt.has("wheel-odom-topic")) config.slip.settle = 0.0;  // the wheels' speed has no controller lag
  config.validate();
  setReference(opt, config);
  return config;
}

std::size_t jobCount(const cli::Options& opt) {
  const long jobs = opt.getInt("jobs", 1);
  if (jobs < 1) throw std::invalid_argument("--jobs must be at least 1, got " + std::to_string(jobs));
  return static_cast<std::size_t>(jobs);
}

void printLabels(const Dataset& data, const cli::Options& opt, double high_below,
                 const std::vector<BalanceReport>& balance) {
  if (opt.has("reference")) {
    std::printf("  IMU calibration from %s: mu = %.4f, sigma = %.4f m/s^2\n", opt.get("reference", "").c_str(),
                data.calibration.mu, data.calibration.sigma);
  } else {
    std::printf("  IMU calibration: mu = %.4f m/s^2 on %zu level steady samples, sigma = %.4f m/s^2 on %zu steady driving samples\n",
                data.calibration.mu, data.counts.steady_imu, data.calibration.sigma, data.counts.driving_imu);
  }
  if (data.counts.imu_without_orientation)
    std::printf("  %zu IMU samples had no orientation: labelled as if level (no tilt compensation)\n",
                data.counts.imu_without_orientation);
  for (const BalanceReport& b : balance) {
    std::printf("  balance '%s': %zu drives, %zu high-cost sequences, %zu of %zu low-cost kept -> low:high = %.2f:1\n",
                b.pattern.c_str(), b.drives, b.high, b.low_kept, b.low_before,
                b.high ? double(b.low_kept) / double(b.high) : INFINITY);
  }
  std::size_t hist[10] = {}, high = 0;
  for (float l : data.label) {
    ++hist[std::min(9, static_cast<int>(l * 10))];
    high += l < high_below;
  }
  std::printf("  label histogram (alpha, 0 = rough .. 1 = smooth):\n");
  for (int b = 0; b < 10; ++b) {
    const int bar = data.size() ? static_cast<int>(50.0 * hist[b] / data.size()) : 0;
    std::printf("    %.1f-%.1f %6zu %s\n", b / 10.0, (b + 1) / 10.0, hist[b], std::string(bar, '#').c_str());
  }
  std::printf("  low:high cost = %.2f:1 (high cost: label < %.2f, %zu samples)\n",
              high ? double(data.size() - high) / high : INFINITY, high_below, high);
}

void printCounts(const Dataset& data, const DatasetConfig& config, const BagReport& total, const LabelMap* label_map) {
  std::printf("  dropped: %zu without a risk label (IMU gap), %zu without a full HDIF window, %zu sparse patches, %zu without an earlier view, %zu out-of-order stamps, %zu by balancing\n",
              data.counts.dropped_no_label, data.counts.dropped_no_hdif, data.counts.dropped_sparse_patch,
              data.counts.dropped_no_view, data.counts.out_of_order, data.counts.dropped_balance);
  if (config.patch_view == PatchView::kFrame && data.size()) {
    std::vector<float> d = data.view_distance;
    std::sort(d.begin(), d.end());
    std::printf("  patch views: one frame each, from %.1f / %.1f / %.1f m away (10th / 50th / 90th percentile)\n",
                d[d.size() / 10], d[d.size() / 2], d[d.size() * 9 / 10]);
  }
  std::printf("  traction: %zu reference speeds; %zu labels with a slip, %zu of them lowered by the traction margin%s\n",
              data.counts.reference_speeds, data.counts.labels_with_slip, data.counts.labels_lowered_by_traction,
              config.traction ? "" : " (--no-traction: not applied)");
  std::printf("  clouds: %zu placed, %zu without transform, %zu without labels; gaps: %zu IMU, %zu odometry\n",
              data.counts.clouds, total.tf_failures, total.unlabelled_clouds, total.imu_gaps, total.odom_gaps);
  for (std::size_t d = 0; d < data.imu_rate.size() && d < data.trajectory_names.size(); ++d) {
    const double rate = data.imu_rate[d];
    const bool seg = d < data.trajectory_semantics.size() && data.trajectory_semantics[d] == Semantics::kSegmenter;
    std::printf("  IMU rate %s%s: %.1f Hz, risk label over %.3f s = %zu samples\n", data.trajectory_names[d].c_str(),
                seg ? " (segmenter)" : "", rate,
                config.label_window, rate > 0.0 ? labelWindowSamples(config.label_window, rate) : std::size_t{0});
  }
  if (label_map) {
    std::printf("  label map '%s': %zu ids mapped; %zu points carried an id it does not map (taken as unknown)\n",
                label_map->name().c_str(), label_map->size(), total.unmapped_points);
  }
  if (total.segmented_frames + total.unmatched_frames + total.bad_frames > 0) {
    std::printf("  segmenter %s: %zu camera frames in %.1f s, %.1f ms per frame (Fast-SCNN, obstacle spreading, "
                "cloud); skipped: %zu without depth or camera_info within %.2f s, %zu refused\n",
                data.segmenter.c_str(), total.segmented_frames, total.segmenter_seconds,
                total.segmented_frames ? 1e3 * total.segmenter_seconds / double(total.segmented_frames) : 0.0,
                total.unmatched_frames, kSyncSlop, total.bad_frames);
    if (total.compared_pixels) {
      std::printf("  segmenter labels agree with the recording's semantic images on %.1f %% of the pixels with a depth return\n",
                  100.0 * double(total.agreeing_pixels) / double(total.compared_pixels));
    }
  }
  std::printf("%s\n", countsJson(data.counts).c_str());
}

// Samples per semantics (truth / segmenter), for the summary.
void printSemantics(const Dataset& data, SemanticsChoice choice) {
  std::size_t n[2] = {0, 0}, drives[2] = {0, 0};
  for (std::int32_t t : data.trajectory) ++n[static_cast<int>(data.trajectory_semantics.at(std::size_t(t)))];
  for (Semantics s : data.trajectory_semantics) ++drives[static_cast<int>(s)];
  std::printf("  semantics %s: %zu samples of %zu drives with the recording's classes, %zu of %zu with the segmenter's\n",
              semanticsChoiceName(choice).c_str(), n[0], drives[0], n[1], drives[1]);
}

// Splits the command line into options (for cli::Options) and bag paths.
std::vector<char*> optionArguments(int argc, char** argv, std::vector<std::string>& bags) {
  std::vector<char*> args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) == 0 && a != "--help") {
      args.push_back(argv[i]);
      if (i + 1 < argc) args.push_back(argv[++i]);
    } else if (a == "--help" || a == "-h") {
      args.push_back(argv[i]);
    } else {
      bags.push_back(a);
    }
  }
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> bags;
    std::vector<char*> args = optionArguments(argc, argv, bags);
    const cli::Options opt(static_cast<int>(args.size()), args.data(), 1, kUsage,
                           {"out", "cloud-topic", "imu-topic", "odom-topic", "odom-frame", "sample-period",
                            "sequence-length", "high-cost-below", "reference", "balance", "patch-view", "view-distance",
                            "view-seed", "label-map", "base-frame", "imu-rotation", "hdif-band", "label-window",
                            "vehicle", "unbalanced-out", "jobs", "semantics", "segmenter-weights",
                            "segmenter-threads", "rgb-topic", "depth-topic", "camera-info-topic",
                            "principal-point-offset", "truth-image-topic", "reference-topic", "wheel-odom-topic"},
                           {"no-rollover", "no-traction"});
    if (opt.helpRequested()) return 0;
    if (bags.empty()) throw std::invalid_argument("no bag given (see --help)");
    const std::size_t jobs = jobCount(opt);
    const DatasetConfig config = datasetConfig(opt);
    std::optional<LabelMap> label_map;
    if (opt.has("label-map")) label_map = LabelMap::fromYamlFile(opt.get("label-map", ""));
    const SemanticsChoice semantics = parseSemanticsChoice(opt.get("semantics", "truth"));
    SegmenterSettings segmenter;
    if (needsSegmenter(semantics)) {
      segmenter = segmenterSettings(opt);
      seg::FrameSegmenter check(segmenter.weights);  // a bad weights file stops here, before any bag is read
    }
    const Context ctx{opt, topicsFrom(opt), config, label_map ? &*label_map : nullptr, semantics, segmenter};
    std::size_t skipped = 0;
    std::vector<DriveResult> drives = buildDrives(usableBags(bags, ctx.topics, semantics, skipped), ctx, jobs);
    DatasetBuilder builder(config);
    const BagReport total = mergeDrives(drives, builder, skipped);
    if (skipped == bags.size()) {
      throw std::invalid_argument(bags.size() == 1 ? "the bag could not be used (the reason is above): no data set written"
                                                   : "none of the " + std::to_string(bags.size()) +
                                                         " bags could be used (the reasons are above): no data set written");
    }
    drives.clear();
    Dataset data = builder.finish();
    if (needsSegmenter(semantics)) data.segmenter = segmenter.weights;
    const double high_below = opt.getDouble("high-cost-below", 0.5);
    std::vector<BalanceReport> balance;
    if (opt.has("unbalanced-out")) writeDataset(data, config, opt.get("unbalanced-out", ""));
    if (opt.has("balance"))
      balance = balanceDataset(data, parseBalance(opt.get("balance", "")), high_below, config.sequence_length);
    const std::string out = opt.get("out", "dataset.safetensors");
    writeDataset(data, config, out);
    std::printf("trav_dataset: %zu samples, %zu sequences of %d from %zu drives (%zu bags skipped) -> %s\n", data.size(),
                data.sequences.size() / std::max(1, config.sequence_length), config.sequence_length,
                data.trajectory_names.size(), skipped, out.c_str());
    printSemantics(data, semantics);
    printLabels(data, opt, high_below, balance);
    printCounts(data, config, total, ctx.label_map);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "trav_dataset: " << e.what() << "\n";
    return 2;
  }
}
