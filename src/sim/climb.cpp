// The vehicle's climbable slope per ground condition, measured on an inclined plane (climb.hpp).
#include "trav_costmap/sim/climb.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/sim/simulator.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::sim {
namespace {

constexpr double kRad = M_PI / 180.0;
constexpr double kPartSeconds = 0.5;  // the window's parts checked for sliding back [s]
constexpr double kPlaneWidth = 4.0;   // across the slope [m]
constexpr double kMargin = 3.0;       // plane beyond the start (room to slide back) and the end [m]

}  // namespace

World inclinedPlane(double length, double slope_deg, GroundCondition condition) {
  constexpr double kRes = 0.1;
  const int nx = int(std::ceil(length / kRes)) + 1, ny = int(std::ceil(kPlaneWidth / kRes)) + 1;
  Terrain t(nx, ny, kRes, 0.0, -0.5 * (ny - 1) * kRes);
  const double k = std::tan(slope_deg * kRad);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) t.at(i, j) = float(k * i * kRes);
  std::vector<SceneObject> objects;
  if (condition == GroundCondition::kHighGrass) {
    SceneObject grass;
    grass.shape = ShapeType::kGrass;
    grass.label = semantic::kHighGrass;
    grass.solid = false;
    const double half_x = 0.5 * (nx - 1) * kRes;
    const double radius = std::hypot(half_x, 0.5 * kPlaneWidth) + 1.0;  // covers the whole plane
    grass.center = Eigen::Vector3f(float(half_x), 0.0f, float(k * half_x));
    grass.size = Eigen::Vector3f(float(radius), float(radius), 1.0f);
    grass.grass_height = 0.8f;
    objects.push_back(grass);
  }
  return World(std::move(t), std::move(objects));
}

std::string groundConditionName(GroundCondition condition) {
  switch (condition) {
    case GroundCondition::kBare: return "bare";
    case GroundCondition::kHighGrass: return "high_grass";
  }
  return "bare";
}

GroundCondition parseGroundCondition(const std::string& name) {
  if (name == "bare") return GroundCondition::kBare;
  if (name == "high_grass") return GroundCondition::kHighGrass;
  throw std::invalid_argument("unknown ground condition '" + name + "' (bare or high_grass)");
}

std::vector<GroundCondition> parseGroundConditions(const std::string& names) {
  std::vector<GroundCondition> out;
  std::size_t pos = 0;
  while (pos <= names.size()) {  // `<=`: an empty item (",," or a trailing comma) is refused too
    const std::size_t comma = std::min(names.find(',', pos), names.size());
    out.push_back(parseGroundCondition(names.substr(pos, comma - pos)));
    pos = comma + 1;
  }
  return out;
}

void ClimbOptions::validate() const {
  if (!(speed > 0.0 && speed <= 5.0)) throw std::invalid_argument("ClimbOptions: speed must be in (0, 5] m/s");
  if (!(settle_s >= 0.0 && settle_s <= 60.0)) throw std::invalid_argument("ClimbOptions: settle_s must be in [0, 60] s");
  if (!(window_s >= kPartSeconds && window_s <= 60.0))
    throw std::invalid_argument("ClimbOptions: window_s must be in [0.5, 60] s");
  if (!(min_speed_fraction > 0.0 && min_speed_fraction <= 1.0))
    throw std::invalid_argument("ClimbOptions: min_speed_fraction must be in (0, 1]");
  if (!(max_deg > 0.0 && max_deg <= 80.0)) throw std::invalid_argument("ClimbOptions: max_deg must be in (0, 80] deg");
  if (!(tolerance_deg >= 0.01 && tolerance_deg <= max_deg))
    throw std::invalid_argument("ClimbOptions: tolerance_deg must be in [0.01, max_deg] deg");
}

SlopeRun driveUphill(const SimConfig& config, GroundCondition condition, double slope_deg, const ClimbOptions& options) {
  options.validate();
  if (!(slope_deg >= 0.0 && slope_deg <= 80.0)) throw std::invalid_argument("driveUphill: slope must be in [0, 80] deg");
  SimConfig c = config;
  c.camera.enabled = false;
  c.start_x = kMargin, c.start_y = 0.0, c.start_yaw = 0.0;
  c.routes.clear();
  if (c.vehicle.urdf.empty()) c.vehicle.urdf = defaultDataDir() + "/urdf/husky_like.urdf";  // as loadSimConfig does
  const double speed = std::min(options.speed, c.vehicle.max_speed);
  const double length = 2 * kMargin + (options.settle_s + options.window_s) * speed * 1.2;
  Simulator sim(c, inclinedPlane(length, slope_deg, condition));
  sim.resetPose(kMargin, 0.0, 0.0);
  sim.setCommand(options.speed, 0.0);

  const Eigen::Vector3d uphill(std::cos(slope_deg * kRad), 0.0, std::sin(slope_deg * kRad));
  bool failed = false;  // rolled over or left the plane
  auto stepFor = [&](double seconds) {
    const std::int64_t end = sim.timeNs() + std::int64_t(std::llround(seconds * 1e9));
    while (sim.timeNs() < end && !failed) {
      sim.step();
      for (const SimEvent& e : sim.events())
        if (e.type == EventType::kRollover || e.type == EventType::kLeftMap) failed = true;
    }
  };
  stepFor(options.settle_s);
  SlopeRun run;
  run.slope_deg = slope_deg;
  const int parts = std::max(1, int(std::floor(options.window_s / kPartSeconds + 1e-9)));
  const double part_s = options.window_s / parts;
  const Eigen::Vector3d start = sim.state().pose.translation();
  run.slowest_speed = std::numeric_limits<double>::infinity();
  Eigen::Vector3d at = start;
  for (int p = 0; p < parts && !failed; ++p) {
    stepFor(part_s);
    const Eigen::Vector3d now = sim.state().pose.translation();
    run.slowest_speed = std::min(run.slowest_speed, (now - at).dot(uphill) / part_s);
    at = now;
  }
  run.mean_speed = (at - start).dot(uphill) / options.window_s;
  if (failed) {
    run.mean_speed = std::min(run.mean_speed, 0.0);
    run.slowest_speed = std::min(run.slowest_speed, 0.0);
  }
  run.slip = 1.0 - run.mean_speed / options.speed;
  run.progress = !failed && run.mean_speed >= options.min_speed_fraction * options.speed && run.slowest_speed > 0.0;
  return run;
}

ClimbLimit measureClimbLimit(const SimConfig& config, GroundCondition condition, const ClimbOptions& options) {
  options.validate();
  ClimbLimit out;
  out.condition = condition;
  out.speed = options.speed;
  auto drive = [&](double slope) {
    out.runs.push_back(driveUphill(config, condition, slope, options));
    return out.runs.back().progress;
  };
  if (!drive(0.0)) {  // not even flat ground: the limit is 0
    out.limit_deg = 0.0;
    out.failed_deg = 0.0;
    return out;
  }
  if (drive(options.max_deg)) {
    out.limit_deg = out.failed_deg = options.max_deg;
    out.reached_max = true;
    return out;
  }
  double lo = 0.0, hi = options.max_deg;  // lo climbs, hi does not
  while (hi - lo > options.tolerance_deg) {
    const double mid = 0.5 * (lo + hi);
    (drive(mid) ? lo : hi) = mid;
  }
  out.limit_deg = lo;
  out.failed_deg = hi;
  return out;
}

ClimbLimit measureClimbTable(const SimConfig& config, GroundCondition condition, const ClimbOptions& options,
                             const std::vector<double>& slopes) {
  ClimbLimit out = measureClimbLimit(config, condition, options);
  for (const double s : slopes)
    if (std::none_of(out.runs.begin(), out.runs.end(), [&](const SlopeRun& r) { return r.slope_deg == s; }))
      out.runs.push_back(driveUphill(config, condition, s, options));
  std::sort(out.runs.begin(), out.runs.end(),
            [](const SlopeRun& a, const SlopeRun& b) { return a.slope_deg < b.slope_deg; });
  return out;
}

void ClimbSurvey::validate() const {
  for (const double s : slopes)
    if (!(s >= 0.0 && s <= 80.0)) throw std::invalid_argument("ClimbSurvey: each slope must be in [0, 80] deg");
  for (const double v : speeds) {
    ClimbOptions check = options;
    check.speed = v;
    check.validate();
  }
}

void measureClimbSurvey(const SimConfig& config, const ClimbSurvey& survey,
                        const std::function<void(const ClimbLimit&)>& each) {
  survey.validate();
  ClimbOptions o = survey.options;
  for (const GroundCondition g : survey.conditions)
    for (const double v : survey.speeds) {
      o.speed = v;
      each(measureClimbTable(config, g, o, survey.slopes));
    }
}

}  // namespace trav_costmap::sim
