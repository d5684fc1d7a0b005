// trav_demo: the quick-start's main job. Takes the embedded default point cloud (a synthetic off-road
// frame), computes the semantic/geometric grid, writes a PNG of its layers and prints a summary.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "trav_costmap/core/grid_features.hpp"
#include "trav_costmap/core/grid_image.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/core/synthetic_scene.hpp"

using namespace trav_costmap;

namespace {

const char* kUsage = R"(usage: trav_demo [options]

Runs trav_costmap's pipeline on the embedded default input and shows the result:
a synthetic 10 m x 10 m off-road point cloud (rolling ground, trail, ramp, step, rock, trunk, bush,
high grass, stones) becomes the 0.1 m semantic/geometric grid; the grid's layers are written as a PNG
and a summary is printed.

options:
  --out DIR        output folder (default: trav_demo_out)
  --points N       points in the synthetic cloud (default: 300000)
  --seed N         seed of the synthetic cloud (default: 1)
  --resolution R   grid cell size [m] (default: 0.1)
  --window W       slope window edge [m] (default: 0.5)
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

}  // namespace

int main(int argc, char** argv) {
  try {
    cli::Options opt(argc, argv, 1, kUsage, {"out", "points", "seed", "resolution", "window"});
    if (opt.helpRequested()) return 0;
    SyntheticSceneConfig scene;
    scene.num_points = static_cast<std::size_t>(std::max(0L, opt.getInt("points", 300000)));
    scene.seed = static_cast<std::uint32_t>(opt.getInt("seed", 1));
    const GridGeometry geometry = GridGeometry::centered(10.0, 10.0, opt.getDouble("resolution", 0.1));
    GridFeatureConfig features;
    features.window_size = opt.getDouble("window", 0.5);
    const std::filesystem::path out = opt.get("out", "trav_demo_out");
    std::filesystem::create_directories(out);

    const SemanticCloud cloud = makeSyntheticScene(scene);
    GridFeatureExtractor extractor(geometry, features);
    LocalGrid grid(geometry);
    const auto t0 = std::chrono::steady_clock::now();
    const GridStats stats = extractor.compute(cloud, grid);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const std::string png = (out / "grid_features.png").string();
    writeFeaturePng(grid, png);

    std::printf("trav_demo: %zu points -> %d x %d grid at %.2f m in %.1f ms\n", cloud.size(), grid.cols(),
                grid.rows(), geometry.resolution, ms);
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
    std::printf("%s\n", stats.toJson().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "trav_demo: " << e.what() << "\n";
    return 2;
  }
}
