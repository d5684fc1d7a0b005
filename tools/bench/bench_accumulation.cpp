// trav_bench accumulation: what accumulating sparse lidar-like scans in the SemanticOctoMap does to
// the costmap's known-cell fraction and AUC, against the same scans used one at a time.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "../cli.hpp"
#include "bench_registry.hpp"
#include "trav_costmap/core/grid_features.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/core/synthetic_scene.hpp"
#include "trav_costmap/costmap/methods.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/eval/metrics.hpp"

namespace trav_costmap::bench {
namespace {

const char* kUsage = R"(usage: trav_bench accumulation [options]

A robot drives along x through the synthetic scene (core/synthetic_scene.hpp, a fixed 10 m x 10 m
world, dense: --points) to the scene's centre, one frame every --step metres. Each frame is a
lidar-like sparse scan: the scene points whose elevation seen from the sensor lies within
--ring-width degrees of one of --rings rings between -30 and -8 degrees (no occlusion). The costmap
of the last frame (grid centred on the robot at the scene's centre) is computed from the last scan
alone and from the SemanticOctoMap holding every scan, and scored against the dense scene's
majority classes (eval::scoreCostmap: known cells with a ground truth, AUC). Prints one JSON line.

options:
  --method M        tns or network (default: tns)
  --weights FILE    network weights (default: the shipped weights/costnet.safetensors)
  --points N        points of the dense scene (default: 2000000)
  --frames N        frames of the drive (default: 7)
  --step S          distance between frames [m] (default: 0.5)
  --rings N         lidar rings (default: 8)
  --ring-width D    half width of a ring [deg] (default: 0.3)
  --resolution R    OctoMap leaf edge [m] (default: 0.1)
  --sensor-height H sensor above the robot [m] (default: 1.0)
)";

struct SparseConfig {
  int rings = 8;
  double ring_width_deg = 0.3, sensor_height = 1.0;
};

/// The scene points on the rings of a sensor at `sensor` (world frame), in the world frame.
SemanticCloud sparseScan(const SemanticCloud& dense, const Eigen::Vector3d& sensor, const SparseConfig& c) {
  SemanticCloud out;
  for (const auto& p : dense) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const double r = std::hypot(p.x - sensor.x(), p.y - sensor.y());
    const double elevation = std::atan2(p.z - sensor.z(), r) * 180.0 / M_PI;
    for (int k = 0; k < c.rings; ++k) {
      const double ring = -30.0 + 22.0 * k / std::max(1, c.rings - 1);
      if (std::abs(elevation - ring) <= c.ring_width_deg) {
        out.push_back(p);
        break;
      }
    }
  }
  return out;
}

/// 1 / 0 per cell from the dense scene's majority class, 255 where the class has no ground truth.
std::vector<std::uint8_t> groundTruth(const SemanticCloud& dense, const GridGeometry& geometry) {
  GridFeatureExtractor extractor(geometry);
  LocalGrid grid(geometry);
  extractor.compute(dense, grid);
  std::vector<std::uint8_t> truth(grid.numCells(), 255);
  const float* semantic = grid.layer(GridLayer::kSemantic);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (const auto t = groundTruthTraversability(static_cast<std::uint32_t>(semantic[i]))) truth[i] = *t > 0.5f;
  }
  return truth;
}

struct Score {
  double known_fraction = 0.0, auc = 0.0;
  std::size_t scored = 0, points = 0;
};

Score score(const TraversabilityGrid& grid, const std::vector<std::uint8_t>& truth, std::size_t points) {
  std::vector<float> prediction(grid.numCells());
  for (std::size_t i = 0; i < prediction.size(); ++i) prediction[i] = grid.value(i);
  const eval::CostmapScores s = eval::scoreCostmap(prediction, truth);
  return {static_cast<double>(grid.numKnown()) / grid.numCells(), s.auc, s.cells, points};
}

int run(int argc, char** argv, int first) {
  cli::Options opt(argc, argv, first, kUsage,
                   {"method", "weights", "points", "frames", "step", "rings", "ring-width", "resolution",
                    "sensor-height"});
  if (opt.helpRequested()) return 0;
  SyntheticSceneConfig scene;
  scene.num_points = static_cast<std::size_t>(std::max(1L, opt.getInt("points", 2000000)));
  SparseConfig sparse;
  sparse.rings = static_cast<int>(std::max(1L, opt.getInt("rings", 8)));
  sparse.ring_width_deg = opt.getDouble("ring-width", 0.3);
  sparse.sensor_height = opt.getDouble("sensor-height", 1.0);
  const int frames = static_cast<int>(std::max(1L, opt.getInt("frames", 7)));
  const double step = opt.getDouble("step", 0.5);
  MethodConfig method;
  method.method = opt.get("method", "tns");
  method.weights_path = opt.get("weights", TRAV_SOURCE_DIR "/weights/costnet.safetensors");
  SemanticOctoMapConfig octo;
  octo.resolution = opt.getDouble("resolution", 0.1);

  const SemanticCloud dense = makeSyntheticScene(scene);
  const PipelineConfig pipeline_config;
  const std::vector<std::uint8_t> truth = groundTruth(dense, pipeline_config.geometry);
  CostmapPipeline single(pipeline_config, makeMethod(method)), accumulated(pipeline_config, makeMethod(method));
  SemanticOctoMap map(octo);
  const Eigen::Vector3d half(5.0, 5.0, 5.0);
  Score alone, acc;
  for (int f = 0; f < frames; ++f) {
    Eigen::Isometry3d odom_from_robot = Eigen::Isometry3d::Identity();
    odom_from_robot.translation().x() = -step * (frames - 1 - f);
    const Eigen::Vector3d sensor(0.0, 0.0, sparse.sensor_height);
    SemanticCloud scan = sparseScan(dense, odom_from_robot * sensor, sparse);
    std::fprintf(stderr, "trav_bench accumulation: frame %d/%d, %zu points\n", f + 1, frames, scan.size());
    const SemanticCloud local = [&] {
      map.insertCloud(scan, odom_from_robot * sensor);
      return map.localCloud(odom_from_robot, half);
    }();
    const Eigen::Isometry3f robot_from_odom = odom_from_robot.inverse().cast<float>();
    for (auto& p : scan) p.getVector3fMap() = robot_from_odom * p.getVector3fMap();
    const Velocity velocity{0.5, 0.0};
    alone = score(single.update(scan, velocity), truth, scan.size());
    acc = score(accumulated.update(local, velocity), truth, local.size());
  }
  std::printf("{\"benchmark\": \"accumulation\", \"method\": \"%s\", \"frames\": %d, \"rings\": %d, "
              "\"octomap_resolution\": %.3f, \"single\": {\"points\": %zu, \"known_fraction\": %.4f, "
              "\"scored_cells\": %zu, \"auc\": %.4f}, \"accumulated\": {\"points\": %zu, \"known_fraction\": %.4f, "
              "\"scored_cells\": %zu, \"auc\": %.4f}}\n",
              method.method.c_str(), frames, sparse.rings, octo.resolution, alone.points, alone.known_fraction,
              alone.scored, alone.auc, acc.points, acc.known_fraction, acc.scored, acc.auc);
  return 0;
}

const BenchmarkRegistration kRegistration(
    "accumulation",
    {"known cells and AUC of sparse lidar-like scans, one at a time vs accumulated in the OctoMap", kUsage, run});

}  // namespace
}  // namespace trav_costmap::bench
