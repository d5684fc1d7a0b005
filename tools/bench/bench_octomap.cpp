// trav_bench octomap: inserting one 300,000-point frame into the SemanticOctoMap (ray casting)
// against the plain voxel GlobalMap in the same run.
#include <cstdio>

#include "../cli.hpp"
#include "bench_registry.hpp"
#include "bench_util.hpp"
#include "trav_costmap/core/global_map.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/core/synthetic_scene.hpp"

namespace trav_costmap::bench {
namespace {

const char* kUsage = R"(usage: trav_bench octomap [options]

Inserts the synthetic frame (core/synthetic_scene.hpp, 10 m x 10 m) seen from a sensor above the
robot into a SemanticOctoMap: into an empty map (first frame) and into a map that already holds the
frame (every later frame of a standing robot), then extracts the local cloud; the plain voxel
GlobalMap's insert in the same run is the anchor. One thread. Prints one JSON line with the medians
[ms] and ratio = octomap_insert_ms / global_map_insert_ms.

options:
  --points N          cloud size (default: 300000)
  --resolution R      leaf edge of the OcTree and voxel edge of the GlobalMap [m] (default: 0.1)
  --sensor-height H   sensor origin above the robot [m] (default: 1.0)
  --repeats N         runs of each measurement (default: 5)
  --seed N            seed of the synthetic cloud (default: 1)
)";

int run(int argc, char** argv, int first) {
  cli::Options opt(argc, argv, first, kUsage, {"points", "resolution", "sensor-height", "repeats", "seed"});
  if (opt.helpRequested()) return 0;
  SyntheticSceneConfig scene;
  scene.num_points = static_cast<std::size_t>(std::max(1L, opt.getInt("points", 300000)));
  scene.seed = static_cast<std::uint32_t>(opt.getInt("seed", 1));
  const int repeats = static_cast<int>(std::max(1L, opt.getInt("repeats", 5)));
  SemanticOctoMapConfig config;
  config.resolution = opt.getDouble("resolution", 0.1);
  const Eigen::Vector3d origin(0.0, 0.0, opt.getDouble("sensor-height", 1.0));
  GlobalMapConfig voxel_config;
  voxel_config.voxel_size = config.resolution;

  const SemanticCloud cloud = makeSyntheticScene(scene);
  std::fprintf(stderr, "trav_bench octomap: %zu points, %d repeats per measurement\n", cloud.size(), repeats);
  OctoMapInsertStats stats;
  const double first_ms = medianMs(repeats, [&] {
    SemanticOctoMap map(config);
    stats = map.insertCloud(cloud, origin);
  });
  SemanticOctoMap warm(config);
  warm.insertCloud(cloud, origin);
  const double warm_ms = medianMs(repeats, [&] { warm.insertCloud(cloud, origin); });
  SemanticCloud local;
  const double extract_ms =
      medianMs(repeats, [&] { local = warm.extractCloud(origin, Eigen::Vector3d(5.0, 5.0, 3.0)); });
  const double voxel_ms = medianMs(repeats, [&] {
    GlobalMap map(voxel_config);
    map.insert(cloud, Eigen::Isometry3d::Identity());
  });
  std::printf("{\"benchmark\": \"octomap\", \"points\": %zu, \"inserted\": %zu, \"resolution\": %.3f, "
              "\"threads\": 1, \"repeats\": %d, \"octomap_insert_ms\": %.2f, \"octomap_insert_warm_ms\": %.2f, "
              "\"octomap_extract_ms\": %.2f, \"extracted_points\": %zu, \"occupied_leaves\": %zu, "
              "\"global_map_insert_ms\": %.2f, \"ratio\": %.1f}\n",
              cloud.size(), stats.inserted, config.resolution, repeats, first_ms, warm_ms, extract_ms,
              local.size(), warm.numOccupiedLeaves(), voxel_ms, first_ms / voxel_ms);
  return 0;
}

const BenchmarkRegistration kRegistration(
    "octomap", {"SemanticOctoMap insertion (ray casting) vs the voxel GlobalMap, one 300k-point frame", kUsage,
                run});

}  // namespace
}  // namespace trav_costmap::bench
