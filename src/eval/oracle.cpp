#include "trav_costmap/eval/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "trav_costmap/core/semantic_classes.hpp"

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

/// Everything the climb measurement depends on, as text (the cache's key).
std::string climbKey(const sim::VehicleConfig& v, const sim::ClimbOptions& o) {
  std::ostringstream k;
  k.precision(17);
  k << v.urdf << '|' << v.max_speed << ' ' << v.max_yaw_rate << ' ' << v.max_accel << ' ' << v.max_yaw_accel << ' '
    << v.suspension_stiffness << ' ' << v.suspension_damping << ' ' << v.suspension_travel << ' ' << v.friction_long
    << ' ' << v.friction_lat << ' ' << v.slip_stiffness << ' ' << v.motor_force << ' ' << v.yaw_gain << ' '
    << v.grass_drag << ' ' << v.grass_drag_const << '|' << o.speed << ' ' << o.settle_s << ' ' << o.window_s << ' '
    << o.min_speed_fraction << ' ' << o.max_deg << ' ' << o.tolerance_deg;
  return k.str();
}

/// The measured climbing limits (bare, high grass) [deg], once per key in the process.
std::pair<double, double> measuredClimb(const sim::VehicleConfig& vehicle, const sim::ClimbOptions& options) {
  static std::mutex mutex;
  static std::map<std::string, std::pair<double, double>> cache;
  const std::string key = climbKey(vehicle, options);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  sim::SimConfig config;  // the default physics rate (both scenes')
  config.vehicle = vehicle;
  config.camera.enabled = false;
  const std::pair<double, double> limits{
      sim::measureClimbLimit(config, sim::GroundCondition::kBare, options).limit_deg,
      sim::measureClimbLimit(config, sim::GroundCondition::kHighGrass, options).limit_deg};
  const std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, limits).first->second;  // a racing thread measured the same
}

}  // namespace

VehicleLimits vehicleLimits(const sim::VehicleConfig& vehicle, const sim::VehicleModel& model,
                            const sim::EventConfig& events, const sim::ClimbOptions& climb) {
  const double mass = model.totalMass();
  if (!(mass > 0.0) || !(vehicle.motor_force > 0.0) || !(vehicle.friction_long > 0.0) ||
      !(vehicle.max_accel >= 0.0) || !(events.rollover_deg > 0.0 && events.rollover_deg <= 90.0)) {
    throw std::invalid_argument("vehicleLimits: needs a positive mass, motor force and friction, an acceleration "
                                "limit >= 0 and a rollover limit in (0, 90] deg");
  }
  if (!(events.stuck_time > 0.0) || !(events.stuck_distance > 0.0))
    throw std::invalid_argument("vehicleLimits: needs a positive stuck_time and stuck_distance");
  const double drive = 4.0 * vehicle.motor_force;  // four driven wheels (skid steer)
  // Climbing means moving faster than the simulator's stuck rule (stuck_distance in stuck_time):
  // slower than that on a slope, a trial ends "stuck".
  sim::ClimbOptions options = climb;
  options.min_speed_fraction = std::min(1.0, events.stuck_distance / events.stuck_time / climb.speed);
  options.validate();
  VehicleLimits l;
  l.static_climb_deg = steepestWith(0.0, vehicle.friction_long, drive, mass) * kDeg;
  l.start_deg = steepestWith(vehicle.max_accel, vehicle.friction_long, drive, mass) * kDeg;
  l.rollover_deg = events.rollover_deg;
  std::tie(l.climb_deg, l.climb_grass_deg) = measuredClimb(vehicle, options);
  if (!(l.climb_deg > 0.0))
    throw std::invalid_argument("vehicleLimits: the vehicle makes no progress uphill even on flat ground");
  // In grass not even flat ground at the required pace: nothing in grass is climbable, which
  // climbDeg's "0 = as bare ground" cannot say; the smallest positive limit makes all of it lethal
  // but level ground.
  if (!(l.climb_grass_deg > 0.0)) l.climb_grass_deg = 1e-6;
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
                            const VehicleLimits& limits, double grass_radius) {
  const std::size_t n = std::size_t(gt.cols) * std::size_t(gt.rows);
  if (gt.traversable.size() != n || slope_deg.size() != n)
    throw std::invalid_argument("oracleCostmap: the ground truth and the slopes must cover the same cells");
  if (gt.label.size() != n) throw std::invalid_argument("oracleCostmap: the ground truth needs a class per cell");
  if (!(limits.climb_deg > 0.0) || !(limits.climb_grass_deg >= 0.0))
    throw std::invalid_argument("oracleCostmap: climb_deg must be > 0 and climb_grass_deg >= 0");
  if (!(grass_radius >= 0.0) || !std::isfinite(grass_radius))
    throw std::invalid_argument("oracleCostmap: grass_radius must be >= 0 and finite");
  // Cells with high grass within grass_radius: the grass cells dilated by a disc.
  std::vector<std::uint8_t> grass(n, 0);
  const int reach = int(std::floor(grass_radius / gt.resolution + 1e-9));
  for (int r = 0; r < gt.rows; ++r)
    for (int c = 0; c < gt.cols; ++c) {
      if (gt.label[std::size_t(r) * gt.cols + c] != semantic::kHighGrass) continue;
      for (int dr = -reach; dr <= reach; ++dr)
        for (int dc = -reach; dc <= reach; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= gt.rows || cc >= gt.cols || dr * dr + dc * dc > reach * reach) continue;
          grass[std::size_t(rr) * gt.cols + cc] = 1;
        }
    }
  OracleCostmap o;
  o.traversability.resize(n);
  o.lethal.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double limit = limits.climbDeg(grass[k] != 0);
    const bool lethal = gt.traversable[k] == 0 || !(slope_deg[k] <= limit);
    o.lethal[k] = lethal ? 1 : 0;
    o.traversability[k] = lethal ? 0.0f : float(1.0 - slope_deg[k] / limit);
  }
  return o;
}

}  // namespace trav_costmap::eval
