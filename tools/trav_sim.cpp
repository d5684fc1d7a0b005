// trav_sim: runs a simulator scene along a scripted route and writes a rosbag of what the robot
// sensed; or, with --benchmark, measures the real-time factor; or, with --climb, measures the
// steepest slope the vehicle climbs per ground condition (no ROS needed at run time).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.hpp"
#include "trav_costmap/core/grid_image.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/ros/sim_bag_writer.hpp"
#include "trav_costmap/sim/climb.hpp"
#include "trav_costmap/sim/route.hpp"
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

/// Forwards every stream to the bag (if any) and writes each camera frame's RGB and label images.
struct RecordingSink : SensorSink {
  SensorSink* bag = nullptr;
  std::string image_dir, prefix;
  std::size_t images = 0;
  void onImu(const ImuSample& s) override {
    if (bag) bag->onImu(s);
  }
  void onOdometry(const OdometrySample& s) override {
    if (bag) bag->onOdometry(s);
  }
  void onEvent(const SimEvent& e) override {
    if (bag) bag->onEvent(e);
  }
  void onCamera(const CameraFrame& f) override {
    if (bag) bag->onCamera(f);
    if (image_dir.empty()) return;
    char frame[32];
    std::snprintf(frame, sizeof frame, "_%06llu", static_cast<unsigned long long>(f.index));
    const std::string stem = image_dir + "/" + prefix + frame;
    cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    writePng(bgr, stem + "_rgb.png", "trav_sim");
    writePng(cv::Mat(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.semantic.data())), stem + "_label.png",
             "trav_sim");
    ++images;
  }
};

struct NullSink : SensorSink {
  std::size_t points = 0;
  void onCamera(const CameraFrame& f) override { points += f.cloud.size(); }
};

double runBenchmark(const std::string& data_dir, const std::string& override_file, int width, int height, double seconds) {
  SimConfig c = loadSimConfig("forest", 1, override_file, data_dir);
  c.camera.width = width;
  c.camera.height = height;
  c.camera.rate = 10;
  c.physics_rate = 200;
  c.imu.rate = 200;
  c.validate();
  Simulator sim(c);
  NullSink sink;
  sim.setSink(&sink);
  PurePursuit pp(routeWaypoints(c.routes.at("loop"), sim.world(), {c.start_x, c.start_y}), c.routes.at("loop").speed,
                 c.routes.at("loop").lookahead);
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t end = std::int64_t(seconds * 1e9);
  while (sim.timeNs() < end) {
    const VehicleState s = sim.state();
    const auto [v, w] = pp.command(s.pose.translation().head<2>(), s.yaw);
    sim.setCommand(v, w);
    sim.step();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "trav_sim: benchmark %dx%d: %.1f s simulated in %.2f s wall, %llu frames, %.0f points/frame\n",
               width, height, sim.time(), wall, static_cast<unsigned long long>(sim.cameraFrames()),
               sim.cameraFrames() ? double(sink.points) / double(sim.cameraFrames()) : 0.0);
  return sim.time() / wall;
}

/// FNV-1a of a name, so that each route of a seed gets its own drive variation.
std::uint64_t nameHash(const std::string& name) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : name) h = (h ^ ch) * 1099511628211ull;
  return h;
}

/// --vary-speed / --sharp-turns, or nothing when --vary-speed is not given.
std::optional<DriveVariation> driveVariation(const cli::Options& opt, const SimConfig& c, const std::string& route) {
  if (!opt.has("vary-speed")) {
    if (opt.has("sharp-turns")) throw std::invalid_argument("--sharp-turns needs --vary-speed");
    return std::nullopt;
  }
  const std::string range = opt.get("vary-speed", "");
  const auto colon = range.find(':');
  DriveVariationConfig v;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    v.min_speed = std::stod(range.substr(0, colon));
    v.max_speed = std::stod(range.substr(colon + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument("--vary-speed needs LO:HI in m/s (e.g. 0.2:1.0), got '" + range + "'");
  }
  if (!(v.min_speed > 0) || !(v.max_speed >= v.min_speed) || v.max_speed > c.vehicle.max_speed)
    throw std::invalid_argument("--vary-speed " + range + ": needs 0 < LO <= HI <= vehicle.max_speed (" +
                                std::to_string(c.vehicle.max_speed) + " m/s)");
  v.turns_per_minute = opt.getDouble("sharp-turns", v.turns_per_minute);
  if (!(v.turns_per_minute >= 0)) throw std::invalid_argument("--sharp-turns must be >= 0");
  return DriveVariation(v, c.seed ^ nameHash(route));
}

/// --benchmark: both camera sizes, one JSON line.
void printBenchmark(const cli::Options& opt, const std::string& data_dir) {
  const double secs = opt.getDouble("bench-seconds", 20.0);
  if (!(secs > 0)) throw std::invalid_argument("--bench-seconds must be > 0");
  const std::string override_file = opt.get("override", "");
  const double rtf640 = runBenchmark(data_dir, override_file, 640, 480, secs);
  const double rtf320 = runBenchmark(data_dir, override_file, 320, 240, secs);
  std::printf("{\"realtime_factor_640x480\": %.3f, \"realtime_factor_320x240\": %.3f, \"scene\": \"forest\", "
              "\"route\": \"loop\", \"sim_seconds\": %.1f, \"camera_hz\": 10, \"physics_hz\": 200, \"threads\": 1}\n",
              rtf640, rtf320, secs);
}

std::vector<double> parseNumberList(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v))
      throw std::invalid_argument("--" + option + " needs comma-separated numbers, got '" + text + "'");
    out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

void printSlopeRun(const SlopeRun& r) {
  std::printf("{\"slope_deg\": %.3f, \"mean_speed\": %.4f, \"slowest_speed\": %.4f, \"slip\": %.4f, \"progress\": %s}",
              r.slope_deg, r.mean_speed, r.slowest_speed, r.slip, r.progress ? "true" : "false");
}

/// --climb: the measured climbing limits of the scene's vehicle, one JSON object.
void printClimbLimits(const cli::Options& opt, const SimConfig& c, long seed) {
  ClimbOptions co;
  co.tolerance_deg = opt.getDouble("climb-tolerance", co.tolerance_deg);
  co.min_speed_fraction = opt.getDouble("climb-min-speed", co.min_speed_fraction);
  const std::vector<double> speeds = parseNumberList(opt.get("climb-speeds", "0.5,0.8,1.0"), "climb-speeds");
  const std::vector<double> slopes =
      opt.has("climb-slopes") ? parseNumberList(opt.get("climb-slopes", ""), "climb-slopes") : std::vector<double>{};
  std::vector<GroundCondition> conditions;
  {
    const std::string text = opt.get("climb-conditions", "bare,high_grass");
    std::size_t pos = 0;
    while (pos <= text.size()) {
      const std::size_t comma = std::min(text.find(',', pos), text.size());
      conditions.push_back(parseGroundCondition(text.substr(pos, comma - pos)));
      pos = comma + 1;
    }
  }
  for (const double s : slopes)
    if (!(s >= 0.0 && s <= 80.0)) throw std::invalid_argument("--climb-slopes: each slope must be in [0, 80] deg");
  for (const double v : speeds) {  // every option checked before any output
    ClimbOptions check = co;
    check.speed = v;
    check.validate();
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::printf("{\"scene\": \"%s\", \"seed\": %ld, \"friction_long\": %.3f, \"motor_force\": %.1f, "
              "\"grass_drag\": %.1f, \"grass_drag_const\": %.1f, \"tolerance_deg\": %.3f, \"min_speed_fraction\": %.3f, "
              "\"window_s\": %.1f, \"limits\": [",
              c.preset.c_str(), seed, c.vehicle.friction_long, c.vehicle.motor_force, c.vehicle.grass_drag,
              c.vehicle.grass_drag_const, co.tolerance_deg, co.min_speed_fraction, co.window_s);
  bool first = true;
  for (const GroundCondition g : conditions)
    for (const double v : speeds) {
      co.speed = v;
      const ClimbLimit l = measureClimbLimit(c, g, co);
      std::printf("%s\n  {\"condition\": \"%s\", \"speed\": %.3f, \"limit_deg\": %.3f, \"failed_deg\": %.3f, "
                  "\"reached_max\": %s, \"slopes\": [",
                  first ? "" : ",", groundConditionName(g).c_str(), v, l.limit_deg, l.failed_deg,
                  l.reached_max ? "true" : "false");
      first = false;
      std::vector<SlopeRun> runs = l.runs;
      for (const double s : slopes)
        if (std::none_of(runs.begin(), runs.end(), [&](const SlopeRun& r) { return r.slope_deg == s; }))
          runs.push_back(driveUphill(c, g, s, co));
      std::sort(runs.begin(), runs.end(), [](const SlopeRun& a, const SlopeRun& b) { return a.slope_deg < b.slope_deg; });
      for (std::size_t k = 0; k < runs.size(); ++k) {
        std::printf(k ? ",\n    " : "\n    ");
        printSlopeRun(runs[k]);
      }
      std::printf("]}");
    }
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
  cv::Mat label(g.rows, g.cols, CV_8UC1, const_cast<std::uint8_t*>(g.label.data()));
  cv::Mat trav(g.rows, g.cols, CV_8UC1), sem(g.rows, g.cols, CV_8UC3);
  for (int i = 0; i < g.rows * g.cols; ++i) {
    trav.data[i] = g.traversable[std::size_t(i)] ? 255 : 0;
    const auto& k = semanticClass(g.label[std::size_t(i)]);
    sem.at<cv::Vec3b>(i / g.cols, i % g.cols) = cv::Vec3b(k.b, k.g, k.r);
  }
  for (const auto& [name, img] : {std::pair<std::string, cv::Mat>{"_label.png", label}, {"_traversable.png", trav},
                                   {"_semantic.png", sem}})
    writePng(img, prefix + name, "trav_sim");
  std::fprintf(stderr, "trav_sim: ground truth %d x %d cells at 0.1 m -> %s_{label,traversable,semantic}.png\n",
               g.cols, g.rows, prefix.c_str());
}

/// Places the robot on the route's first waypoint, facing the second; returns its pure-pursuit follower.
PurePursuit startOnRoute(Simulator& sim, const RouteConfig& route, const SimConfig& c) {
  std::vector<Eigen::Vector2d> wps = routeWaypoints(route, sim.world(), {c.start_x, c.start_y});
  if (wps.size() >= 2) {
    const Eigen::Vector2d dir = wps[1] - wps[0];
    sim.resetPose(wps[0].x(), wps[0].y(), std::atan2(dir.y(), dir.x()));
  }
  return PurePursuit(wps, route.speed, route.lookahead, c.vehicle.max_yaw_rate);
}

/// Follows the route until its end, `duration` seconds, or the robot leaves the map, with a
/// progress line every simulated second.
void driveRoute(Simulator& sim, PurePursuit& pp, std::optional<DriveVariation>& variation, double duration) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t end = std::int64_t(duration * 1e9);
  std::int64_t next_report = 0;
  bool left = false;
  while (sim.timeNs() < end && !pp.done() && !left) {
    const VehicleState s = sim.state();
    if (variation) pp.setSpeed(variation->speed(sim.time()));
    const auto [v, w] = pp.command(s.pose.translation().head<2>(), s.yaw);
    // A sharp turn only while driving (not during the follower's turns in place or at the end).
    sim.setCommand(v, w + (variation && v > 0 ? variation->turnRate(sim.time()) : 0.0));
    sim.step();
    left = !sim.events().empty() && sim.events().back().type == EventType::kLeftMap;
    if (sim.timeNs() >= next_report) {
      next_report += 1'000'000'000;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "\r[%3.0f%%] t=%6.1f s  pos (%6.1f, %6.1f)  frames %5llu  events %zu  %.2fx real time   ",
                   100.0 * sim.time() / duration, sim.time(), s.pose.translation().x(), s.pose.translation().y(),
                   static_cast<unsigned long long>(sim.cameraFrames()), sim.events().size(),
                   wall > 0 ? sim.time() / wall : 0.0);
    }
  }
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
  PurePursuit pp = startOnRoute(sim, it->second, c);
  std::optional<DriveVariation> variation = driveVariation(opt, c, route_name);
  ros_adapter::SimBagOptions bo;
  bo.images = !opt.has("no-images");
  RecordingSink rec;
  rec.image_dir = opt.get("image-dir", "");
  rec.prefix = opt.get("image-prefix", c.preset + "_s" + std::to_string(seed) + "_" + route_name);
  if (opt.has("no-bag") && rec.image_dir.empty()) throw std::invalid_argument("--no-bag without --image-dir records nothing");
  if (!rec.image_dir.empty()) std::filesystem::create_directories(rec.image_dir);
  std::unique_ptr<ros_adapter::SimBagWriter> bag;
  if (!opt.has("no-bag")) bag = std::make_unique<ros_adapter::SimBagWriter>(out, sim.vehicle(), bo);
  rec.bag = bag.get();
  sim.setSink(&rec);
  std::fprintf(stderr, "trav_sim: route '%s' (%.1f m), up to %.0f s, writing %s\n", route_name.c_str(), pp.length(),
               duration, bag ? out.c_str() : rec.image_dir.c_str());
  driveRoute(sim, pp, variation, duration);
  if (bag) bag->close();
  std::fprintf(stderr, "\n");
  for (const auto& e : sim.events()) std::printf("event: %s\n", e.describe().c_str());
  std::printf("trav_sim: %.1f s simulated, route %s, %zu messages, %llu camera frames, %zu image pairs -> %s\n",
              sim.time(), pp.done() ? "completed" : "not completed", bag ? bag->messages() : std::size_t(0),
              static_cast<unsigned long long>(sim.cameraFrames()), rec.images, bag ? out.c_str() : rec.image_dir.c_str());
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
