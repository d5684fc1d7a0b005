#include "trav_costmap/eval/fused_costmap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace trav_costmap::eval {
namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();
}

bool WorldGrid::cellOf(double x, double y, int& c, int& r) const {
  c = int(std::floor((x - x0) / resolution));
  r = int(std::floor((y - y0) / resolution));
  return contains(c, r);
}

FusedCostmap::FusedCostmap(const WorldGrid& grid)
    : grid_(grid), sum_(grid.size(), 0.0), count_(grid.size(), 0),
      latest_(unsigned(std::max(grid.cols, 1)), unsigned(std::max(grid.rows, 1)), grid.resolution > 0 ? grid.resolution : 1.0,
              grid.x0, grid.y0) {
  if (grid.cols <= 0 || grid.rows <= 0 || !(grid.resolution > 0)) throw std::invalid_argument("FusedCostmap: empty grid");
}

void FusedCostmap::add(const TraversabilityGrid& local, const Eigen::Isometry3d& world_from_level, double stamp) {
  forEachPlacedCell(local, grid_, world_from_level, [&](std::size_t i, std::size_t k) {
    sum_[k] += local.value(i);
    count_[k]++;
  });
  latest_.place(local, world_from_level, stamp);
}

std::vector<float> FusedCostmap::mean() const {
  std::vector<float> m(sum_.size(), kNaN);
  for (std::size_t k = 0; k < m.size(); ++k)
    if (count_[k]) m[k] = float(sum_[k] / count_[k]);
  return m;
}

std::vector<float> FusedCostmap::latest() const {
  std::vector<float> t(latest_.numCells());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = latest_.value(k);
  return t;
}

std::vector<std::uint8_t> FusedCostmap::latestLethal() const {
  std::vector<std::uint8_t> lethal(latest_.numCells());
  for (std::size_t k = 0; k < lethal.size(); ++k) lethal[k] = latest_.state(k) == cost::CellState::kLethal;
  return lethal;
}

std::size_t FusedCostmap::observed() const {
  return std::size_t(std::count_if(count_.begin(), count_.end(), [](std::uint32_t n) { return n > 0; }));
}

GridPlanner::GridPlanner(const WorldGrid& grid, const PlannerConfig& config)
    : grid_(grid), config_(config), cost_(grid.size(), 1.0f), g_(grid.size()), parent_(grid.size()),
      visit_(grid.size(), 0) {
  if (!(config.inscribed_radius >= 0) || !(config.inflation_radius >= config.inscribed_radius) ||
      !(config.cost_factor >= 0) || !(config.unknown_traversability >= 0 && config.unknown_traversability <= 1)) {
    throw std::invalid_argument("GridPlanner: radii must satisfy 0 ≤ inscribed ≤ inflation, cost_factor ≥ 0, "
                                "unknown_traversability in [0, 1]");
  }
}

void GridPlanner::setMap(const std::vector<float>& t, const std::vector<std::uint8_t>& lethal) {
  if (t.size() != grid_.size() || lethal.size() != grid_.size()) {
    throw std::invalid_argument("GridPlanner::setMap: map of " + std::to_string(t.size()) + " cells for a grid of " +
                                std::to_string(grid_.size()));
  }
  // Distance to the nearest lethal cell within the inflation radius (brute force over a disc
  // around each lethal cell; lethal cells are sparse).
  const int reach = int(std::ceil(config_.inflation_radius / grid_.resolution));
  std::vector<float> dist(grid_.size(), std::numeric_limits<float>::infinity());
  for (int r = 0; r < grid_.rows; ++r) {
    for (int c = 0; c < grid_.cols; ++c) {
      if (!lethal[std::size_t(r) * grid_.cols + c]) continue;
      for (int dr = -reach; dr <= reach; ++dr) {
        for (int dc = -reach; dc <= reach; ++dc) {
          if (!grid_.contains(c + dc, r + dr)) continue;
          const float d = float(std::hypot(dc, dr) * grid_.resolution);
          float& cur = dist[std::size_t(r + dr) * grid_.cols + (c + dc)];
          cur = std::min(cur, d);
        }
      }
    }
  }
  const double band = std::max(1e-9, config_.inflation_radius - config_.inscribed_radius);
  for (std::size_t k = 0; k < grid_.size(); ++k) {
    if (lethal[k]) {
      cost_[k] = -2.0f;  // never entered
      continue;
    }
    if (dist[k] <= config_.inscribed_radius) {
      cost_[k] = -1.0f;  // entered only from inside the ring (a robot that starts there may leave)
      continue;
    }
    const double tt = std::isnan(t[k]) ? config_.unknown_traversability : std::clamp(double(t[k]), 0.0, 1.0);
    double c = 1.0 - tt;
    if (dist[k] < config_.inflation_radius)
      c += config_.inflation_cost * std::exp(-3.0 * (dist[k] - config_.inscribed_radius) / band);
    cost_[k] = float(1.0 + config_.cost_factor * std::min(c, 1.0));
  }
}

std::vector<Eigen::Vector2d> GridPlanner::plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
  int sc, sr, gc, gr;
  if (!grid_.cellOf(start.x(), start.y(), sc, sr) || !grid_.cellOf(goal.x(), goal.y(), gc, gr)) return {};
  if (blocked(gc, gr)) return {};
  if (++stamp_ == 0) {
    std::fill(visit_.begin(), visit_.end(), 0);
    stamp_ = 1;
  }
  const std::size_t s = std::size_t(sr) * grid_.cols + sc, goal_k = std::size_t(gr) * grid_.cols + gc;
  using Node = std::pair<float, std::size_t>;
  std::priority_queue<Node, std::vector<Node>, std::greater<Node>> open;
  auto h = [&](std::size_t k) {
    const int c = int(k % grid_.cols), r = int(k / grid_.cols);
    return float(std::hypot(c - gc, r - gr) * grid_.resolution);  // ≥ 1 per metre everywhere
  };
  g_[s] = 0.0f;
  parent_[s] = -1;
  visit_[s] = stamp_;
  open.emplace(h(s), s);
  const int dc[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    if (f > g_[k] + h(k) + 1e-4f) continue;  // stale entry
    if (k == goal_k) {
      found = true;
      break;
    }
    const int c = int(k % grid_.cols), r = int(k / grid_.cols);
    // Leaving the start cell is allowed even when it lies in the inflated ring.
    const float ck = cost_[k] < 0 ? 1.0f + float(config_.cost_factor) : cost_[k];
    for (int n = 0; n < 8; ++n) {
      const int nc = c + dc[n], nr = r + dr[n];
      if (!grid_.contains(nc, nr)) continue;
      const std::size_t nk = std::size_t(nr) * grid_.cols + nc;
      if (cost_[nk] < -1.5f || (cost_[nk] < 0 && cost_[k] >= 0)) continue;
      const float step = float((n < 4 ? 1.0 : std::sqrt(2.0)) * grid_.resolution);
      const float cn = cost_[nk] < 0 ? 1.0f + float(config_.cost_factor) : cost_[nk];
      const float g = g_[k] + step * 0.5f * (ck + cn);
      if (visit_[nk] == stamp_ && g >= g_[nk]) continue;
      visit_[nk] = stamp_;
      g_[nk] = g;
      parent_[nk] = std::int32_t(k);
      open.emplace(g + h(nk), nk);
    }
  }
  if (!found) return {};
  std::vector<Eigen::Vector2d> path;
  for (std::int64_t k = std::int64_t(goal_k); k >= 0; k = parent_[std::size_t(k)])
    path.push_back(grid_.centre(int(std::size_t(k) % grid_.cols), int(std::size_t(k) / grid_.cols)));
  std::reverse(path.begin(), path.end());
  path.front() = start;
  path.back() = goal;
  return path;
}

double pathLength(const std::vector<Eigen::Vector2d>& path) {
  double L = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) L += (path[i] - path[i - 1]).norm();
  return L;
}

}  // namespace trav_costmap::eval
