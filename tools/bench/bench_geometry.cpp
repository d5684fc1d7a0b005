// trav_bench geometry: the fast grid features against the PCL-octree reference on one frame.
#include <cstdio>

#include "../cli.hpp"
#include "bench_registry.hpp"
#include "bench_util.hpp"
#include "trav_costmap/core/grid_features.hpp"
#include "testing/grid_features_reference.hpp"
#include "trav_costmap/core/synthetic_scene.hpp"

namespace trav_costmap::bench {
namespace {

const char* kUsage = R"(usage: trav_bench geometry [options]

Grid features of one synthetic RGB-D-sized frame (10 m x 10 m, 0.1 m cells, 0.5 m window), the fast
implementation against the PCL-octree reference in the same run, one thread. Prints one JSON line
with points, cells, fast_ms and reference_ms (medians over the repeats) and ratio = reference/fast.

options:
  --points N             cloud size (default: 300000)
  --repeats N            runs of the fast implementation (default: 21)
  --reference-repeats N  runs of the reference (default: 3)
  --seed N               seed of the synthetic cloud (default: 1)
)";

int run(int argc, char** argv, int first) {
  cli::Options opt(argc, argv, first, kUsage, {"points", "repeats", "reference-repeats", "seed"});
  if (opt.helpRequested()) return 0;
  SyntheticSceneConfig scene;
  scene.num_points = static_cast<std::size_t>(std::max(1L, opt.getInt("points", 300000)));
  scene.seed = static_cast<std::uint32_t>(opt.getInt("seed", 1));
  const int repeats = static_cast<int>(std::max(1L, opt.getInt("repeats", 21)));
  const int ref_repeats = static_cast<int>(std::max(1L, opt.getInt("reference-repeats", 3)));

  const SemanticCloud cloud = makeSyntheticScene(scene);
  const GridGeometry geometry = GridGeometry::centered(10.0, 10.0, 0.1);
  const GridFeatureConfig config;
  GridFeatureExtractor fast(geometry, config);
  LocalGrid grid(geometry), ref_grid(geometry);
  fast.compute(cloud, grid);  // warm-up: first touch of the buffers
  const double fast_ms = medianMs(repeats, [&] { fast.compute(cloud, grid); });
  const double ref_ms =
      medianMs(ref_repeats, [&] { computeGridFeaturesReference(cloud, geometry, config, ref_grid); });
  std::printf("{\"benchmark\": \"geometry\", \"points\": %zu, \"cells\": %zu, \"known_cells\": %zu, "
              "\"threads\": 1, \"repeats\": %d, \"reference_repeats\": %d, \"fast_ms\": %.3f, "
              "\"reference_ms\": %.3f, \"ratio\": %.1f}\n",
              cloud.size(), grid.numCells(), grid.numKnownCells(), repeats, ref_repeats, fast_ms, ref_ms,
              ref_ms / fast_ms);
  return 0;
}

const BenchmarkRegistration kRegistration(
    "geometry", {"grid features, fast vs PCL-octree reference, one 300k-point frame", kUsage, run});

}  // namespace
}  // namespace trav_costmap::bench
