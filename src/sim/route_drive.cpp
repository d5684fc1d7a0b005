// Route drives and the real-time benchmark.
#include "trav_costmap/sim/route_drive.hpp"

#include <chrono>
#include <cmath>
#include <vector>

namespace trav_costmap::sim {

PurePursuit startOnRoute(Simulator& sim, const RouteConfig& route) {
  const SimConfig& c = sim.config();
  std::vector<Eigen::Vector2d> wps = routeWaypoints(route, sim.world(), {c.start_x, c.start_y});
  if (wps.size() >= 2) {
    const Eigen::Vector2d dir = wps[1] - wps[0];
    sim.resetPose(wps[0].x(), wps[0].y(), std::atan2(dir.y(), dir.x()));
  }
  return PurePursuit(wps, route.speed, route.lookahead, c.vehicle.max_yaw_rate);
}

DriveEnd driveRoute(Simulator& sim, PurePursuit& follower, DriveVariation* variation, double duration,
                    const std::function<void(const VehicleState&)>& on_second) {
  const std::int64_t end = std::int64_t(duration * 1e9);
  std::int64_t next_report = 0;
  while (sim.timeNs() < end && !follower.done()) {
    const VehicleState s = sim.state();
    if (variation) follower.setSpeed(variation->speed(sim.time()));
    const auto [v, w] = follower.command(s.pose.translation().head<2>(), s.yaw);
    // A sharp turn only while driving: a pulse during a turn in place would change the route taken.
    sim.setCommand(v, w + (variation && v > 0 ? variation->turnRate(sim.time()) : 0.0));
    sim.step();
    const bool left = !sim.events().empty() && sim.events().back().type == EventType::kLeftMap;
    if (sim.timeNs() >= next_report) {
      next_report += 1'000'000'000;
      if (on_second) on_second(s);
    }
    if (left) return DriveEnd::kLeftMap;
  }
  return follower.done() ? DriveEnd::kRouteDone : DriveEnd::kDuration;
}

SimConfig benchmarkConfig(const std::string& override_file, const std::string& data_dir, int width, int height) {
  SimConfig c = loadSimConfig("forest", 1, override_file, data_dir);
  c.camera.width = width;
  c.camera.height = height;
  c.camera.rate = 10;
  c.physics_rate = 200;
  c.imu.rate = 200;
  c.validate();
  return c;
}

namespace {

/// Counts the points of the camera frames' clouds and drops everything else.
struct PointCounter : SensorSink {
  std::size_t points = 0;
  void onCamera(const CameraFrame& f) override { points += f.cloud.size(); }
};

}  // namespace

BenchmarkRun runBenchmark(const SimConfig& config, double seconds) {
  Simulator sim(config);
  PointCounter sink;
  sim.setSink(&sink);
  const RouteConfig& loop = config.routes.at("loop");
  // From the config's start pose at the follower's default yaw-rate limit (not startOnRoute): the
  // drive the real-time factors in launch_docs/simulator.md were measured on.
  PurePursuit pp(routeWaypoints(loop, sim.world(), {config.start_x, config.start_y}), loop.speed, loop.lookahead);
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t end = std::int64_t(seconds * 1e9);
  while (sim.timeNs() < end) {
    const VehicleState s = sim.state();
    const auto [v, w] = pp.command(s.pose.translation().head<2>(), s.yaw);
    sim.setCommand(v, w);
    sim.step();
  }
  BenchmarkRun run;
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.sim_seconds = sim.time();
  run.frames = sim.cameraFrames();
  run.points = sink.points;
  return run;
}

}  // namespace trav_costmap::sim
