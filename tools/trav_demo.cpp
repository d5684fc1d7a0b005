// trav_demo: the quick-start's main job. By default drives the Husky-like vehicle a few seconds along
// the trail of the simulator's forest scene, takes one RGB-D frame, writes a PNG of what the camera
// saw (RGB, depth, semantic) and of the grid computed from its semantic point cloud, and prints a
// summary. --source synthetic uses the embedded synthetic off-road cloud instead (no simulator);
// --source file runs on a .pcd / .ply cloud (as `trav_costmap file` does; trav_costmap also runs bags).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cloud_file.hpp"
#include "offline_runner.hpp"
#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/costmap/methods.hpp"
#include "trav_costmap/costmap/safety_net.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"
#include "trav_costmap/core/grid_features.hpp"
#include "trav_costmap/core/pose.hpp"
#include "trav_costmap/core/grid_image.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/core/synthetic_scene.hpp"
#include "trav_costmap/sim/route.hpp"
#include "trav_costmap/sim/simulator.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

using namespace trav_costmap;

namespace {

const char* kShippedWeights = TRAV_SOURCE_DIR "/weights/costnet.safetensors";

const char* kUsage = R"(usage: trav_demo [options]

Runs trav_costmap's pipeline on the embedded default input and shows the result.
Default (--source sim): the simulator's forest scene; the vehicle drives a few seconds along the
trail, then one RGB-D frame is taken; camera.png shows its RGB, depth and semantic images, and its
semantic point cloud (levelled by the robot's roll and pitch) becomes the 0.1 m grid, whose layers
are written to grid_features.png.
--source synthetic: a synthetic 10 m x 10 m off-road point cloud (rolling ground, trail, ramp, step,
rock, trunk, bush, high grass, stones) becomes the grid instead.
--source file --cloud F.pcd (or .ply): your own cloud, in the robot's gravity-aligned frame (x
forward, y left, z up, origin at base_link); x, y, z and a `label` field (class ids of the table, or
another label set's with --label-map); without a label field the classes come from exact display
colours where rgb has them, else the cloud is geometry only (launch_docs/real_robot.md;
`trav_costmap file` gives the same costmap, `trav_costmap bag` one per cloud of a rosbag).
Every source also writes the costmap as costmap.png and as costmap.safetensors (tensors
"traversability" [rows, cols] float32, NaN unknown, 0 lethal, and "state" [rows, cols] int32:
0 unknown, 1 traversable, 2 lethal; metadata: resolution, origin_x, origin_y, method, v, omega).

options:
  --out DIR        output folder (default: trav_demo_out)
  --source S       sim, synthetic or file (default: sim)
  --cloud FILE     --source file: the .pcd or .ply cloud
  --label-map FILE --source file: map the label field's ids onto the class table (config/label_maps/)
  --velocity V,W   --source file: the robot's v [m/s] and omega [rad/s] (default: 0.8,0)
  --save-cloud F   also write the input cloud (robot frame) as F (.pcd or .ply)
  --scene NAME     simulator scene: forest or hill (default: forest)
  --drive S        seconds to drive before the frame (default: 4)
  --points N       points in the synthetic cloud (default: 300000)
  --seed N         seed of the scene / synthetic cloud (default: 1)
  --resolution R   grid cell size [m] (default: 0.1)
  --window W       slope window edge [m] (default: 0.5)
  --method M       costmap method: network or tns (default: network)
  --weights FILE   network weights (default: the shipped weights/costnet.safetensors)
  --help           this text
)";

void printLayerRange(const LocalGrid& grid, GridLayer layer, const char* unit) {
  double lo = INFINITY, hi = -INFINITY, sum = 0;
  std::size_t n = 0;
  const float* v = grid.layer(layer);
  for (std::size_t i = 0; i < grid.numCells(); ++i) {
    if (std::isnan(v[i])) continue;
    lo = std::min(lo, double(v[i]));
    hi = std::max(hi, double(v[i]));
    sum += v[i];
    ++n;
  }
  std::printf("  %-12s min %8.4f  mean %8.4f  max %8.4f %s\n", std::string(gridLayerName(layer)).c_str(),
              n ? lo : NAN, n ? sum / n : NAN, n ? hi : NAN, unit);
}

// Depth [m] → a colour picture (near warm, far cool; black where no return).
cv::Mat depthPicture(const sim::CameraFrame& f, double max_range) {
  cv::Mat d(f.height, f.width, CV_8UC1);
  for (int i = 0; i < f.width * f.height; ++i)
    d.data[i] = f.depth[i] > 0 ? std::uint8_t(255 - std::min(254.0, 254.0 * f.depth[i] / max_range)) : 0;
  cv::Mat c;
  cv::applyColorMap(d, c, cv::COLORMAP_JET);
  for (int i = 0; i < f.width * f.height; ++i)
    if (f.depth[i] <= 0) c.at<cv::Vec3b>(i / f.width, i % f.width) = cv::Vec3b(0, 0, 0);
  return c;
}

void writeCameraPng(const sim::CameraFrame& f, double max_range, const std::string& path) {
  cv::Mat rgb(f.height, f.width, CV_8UC3), sem(f.height, f.width, CV_8UC3);
  for (int i = 0; i < f.width * f.height; ++i) {
    rgb.at<cv::Vec3b>(i / f.width, i % f.width) = cv::Vec3b(f.rgb[3 * i + 2], f.rgb[3 * i + 1], f.rgb[3 * i]);
    const auto& c = semanticClass(f.semantic[i]);
    sem.at<cv::Vec3b>(i / f.width, i % f.width) = cv::Vec3b(c.b, c.g, c.r);
  }
  cv::Mat row;
  cv::hconcat(std::vector<cv::Mat>{rgb, depthPicture(f, max_range), sem}, row);
  const int bar = 24;
  cv::Mat out(row.rows + bar, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  row.copyTo(out(cv::Rect(0, bar, row.cols, row.rows)));
  const char* titles[3] = {"RGB", "depth (0 - 8 m)", "semantic"};
  for (int k = 0; k < 3; ++k)
    cv::putText(out, titles[k], cv::Point(k * f.width + 6, 17), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1);
  writePng(out, path, "trav_demo");
}

/// Drives the forest (or hill) scene and returns the levelled cloud of one frame.
SemanticCloud simulatorCloud(const cli::Options& opt, const std::filesystem::path& out, Velocity& velocity) {
  const long seed = opt.getInt("seed", 1);
  if (seed < 0) throw std::invalid_argument("--seed must be >= 0");
  const double drive = opt.getDouble("drive", 4.0);
  if (!(drive >= 0 && drive <= 600)) throw std::invalid_argument("--drive must be in [0, 600] s");
  sim::SimConfig c = sim::loadSimConfig(opt.get("scene", "forest"), std::uint64_t(seed));
  c.camera.enabled = false;  // only the last frame is rendered
  std::printf("trav_demo: simulator scene '%s' (seed %ld), driving %.1f s along the trail...\n", c.preset.c_str(),
              seed, drive);
  sim::Simulator simulator(c);
  const auto& route = c.routes.count("trail") ? c.routes.at("trail") : c.routes.begin()->second;
  const auto wps = sim::routeWaypoints(route, simulator.world(), {c.start_x, c.start_y});
  if (wps.size() >= 2)
    simulator.resetPose(wps[0].x(), wps[0].y(), std::atan2(wps[1].y() - wps[0].y(), wps[1].x() - wps[0].x()));
  sim::PurePursuit pp(wps, route.speed, route.lookahead);
  while (simulator.time() < drive) {
    const auto s = simulator.state();
    const auto [v, w] = pp.command(s.pose.translation().head<2>(), s.yaw);
    simulator.setCommand(v, w);
    simulator.step();
  }
  const sim::VehicleState s = simulator.state();
  velocity.v = std::hypot(s.linear_velocity_body.x(), s.linear_velocity_body.y());
  velocity.omega = s.angular_velocity_body.z();
  sim::CameraFrame frame;
  const auto t0 = std::chrono::steady_clock::now();
  simulator.camera().render(simulator.caster(), simulator.world(), s.pose, simulator.timeNs(), 0, frame);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const std::string png = (out / "camera.png").string();
  writeCameraPng(frame, c.camera.max_range, png);
  std::printf("  robot at (%.2f, %.2f), yaw %.1f deg; %d x %d frame in %.1f ms, %zu points; events: %zu\n",
              s.pose.translation().x(), s.pose.translation().y(), s.yaw * 180 / M_PI, frame.width, frame.height, ms,
              frame.cloud.size(), simulator.events().size());
  std::printf("  picture: %s\n", png.c_str());
  // The grid expects a gravity-aligned robot frame: undo roll and pitch, keep heading.
  const Eigen::Matrix3f level = (levelledPose(s.pose).inverse() * s.pose).linear().cast<float>();
  SemanticCloud cloud = frame.cloud;
  for (auto& p : cloud) {
    const Eigen::Vector3f q = level * Eigen::Vector3f(p.x, p.y, p.z);
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
  }
  return cloud;
}

/// The cloud of --source file, its classes mapped or recovered as the file allows.
SemanticCloud fileCloud(const cli::Options& opt, Velocity& velocity) {
  if (!opt.has("cloud")) throw std::invalid_argument("--source file needs --cloud FILE (.pcd or .ply)");
  std::unique_ptr<LabelMap> map;
  if (opt.has("label-map")) map = std::make_unique<LabelMap>(LabelMap::fromYamlFile(opt.get("label-map", "")));
  SemanticCloud cloud = tools::loadLabelledCloud(opt.get("cloud", ""), map.get(), "trav_demo").cloud;
  if (opt.has("velocity")) velocity = tools::parseVelocity(opt.get("velocity", ""), "--velocity");
  return cloud;
}

SemanticCloud inputCloud(const cli::Options& opt, const std::filesystem::path& out, Velocity& velocity) {
  const std::string source = opt.get("source", "sim");
  if (source == "sim") return simulatorCloud(opt, out, velocity);
  if (source == "file") return fileCloud(opt, velocity);
  if (source != "synthetic")
    throw std::invalid_argument("--source must be 'sim', 'synthetic' or 'file', got '" + source + "'");
  SyntheticSceneConfig scene;
  scene.num_points = static_cast<std::size_t>(std::max(0L, opt.getInt("points", 300000)));
  scene.seed = static_cast<std::uint32_t>(opt.getInt("seed", 1));
  return makeSyntheticScene(scene);
}

/// The grid features of `cloud`, timed; writes their picture to <out>/grid_features.png and prints
/// what became of the points and cells.
GridStats computeGrid(const SemanticCloud& cloud, const GridFeatureConfig& features, const std::filesystem::path& out,
                      LocalGrid& grid) {
  GridFeatureExtractor extractor(grid.geometry(), features);
  const auto t0 = std::chrono::steady_clock::now();
  const GridStats stats = extractor.compute(cloud, grid);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const std::string png = (out / "grid_features.png").string();
  writeFeaturePng(grid, png);
  std::printf("trav_demo: %zu points -> %d x %d grid at %.2f m in %.1f ms\n", cloud.size(), grid.cols(),
              grid.rows(), grid.geometry().resolution, ms);
  std::printf("  points: %zu used, %zu non-finite, %zu above %.1f m, %zu outside the grid\n",
              stats.used_points, stats.dropped_nonfinite, stats.dropped_too_high, features.max_height,
              stats.dropped_outside);
  std::printf("  cells: %zu known of %zu\n", stats.known_cells, grid.numCells());
  printLayerRange(grid, GridLayer::kSlope, "deg");
  printLayerRange(grid, GridLayer::kFlatness, "m");
  printLayerRange(grid, GridLayer::kHeightDiff, "m");
  std::size_t per_class[kNumSemanticClasses] = {};
  const float* sem = grid.layer(GridLayer::kSemantic);
  for (std::size_t i = 0; i < grid.numCells(); ++i)
    if (!std::isnan(sem[i])) ++per_class[static_cast<int>(sem[i])];
  std::printf("  cells per majority class:");
  for (const auto& c : kSemanticClasses)
    if (per_class[c.id]) std::printf(" %s=%zu", std::string(c.name).c_str(), per_class[c.id]);
  std::printf("\n  picture: %s\n", png.c_str());
  return stats;
}

/// The costmap of `grid`: the learned network with the shipped weights (--method, --weights), then the safety net as CostmapPipeline (the node, the layer,
/// trav_costmap) applies it after every method; written to <out>/costmap.png and .safetensors.
void computeCostmap(const cli::Options& opt, const LocalGrid& grid, Velocity velocity, const std::filesystem::path& out) {
  MethodConfig method;
  method.weights_path = opt.get("weights", kShippedWeights);
  method.method = opt.get("method", method.method);
  auto predictor = makeMethod(method);
  TraversabilityGrid costmap(grid.geometry());
  StageTimes times;
  predictor->predict(grid, velocity, costmap, times);
  const SafetyNetConfig safety_net;
  const std::size_t net_cells = safety_net.enabled ? applySafetyNet(grid, safety_net, costmap) : 0;
  double sum = 0;
  std::size_t traversable = 0;
  for (std::size_t i = 0; i < costmap.numCells(); ++i) {
    if (costmap.state(i) != cost::CellState::kTraversable) continue;
    sum += costmap.value(i);
    ++traversable;
  }
  const std::string costmap_png = (out / "costmap.png").string();
  CostmapImageConfig image;
  image.title = method.method + ": red 0 .. purple 1, black lethal, grey unknown";
  writeTraversabilityPng(costmap, costmap_png, image);
  std::printf("trav_demo: costmap by '%s'%s at v = %.2f m/s, omega = %.2f rad/s in %.1f ms\n", method.method.c_str(),
              method.method == "tns" ? " (no trained weights found; --weights FILE to use some)" : "",
              velocity.v, velocity.omega, times.total());
  std::printf("  cells: %zu traversable (mean traversability %.3f), %zu lethal (%zu by the safety net), %zu unknown\n",
              traversable, traversable ? sum / traversable : NAN, costmap.numLethal(), net_cells,
              costmap.numCells() - costmap.numKnown());
  std::printf("  picture: %s\n", costmap_png.c_str());
  const std::string costmap_file = (out / "costmap.safetensors").string();
  tools::writeCostmapFile(costmap, method.method, velocity, costmap_file);
  std::printf("  grid: %s\n", costmap_file.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  try {
    cli::Options opt(argc, argv, 1, kUsage,
                     {"out", "points", "seed", "resolution", "window", "source", "scene", "drive", "method", "weights",
                      "cloud", "label-map", "velocity", "save-cloud"});
    if (opt.helpRequested()) return 0;
    const GridGeometry geometry = GridGeometry::centered(10.0, 10.0, opt.getDouble("resolution", 0.1));
    GridFeatureConfig features;
    features.window_size = opt.getDouble("window", 0.5);
    const std::filesystem::path out = opt.get("out", "trav_demo_out");
    std::filesystem::create_directories(out);

    Velocity velocity{0.8, 0.0};  // the synthetic frame and files: as if driving straight at 0.8 m/s
    const SemanticCloud cloud = inputCloud(opt, out, velocity);
    if (opt.has("save-cloud")) {
      tools::saveCloudFile(opt.get("save-cloud", ""), cloud);
      std::printf("  cloud written to %s\n", opt.get("save-cloud", "").c_str());
    }
    LocalGrid grid(geometry);
    const GridStats stats = computeGrid(cloud, features, out, grid);
    computeCostmap(opt, grid, velocity, out);
    std::printf("%s\n", stats.toJson().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "trav_demo: " << e.what() << "\n";
    return 2;
  }
}
