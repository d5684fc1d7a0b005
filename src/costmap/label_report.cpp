#include "trav_costmap/costmap/label_report.hpp"

#include <cmath>
#include <limits>
#include <map>

namespace trav_costmap {

std::vector<LabelCells> costmapByLabel(const SemanticCloud& cloud, const TraversabilityGrid& costmap,
                                       std::size_t min_points, double max_z) {
  const GridGeometry& g = costmap.geometry();
  // Points per label in each cell that has any.
  std::vector<std::map<std::uint32_t, std::size_t>> counts(costmap.numCells());
  for (const SemanticPoint& p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || p.z > max_z) continue;
    const double fx = std::floor((p.x - g.origin_x) / g.resolution), fy = std::floor((p.y - g.origin_y) / g.resolution);
    if (fx < 0 || fy < 0 || fx >= costmap.cols() || fy >= costmap.rows()) continue;
    ++counts[costmap.index(int(fx), int(fy))][p.label];
  }
  std::map<std::uint32_t, LabelCells> by_label;  // mean_t holds the sum of t until the end
  for (std::size_t i = 0; i < counts.size(); ++i) {
    std::size_t total = 0, best = 0;
    std::uint32_t label = 0;
    for (const auto& [l, n] : counts[i]) {  // ascending ids: a tie keeps the lower one
      total += n;
      if (n > best) best = n, label = l;
    }
    if (total == 0 || total < min_points) continue;
    LabelCells& c = by_label[label];
    c.label = label;
    ++c.cells;
    const cost::CellState state = costmap.state(i);
    if (state == cost::CellState::kUnknown) continue;
    ++c.known;
    if (state == cost::CellState::kLethal) ++c.lethal;
    if (state != cost::CellState::kLethal) c.mean_t += double(costmap.value(i));
  }
  std::vector<LabelCells> out;
  for (auto& [label, c] : by_label) {  // ascending ids
    c.mean_t = c.known ? c.mean_t / double(c.known) : std::numeric_limits<double>::quiet_NaN();
    out.push_back(c);
  }
  return out;
}

}  // namespace trav_costmap
