#include "trav_costmap/costmap/safety_net.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap {
namespace {

// Which cells a cell is compared with: offsets within reach and the rise the allowed slope explains
// over each offset's distance.
struct Neighbourhood {
  struct Offset {
    int dx, dy;
    float allowance;  ///< d · tan(slope) [m]
  };
  std::vector<Offset> offsets;

  Neighbourhood(const SafetyNetConfig& c, double resolution) {
    const int n = std::max(1, int(std::lround(c.reach / resolution)));
    const double tan_slope = std::tan(c.slope_allowance_deg * M_PI / 180.0);
    for (int dy = -n; dy <= n; ++dy)
      for (int dx = -n; dx <= n; ++dx)
        if (dx != 0 || dy != 0) offsets.push_back({dx, dy, float(std::hypot(dx, dy) * resolution * tan_slope)});
  }
};

// The largest rise of cell (ix, iy) over its known cells within reach, and with `own_points` over
// its own points.
float stepOf(const LocalGrid& grid, const Neighbourhood& near, int ix, int iy, int min_points, bool own_points) {
  const float* count = grid.layer(GridLayer::kCount);
  const float* mean_z = grid.layer(GridLayer::kMeanZ);
  const std::size_t i = grid.index(ix, iy);
  float step = own_points ? grid.layer(GridLayer::kHeightDiff)[i] : 0.0f;
  if (!std::isfinite(step)) step = 0.0f;
  for (const Neighbourhood::Offset& o : near.offsets) {
    const int jx = ix + o.dx, jy = iy + o.dy;
    if (jx < 0 || jy < 0 || jx >= grid.cols() || jy >= grid.rows()) continue;
    const std::size_t j = grid.index(jx, jy);
    if (count[j] < float(min_points)) continue;
    step = std::max(step, mean_z[i] - mean_z[j] - o.allowance);
  }
  return step;
}

}  // namespace

ClassMask pushableClassesDefault() {
  ClassMask m{};
  m[semantic::kHighGrass] = true;
  return m;
}

SafetyNetExemption safetyNetExemption(float count, float semantic, const SafetyNetConfig& config) {
  if (count < float(config.min_points)) return SafetyNetExemption::kSparse;
  const int cls = int(semantic);
  if (cls >= 0 && std::size_t(cls) < kNumSemanticClasses && config.pushable_classes[std::size_t(cls)])
    return SafetyNetExemption::kPushable;
  return SafetyNetExemption::kJudged;
}

void SafetyNetConfig::validate() const {
  if (!(std::isfinite(max_step) && max_step > 0.0))
    throw std::invalid_argument("SafetyNetConfig: max_step must be finite and > 0, got " + std::to_string(max_step));
  if (min_points < 1) throw std::invalid_argument("SafetyNetConfig: min_points must be >= 1");
  if (!(std::isfinite(reach) && reach >= 0.0 && reach <= 2.0))
    throw std::invalid_argument("SafetyNetConfig: reach must lie in [0, 2] m, got " + std::to_string(reach));
  if (!(slope_allowance_deg >= 0.0 && slope_allowance_deg <= 60.0))
    throw std::invalid_argument("SafetyNetConfig: slope_allowance_deg must lie in [0, 60], got " +
                                std::to_string(slope_allowance_deg));
}

std::size_t applySafetyNet(const LocalGrid& grid, const SafetyNetConfig& config, TraversabilityGrid& out) {
  if (!config.enabled) return 0;
  if (grid.cols() != out.cols() || grid.rows() != out.rows())
    throw std::invalid_argument("applySafetyNet: the traversability grid's size differs from the local grid's");
  const float* count = grid.layer(GridLayer::kCount);
  const float* semantic = grid.layer(GridLayer::kSemantic);
  const float max_step = float(config.max_step);
  const Neighbourhood near(config, grid.resolution());
  std::size_t marked = 0;
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      const std::size_t i = grid.index(ix, iy);
      if (safetyNetExemption(count[i], semantic[i], config) != SafetyNetExemption::kJudged) continue;
      if (stepOf(grid, near, ix, iy, config.min_points, config.cell_height_difference) <= max_step) continue;
      if (out.state(i) != cost::CellState::kLethal) ++marked;
      out.setLethal(i);
    }
  }
  return marked;
}

}  // namespace trav_costmap
