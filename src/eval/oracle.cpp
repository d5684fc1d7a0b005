#include "trav_costmap/eval/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace trav_costmap::eval {
namespace {

constexpr double kGravity = 9.81;
constexpr double kDeg = 180.0 / M_PI;

/// The largest slope [rad] on which the wheels' drive force, limited by friction and by the
/// motors, still exceeds gravity's pull down the slope plus `accel` [m/s²]. 0 when not even flat
/// ground allows that acceleration.
double steepestWith(double accel, double mu, double drive_force, double mass) {
  auto holds = [&](double theta) {
    const double available = std::min(mu * mass * kGravity * std::cos(theta), drive_force);
    return available >= mass * (kGravity * std::sin(theta) + accel);
  };
  if (!holds(0.0)) return 0.0;
  double lo = 0.0, hi = M_PI / 2;  // holds(lo), !holds(hi): gravity's whole weight, no friction left
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

VehicleLimits vehicleLimits(const sim::VehicleConfig& vehicle, const sim::VehicleModel& model,
                            const sim::EventConfig& events) {
  const double mass = model.totalMass();
  if (!(mass > 0.0) || !(vehicle.motor_force > 0.0) || !(vehicle.friction_long > 0.0) ||
      !(vehicle.max_accel >= 0.0) || !(events.rollover_deg > 0.0 && events.rollover_deg <= 90.0)) {
    throw std::invalid_argument("vehicleLimits: needs a positive mass, motor force and friction, an acceleration "
                                "limit >= 0 and a rollover limit in (0, 90] deg");
  }
  const double drive = 4.0 * vehicle.motor_force;  // four driven wheels (skid steer)
  VehicleLimits l;
  l.climb_deg = steepestWith(0.0, vehicle.friction_long, drive, mass) * kDeg;
  l.start_deg = steepestWith(vehicle.max_accel, vehicle.friction_long, drive, mass) * kDeg;
  l.rollover_deg = events.rollover_deg;
  return l;
}

double steepestSlopeNear(const sim::Terrain& terrain, const Eigen::Vector2d& p, double radius) {
  constexpr double kStep = 0.1;
  const int n = int(std::floor(std::max(0.0, radius) / kStep));
  double steepest = 0.0;
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      if (double(i * i + j * j) * kStep * kStep > radius * radius) continue;
      const Eigen::Vector3f up = terrain.normal(float(p.x() + i * kStep), float(p.y() + j * kStep));
      steepest = std::max(steepest, std::acos(std::clamp(double(up.z()), -1.0, 1.0)) * kDeg);
    }
  return steepest;
}

std::vector<float> groundSlopeDeg(const sim::Terrain& terrain, const WorldGrid& grid, double radius) {
  std::vector<float> out(grid.size(), 0.0f);
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      out[std::size_t(r) * grid.cols + c] = float(steepestSlopeNear(terrain, grid.centre(c, r), radius));
  return out;
}

OracleCostmap oracleCostmap(const sim::GroundTruthGrid& gt, const std::vector<float>& slope_deg,
                            const VehicleLimits& limits) {
  const std::size_t n = std::size_t(gt.cols) * std::size_t(gt.rows);
  if (gt.traversable.size() != n || slope_deg.size() != n)
    throw std::invalid_argument("oracleCostmap: the ground truth and the slopes must cover the same cells");
  if (!(limits.climb_deg > 0.0)) throw std::invalid_argument("oracleCostmap: climb_deg must be > 0");
  OracleCostmap o;
  o.traversability.resize(n);
  o.lethal.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool lethal = gt.traversable[k] == 0 || !(slope_deg[k] <= limits.climb_deg);
    o.lethal[k] = lethal ? 1 : 0;
    o.traversability[k] = lethal ? 0.0f : float(1.0 - slope_deg[k] / limits.climb_deg);
  }
  return o;
}

}  // namespace trav_costmap::eval
