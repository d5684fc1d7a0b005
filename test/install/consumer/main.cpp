// A downstream program: builds a grid from a synthetic cloud through the installed package.
#include <cstdio>

#include <trav_costmap/core/grid_features.hpp>
#include <trav_costmap/core/synthetic_scene.hpp>

int main() {
  trav_costmap::SyntheticSceneConfig scene;
  scene.num_points = 5000;
  const auto cloud = trav_costmap::makeSyntheticScene(scene);
  trav_costmap::GridFeatureExtractor extractor(trav_costmap::GridGeometry{});
  trav_costmap::LocalGrid grid;
  const auto stats = extractor.compute(cloud, grid);
  if (stats.known_cells == 0) return 1;
  std::printf("consumer: ok, %zu known cells\n", stats.known_cells);
  return 0;
}
