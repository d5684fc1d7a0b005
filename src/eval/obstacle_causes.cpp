#include "trav_costmap/eval/obstacle_causes.hpp"

#include <stdexcept>
#include <string>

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
  switch (safetyNetExemption(count, semantic, net)) {
    case SafetyNetExemption::kSparse: return ObstacleCause::kSparse;
    case SafetyNetExemption::kPushable: return ObstacleCause::kPushable;
    case SafetyNetExemption::kJudged: break;
  }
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
    : grid_(grid), count_(grid.size()), t_(grid.size()) {}

void ObstacleCauseMap::add(const LocalGrid& features, const TraversabilityGrid& before_net,
                           const TraversabilityGrid& after_net, const SafetyNetConfig& net,
                           const Eigen::Isometry3d& world_from_level) {
  if (!features.geometry().sameCells(before_net.geometry()) || !features.geometry().sameCells(after_net.geometry()))
    throw std::invalid_argument("ObstacleCauseMap::add: the local grid and the two traversability grids differ in geometry");
  const float* count = features.layer(GridLayer::kCount);
  const float* semantic = features.layer(GridLayer::kSemantic);
  forEachPlacedCell(after_net, grid_, world_from_level, [&](std::size_t i, std::size_t k) {
    const auto cause = std::size_t(obstacleCauseOf(before_net.state(i), after_net.state(i), count[i], semantic[i], net));
    ++count_[k][cause];
    t_[k][cause] += after_net.value(i);
  });
}

ObstacleCauseShares ObstacleCauseMap::summarise(const std::vector<std::uint8_t>& truth) const {
  if (truth.size() != count_.size()) {
    throw std::invalid_argument("ObstacleCauseMap::summarise: " + std::to_string(truth.size()) +
                                " ground-truth cells for a grid of " + std::to_string(count_.size()));
  }
  ObstacleCauseShares s;
  for (std::size_t k = 0; k < count_.size(); ++k) {
    if (truth[k] != 0) continue;
    std::uint32_t seen = 0;
    for (std::uint32_t n : count_[k]) seen += n;
    if (seen == 0) continue;
    ++s.cells;
    for (std::size_t c = 0; c < kNumObstacleCauses; ++c) {
      s.t_sum[c] += t_[k][c] / double(seen);
      s.observations[c] += count_[k][c];
    }
  }
  return s;
}

}  // namespace trav_costmap::eval
