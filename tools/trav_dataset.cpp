// trav_dataset: rosbags of drives → the training data set (launch_docs/method.md §3–§7). One bag is one drive.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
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
#include "trav_costmap/ros/cloud_conversion.hpp"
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
  --unbalanced-out FILE also write the data set before --balance to FILE (label statistics:
                        training/label_stats.py)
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
                   const tf2::BufferCore& tf, const cli::Options& opt, DatasetBuilder& builder) {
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
    std::fprintf(stderr, "  %s: IMU frame '%s' -> %s (%s): mean specific force (%.2f, %.2f, %.2f) m/s^2, %.1f deg from up\n",
                 drive.c_str(), imu_frame.c_str(), base_frame.c_str(), how.c_str(), g.mean[0], g.mean[1], g.mean[2],
                 g.tilt_deg);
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
};

// Watches one topic's stamps: names its gaps (the first few) and its out-of-order stamps, which the
// builder skips and counts.
struct StampWatch {
  std::string drive, topic;
  double max_gap;  // [s]
  double last = NAN;
  std::size_t gaps = 0;

  void check(double t) {
    if (!std::isnan(last) && t - last > max_gap && gaps++ < 5) {  // every gap counted, five named
      std::cerr << "\ntrav_dataset: " << drive << ": gap of " << t - last << " s on " << topic << " at t = " << last << "\n";
    }
    if (!std::isnan(last) && !(t > last)) {
      std::cerr << "\ntrav_dataset: " << drive << ": out-of-order stamp on " << topic << " at t = " << t << " (skipped)\n";
    }
    last = std::isnan(last) ? t : std::max(last, t);
  }
};

void progress(const std::string& bag, std::size_t i, std::size_t n, const char* phase) {
  if (n == 0 || (i % 200 != 0 && i + 1 != n)) return;
  std::fprintf(stderr, "\r  %s: %s %3.0f%% (%zu/%zu messages)", bag.c_str(), phase, 100.0 * (i + 1) / n, i + 1, n);
  if (i + 1 == n) std::fprintf(stderr, "\n");
}

// Reads one bag into the builder; returns false (with a message) when a needed topic is missing.
bool readBag(const std::string& path, const cli::Options& opt, const LabelMap* label_map, DatasetBuilder& builder,
             BagReport& r) {
  const std::string cloud_topic = opt.get("cloud-topic", "/camera/depth/points");
  const std::string imu_topic = opt.get("imu-topic", "/imu/data");
  const std::string odom_topic = opt.get("odom-topic", "/odom");
  const std::string odom_frame = opt.get("odom-frame", "odom");
  const std::string name = std::filesystem::path(path).stem().string();
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  checkTopicTypes(bag, path, {{cloud_topic, "sensor_msgs/PointCloud2"}, {imu_topic, "sensor_msgs/Imu"},
                              {odom_topic, "nav_msgs/Odometry"}});
  {
    rosbag::View all(bag);
    std::map<std::string, std::size_t> per_topic;
    for (const auto* c : all.getConnections()) per_topic[c->topic] = 0;
    for (const char* needed : {cloud_topic.c_str(), imu_topic.c_str(), odom_topic.c_str()}) {
      if (!per_topic.count(needed)) {
        std::cerr << "trav_dataset: " << path << " has no messages on " << needed << "; skipping this bag\n";
        return false;
      }
    }
  }
  builder.beginTrajectory(name);
  // Pass 1: tf, odometry, IMU (clouds need the whole tf history of the drive).
  tf2::BufferCore tf(ros::Duration(1e6));
  rosbag::View pass1(bag, rosbag::TopicQuery({"/tf", "/tf_static", imu_topic, odom_topic}));
  std::size_t i = 0;
  const std::size_t n1 = pass1.size();
  StampWatch imu_watch{name, imu_topic, 0.1}, odom_watch{name, odom_topic, 0.2};
  std::vector<RawImu> raw_imu;
  std::string imu_frame;
  for (const rosbag::MessageInstance& m : pass1) {
    progress(name, i++, n1, "tf/odom/imu");
    if (m.getTopic() == "/tf" || m.getTopic() == "/tf_static") {
      if (auto msg = m.instantiate<tf2_msgs::TFMessage>()) {
        for (const auto& t : msg->transforms) {
          try {
            tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
          } catch (const std::exception& e) {
            std::cerr << "\ntrav_dataset: " << name << ": bad transform on " << m.getTopic() << " at t = "
                      << t.header.stamp.toSec() << ": " << e.what() << "\n";
          }
        }
      }
    } else if (m.getTopic() == imu_topic) {
      if (auto msg = m.instantiate<sensor_msgs::Imu>()) {
        const double t = msg->header.stamp.toSec();
        imu_watch.check(t);
        if (raw_imu.empty()) imu_frame = msg->header.frame_id;
        raw_imu.push_back(rawImu(*msg));
        ++r.imu;
      }
    } else if (auto msg = m.instantiate<nav_msgs::Odometry>()) {
      const double t = msg->header.stamp.toSec();
      odom_watch.check(t);
      Eigen::Isometry3d pose;
      tf2::fromMsg(msg->pose.pose, pose);
      builder.addOdometry({t, pose, std::hypot(msg->twist.twist.linear.x, msg->twist.twist.linear.y),
                           msg->twist.twist.angular.z});
      ++r.odom;
    }
  }
  addImuSamples(raw_imu, imu_frame, name, tf, opt, builder);
  r.imu_gaps = imu_watch.gaps;
  r.odom_gaps = odom_watch.gaps;
  // Pass 2: clouds, placed through tf.
  rosbag::View pass2(bag, rosbag::TopicQuery(cloud_topic));
  i = 0;
  const std::size_t n2 = pass2.size();
  for (const rosbag::MessageInstance& m : pass2) {
    progress(name, i++, n2, "clouds     ");
    auto msg = m.instantiate<sensor_msgs::PointCloud2>();
    if (!msg) continue;
    ros_glue::ConvertedCloud c;
    try {
      c = ros_glue::fromPointCloud2(*msg, label_map);
    } catch (const std::exception& e) {
      std::cerr << "\ntrav_dataset: " << name << ": malformed cloud on " << cloud_topic << " at t = "
                << msg->header.stamp.toSec() << ": " << e.what() << " (skipped)\n";
      continue;
    }
    if (c.unmapped_labels > 0 && r.unmapped_points == 0) {
      std::cerr << "\ntrav_dataset: " << name << ": the label map '" << label_map->name() << "' does not map the ids of "
                << c.unmapped_labels << " points of the cloud at t = " << msg->header.stamp.toSec()
                << " (taken as unknown; the summary counts them all)\n";
    }
    r.unmapped_points += c.unmapped_labels;
    if (!c.has_label) {
      if (r.unlabelled_clouds++ == 0) {
        std::cerr << "\ntrav_dataset: " << name << ": cloud on " << cloud_topic << " at t = " << msg->header.stamp.toSec()
                  << (c.has_rgb ? " has no 'label' field: classes taken from exact display colours only, other points unknown\n"
                                : " has neither a 'label' nor an 'rgb' field: unknown semantics, geometry only\n");
      }
      if (c.has_rgb) labelFromDisplayColours(c.cloud);
    }
    try {
      const auto T = tf.lookupTransform(odom_frame, msg->header.frame_id, msg->header.stamp);
      builder.addCloud(c.cloud, tf2::transformToEigen(T), msg->header.stamp.toSec());
      ++r.clouds;
    } catch (const tf2::TransformException& e) {
      if (r.tf_failures++ < 5) {
        std::cerr << "\ntrav_dataset: " << name << ": no transform " << odom_frame << " <- " << msg->header.frame_id
                  << " for the cloud at t = " << msg->header.stamp.toSec() << ": " << e.what() << " (skipped)\n";
      }
    }
  }
  if (r.clouds == 0 && r.tf_failures > 0) {
    std::cerr << "trav_dataset: " << name << ": none of the " << r.tf_failures << " clouds on " << cloud_topic
              << " could be placed: the bag has no transform from their frame to " << odom_frame
              << " (--odom-frame) on /tf or /tf_static\n";
  }
  builder.endTrajectory();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> bags;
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
    cli::Options opt(static_cast<int>(args.size()), args.data(), 1, kUsage,
                     {"out", "cloud-topic", "imu-topic", "odom-topic", "odom-frame", "sample-period", "sequence-length",
                      "high-cost-below", "reference", "balance", "patch-view", "view-distance", "view-seed",
                      "label-map", "base-frame", "imu-rotation", "hdif-band", "label-window", "vehicle",
                      "unbalanced-out"},
                     {"no-rollover"});
    if (opt.helpRequested()) return 0;
    if (bags.empty()) throw std::invalid_argument("no bag given (see --help)");
    DatasetConfig config;
    config.sample_period = opt.getDouble("sample-period", config.sample_period);
    config.label_window = opt.getDouble("label-window", config.label_window);
    config.sequence_length = static_cast<int>(opt.getInt("sequence-length", config.sequence_length));
    config.patch_view = parsePatchView(opt.get("patch-view", patchViewName(config.patch_view)));
    if (opt.has("view-distance")) {
      const std::string v = opt.get("view-distance", "");
      const auto comma = v.find(',');
      std::size_t used_a = 0, used_b = 0;
      try {
        if (comma == std::string::npos) throw std::invalid_argument("no comma");
        config.view_min_distance = std::stod(v.substr(0, comma), &used_a);
        config.view_max_distance = std::stod(v.substr(comma + 1), &used_b);
      } catch (const std::exception&) {
        throw std::invalid_argument("--view-distance: '" + v + "' is not MIN,MAX in metres");
      }
      if (used_a != comma || used_b != v.size() - comma - 1)
        throw std::invalid_argument("--view-distance: '" + v + "' is not MIN,MAX in metres");
    }
    if (opt.has("hdif-band")) {
      const std::string v = opt.get("hdif-band", "");
      const auto comma = v.find(',');
      try {
        if (comma == std::string::npos) throw std::invalid_argument("no comma");
        config.bandpower.f_min = std::stod(v.substr(0, comma));
        config.bandpower.f_max = std::stod(v.substr(comma + 1));
      } catch (const std::exception&) {
        throw std::invalid_argument("--hdif-band: '" + v + "' is not MIN,MAX in Hz");
      }
    }
    config.view_seed = static_cast<std::uint64_t>(opt.getInt("view-seed", static_cast<long>(config.view_seed)));
    if (!opt.has("no-rollover")) {
      const std::string urdf = opt.get("vehicle", sim::defaultDataDir() + "/urdf/husky_like.urdf");
      config.rollover_stability_angle = staticStabilityAngle(sim::loadVehicleModel(urdf).stability());
      std::fprintf(stderr, "rollover term: static stability angle %.1f deg (%s)\n",
                   *config.rollover_stability_angle * 180.0 / M_PI, urdf.c_str());
    }
    config.validate();
    if (opt.has("reference")) {
      const Dataset ref = readDataset(opt.get("reference", ""));
      config.fixed_calibration = ref.calibration;
      config.fixed_hdif_normalization = ref.hdif_normalization;
      std::fprintf(stderr, "labelling like %s: mu = %.4f, sigma = %.4f, HDIF band power %.4g..%.4g\n",
                   opt.get("reference", "").c_str(), ref.calibration.mu, ref.calibration.sigma,
                   ref.hdif_normalization.min, ref.hdif_normalization.max);
    }
    std::optional<LabelMap> label_map;
    if (opt.has("label-map")) label_map = LabelMap::fromYamlFile(opt.get("label-map", ""));
    DatasetBuilder builder(config);
    std::size_t skipped = 0;
    BagReport total;
    for (std::size_t b = 0; b < bags.size(); ++b) {
      std::fprintf(stderr, "[%zu/%zu] %s\n", b + 1, bags.size(), bags[b].c_str());
      BagReport r;
      try {
        if (!readBag(bags[b], opt, label_map ? &*label_map : nullptr, builder, r)) ++skipped;
      } catch (const rosbag::BagException& e) {
        std::cerr << "trav_dataset: cannot read " << bags[b] << ": " << e.what() << "; skipping this bag\n";
        ++skipped;
      }
      total.tf_failures += r.tf_failures;
      total.unlabelled_clouds += r.unlabelled_clouds;
      total.unmapped_points += r.unmapped_points;
      total.imu_gaps += r.imu_gaps;
      total.odom_gaps += r.odom_gaps;
    }
    Dataset data = builder.finish();
    const double high_below = opt.getDouble("high-cost-below", 0.5);
    std::vector<BalanceReport> balance;
    if (opt.has("unbalanced-out")) writeDataset(data, config, opt.get("unbalanced-out", ""));
    if (opt.has("balance"))
      balance = balanceDataset(data, parseBalance(opt.get("balance", "")), high_below, config.sequence_length);
    const std::string out = opt.get("out", "dataset.safetensors");
    writeDataset(data, config, out);

    std::size_t hist[10] = {}, high = 0;
    for (float l : data.label) {
      ++hist[std::min(9, static_cast<int>(l * 10))];
      high += l < high_below;
    }
    std::printf("trav_dataset: %zu samples, %zu sequences of %d from %zu drives (%zu bags skipped) -> %s\n", data.size(),
                data.sequences.size() / std::max(1, config.sequence_length), config.sequence_length,
                data.trajectory_names.size(), skipped, out.c_str());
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
    std::printf("  label histogram (alpha, 0 = rough .. 1 = smooth):\n");
    for (int b = 0; b < 10; ++b) {
      const int bar = data.size() ? static_cast<int>(50.0 * hist[b] / data.size()) : 0;
      std::printf("    %.1f-%.1f %6zu %s\n", b / 10.0, (b + 1) / 10.0, hist[b], std::string(bar, '#').c_str());
    }
    std::printf("  low:high cost = %.2f:1 (high cost: label < %.2f, %zu samples)\n",
                high ? double(data.size() - high) / high : INFINITY, high_below, high);
    std::printf("  dropped: %zu without a risk label (IMU gap), %zu without a full HDIF window, %zu sparse patches, %zu without an earlier view, %zu out-of-order stamps, %zu by balancing\n",
                data.counts.dropped_no_label, data.counts.dropped_no_hdif, data.counts.dropped_sparse_patch,
                data.counts.dropped_no_view, data.counts.out_of_order, data.counts.dropped_balance);
    if (config.patch_view == PatchView::kFrame && data.size()) {
      std::vector<float> d = data.view_distance;
      std::sort(d.begin(), d.end());
      std::printf("  patch views: one frame each, from %.1f / %.1f / %.1f m away (10th / 50th / 90th percentile)\n",
                  d[d.size() / 10], d[d.size() / 2], d[d.size() * 9 / 10]);
    }
    std::printf("  clouds: %zu placed, %zu without transform, %zu without labels; gaps: %zu IMU, %zu odometry\n",
                data.counts.clouds, total.tf_failures, total.unlabelled_clouds, total.imu_gaps,
                total.odom_gaps);
    for (std::size_t d = 0; d < data.imu_rate.size() && d < data.trajectory_names.size(); ++d) {
      const double rate = data.imu_rate[d];
      std::printf("  IMU rate %s: %.1f Hz, risk label over %.3f s = %zu samples\n", data.trajectory_names[d].c_str(), rate,
                  config.label_window, rate > 0.0 ? labelWindowSamples(config.label_window, rate) : std::size_t{0});
    }
    if (label_map) {
      std::printf("  label map '%s': %zu ids mapped; %zu points carried an id it does not map (taken as unknown)\n",
                  label_map->name().c_str(), label_map->size(), total.unmapped_points);
    }
    std::printf("%s\n", countsJson(data.counts).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "trav_dataset: " << e.what() << "\n";
    return 2;
  }
}
