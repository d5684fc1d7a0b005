// Pure pursuit and route waypoints.
#include "trav_costmap/sim/route.hpp"

#include "random.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trav_costmap::sim {

PurePursuit::PurePursuit(std::vector<Eigen::Vector2d> waypoints, double speed, double lookahead, double max_yaw_rate)
    : wp_(std::move(waypoints)), speed_(speed), lookahead_(lookahead), max_w_(max_yaw_rate) {
  if (wp_.empty()) throw std::invalid_argument("PurePursuit: the route has no waypoints");
  if (!(speed > 0)) throw std::invalid_argument("PurePursuit: speed must be > 0");
  if (!(lookahead > 0)) throw std::invalid_argument("PurePursuit: lookahead must be > 0");
  if (!(max_yaw_rate > 0)) throw std::invalid_argument("PurePursuit: max_yaw_rate must be > 0");
}

double PurePursuit::length() const {
  double l = 0;
  for (std::size_t k = 1; k < wp_.size(); ++k) l += (wp_[k] - wp_[k - 1]).norm();
  return l;
}

void PurePursuit::setSpeed(double speed) {
  if (!(speed > 0)) throw std::invalid_argument("PurePursuit: speed must be > 0");
  speed_ = speed;
}

std::pair<double, double> PurePursuit::command(const Eigen::Vector2d& pos, double yaw) {
  if (done_) return {0.0, 0.0};
  // Advance along the segments while the robot is past the end of the current one.
  while (seg_ + 1 < wp_.size()) {
    const Eigen::Vector2d a = wp_[seg_], b = wp_[seg_ + 1];
    const Eigen::Vector2d ab = b - a;
    const double t = ab.squaredNorm() > 1e-12 ? (pos - a).dot(ab) / ab.squaredNorm() : 1.0;
    if (t < 1.0 && (b - pos).norm() > lookahead_ * 0.5) break;
    ++seg_;
  }
  const Eigen::Vector2d last = wp_.back();
  if (seg_ + 1 >= wp_.size() && (last - pos).norm() < 0.3) {
    done_ = true;
    return {0.0, 0.0};
  }
  // Target: the point one lookahead ahead along the route from the robot's projection.
  Eigen::Vector2d target = last;
  {
    double remaining = lookahead_;
    Eigen::Vector2d from = pos;
    if (seg_ + 1 < wp_.size()) {
      const Eigen::Vector2d a = wp_[seg_], b = wp_[seg_ + 1];
      const Eigen::Vector2d ab = b - a;
      const double t = std::clamp((pos - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
      from = a + t * ab;
    }
    for (std::size_t k = seg_ + 1; k < wp_.size(); ++k) {
      const double d = (wp_[k] - from).norm();
      if (d >= remaining) {
        target = from + (wp_[k] - from) * (remaining / d);
        break;
      }
      remaining -= d;
      from = wp_[k];
    }
  }
  const Eigen::Vector2d rel = target - pos;
  const double alpha = std::remainder(std::atan2(rel.y(), rel.x()) - yaw, 2 * M_PI);
  const double dist = std::max(rel.norm(), 1e-3);
  if (std::abs(alpha) > M_PI / 3) return {0.0, std::copysign(std::min(max_w_, 1.0), alpha)};
  double v = speed_;
  double w = 2.0 * v * std::sin(alpha) / dist;
  if (std::abs(w) > max_w_) {
    v *= max_w_ / std::abs(w);
    w = std::copysign(max_w_, w);
  }
  // Slow down for the final approach.
  const double to_end = (last - pos).norm();
  if (seg_ + 2 >= wp_.size() && to_end < 1.0) v *= std::max(0.3, to_end);
  return {v, w};
}

void DriveVariationConfig::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("DriveVariationConfig: ") + what);
  };
  require(std::isfinite(min_speed) && min_speed > 0, "min_speed must be > 0");
  require(std::isfinite(max_speed) && max_speed >= min_speed, "max_speed must be >= min_speed");
  require(std::isfinite(hold_min) && hold_min > 0, "hold_min must be > 0");
  require(std::isfinite(hold_max) && hold_max >= hold_min, "hold_max must be >= hold_min");
  require(std::isfinite(turns_per_minute) && turns_per_minute >= 0, "turns_per_minute must be >= 0");
  require(std::isfinite(turn_yaw_rate_min) && turn_yaw_rate_min > 0, "turn_yaw_rate_min must be > 0");
  require(std::isfinite(turn_yaw_rate_max) && turn_yaw_rate_max >= turn_yaw_rate_min,
          "turn_yaw_rate_max must be >= turn_yaw_rate_min");
  require(std::isfinite(turn_duration_min) && turn_duration_min > 0, "turn_duration_min must be > 0");
  require(std::isfinite(turn_duration_max) && turn_duration_max >= turn_duration_min,
          "turn_duration_max must be >= turn_duration_min");
}

DriveVariationConfig parseSpeedRange(const std::string& text, double max_speed) {
  const auto colon = text.find(':');
  DriveVariationConfig v;
  const std::invalid_argument bad("--vary-speed needs LO:HI in m/s (e.g. 0.2:1.0), got '" + text + "'");
  if (colon == std::string::npos) throw bad;
  // Each side whole: "1.0abc" is refused, not read as 1.0.
  auto number = [&](const std::string& s) {
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0') throw bad;
    return x;
  };
  v.min_speed = number(text.substr(0, colon));
  v.max_speed = number(text.substr(colon + 1));
  if (!(v.min_speed > 0) || !(v.max_speed >= v.min_speed) || v.max_speed > max_speed)
    throw std::invalid_argument("--vary-speed " + text + ": needs 0 < LO <= HI <= vehicle.max_speed (" +
                                std::to_string(max_speed) + " m/s)");
  return v;
}

std::uint64_t driveVariationSeed(std::uint64_t scene_seed, const std::string& route) {
  // FNV-1a's steps, but an offset basis one digit short of the standard 14695981039346656037: the
  // seeds of the drives recorded so far came from it, so it stays.
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : route) h = (h ^ ch) * 1099511628211ull;
  return scene_seed ^ h;
}

DriveVariation::DriveVariation(const DriveVariationConfig& config, std::uint64_t seed)
    : cfg_(config), state_(detail::splitmix64(seed ^ 0xD21FE5A7ull)) {
  cfg_.validate();
  speed_ = uniform(cfg_.min_speed, cfg_.max_speed);
  next_change_ = uniform(cfg_.hold_min, cfg_.hold_max);
  scheduleTurn(0.0);
}

double DriveVariation::uniform(double lo, double hi) {
  state_ = detail::splitmix64(state_);
  return lo + (hi - lo) * detail::toUnit(state_);
}

void DriveVariation::scheduleTurn(double after) {
  if (cfg_.turns_per_minute <= 0) {
    turn_start_ = turn_end_ = INFINITY;
    return;
  }
  // Exponential waiting time: sharp turns come as a Poisson process.
  const double wait = -std::log(1.0 - uniform(0.0, 1.0)) * 60.0 / cfg_.turns_per_minute;
  turn_start_ = after + wait;
  turn_end_ = turn_start_ + uniform(cfg_.turn_duration_min, cfg_.turn_duration_max);
  const double rate = uniform(cfg_.turn_yaw_rate_min, cfg_.turn_yaw_rate_max);
  turn_rate_ = uniform(0.0, 1.0) < 0.5 ? -rate : rate;
}

double DriveVariation::speed(double t) {
  while (t >= next_change_) {
    speed_ = uniform(cfg_.min_speed, cfg_.max_speed);
    next_change_ += uniform(cfg_.hold_min, cfg_.hold_max);
  }
  return speed_;
}

double DriveVariation::turnRate(double t) {
  while (t >= turn_end_) scheduleTurn(turn_end_);
  return t >= turn_start_ ? turn_rate_ : 0.0;
}

std::vector<Eigen::Vector2d> routeWaypoints(const RouteConfig& route, const World& world, const Eigen::Vector2d& start) {
  std::vector<Eigen::Vector2d> wp;
  if (route.follow_trail) {
    const auto& c = world.trail().centre;
    if (c.size() < 2) throw std::invalid_argument("route follows the trail, but the scene has none");
    // Only the part of the trail at least 2 m inside the map, from the point nearest the start
    // toward the farther end.
    const double xlim = world.terrain().xMax() - 2.0, xmin = world.terrain().x0() + 2.0;
    std::vector<Eigen::Vector2d> inner;
    for (const auto& p : c)
      if (p.x() >= xmin && p.x() <= xlim && p.y() >= world.terrain().y0() + 2.0 && p.y() <= world.terrain().yMax() - 2.0)
        inner.push_back(p);
    if (inner.size() < 2) throw std::invalid_argument("route follows the trail, but the trail lies outside the map");
    std::size_t best = 0;
    for (std::size_t k = 0; k < inner.size(); ++k)
      if ((inner[k] - start).norm() < (inner[best] - start).norm()) best = k;
    if (inner.size() - 1 - best >= best) {
      wp.assign(inner.begin() + long(best), inner.end());
    } else {
      for (std::size_t k = best + 1; k-- > 0;) wp.push_back(inner[k]);
    }
  } else {
    for (const auto& [x, y] : route.waypoints) wp.emplace_back(x, y);
  }
  if (wp.empty()) throw std::invalid_argument("route has no waypoints");
  return wp;
}

}  // namespace trav_costmap::sim
