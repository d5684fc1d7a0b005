#include "trav_costmap/costmap/safety_net.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap {
namespace {

// The largest rise of cell (ix, iy) over its known neighbours, or over its own points.
float stepOf(const LocalGrid& grid, int ix, int iy, int min_points) {
  const float* count = grid.layer(GridLayer::kCount);
  const float* mean_z = grid.layer(GridLayer::kMeanZ);
  const std::size_t i = grid.index(ix, iy);
  float step = grid.layer(GridLayer::kHeightDiff)[i];
  if (!std::isfinite(step)) step = 0.0f;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int jx = ix + dx, jy = iy + dy;
      if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 || jx >= grid.cols() || jy >= grid.rows()) continue;
      const std::size_t j = grid.index(jx, jy);
      if (count[j] < float(min_points)) continue;
      step = std::max(step, mean_z[i] - mean_z[j]);
    }
  }
  return step;
}

}  // namespace

ClassMask pushableClassesDefault() {
  ClassMask m{};
  m[semantic::kHighGrass] = true;
  return m;
}

void SafetyNetConfig::validate() const {
  if (!(std::isfinite(max_step) && max_step > 0.0))
    throw std::invalid_argument("SafetyNetConfig: max_step must be finite and > 0, got " + std::to_string(max_step));
  if (min_points < 1) throw std::invalid_argument("SafetyNetConfig: min_points must be >= 1");
}

std::size_t applySafetyNet(const LocalGrid& grid, const SafetyNetConfig& config, TraversabilityGrid& out) {
  if (!config.enabled) return 0;
  if (grid.cols() != out.cols() || grid.rows() != out.rows())
    throw std::invalid_argument("applySafetyNet: the traversability grid's size differs from the local grid's");
  const float* count = grid.layer(GridLayer::kCount);
  const float* semantic = grid.layer(GridLayer::kSemantic);
  const float max_step = float(config.max_step);
  std::size_t marked = 0;
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      const std::size_t i = grid.index(ix, iy);
      if (count[i] < float(config.min_points)) continue;
      const int cls = int(semantic[i]);
      if (cls >= 0 && std::size_t(cls) < kNumSemanticClasses && config.pushable_classes[std::size_t(cls)]) continue;
      if (stepOf(grid, ix, iy, config.min_points) <= max_step) continue;
      if (out.state(i) != cost::CellState::kLethal) ++marked;
      out.setLethal(i);
    }
  }
  return marked;
}

}  // namespace trav_costmap
