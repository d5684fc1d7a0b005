#include "trav_costmap/costmap/world_costmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace trav_costmap {
namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr auto kUnknownState = static_cast<std::uint8_t>(cost::CellState::kUnknown);

/// The world bounding box of some points.
void boxOf(const std::vector<Eigen::Vector2d>& points, double& lo_x, double& lo_y, double& hi_x, double& hi_y) {
  lo_x = lo_y = std::numeric_limits<double>::infinity();
  hi_x = hi_y = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& p : points) {
    lo_x = std::min(lo_x, p.x());
    lo_y = std::min(lo_y, p.y());
    hi_x = std::max(hi_x, p.x());
    hi_y = std::max(hi_y, p.y());
  }
}

/// Inside a convex polygon (either winding): on the same side of every edge.
bool insideConvex(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool pos = false, neg = false;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector2d& a = poly[k];
    const Eigen::Vector2d& b = poly[(k + 1) % poly.size()];
    const double cross = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
    pos |= cross > 0.0;
    neg |= cross < 0.0;
    if (pos && neg) return false;
  }
  return true;
}

}  // namespace

Combination combinationFromInt(int value) {
  switch (value) {
    case 0: return Combination::kOverwrite;
    case 1: return Combination::kMaximum;
    case 99: return Combination::kNothing;
    default:
      throw std::invalid_argument("combination_method must be 0 (overwrite), 1 (maximum) or 99 (nothing), got " +
                                  std::to_string(value));
  }
}

Combination combinationFromName(const std::string& name) {
  if (name == "overwrite") return Combination::kOverwrite;
  if (name == "max" || name == "maximum") return Combination::kMaximum;
  if (name == "nothing") return Combination::kNothing;
  throw std::invalid_argument("combination_method must be 'overwrite', 'max' (or 'maximum') or 'nothing', got '" +
                              name + "'");
}

const char* combinationName(Combination combination) {
  switch (combination) {
    case Combination::kOverwrite: return "overwrite";
    case Combination::kMaximum: return "maximum";
    case Combination::kNothing: return "nothing";
  }
  return "?";
}

void CellBounds::include(int i, int j) {
  if (empty()) {
    *this = {i, j, i + 1, j + 1};
    return;
  }
  min_i = std::min(min_i, i);
  min_j = std::min(min_j, j);
  max_i = std::max(max_i, i + 1);
  max_j = std::max(max_j, j + 1);
}

void CellBounds::merge(const CellBounds& other) {
  if (other.empty()) return;
  if (empty()) {
    *this = other;
    return;
  }
  min_i = std::min(min_i, other.min_i);
  min_j = std::min(min_j, other.min_j);
  max_i = std::max(max_i, other.max_i);
  max_j = std::max(max_j, other.max_j);
}

WorldCostmap::WorldCostmap(unsigned cols, unsigned rows, double resolution, double origin_x, double origin_y)
    : cols_(cols), rows_(rows), resolution_(resolution), origin_x_(origin_x), origin_y_(origin_y) {
  if (cols == 0 || rows == 0 || !(resolution > 0.0) || !std::isfinite(origin_x) || !std::isfinite(origin_y)) {
    throw std::invalid_argument("WorldCostmap: needs at least one cell, a resolution > 0 and a finite origin (got " +
                                std::to_string(cols) + " x " + std::to_string(rows) + " cells at " +
                                std::to_string(resolution) + " m)");
  }
  const std::size_t n = std::size_t(cols) * rows;
  values_.assign(n, kNaN);
  states_.assign(n, kUnknownState);
  observed_at_.assign(n, 0.0);
}

bool WorldCostmap::worldToCell(double x, double y, int& i, int& j) const {
  const double fx = std::floor((x - origin_x_) / resolution_), fy = std::floor((y - origin_y_) / resolution_);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < cols_ && fy < rows_)) return false;
  i = static_cast<int>(fx);
  j = static_cast<int>(fy);
  return true;
}

Eigen::Vector2d WorldCostmap::cellCentre(int i, int j) const {
  return {origin_x_ + (i + 0.5) * resolution_, origin_y_ + (j + 0.5) * resolution_};
}

std::size_t WorldCostmap::numKnown() const {
  return std::size_t(std::count_if(states_.begin(), states_.end(), [](std::uint8_t s) { return s != kUnknownState; }));
}

void WorldCostmap::setUnknown(std::size_t k) {
  values_[k] = kNaN;
  states_[k] = kUnknownState;
  observed_at_[k] = 0.0;
}

CellBounds WorldCostmap::clip(const CellBounds& b) const {
  CellBounds c{std::max(b.min_i, 0), std::max(b.min_j, 0), std::min(b.max_i, int(cols_)), std::min(b.max_j, int(rows_))};
  return c.empty() ? CellBounds{} : c;
}

CellBounds WorldCostmap::cellsUnder(const std::vector<Eigen::Vector2d>& points) const {
  double lo_x, lo_y, hi_x, hi_y;
  boxOf(points, lo_x, lo_y, hi_x, hi_y);
  return clip({int(std::floor((lo_x - origin_x_) / resolution_)), int(std::floor((lo_y - origin_y_) / resolution_)),
               int(std::floor((hi_x - origin_x_) / resolution_)) + 1,
               int(std::floor((hi_y - origin_y_) / resolution_)) + 1});
}

CellBounds WorldCostmap::place(const TraversabilityGrid& frame, const Eigen::Isometry3d& world_from_grid,
                               double stamp) {
  const GridGeometry& g = frame.geometry();
  // The rotated frame's footprint in the world, as a range of world cells.
  std::vector<Eigen::Vector2d> corners;
  for (double cx : {g.origin_x, g.origin_x + g.cols() * g.resolution}) {
    for (double cy : {g.origin_y, g.origin_y + g.rows() * g.resolution}) {
      corners.push_back((world_from_grid * Eigen::Vector3d(cx, cy, 0.0)).head<2>());
    }
  }
  const CellBounds box = cellsUnder(corners);
  // Only the heading matters for the 2-D placement: the grid frame is level.
  const Eigen::Isometry3d grid_from_world = world_from_grid.inverse();
  const Eigen::Matrix2d R = grid_from_world.linear().topLeftCorner<2, 2>();
  const Eigen::Vector2d t = grid_from_world.translation().head<2>();
  CellBounds written;
  for (int j = box.min_j; j < box.max_j; ++j) {
    for (int i = box.min_i; i < box.max_i; ++i) {
      const Eigen::Vector2d p = R * cellCentre(i, j) + t;
      const double fx = (p.x() - g.origin_x) / g.resolution, fy = (p.y() - g.origin_y) / g.resolution;
      if (!(fx >= 0.0 && fy >= 0.0 && fx < frame.cols() && fy < frame.rows())) continue;
      const std::size_t src = frame.index(static_cast<int>(fx), static_cast<int>(fy));
      if (frame.state(src) == cost::CellState::kUnknown) continue;  // not observed: keep the old value
      const std::size_t k = index(i, j);
      const float value = frame.value(src);
      // A known cell without a number would render NO_INFORMATION and, under the maximum
      // combination, write 255 over a lower layer's 254: such a cell is taken as lethal instead.
      const bool lethal = frame.state(src) == cost::CellState::kLethal || !std::isfinite(value);
      values_[k] = lethal ? 0.0f : value;
      states_[k] = static_cast<std::uint8_t>(lethal ? cost::CellState::kLethal : cost::CellState::kTraversable);
      observed_at_[k] = stamp;
      written.include(i, j);
    }
  }
  return written;
}

CellBounds WorldCostmap::decay(double now, double decay_time) {
  CellBounds changed;
  if (!(decay_time > 0.0)) return changed;
  const double cutoff = now - decay_time;
  for (unsigned j = 0; j < rows_; ++j) {
    for (unsigned i = 0; i < cols_; ++i) {
      const std::size_t k = index(int(i), int(j));
      if (states_[k] == kUnknownState || observed_at_[k] >= cutoff) continue;
      setUnknown(k);
      changed.include(int(i), int(j));
    }
  }
  return changed;
}

CellBounds WorldCostmap::clearArea(int start_i, int start_j, int end_i, int end_j, bool invert) {
  CellBounds changed;
  for (unsigned j = 0; j < rows_; ++j) {
    for (unsigned i = 0; i < cols_; ++i) {
      const bool inside = int(i) > start_i && int(i) < end_i && int(j) > start_j && int(j) < end_j;
      if (inside != invert) continue;
      const std::size_t k = index(int(i), int(j));
      if (states_[k] == kUnknownState) continue;
      setUnknown(k);
      changed.include(int(i), int(j));
    }
  }
  return changed;
}

CellBounds WorldCostmap::clearPolygon(const std::vector<Eigen::Vector2d>& polygon, double stamp,
                                      float lethal_threshold) {
  CellBounds changed;
  if (polygon.empty()) return changed;
  auto mark = [&](int i, int j) {
    const std::size_t k = index(i, j);
    // Observed ground the threshold does not make lethal keeps its t; everything that would
    // render lethal or unknown is freed.
    const std::uint8_t c = cost(k, lethal_threshold);
    if (c != cost::kLethal && c != cost::kNoInformation) return;
    values_[k] = 1.0f;
    states_[k] = static_cast<std::uint8_t>(cost::CellState::kTraversable);
    observed_at_[k] = stamp;
    changed.include(i, j);
  };
  const CellBounds box = cellsUnder(polygon);
  for (int j = box.min_j; j < box.max_j; ++j) {
    for (int i = box.min_i; i < box.max_i; ++i) {
      if (insideConvex(polygon, cellCentre(i, j))) mark(i, j);
    }
  }
  // The outline's cells too (costmap_2d's setConvexPolygonCost fills the outline and its inside).
  for (std::size_t e = 0; e < polygon.size(); ++e) {
    const Eigen::Vector2d a = polygon[e], b = polygon[(e + 1) % polygon.size()];
    const int steps = std::max(1, int(std::ceil(2.0 * (b - a).norm() / resolution_)));
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2d p = a + (b - a) * (double(s) / steps);
      int i, j;
      if (worldToCell(p.x(), p.y(), i, j)) mark(i, j);
    }
  }
  return changed;
}

void WorldCostmap::clear() {
  std::fill(values_.begin(), values_.end(), kNaN);
  std::fill(states_.begin(), states_.end(), kUnknownState);
  std::fill(observed_at_.begin(), observed_at_.end(), 0.0);
}

void WorldCostmap::moveOrigin(double new_origin_x, double new_origin_y) {
  // The same arithmetic as Costmap2D::updateOrigin, so this grid stays aligned with costmap_2d's.
  const int di = static_cast<int>((new_origin_x - origin_x_) / resolution_);
  const int dj = static_cast<int>((new_origin_y - origin_y_) / resolution_);
  origin_x_ += di * resolution_;
  origin_y_ += dj * resolution_;
  if (di == 0 && dj == 0) return;
  if (std::abs(di) >= int(cols_) || std::abs(dj) >= int(rows_)) {
    clear();
    return;
  }
  shiftRows(di, dj);
}

void WorldCostmap::shiftRows(int di, int dj) {
  // New cell (i, j) is old cell (i + di, j + dj). Rows are visited so that every source row is read
  // before it is overwritten; memmove handles the overlap inside a row.
  const int cols = int(cols_), rows = int(rows_);
  const int keep_lo = std::max(0, -di), keep_hi = std::min(cols, cols - di);  // new columns with a source
  const std::size_t n = std::size_t(keep_hi - keep_lo);
  for (int step = 0; step < rows; ++step) {
    const int j = dj >= 0 ? step : rows - 1 - step;
    const int src_j = j + dj;
    const std::size_t row = index(0, j);
    if (src_j < 0 || src_j >= rows) {
      for (int i = 0; i < cols; ++i) setUnknown(row + std::size_t(i));
      continue;
    }
    const std::size_t from = index(keep_lo + di, src_j), to = row + std::size_t(keep_lo);
    std::memmove(&values_[to], &values_[from], n * sizeof(float));
    std::memmove(&states_[to], &states_[from], n * sizeof(std::uint8_t));
    std::memmove(&observed_at_[to], &observed_at_[from], n * sizeof(double));
    for (int i = 0; i < keep_lo; ++i) setUnknown(row + std::size_t(i));
    for (int i = keep_hi; i < cols; ++i) setUnknown(row + std::size_t(i));
  }
}

std::uint8_t WorldCostmap::cost(std::size_t k, float lethal_threshold, bool track_unknown) const {
  if (states_[k] == kUnknownState) return track_unknown ? cost::kNoInformation : cost::kFreeSpace;
  return cost::toCostmapCost(state(k), values_[k], lethal_threshold);
}

void WorldCostmap::renderCosts(std::uint8_t* costs, const CellBounds& bounds, float lethal_threshold,
                               bool track_unknown) const {
  const CellBounds b = clip(bounds);
  for (int j = b.min_j; j < b.max_j; ++j) {
    for (int i = b.min_i; i < b.max_i; ++i) {
      const std::size_t k = index(i, j);
      costs[k] = cost(k, lethal_threshold, track_unknown);
    }
  }
}

void WorldCostmap::combineInto(std::uint8_t* master, const CellBounds& bounds, Combination combination,
                               float lethal_threshold) const {
  if (combination == Combination::kNothing) return;
  const CellBounds b = clip(bounds);
  for (int j = b.min_j; j < b.max_j; ++j) {
    for (int i = b.min_i; i < b.max_i; ++i) {
      const std::size_t k = index(i, j);
      if (states_[k] == kUnknownState) continue;
      const std::uint8_t c = cost::toCostmapCost(state(k), values_[k], lethal_threshold);
      if (combination == Combination::kOverwrite || master[k] == cost::kNoInformation || master[k] < c) master[k] = c;
    }
  }
}

}  // namespace trav_costmap
