// trav_sim: runs a simulator scene along a scripted route and writes a rosbag of what the robot
// sensed; or, with --benchmark, measures the real-time factor; or, with --climb, measures the
// steepest slope the vehicle climbs per ground condition (no ROS needed at run time). The drives,
// measurements and image files are the sim library's (sim/route_drive.hpp, sim/climb.hpp,
// sim/image_files.hpp); this program reads the options and prints.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "trav_costmap/ros/sim_bag_writer.hpp"
#include "trav_costmap/sim/climb.hpp"
#include "trav_costmap/sim/image_files.hpp"
#include "trav_costmap/sim/route.hpp"
#include "trav_costmap/sim/route_drive.hpp"
#include "trav_costmap/sim/simulator.hpp"

using namespace trav_costmap;
using namespace trav_costmap::sim;

namespace {

const char* kUsage = R"(usage: trav_sim [options]

Runs an off-road scene of the Bullet simulator with the Husky-like vehicle following a scripted route
(pure pursuit) and records camera (RGB, depth, semantic images, semantic point cloud), IMU, odometry,
/tf and events into a rosbag (no ROS master needed). See launch_docs/simulator.md.

options:
  --scene NAME       scene preset: forest or hill (default: forest)
  --seed N           world and sensor-noise seed (default: 1)
  --override FILE    YAML file applied over the preset (any parameter)
  --route NAME       route of the preset (default: trail); --list-routes shows them
  --duration S       simulated seconds at most (default: 60; stops earlier at the route's end)
  --vary-speed LO:HI training drives: instead of the route's one speed, a new cruise speed drawn
                     uniformly from [LO, HI] m/s every 2-6 s (HI at most the vehicle's max_speed),
                     and sharp turns (see --sharp-turns); seeded by --seed and the route's name
  --sharp-turns N    with --vary-speed: sharp turns per minute on average (default: 6; 0: none), each
                     a 0.3-0.6 s yaw-rate pulse of 1-2 rad/s (clamped to max_yaw_rate), either side
  --out BAG          output bag (default: trav_sim.bag)
  --width W          camera width [px] (default: from the preset, 640)
  --height H         camera height [px] (default: from the preset, 480)
  --camera-rate HZ   camera frame rate [Hz] (default: 10)
  --threads N        camera rendering threads (default: 1; output is identical for any N)
  --no-images        do not record images (point cloud, IMU, odometry and tf only)
  --image-dir DIR    also write every camera frame as DIR/<prefix>_<frame>_rgb.png (8-bit RGB) and
                     DIR/<prefix>_<frame>_label.png (8-bit class ids): the segmentation training data
                     (training/train_segmentation.py); <prefix> is --image-prefix
  --image-prefix P   file name prefix of --image-dir (default: <scene>_s<seed>_<route>)
  --no-bag           write no bag (with --image-dir: images only)
  --data-dir DIR     folder with urdf/ and config/ (default: the source tree's)
  --list-routes      print the preset's routes and exit
  --ground-truth P   also write the world's 0.1 m ground truth: P_label.png (class ids, 8 bit),
                     P_traversable.png (255 traversable, 0 trunk/bush/rock/fallen trunk) and
                     P_semantic.png (class colours); image row 0 is the map's south edge (y min),
                     column 0 its west edge (x min)
  --benchmark        measure real-time factors (forest, route loop, camera 10 Hz at 640x480 and
                     320x240, physics and IMU 200 Hz, one thread) and print one JSON line;
                     --override applies (e.g. camera: {shadows: false})
  --bench-seconds S  simulated seconds per benchmark run (default: 20)
  --climb            measure the steepest slope the scene's vehicle climbs straight uphill, per
                     ground condition and speed (sim::measureClimbLimit: an inclined plane, bisection
                     on its slope), and print one JSON object; uses --scene, --seed, --override
  --climb-speeds L   with --climb: commanded speeds [m/s], comma-separated (default: 0.5,0.8,1.0)
  --climb-conditions L  with --climb: bare, high_grass or both, comma-separated (default: both)
  --climb-slopes L   with --climb: also drive these slopes [deg] (comma-separated) and print their
                     speed and slip
  --climb-tolerance D  with --climb: bisection step [deg] (default: 0.25)
  --climb-min-speed F  with --climb: progress = mean ground speed >= F x commanded (default: 0.25)
  --help             this text
)";

/// One benchmark run with its line on standard error; returns its real-time factor.
double benchmark(const std::string& data_dir, const std::string& override_file, int width, int height, double seconds) {
  const BenchmarkRun r = runBenchmark(benchmarkConfig(override_file, data_dir, width, height), seconds);
  std::fprintf(stderr, "trav_sim: benchmark %dx%d: %.1f s simulated in %.2f s wall, %llu frames, %.0f points/frame\n",
               width, height, r.sim_seconds, r.wall_seconds, static_cast<unsigned long long>(r.frames),
               r.pointsPerFrame());
  return r.realTimeFactor();
}

/// --benchmark: both camera sizes, one JSON line.
void printBenchmark(const cli::Options& opt, const std::string& data_dir) {
  const double secs = opt.getDouble("bench-seconds", 20.0);
  if (!(secs > 0)) throw std::invalid_argument("--bench-seconds must be > 0");
  const std::string override_file = opt.get("override", "");
  const double rtf640 = benchmark(data_dir, override_file, 640, 480, secs);
  const double rtf320 = benchmark(data_dir, override_file, 320, 240, secs);
  std::printf("{\"realtime_factor_640x480\": %.3f, \"realtime_factor_320x240\": %.3f, \"scene\": \"forest\", "
              "\"route\": \"loop\", \"sim_seconds\": %.1f, \"camera_hz\": 10, \"physics_hz\": 200, \"threads\": 1}\n",
              rtf640, rtf320, secs);
}

/// --vary-speed / --sharp-turns, or nothing when --vary-speed is not given.
std::optional<DriveVariation> driveVariation(const cli::Options& opt, const SimConfig& c, const std::string& route) {
  if (!opt.has("vary-speed")) {
    if (opt.has("sharp-turns")) throw std::invalid_argument("--sharp-turns needs --vary-speed");
    return std::nullopt;
  }
  DriveVariationConfig v = parseSpeedRange(opt.get("vary-speed", ""), c.vehicle.max_speed);
  v.turns_per_minute = opt.getDouble("sharp-turns", v.turns_per_minute);
  if (!(v.turns_per_minute >= 0)) throw std::invalid_argument("--sharp-turns must be >= 0");
  return DriveVariation(v, driveVariationSeed(c.seed, route));
}

/// Reads --climb's options and checks every one, so that a bad one stops before any output.
ClimbSurvey climbSurvey(const cli::Options& opt) {
  ClimbSurvey q;
  q.options.tolerance_deg = opt.getDouble("climb-tolerance", q.options.tolerance_deg);
  q.options.min_speed_fraction = opt.getDouble("climb-min-speed", q.options.min_speed_fraction);
  q.speeds = cli::parseNumberList(opt.get("climb-speeds", "0.5,0.8,1.0"), "climb-speeds");
  if (opt.has("climb-slopes")) q.slopes = cli::parseNumberList(opt.get("climb-slopes", ""), "climb-slopes");
  q.conditions = parseGroundConditions(opt.get("climb-conditions", "bare,high_grass"));
  for (const double s : q.slopes)  // the library's own check does not name the option
    if (!(s >= 0.0 && s <= 80.0)) throw std::invalid_argument("--climb-slopes: each slope must be in [0, 80] deg");
  q.validate();
  return q;
}

void printSlopeRun(const SlopeRun& r) {
  std::printf("{\"slope_deg\": %.3f, \"mean_speed\": %.4f, \"slowest_speed\": %.4f, \"slip\": %.4f, \"progress\": %s}",
              r.slope_deg, r.mean_speed, r.slowest_speed, r.slip, r.progress ? "true" : "false");
}

/// --climb: the measured climbing limits of the scene's vehicle, one JSON object; each limit is
/// printed as soon as it is measured.
void printClimbLimits(const cli::Options& opt, const SimConfig& c, long seed) {
  const ClimbSurvey q = climbSurvey(opt);
  const auto t0 = std::chrono::steady_clock::now();
  std::printf("{\"scene\": \"%s\", \"seed\": %ld, \"friction_long\": %.3f, \"motor_force\": %.1f, "
              "\"grass_drag\": %.1f, \"grass_drag_const\": %.1f, \"tolerance_deg\": %.3f, \"min_speed_fraction\": %.3f, "
              "\"window_s\": %.1f, \"limits\": [",
              c.preset.c_str(), seed, c.vehicle.friction_long, c.vehicle.motor_force, c.vehicle.grass_drag,
              c.vehicle.grass_drag_const, q.options.tolerance_deg, q.options.min_speed_fraction, q.options.window_s);
  bool first = true;
  measureClimbSurvey(c, q, [&](const ClimbLimit& l) {
    std::printf("%s\n  {\"condition\": \"%s\", \"speed\": %.3f, \"limit_deg\": %.3f, \"failed_deg\": %.3f, "
                "\"reached_max\": %s, \"slopes\": [",
                first ? "" : ",", groundConditionName(l.condition).c_str(), l.speed, l.limit_deg, l.failed_deg,
                l.reached_max ? "true" : "false");
    first = false;
    for (std::size_t k = 0; k < l.runs.size(); ++k) {
      std::printf(k ? ",\n    " : "\n    ");
      printSlopeRun(l.runs[k]);
    }
    std::printf("]}");
  });
  std::printf("\n]}\n");
  std::fprintf(stderr, "trav_sim: climb limits measured in %.2f s\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

void printRoutes(const SimConfig& c) {
  for (const auto& [name, r] : c.routes)
    std::printf("%s: %s, %.2f m/s\n", name.c_str(),
                r.follow_trail ? "follows the trail" : (std::to_string(r.waypoints.size()) + " waypoints").c_str(),
                r.speed);
}

/// --width, --height, --camera-rate, --threads over the preset's camera; validates the config.
void applyCameraOptions(const cli::Options& opt, SimConfig& c) {
  c.camera.width = int(opt.getInt("width", c.camera.width));
  c.camera.height = int(opt.getInt("height", c.camera.height));
  c.camera.rate = opt.getDouble("camera-rate", c.camera.rate);
  c.camera.threads = int(opt.getInt("threads", c.camera.threads));
  c.validate();
}

/// --ground-truth: the world's 0.1 m label, traversable and semantic-colour images.
void writeGroundTruth(const World& world, const std::string& prefix) {
  const GroundTruthGrid g = groundTruthGrid(world, 0.1);
  writeGroundTruthImages(g, prefix);
  std::fprintf(stderr, "trav_sim: ground truth %d x %d cells at 0.1 m -> %s_{label,traversable,semantic}.png\n",
               g.cols, g.rows, prefix.c_str());
}

/// The drive's progress line, rewritten in place on standard error.
void printProgress(const Simulator& sim, const VehicleState& s, double duration, std::chrono::steady_clock::time_point t0) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "\r[%3.0f%%] t=%6.1f s  pos (%6.1f, %6.1f)  frames %5llu  events %zu  %.2fx real time   ",
               100.0 * sim.time() / duration, sim.time(), s.pose.translation().x(), s.pose.translation().y(),
               static_cast<unsigned long long>(sim.cameraFrames()), sim.events().size(),
               wall > 0 ? sim.time() / wall : 0.0);
}

/// Records one drive of scene `c` along --route into the bag and/or --image-dir.
void recordDrive(const cli::Options& opt, const SimConfig& c, long seed) {
  const std::string route_name = opt.get("route", "trail");
  const auto it = c.routes.find(route_name);
  if (it == c.routes.end()) throw std::invalid_argument("scene '" + c.preset + "' has no route '" + route_name + "' (see --list-routes)");
  const double duration = opt.getDouble("duration", 60.0);
  if (!(duration > 0)) throw std::invalid_argument("--duration must be > 0");
  const std::string out = opt.get("out", "trav_sim.bag");

  std::fprintf(stderr, "trav_sim: generating scene '%s' (seed %ld)...\n", c.preset.c_str(), seed);
  Simulator sim(c);
  if (opt.has("ground-truth")) writeGroundTruth(sim.world(), opt.get("ground-truth", ""));
  PurePursuit pp = startOnRoute(sim, it->second);
  std::optional<DriveVariation> variation = driveVariation(opt, c, route_name);
  ros_adapter::SimBagOptions bo;
  bo.images = !opt.has("no-images");
  const std::string image_dir = opt.get("image-dir", "");
  const std::string prefix = opt.get("image-prefix", c.preset + "_s" + std::to_string(seed) + "_" + route_name);
  if (opt.has("no-bag") && image_dir.empty()) throw std::invalid_argument("--no-bag without --image-dir records nothing");
  if (!image_dir.empty()) std::filesystem::create_directories(image_dir);
  std::unique_ptr<ros_adapter::SimBagWriter> bag;
  if (!opt.has("no-bag")) bag = std::make_unique<ros_adapter::SimBagWriter>(out, sim.vehicle(), bo);
  ImagePairSink rec(bag.get(), image_dir, prefix);
  sim.setSink(&rec);
  const std::string& written = bag ? out : image_dir;
  std::fprintf(stderr, "trav_sim: route '%s' (%.1f m), up to %.0f s, writing %s\n", route_name.c_str(), pp.length(),
               duration, written.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  driveRoute(sim, pp, variation ? &*variation : nullptr, duration,
             [&](const VehicleState& s) { printProgress(sim, s, duration, t0); });
  if (bag) bag->close();
  std::fprintf(stderr, "\n");
  for (const auto& e : sim.events()) std::printf("event: %s\n", e.describe().c_str());
  std::printf("trav_sim: %.1f s simulated, route %s, %zu messages, %llu camera frames, %zu image pairs -> %s\n",
              sim.time(), pp.done() ? "completed" : "not completed", bag ? bag->messages() : std::size_t(0),
              static_cast<unsigned long long>(sim.cameraFrames()), rec.images(), written.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  try {
    cli::Options opt(argc, argv, 1, kUsage,
                     {"scene", "seed", "override", "route", "duration", "vary-speed", "sharp-turns", "out", "width", "height", "camera-rate", "threads",
                      "data-dir", "bench-seconds", "ground-truth", "image-dir", "image-prefix", "climb-speeds",
                      "climb-conditions", "climb-slopes", "climb-tolerance", "climb-min-speed"},
                     {"no-images", "list-routes", "benchmark", "no-bag", "climb"});
    if (opt.helpRequested()) return 0;
    const std::string data_dir = opt.get("data-dir", defaultDataDir());
    if (opt.has("benchmark")) {
      printBenchmark(opt, data_dir);
      return 0;
    }
    const long seed = opt.getInt("seed", 1);
    if (seed < 0) throw std::invalid_argument("--seed must be >= 0");
    SimConfig c = loadSimConfig(opt.get("scene", "forest"), std::uint64_t(seed), opt.get("override", ""), data_dir);
    if (opt.has("list-routes")) {
      printRoutes(c);
      return 0;
    }
    if (opt.has("climb")) {
      printClimbLimits(opt, c, seed);
      return 0;
    }
    applyCameraOptions(opt, c);
    recordDrive(opt, c, seed);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "trav_sim: " << e.what() << "\n";
    return 2;
  }
}
