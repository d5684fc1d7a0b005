// trav_dataset: rosbags of drives → the training data set (launch_docs/method.md §3–§7). One bag is one drive.
// Reading the bags is ros_adapter::readDrives (trav_costmap/ros/bag_drives.hpp), the summary's text
// dataset/summary.hpp's and ros_adapter::readingSummary; this program parses the options, writes the
// data set and prints the summary.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "cli.hpp"
#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/core/rollover_risk.hpp"
#include "trav_costmap/dataset/dataset_builder.hpp"
#include "trav_costmap/dataset/dataset_io.hpp"
#include "trav_costmap/dataset/semantics.hpp"
#include "trav_costmap/dataset/summary.hpp"
#include "trav_costmap/ros/bag_drives.hpp"
#include "trav_costmap/seg/frame_segmenter.hpp"
#include "trav_costmap/sim/sim_config.hpp"
#include "trav_costmap/sim/vehicle_model.hpp"

using namespace trav_costmap;
using ros_adapter::BagReading;
using ros_adapter::BagReport;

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

ros_adapter::BagTopics topicsFrom(const cli::Options& opt) {
  ros_adapter::BagTopics t;
  t.cloud = opt.get("cloud-topic", t.cloud);
  t.imu = opt.get("imu-topic", t.imu);
  t.odom = opt.get("odom-topic", t.odom);
  t.odom_frame = opt.get("odom-frame", t.odom_frame);
  t.rgb = opt.get("rgb-topic", t.rgb);
  t.depth = opt.get("depth-topic", t.depth);
  t.info = opt.get("camera-info-topic", t.info);
  t.truth_image = opt.get("truth-image-topic", t.truth_image);
  t.reference = opt.has("wheel-odom-topic") ? opt.get("wheel-odom-topic", "") : opt.get("reference-topic", t.reference);
  return t;
}

// The segmenter drives' settings (--semantics segmenter or mix).
ros_adapter::SegmenterSettings segmenterSettings(const cli::Options& opt) {
  ros_adapter::SegmenterSettings s;
  s.weights = opt.get("segmenter-weights", sim::defaultDataDir() + "/weights/fastscnn.safetensors");
  s.threads = static_cast<int>(opt.getInt("segmenter-threads", 1));
  if (s.threads < 1) throw std::invalid_argument("--segmenter-threads must be at least 1, got " + std::to_string(s.threads));
  s.principal_point_offset = opt.getDouble("principal-point-offset", 0.0);
  if (!std::isfinite(s.principal_point_offset)) throw std::invalid_argument("--principal-point-offset must be finite");
  return s;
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
    std::tie(config.view_min_distance, config.view_max_distance) = cli::parsePair(opt.get("view-distance", ""), "view-distance", "metres");
  if (opt.has("hdif-band"))
    std::tie(config.bandpower.f_min, config.bandpower.f_max) = cli::parsePair(opt.get("hdif-band", ""), "hdif-band", "Hz");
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

// How the bags are read: the options, in the order they are checked. A bad segmenter weights file
// stops here, before any bag is read.
BagReading bagReading(const cli::Options& opt, std::optional<LabelMap>& label_map) {
  BagReading how;
  how.jobs = jobCount(opt);
  how.config = datasetConfig(opt);
  if (opt.has("label-map")) label_map = LabelMap::fromYamlFile(opt.get("label-map", ""));
  how.label_map = label_map ? &*label_map : nullptr;
  how.semantics = parseSemanticsChoice(opt.get("semantics", "truth"));
  if (needsSegmenter(how.semantics)) {
    how.segmenter = segmenterSettings(opt);
    seg::FrameSegmenter check(how.segmenter.weights);
  }
  how.topics = topicsFrom(opt);
  how.base_frame = opt.get("base-frame", how.base_frame);
  if (opt.has("imu-rotation")) how.imu_rotation = opt.get("imu-rotation", "");
  return how;
}

// Splits the command line into options (for cli::Options) and bag paths.
const std::vector<std::string> kFlags = {"no-rollover", "no-traction"};

// Options with their values, and the bags (every other argument). A flag takes no value, so a bag
// or an option may follow it.
std::vector<char*> optionArguments(int argc, char** argv, std::vector<std::string>& bags) {
  std::vector<char*> args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) == 0 && a != "--help") {
      args.push_back(argv[i]);
      const bool flag = std::find(kFlags.begin(), kFlags.end(), a.substr(2)) != kFlags.end();
      if (!flag && i + 1 < argc) args.push_back(argv[++i]);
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
                           kFlags);
    if (opt.helpRequested()) return 0;
    if (bags.empty()) throw std::invalid_argument("no bag given (see --help)");
    std::optional<LabelMap> label_map;
    const BagReading how = bagReading(opt, label_map);
    const DatasetConfig& config = how.config;
    const SemanticsChoice semantics = how.semantics;
    std::size_t skipped = 0;
    DatasetBuilder builder(config);
    const BagReport total = ros_adapter::readDrives(bags, how, builder, skipped);
    if (skipped == bags.size()) {
      throw std::invalid_argument(bags.size() == 1 ? "the bag could not be used (the reason is above): no data set written"
                                                   : "none of the " + std::to_string(bags.size()) +
                                                         " bags could be used (the reasons are above): no data set written");
    }
    Dataset data = builder.finish();
    if (needsSegmenter(semantics)) data.segmenter = how.segmenter.weights;
    const double high_below = opt.getDouble("high-cost-below", 0.5);
    std::vector<BalanceReport> balance;
    if (opt.has("unbalanced-out")) writeDataset(data, config, opt.get("unbalanced-out", ""));
    if (opt.has("balance"))
      balance = balanceDataset(data, parseBalanceRules(opt.get("balance", "")), high_below, config.sequence_length);
    const std::string out = opt.get("out", "dataset.safetensors");
    writeDataset(data, config, out);
    std::printf("trav_dataset: %zu samples, %zu sequences of %d from %zu drives (%zu bags skipped) -> %s\n", data.size(),
                data.sequences.size() / std::max(1, config.sequence_length), config.sequence_length,
                data.trajectory_names.size(), skipped, out.c_str());
    std::fputs(semanticsSummary(data, semantics).c_str(), stdout);
    std::fputs(labelSummary(data, high_below, balance, opt.get("reference", "")).c_str(), stdout);
    std::fputs(ros_adapter::readingSummary(data, config, total, how.label_map).c_str(), stdout);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "trav_dataset: " << e.what() << "\n";
    return 2;
  }
}
