// trav_costmap: the offline runner. `file` computes the costmap of one .pcd / .ply cloud; `bag` of
// every cloud of a rosbag, as traversability_node would publish it (launch_docs/real_robot.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "cli.hpp"
#include "cloud_file.hpp"
#include "offline_runner.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/costmap/cloud_front_end.hpp"
#include "trav_costmap/costmap/label_report.hpp"
#ifdef TRAV_COSTMAP_HAVE_BAG
#include "costmap_bag.hpp"
#endif

using namespace trav_costmap;

namespace {

const char* kShippedWeights = TRAV_SOURCE_DIR "/weights/costnet.safetensors";

const char* kUsage = R"(usage: trav_costmap file CLOUD.pcd|CLOUD.ply|SCAN.bin [options]
       trav_costmap file MAP.ot|MAP.bt --pose X,Y,YAW [options]
       trav_costmap bag IN.bag [options]

Computes traversability costmaps offline, with the pipeline of the layer and traversability_node.

file: one cloud in the robot's gravity-aligned frame (x forward, y left, z up, origin at base_link):
  x, y, z and a `label` field (class ids of the table, or another label set's with --label-map);
  without a label field the classes come from exact display colours where rgb has them, else the
  cloud is geometry only. SCAN.bin: a lidar scan in the KITTI layout (SemanticKITTI, RELLIS-3D:
  float32 x, y, z, intensity), its labels from SCAN.label beside it or in ../labels/ (uint32, the
  semantic id in the lower 16 bits). Writes OUT/costmap.png and OUT/costmap.safetensors: "traversability"
  [rows, cols] float32 (NaN unknown, 0 lethal), "state" [rows, cols] int32 (0 unknown,
  1 traversable, 2 lethal); metadata resolution, origin_x, origin_y, method, v, omega.
  A map file instead of a cloud: an OctoMap (.ot written by SemanticOctoMap, with classes; or any
  .bt, occupancy only, every leaf unknown) in a gravity-aligned map frame; --pose places the robot
  in it and the grid is built from the occupied leaves around it (one point per leaf: the mean of its hits).
bag: every cloud of a PointCloud2 topic (--cloud-topic), placed and levelled through the bag's /tf
  and /tf_static (cloud frame -> --robot-frame -> --odom-frame) with v and omega from the latest
  nav_msgs/Odometry (--odom-topic), as traversability_node computes them. Writes, in OUT:
  costmap_<sec>.<nsec>.png per computed grid (stamp of its cloud), and grids.safetensors:
  "traversability" and "state" [N, rows, cols] as above, "stamp" [N, 2] int32 (sec, nsec),
  "pose" [N, 3] float32 (x, y, yaw of the grid's centre in the odom frame), "velocity" [N, 2]
  float32 (v, omega). --occupancy-bag writes each grid as a nav_msgs/OccupancyGrid (0-100, -1
  unknown) and a trav_costmap/TraversabilityMap, in the odom frame with the cloud's stamp, on the
  node's topics. Needs a build with ROS.

options (both):
  --config FILE          the node's YAML (launch_docs/config/traversability_node.yaml): every pipeline
                         key as traversability_node reads it, unknown keys refused; the options
                         below override it (bag: the topics stay --cloud-topic and --odom-topic)
  --out DIR              output folder (default: trav_costmap_out)
  --method M             network or tns (default: network)
  --weights FILE         network weights (default: the shipped weights/costnet.safetensors)
  --label-map FILE       map the label field's ids onto the class table (config/label_maps/)
  --map-size S           grid edge [m] (default: 10)
  --resolution R         cell size [m] (default: 0.1)
  --window W             slope window edge [m] (default: 0.5)
  --max-height H         points above H [m, robot frame] are dropped (default: 2)
  --threads N            inference threads (default: 2)
  --max-step S           the safety net's highest climbable step [m] (default: 0.13, launch_docs/method.md 8a)
  --column-height H      the safety net's column rule: a stack of points this high above the ground
                         is lethal [m] (default: 0.6; 0: off; launch_docs/method.md 8a)
  --overhang-height H    points more than H above the ground and apart from what stands on it are
                         overhangs the robot passes under, left out of the grid [m] (default: 0.6; 0: none)
  --no-safety-net        the method's prediction without the geometric safety net
  --velocity V,W         v [m/s] and omega [rad/s] (file default: 0.8,0; bag: instead of odometry)
options (file with a map):
  --pose X,Y,YAW         the robot in the map's frame [m, m, rad]; X,Y,Z,YAW to give its height
options (file with a cloud):
  --by-label             also print the costmap per label id of the file (before --label-map, named
                         by the map's `labels`): the cells where that label has most of the points,
                         their share made lethal and their mean t (launch_docs/real_robot.md)
  --save-map MAP.ot      also insert the cloud into a SemanticOctoMap (0.1 m leaves, rays from a
                         sensor 1 m above the cloud frame's origin) and write it: a map that
                         `trav_costmap file MAP.ot --pose 0,0,0` reads back
options (bag):
  --cloud-topic T        sensor_msgs/PointCloud2 topic (default: /camera/depth/points)
  --odom-topic T         nav_msgs/Odometry topic (default: /odom)
  --robot-frame F        the robot's frame (default: base_link)
  --odom-frame F         the gravity-aligned odom frame (default: odom)
  --every N              every Nth cloud of the time range (default: 1)
  --start S, --end S     only clouds from S to E seconds after the bag's first message
  --max-points N         larger clouds are decimated (default: 3000000)
  --no-pictures          no PNGs
  --occupancy-bag FILE   also write the grids as a bag
  --occupancy-topic T    its OccupancyGrid topic (default: /traversability_node/traversability)
  --grid-topic T         its TraversabilityMap topic (default: /traversability_node/grid)
  --lethal-threshold X   OccupancyGrid: traversability below X is 100 (default: 0, off)
  --help                 this text

exit status:
  0  a costmap was written (file), or at least one cloud gave a grid (bag)
  1  the input was read but gave no costmap: a cloud without one finite point, or whose points all
     lie outside the grid or above --max-height (file: no picture is written); a bag without a
     usable cloud. A sentence on stderr says which
  2  an error: a bad option, or an input that is missing, empty, not a point cloud or truncated,
     named with what is wrong
)";

bool isMapFile(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".ot" || ext == ".bt";
}

/// --pose X,Y,YAW or X,Y,Z,YAW: the levelled robot frame in the map frame.
Eigen::Isometry3d parsePose(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    try {
      v.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v.back()))
      throw std::invalid_argument("--pose: '" + text + "' is not X,Y,YAW or X,Y,Z,YAW (finite numbers)");
  }
  if (v.size() != 3 && v.size() != 4)
    throw std::invalid_argument("--pose: '" + text + "' is not X,Y,YAW or X,Y,Z,YAW");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v.size() == 4 ? v[2] : 0.0);
  pose.linear() = Eigen::AngleAxisd(v.back(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

/// The local cloud of a robot at --pose in an OctoMap file.
SemanticCloud loadMapCloud(const std::string& path, const cli::Options& opt, const GridGeometry& g) {
  if (!opt.has("pose")) throw std::invalid_argument(path + " is a map: give the robot's place with --pose X,Y,YAW");
  const SemanticOctoMap map = SemanticOctoMap::read(path);
  SemanticCloud cloud = map.localCloud(parsePose(opt.get("pose", "")), gridHalfExtent(g));
  std::fprintf(stderr, "trav_costmap: %s: %zu occupied leaves of %.2f m, %zu around the robot\n", path.c_str(),
               map.numOccupiedLeaves(), map.config().resolution, cloud.size());
  return cloud;
}

/// --save-map: the cloud (robot frame) as a map seen from 1 m above the robot.
void saveMap(const SemanticCloud& cloud, const std::string& path) {
  if (isMapFile(path) == false || std::filesystem::path(path).extension() != ".ot")
    throw std::invalid_argument("--save-map: '" + path + "' must end in .ot (the format that keeps the classes)");
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  SemanticOctoMap map;
  const OctoMapInsertStats stats = map.insertCloud(cloud, Eigen::Vector3d(0.0, 0.0, 1.0));
  map.write(path);
  std::printf("trav_costmap: map %s: %zu points inserted, %zu occupied leaves\n", path.c_str(), stats.inserted,
              map.numOccupiedLeaves());
}

/// Exit status 1 with the reason a cloud of `points` points gave no costmap (see the usage's exit
/// status).
int reportNoCostmap(const std::string& path, CloudOutcome outcome, std::size_t points, const GridStats& stats,
                    const std::string& error) {
  std::fprintf(stderr, "trav_costmap: %s: no costmap: ", path.c_str());
  if (outcome == CloudOutcome::kNoFinitePoints) {
    if (points == 0) std::fprintf(stderr, "the cloud has no points\n");
    else std::fprintf(stderr, "none of its %zu points has finite x, y and z (all NaN or infinite)\n", points);
  } else if (outcome == CloudOutcome::kNothingObserved) {
    std::fprintf(stderr,
                 "none of its %zu points lies on the grid (%zu not finite, %zu above --max-height, %zu outside "
                 "the grid around the robot); is the cloud in the robot's frame (x forward, z up)?\n",
                 stats.input_points, stats.dropped_nonfinite, stats.dropped_too_high, stats.dropped_outside);
  } else {
    std::fprintf(stderr, "%s\n", error.c_str());
  }
  return 1;
}

// The cloud or the map's local cloud, with whether it carries classes (an .ot map and a cloud with a
// label field do; a .bt map has occupancy only).
tools::LoadedCloud loadInput(const std::string& path, const cli::Options& opt, const CostmapConfig& config) {
  if (!isMapFile(path)) return tools::loadLabelledCloud(path, config.label_map.get(), "trav_costmap");
  tools::LoadedCloud loaded;
  loaded.cloud = loadMapCloud(path, opt, config.pipeline.geometry);
  loaded.has_label = std::filesystem::path(path).extension() == ".ot";
  return loaded;
}

/// --by-label: the costmap per label id of the file, before any label map (named by its labels).
void printByLabel(const std::string& path, const TraversabilityGrid& costmap, const CostmapConfig& config) {
  if (isMapFile(path)) throw std::invalid_argument("--by-label needs a cloud file with a label field, not a map");
  const tools::LoadedCloud raw = tools::loadCloudFile(path);
  if (!raw.has_label) throw std::invalid_argument("--by-label: " + path + " has no label field");
  std::printf("  by the file's labels (cells where a label has most of the points below --max-height):\n"
              "  %6s  %-14s %7s %7s %9s %7s\n", "label", "name", "cells", "known", "lethal %", "mean t");
  for (const LabelCells& c : costmapByLabel(raw.cloud, costmap, 1, config.pipeline.features.max_height)) {
    const std::string name = config.label_map ? config.label_map->labelName(c.label) : (c.label < kNumSemanticClasses ? std::string(kSemanticClasses[c.label].name) : std::string());
    std::printf("  %6u  %-14s %7zu %7zu %9.1f %7.3f\n", c.label, name.empty() ? "-" : name.c_str(), c.cells, c.known,
                100.0 * c.lethalShare(), c.mean_t);
  }
}

int runFile(const std::string& path, const cli::Options& opt) {
  CostmapConfig config = tools::offlineConfig(opt, kShippedWeights);
  // One point per leaf stands for every hit of the leaf: the net judges cells from one point on.
  if (isMapFile(path)) useMapCloud(config.pipeline.safety_net);
  const Velocity velocity = opt.has("velocity") ? tools::parseVelocity(opt.get("velocity", ""), "--velocity")
                                                : Velocity{0.8, 0.0};
  if (opt.has("pose") && !isMapFile(path)) throw std::invalid_argument("--pose needs a map file (.ot or .bt)");
  if (opt.has("save-map") && isMapFile(path)) throw std::invalid_argument("--save-map needs a cloud file, not a map");
  tools::LoadedCloud loaded = loadInput(path, opt, config);
  if (opt.has("save-map")) saveMap(loaded.cloud, opt.get("save-map", ""));
  // The node's front end, in the robot's frame: the loader has already given the classes.
  CloudFrontEnd front_end(config);
  const std::size_t points = loaded.cloud.size();
  std::string error;
  const CloudOutcome outcome = front_end.process(std::move(loaded.cloud), CloudFields{loaded.has_label, false, 0},
                                                 CloudPoses{}, velocity, path, error);
  const std::string warning = front_end.takeOneTimeWarning();
  if (!warning.empty()) std::fprintf(stderr, "trav_costmap: %s\n", warning.c_str());
  if (outcome != CloudOutcome::kPredicted) return reportNoCostmap(path, outcome, points, front_end.gridStats(), error);
  const TraversabilityGrid& costmap = front_end.result();
  const std::filesystem::path out = opt.get("out", "trav_costmap_out");
  std::filesystem::create_directories(out);
  CostmapImageConfig image;
  image.title = config.method.method + ": red 0 .. purple 1, black lethal, grey unknown";
  writeTraversabilityPng(costmap, (out / "costmap.png").string(), image);
  tools::writeCostmapFile(costmap, config.method.method, velocity, (out / "costmap.safetensors").string());
  std::printf("trav_costmap: costmap by '%s' at v = %.2f m/s, omega = %.2f rad/s in %.1f ms\n",
              config.method.method.c_str(), velocity.v, velocity.omega, front_end.times().total());
  std::printf("  cells: %zu known, %zu lethal of %zu; points: %zu used\n", costmap.numKnown(), costmap.numLethal(),
              costmap.numCells(), front_end.gridStats().used_points);
  std::printf("  picture: %s\n  grid: %s\n", (out / "costmap.png").c_str(), (out / "costmap.safetensors").c_str());
  if (opt.has("by-label")) printByLabel(path, costmap, config);
  return 0;
}

int runBag(const std::string& path, const cli::Options& opt) {
#ifdef TRAV_COSTMAP_HAVE_BAG
  return tools::runCostmapBag(path, opt, tools::offlineConfig(opt, kShippedWeights));
#else
  (void)opt;
  throw std::invalid_argument("bag " + path + ": this build has no ROS; the bag mode needs rosbag (a build with "
                              "catkin and the ROS packages, scripts/setup.sh)");
#endif
}

std::vector<std::string> optionNames() {
  std::vector<std::string> names = tools::offlineConfigOptions();
  for (const char* n : {"out", "velocity", "cloud-topic", "odom-topic", "robot-frame", "odom-frame", "every", "start",
                        "end", "occupancy-bag", "occupancy-topic", "grid-topic", "max-points", "pose", "save-map"})
    names.emplace_back(n);
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // keeps the summary in order with the progress on stderr
  try {
    const std::string command = argc > 1 ? argv[1] : "";
    if (command.empty() || command == "--help" || command == "-h") {
      std::cout << kUsage;
      return command.empty() ? 2 : 0;
    }
    if (command != "file" && command != "bag")
      throw std::invalid_argument("unknown subcommand '" + command + "' (file or bag; see --help)");
    const bool has_input = argc > 2 && std::string(argv[2]).rfind("--", 0) != 0;
    const cli::Options opt(argc, argv, has_input ? 3 : 2, kUsage, optionNames(), {"no-pictures", "no-safety-net", "by-label"});
    if (opt.helpRequested()) return 0;
    if (!has_input)
      throw std::invalid_argument(command + " needs its input: trav_costmap " + command +
                                  (command == "file" ? " CLOUD.pcd|MAP.ot" : " IN.bag") + " [options]");
    return command == "file" ? runFile(argv[2], opt) : runBag(argv[2], opt);
  } catch (const std::exception& e) {
    std::cerr << "trav_costmap: " << e.what() << "\n";
    return 2;
  }
}
