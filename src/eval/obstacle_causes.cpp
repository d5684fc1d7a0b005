#include "trav_costmap/eval/obstacle_causes.hpp"

#include <stdexcept>
#include <string>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::eval {

std::string_view obstacleCauseName(ObstacleCause cause) {
  switch (cause) {
    case ObstacleCause::kLethalBeforeNet: return "lethal before the net";
    case ObstacleCause::kSafetyNet: return "made lethal by the net";
    case ObstacleCause::kSparse: return "sparse";
    case ObstacleCause::kPushable: return "pushable class";
    case ObstacleCause::kBelowStep: return "below the step";
  }
  return "?";
}

ObstacleCause obstacleCauseOf(cost::CellState before_net, cost::CellState after_net, float count, float semantic,
                              const SafetyNetConfig& net) {
  if (before_net == cost::CellState::kLethal) return ObstacleCause::kLethalBeforeNet;
  if (after_net == cost::CellState::kLethal) return ObstacleCause::kSafetyNet;
  if (count < float(net.min_points)) return ObstacleCause::kSparse;
  const int cls = int(semantic);
  if (cls >= 0 && std::size_t(cls) < kNumSemanticClasses && net.pushable_classes[std::size_t(cls)])
    return ObstacleCause::kPushable;
  return ObstacleCause::kBelowStep;
}

double ObstacleCauseShares::part(ObstacleCause cause) const {
  return cells ? t_sum[std::size_t(cause)] / double(cells) : 0.0;
}

double ObstacleCauseShares::observationShare(ObstacleCause cause) const {
  std::size_t all = 0;
  for (std::size_t n : observations) all += n;
  return all ? double(observations[std::size_t(cause)]) / double(all) : 0.0;
}

ObstacleCauseShares& ObstacleCauseShares::operator+=(const ObstacleCauseShares& other) {
  cells += other.cells;
  for (std::size_t k = 0; k < kNumObstacleCauses; ++k) {
    t_sum[k] += other.t_sum[k];
    observations[k] += other.observations[k];
  }
  return *this;
}

ObstacleCauseMap::ObstacleCauseMap(const WorldGrid& grid)
    : grid_(grid), seen_(grid.size(), 0), count_(grid.size()), t_(grid.size()) {}

void ObstacleCauseMap::add(const LocalGrid& features, const TraversabilityGrid& before_net,
                           const TraversabilityGrid& after_net, const SafetyNetConfig& net,
                           const Eigen::Isometry3d& world_T_level) {
  if (!features.geometry().sameCells(before_net.geometry()) || !features.geometry().sameCells(after_net.geometry()))
    throw std::invalid_argument("ObstacleCauseMap::add: the local grid and the two traversability grids differ in geometry");
  const float* count = features.layer(GridLayer::kCount);
  const float* semantic = features.layer(GridLayer::kSemantic);
  forEachPlacedCell(after_net, grid_, world_T_level, [&](std::size_t i, std::size_t k) {
    const auto cause = std::size_t(obstacleCauseOf(before_net.state(i), after_net.state(i), count[i], semantic[i], net));
    ++seen_[k];
    ++count_[k][cause];
    t_[k][cause] += after_net.value(i);
  });
}

ObstacleCauseShares ObstacleCauseMap::summarise(const std::vector<std::uint8_t>& truth) const {
  if (truth.size() != seen_.size()) {
    throw std::invalid_argument("ObstacleCauseMap::summarise: " + std::to_string(truth.size()) +
                                " ground-truth cells for a grid of " + std::to_string(seen_.size()));
  }
  ObstacleCauseShares s;
  for (std::size_t k = 0; k < seen_.size(); ++k) {
    if (truth[k] != 0 || seen_[k] == 0) continue;
    ++s.cells;
    for (std::size_t c = 0; c < kNumObstacleCauses; ++c) {
      s.t_sum[c] += t_[k][c] / double(seen_[k]);
      s.observations[c] += count_[k][c];
    }
  }
  return s;
}

}  // namespace trav_costmap::eval
