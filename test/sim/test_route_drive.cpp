// trav_sim's drives as library calls (sim/route.hpp's drive variation options, sim/route_drive.hpp):
// the speed range and seed of a varied drive, the robot placed on a route's start, a route driven
// to its end, its duration or off the map, and the benchmark's timed drive.
#include <gtest/gtest.h>

#include "../common/sim_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "trav_costmap/sim/route.hpp"
#include "trav_costmap/sim/route_drive.hpp"
#include "trav_costmap/sim/simulator.hpp"

using namespace trav_costmap::sim;

namespace {

SimConfig testConfig() { return trav_costmap::test::simTestConfig(); }

RouteConfig straightRoute(double x0, double y0, double x1, double y1) {
  RouteConfig r;
  r.speed = 1.0;
  r.lookahead = 1.0;
  r.waypoints = {{x0, y0}, {x1, y1}};
  return r;
}

std::string rangeError(const std::string& text, double max_speed) {
  try {
    parseSpeedRange(text, max_speed);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(SimDriveVariation, SpeedRangeIsLoHiWithinTheVehiclesLimit) {
  const DriveVariationConfig v = parseSpeedRange("0.2:1.0", 1.0);
  EXPECT_EQ(v.min_speed, 0.2);
  EXPECT_EQ(v.max_speed, 1.0);
  EXPECT_EQ(v.turns_per_minute, DriveVariationConfig{}.turns_per_minute);  // the other fields keep their defaults
  EXPECT_EQ(parseSpeedRange("0.5:0.5", 1.0).max_speed, 0.5);
  for (const std::string bad : {"fast", "0.2", "0.2-1.0", "x:1", ":1", "0.2:", "0.2:1.0abc", "0.2x:1.0"})
    EXPECT_EQ(rangeError(bad, 1.0), "--vary-speed needs LO:HI in m/s (e.g. 0.2:1.0), got '" + bad + "'") << bad;
  for (const std::string bad : {"0:1", "-0.1:0.5", "0.8:0.5", "0.2:1.5", "nan:1"})
    EXPECT_EQ(rangeError(bad, 1.0),
              "--vary-speed " + bad + ": needs 0 < LO <= HI <= vehicle.max_speed (1.000000 m/s)") << bad;
}

TEST(SimDriveVariation, SeedIsTheScenesMixedWithTheRoutesName) {
  // The hash of the route's name, values computed apart from the code (Python): recorded training
  // drives are reproduced only while it stays. Its offset basis is not FNV-1a's standard one.
  EXPECT_EQ(driveVariationSeed(0, ""), 1469598103934665603ull);
  EXPECT_EQ(driveVariationSeed(0, "a"), 4953267810257967366ull);
  EXPECT_EQ(driveVariationSeed(5, "a"), 5ull ^ 4953267810257967366ull);
  EXPECT_EQ(driveVariationSeed(1, "trail"), 1ull ^ 9293437986751803241ull);
  EXPECT_NE(driveVariationSeed(1, "trail"), driveVariationSeed(1, "loop"));
}

TEST(SimDriveVariation, SpeedsOfAParsedRangeStayInItAndRepeatForASeed) {
  const DriveVariationConfig v = parseSpeedRange("0.4:0.7", 1.0);
  DriveVariation a(v, driveVariationSeed(3, "trail")), b(v, driveVariationSeed(3, "trail"));
  DriveVariation other(v, driveVariationSeed(3, "loop"));
  int differs = 0;
  for (int k = 0; k < 3000; ++k) {  // 300 s at 10 Hz
    const double t = 0.1 * k, s = a.speed(t);
    ASSERT_GE(s, 0.4) << t;
    ASSERT_LE(s, 0.7) << t;
    ASSERT_EQ(s, b.speed(t)) << t;
    differs += s != other.speed(t);
  }
  EXPECT_GT(differs, 1500);  // another route, another drive
}

TEST(SimRouteDrive, StartsOnTheFirstWaypointFacingTheSecond) {
  Simulator sim(testConfig(), makeFlatWorld(30));
  RouteConfig r = straightRoute(2, 1, 2, 6);
  r.speed = 0.6;
  PurePursuit pp = startOnRoute(sim, r);
  const VehicleState s = sim.state();
  EXPECT_NEAR(s.pose.translation().x(), 2.0, 1e-6);
  EXPECT_NEAR(s.pose.translation().y(), 1.0, 1e-6);
  EXPECT_NEAR(s.yaw, M_PI / 2, 1e-6);
  EXPECT_EQ(pp.speed(), 0.6);
  ASSERT_EQ(pp.waypoints().size(), 2u);
  EXPECT_EQ(pp.waypoints()[1], Eigen::Vector2d(2, 6));
}

TEST(SimRouteDrive, StopsAtTheRoutesEndItsDurationOrTheMapsEdge) {
  {
    Simulator sim(testConfig(), makeFlatWorld(30));
    PurePursuit pp = startOnRoute(sim, straightRoute(0, 0, 3, 0));
    int reports = 0;
    EXPECT_EQ(driveRoute(sim, pp, nullptr, 60.0, [&](const VehicleState&) { ++reports; }), DriveEnd::kRouteDone);
    EXPECT_TRUE(pp.done());
    EXPECT_LT(sim.time(), 20.0);
    EXPECT_EQ(reports, int(std::floor(sim.time())) + 1);  // after the first step, then once a second
  }
  {
    Simulator sim(testConfig(), makeFlatWorld(30));
    PurePursuit pp = startOnRoute(sim, straightRoute(-10, 0, 10, 0));
    int reports = 0;
    EXPECT_EQ(driveRoute(sim, pp, nullptr, 1.5, [&](const VehicleState&) { ++reports; }), DriveEnd::kDuration);
    EXPECT_GE(sim.time(), 1.5);
    EXPECT_LT(sim.time(), 1.52);
    EXPECT_EQ(reports, 2);
  }
  {
    Simulator sim(testConfig(), makeFlatWorld(8));
    PurePursuit pp = startOnRoute(sim, straightRoute(0, 0, 20, 0));
    EXPECT_EQ(driveRoute(sim, pp, nullptr, 30.0), DriveEnd::kLeftMap);
    EXPECT_LT(sim.time(), 15.0);
  }
}

TEST(SimRouteDrive, VariationSetsTheCruiseSpeed) {
  Simulator sim(testConfig(), makeFlatWorld(30));
  PurePursuit pp = startOnRoute(sim, straightRoute(-10, 0, 10, 0));
  DriveVariation v(parseSpeedRange("0.3:0.5", 1.0), 1);
  EXPECT_EQ(driveRoute(sim, pp, &v, 3.0), DriveEnd::kDuration);
  EXPECT_GE(pp.speed(), 0.3);
  EXPECT_LE(pp.speed(), 0.5);
}

TEST(SimBenchmark, DrivesTheForestLoopAtTheAskedCamera) {
  const SimConfig c = benchmarkConfig("", defaultDataDir(), 64, 48);
  EXPECT_EQ(c.preset, "forest");
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.camera.width, 64);
  EXPECT_EQ(c.camera.height, 48);
  EXPECT_EQ(c.camera.rate, 10);
  EXPECT_EQ(c.physics_rate, 200);
  EXPECT_EQ(c.imu.rate, 200);
  const BenchmarkRun run = runBenchmark(c, 0.35);
  EXPECT_GE(run.sim_seconds, 0.35);
  EXPECT_LT(run.sim_seconds, 0.36);
  EXPECT_GE(run.frames, 3u);  // 10 Hz over 0.35 s
  EXPECT_LE(run.frames, 4u);
  EXPECT_GT(run.points, 0u);
  EXPECT_GT(run.wall_seconds, 0.0);
  EXPECT_DOUBLE_EQ(run.pointsPerFrame(), double(run.points) / double(run.frames));
  EXPECT_DOUBLE_EQ(run.realTimeFactor(), run.sim_seconds / run.wall_seconds);
  EXPECT_EQ(BenchmarkRun{}.pointsPerFrame(), 0.0);
  EXPECT_THROW(benchmarkConfig("/nonexistent.yaml", defaultDataDir(), 64, 48), std::exception);
}
