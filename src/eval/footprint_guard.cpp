#include "trav_costmap/eval/footprint_guard.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace trav_costmap::eval {

FootprintGuard::FootprintGuard(const WorldGrid& grid, const FootprintGuardConfig& config)
    : grid_(grid), config_(config), lethal_(grid.size(), 0) {
  if (!(config.half_length > 0 && config.half_width > 0 && config.horizon > 0 && config.step > 0 &&
        config.max_yaw_rate > 0) || config.yaw_samples < 2) {
    throw std::invalid_argument("FootprintGuard: sizes, horizon, step and max_yaw_rate must be > 0, yaw_samples >= 2");
  }
  // The filled rectangle, sampled at half a cell so that no cell it covers is skipped.
  const double d = 0.5 * grid.resolution;
  for (double x = -config.half_length; x <= config.half_length + 1e-9; x += d)
    for (double y = -config.half_width; y <= config.half_width + 1e-9; y += d) samples_.emplace_back(x, y);
}

void FootprintGuard::setLethal(const std::vector<std::uint8_t>& lethal) {
  if (lethal.size() != grid_.size()) throw std::invalid_argument("FootprintGuard: lethal map size differs from the grid");
  lethal_ = lethal;
}

bool FootprintGuard::footprintClear(const Eigen::Vector2d& p, double yaw) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (const Eigen::Vector2d& q : samples_) {
    int col, row;
    if (!grid_.cellOf(p.x() + c * q.x() - s * q.y(), p.y() + s * q.x() + c * q.y(), col, row)) continue;
    if (lethal_[std::size_t(row) * grid_.cols + col]) return false;
  }
  return true;
}

bool FootprintGuard::rolloutClear(const Eigen::Vector2d& position, double yaw, double v, double w) const {
  Eigen::Vector2d p = position;
  for (double t = config_.step; t <= config_.horizon + 1e-9; t += config_.step) {
    yaw += w * config_.step;
    p += v * config_.step * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    if (!footprintClear(p, yaw)) return false;
  }
  return true;
}

std::pair<double, double> FootprintGuard::command(const Eigen::Vector2d& position, double yaw,
                                                  std::pair<double, double> wanted) {
  replaced_ = false;
  const auto [v, w] = wanted;
  // Where the robot already overlaps a lethal cell every rollout "collides": nothing to choose.
  if (!footprintClear(position, yaw) || rolloutClear(position, yaw, v, w)) return wanted;
  replaced_ = true;
  double best = std::numeric_limits<double>::infinity();
  std::pair<double, double> choice{0.0, 0.0};
  for (double speed : {v, 0.5 * v}) {
    if (speed <= 0.0) continue;
    for (int k = 0; k < config_.yaw_samples; ++k) {
      const double wc = -config_.max_yaw_rate + 2.0 * config_.max_yaw_rate * k / (config_.yaw_samples - 1);
      const double score = std::abs(wc - w) + 2.0 * std::abs(speed - v);
      if (score < best && rolloutClear(position, yaw, speed, wc)) {
        best = score;
        choice = {speed, wc};
      }
    }
  }
  if (std::isfinite(best)) return choice;
  const double turn = std::copysign(config_.max_yaw_rate * 0.5, w == 0.0 ? 1.0 : w);
  if (rolloutClear(position, yaw, 0.0, turn)) return {0.0, turn};
  return {0.0, 0.0};
}

}  // namespace trav_costmap::eval
