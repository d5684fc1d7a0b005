#include "trav_costmap/costmap/safety_net.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"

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
// its own points; `foot` is set to the cell it rises over (unchanged when none or its own points).
float stepOf(const LocalGrid& grid, const Neighbourhood& near, int ix, int iy, int min_points, bool own_points,
             std::ptrdiff_t& foot) {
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
    const float rise = mean_z[i] - mean_z[j] - o.allowance;
    if (rise > step) {
      step = rise;
      foot = std::ptrdiff_t(j);
    }
  }
  return step;
}

// Follows the tops of the obstacles whose steps `foot` holds (foot[i] ≥ 0: cell i is lethal, rising
// over cell foot[i]) across the 8-neighbours, breadth first: a neighbour with at least
// top_min_points points, not pushable, within top_reach of the foot and more than max_step above it
// after the top slope's rise over that distance, becomes lethal with the same foot. Returns how many
// cells it made lethal that were not before.
std::size_t followTops(const LocalGrid& grid, const SafetyNetConfig& config, std::vector<std::ptrdiff_t>& foot,
                       std::vector<std::size_t>& queue, TraversabilityGrid& out) {
  const float* count = grid.layer(GridLayer::kCount);
  const float* semantic = grid.layer(GridLayer::kSemantic);
  const float* mean_z = grid.layer(GridLayer::kMeanZ);
  const double tan_slope = std::tan(config.top_slope_deg * M_PI / 180.0);
  const double reach = config.top_reach / grid.resolution();  // in cells
  std::size_t marked = 0;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::size_t c = queue[q];
    const std::size_t f = std::size_t(foot[c]);
    const int cx = int(c % std::size_t(grid.cols())), cy = int(c / std::size_t(grid.cols()));
    const int fx = int(f % std::size_t(grid.cols())), fy = int(f / std::size_t(grid.cols()));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = cx + dx, jy = cy + dy;
        if (jx < 0 || jy < 0 || jx >= grid.cols() || jy >= grid.rows()) continue;
        const std::size_t j = grid.index(jx, jy);
        if (foot[j] >= 0 || j == f || count[j] < float(config.top_min_points)) continue;
        if (safetyNetExemption(count[j], semantic[j], config) == SafetyNetExemption::kPushable) continue;
        const double d = std::hypot(jx - fx, jy - fy);
        if (d > reach) continue;
        if (!(mean_z[j] - mean_z[f] - d * grid.resolution() * tan_slope > config.max_step)) continue;
        if (out.state(j) != cost::CellState::kLethal) ++marked;
        out.setLethal(j);
        foot[j] = std::ptrdiff_t(f);
        queue.push_back(j);
      }
    }
  }
  return marked;
}

}  // namespace

ClassMask pushableClassesDefault() {
  ClassMask m{};
  m[semantic::kHighGrass] = true;
  return m;
}

void useMapCloud(SafetyNetConfig& config) { config.min_points = kMapCloudMinPoints; }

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
  if (!(std::isfinite(top_reach) && top_reach >= 0.0 && top_reach <= 3.0))
    throw std::invalid_argument("SafetyNetConfig: top_reach must lie in [0, 3] m, got " + std::to_string(top_reach));
  if (!(top_slope_deg >= 0.0 && top_slope_deg <= 60.0))
    throw std::invalid_argument("SafetyNetConfig: top_slope_deg must lie in [0, 60], got " + std::to_string(top_slope_deg));
  if (top_min_points < 1) throw std::invalid_argument("SafetyNetConfig: top_min_points must be >= 1");
  if (!(column_height == 0.0 || (column_height >= 0.2 && column_height <= 5.0)))
    throw std::invalid_argument("SafetyNetConfig: column_height must be 0 or lie in [0.2, 5] m, got " +
                                std::to_string(column_height));
  if (!(column_base >= 0.0 && column_base <= 1.0 && (column_height == 0.0 || column_base < column_height)))
    throw std::invalid_argument("SafetyNetConfig: column_base must lie in [0, 1] m and below column_height, got " +
                                std::to_string(column_base));
  if (column_min_points < 1) throw std::invalid_argument("SafetyNetConfig: column_min_points must be >= 1");
}

bool isColumn(const LocalGrid& grid, std::size_t i, const SafetyNetConfig& config) {
  if (config.column_height <= 0.0 || grid.layer(GridLayer::kCount)[i] < float(config.column_min_points)) return false;
  const float ground = grid.layer(GridLayer::kGroundZ)[i];
  // NaN layers (no points) compare false.
  return grid.layer(GridLayer::kMinZ)[i] - ground <= float(config.column_base) &&
         grid.layer(GridLayer::kStackTopZ)[i] - ground >= float(config.column_height);
}

std::size_t applySafetyNet(const LocalGrid& grid, const SafetyNetConfig& config, TraversabilityGrid& out) {
  if (!config.enabled) return 0;
  if (grid.cols() != out.cols() || grid.rows() != out.rows())
    throw std::invalid_argument("applySafetyNet: the traversability grid's size differs from the local grid's");
  const float* count = grid.layer(GridLayer::kCount);
  const float* semantic = grid.layer(GridLayer::kSemantic);
  const float max_step = float(config.max_step);
  const Neighbourhood near(config, grid.resolution());
  // With tops followed: per cell that is a step, the cell it rises over (its foot), else -1; and
  // the steps in order. Not kept when tops are not followed.
  const bool tops = config.top_reach > 0.0;
  std::vector<std::ptrdiff_t> foot(tops ? std::size_t(grid.cols()) * std::size_t(grid.rows()) : 0, -1);
  std::vector<std::size_t> steps;
  std::size_t marked = 0;
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      const std::size_t i = grid.index(ix, iy);
      // Pushable classes are left alone by both rules; the column rule has its own minimum of
      // points (a sparse lidar's trunk has one per ring), so it comes before the step rule's.
      if (safetyNetExemption(std::max(count[i], float(config.min_points)), semantic[i], config) ==
          SafetyNetExemption::kPushable)
        continue;
      if (isColumn(grid, i, config)) {
        if (out.state(i) != cost::CellState::kLethal) ++marked;
        out.setLethal(i);
      }
      if (count[i] < float(config.min_points)) continue;
      std::ptrdiff_t f = -1;
      if (stepOf(grid, near, ix, iy, config.min_points, config.cell_height_difference, f) <= max_step) continue;
      if (out.state(i) != cost::CellState::kLethal) ++marked;
      out.setLethal(i);
      if (tops && f >= 0) {
        foot[i] = f;
        steps.push_back(i);
      }
    }
  }
  if (tops) marked += followTops(grid, config, foot, steps, out);
  return marked;
}

}  // namespace trav_costmap
