// The measured climbing limit (sim/climb.hpp): below what friction alone allows on bare ground,
// lower in high grass, lower still with more drag, and the slip growing with the slope. Tolerances
// come from the bisection's step (ClimbOptions::tolerance_deg), never from exact values: Bullet may
// differ in the last bits between CPUs.
#include <gtest/gtest.h>

#include "../common/sim_config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

#include "trav_costmap/sim/climb.hpp"
#include "trav_costmap/sim/vehicle_model.hpp"

using namespace trav_costmap::sim;

namespace {

constexpr double kDeg = 180.0 / M_PI;

SimConfig testConfig() { return trav_costmap::test::simTestConfig(); }

/// The steepest slope [deg] on which the four wheels' grip, with the load moved to the rear
/// wheels, holds gravity's pull: per wheel min(μ·load, F_motor), the load on each axle shifted by
/// m·g·sin θ · h / wheelbase, h = base_link's height over the ground (the rigid body's centre of
/// mass). A static bound of the model, below atan(μ).
double loadTransferBound(const VehicleConfig& v, const VehicleModel& m) {
  const double w = m.totalMass() * 9.81, k = 2.0 * m.base_height / m.wheelbase;
  auto holds = [&](double t) {
    const double front = std::max(0.0, w / 4 * (std::cos(t) - k * std::sin(t)));
    const double rear = w / 4 * (std::cos(t) + k * std::sin(t));
    const double grip = 2 * std::min(v.friction_long * front, v.motor_force) + 2 * std::min(v.friction_long * rear, v.motor_force);
    return grip >= w * std::sin(t);
  };
  double lo = 0, hi = M_PI / 2;
  for (int i = 0; i < 60; ++i) (holds(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  return lo * kDeg;
}

}  // namespace

TEST(ClimbLimit, BareGroundIsBelowTheFrictionBoundAndWellAboveGentleSlopes) {
  const SimConfig c = testConfig();
  const ClimbOptions o;  // 0.8 m/s, bisection to 0.25 deg
  const ClimbLimit l = measureClimbLimit(c, GroundCondition::kBare, o);
  const double friction = std::atan(c.vehicle.friction_long) * kDeg;  // 38.7 deg
  const double bound = loadTransferBound(c.vehicle, loadVehicleModel(c.vehicle.urdf));
  EXPECT_LT(bound, friction - 1.0);
  EXPECT_FALSE(l.reached_max);
  EXPECT_LE(l.failed_deg - l.limit_deg, o.tolerance_deg + 1e-9);
  EXPECT_LT(l.limit_deg, bound + o.tolerance_deg) << "friction " << friction << " deg";
  EXPECT_GT(l.limit_deg, 30.0);
  // The bracket's ends are what they say: progress at the limit, none at the first failure.
  bool limit_ok = false, failed_ok = false;
  for (const SlopeRun& r : l.runs) {
    if (r.slope_deg == l.limit_deg) limit_ok = r.progress;
    if (r.slope_deg == l.failed_deg) failed_ok = !r.progress;
  }
  EXPECT_TRUE(limit_ok);
  EXPECT_TRUE(failed_ok);
  // Clearly climbable: 10 deg at nearly the commanded speed.
  const SlopeRun gentle = driveUphill(c, GroundCondition::kBare, 10.0, o);
  EXPECT_TRUE(gentle.progress);
  EXPECT_GT(gentle.mean_speed, 0.9 * o.speed);
}

TEST(ClimbLimit, HighGrassClimbsLessAndMoreDragLess) {
  SimConfig c = testConfig();
  const ClimbOptions o;
  const double bare = measureClimbLimit(c, GroundCondition::kBare, o).limit_deg;
  const double grass = measureClimbLimit(c, GroundCondition::kHighGrass, o).limit_deg;
  EXPECT_LT(grass, bare - 5.0);  // the drag takes most of the motors' force at 0.8 m/s
  EXPECT_GT(grass, 10.0);
  double previous = grass;
  for (double drag : {700.0, 850.0}) {
    c.vehicle.grass_drag = drag;
    const double l = measureClimbLimit(c, GroundCondition::kHighGrass, o).limit_deg;
    EXPECT_LT(l, previous - 2 * o.tolerance_deg) << "grass_drag " << drag;
    previous = l;
  }
  // The drag acts in grass only.
  EXPECT_NEAR(measureClimbLimit(c, GroundCondition::kBare, o).limit_deg, bare, 2 * o.tolerance_deg);
}

TEST(ClimbLimit, SlipGrowsWithTheSlope) {
  const SimConfig c = testConfig();
  for (GroundCondition g : {GroundCondition::kBare, GroundCondition::kHighGrass}) {
    ClimbOptions o;
    o.speed = 0.5;
    double previous = -1.0;
    for (double slope : {0.0, 8.0, 16.0, 24.0}) {
      const SlopeRun r = driveUphill(c, g, slope, o);
      EXPECT_NEAR(r.slip, 1.0 - r.mean_speed / o.speed, 1e-12);
      EXPECT_GT(r.slip, previous + 0.01) << groundConditionName(g) << " " << slope << " deg";
      EXPECT_GE(r.slip, -0.01);
      EXPECT_LE(r.slip, 1.0);
      previous = r.slip;
    }
  }
  // On flat bare ground the wheels roll without slip.
  EXPECT_NEAR(driveUphill(c, GroundCondition::kBare, 0.0).slip, 0.0, 0.01);
  // Beyond the limit it slides back: slip above 1.
  EXPECT_GT(driveUphill(c, GroundCondition::kBare, 37.0).slip, 1.0);
}

TEST(ClimbLimit, IsReproducibleAndRejectsBadInput) {
  const SimConfig c = testConfig();
  const ClimbLimit a = measureClimbLimit(c, GroundCondition::kHighGrass);
  const ClimbLimit b = measureClimbLimit(c, GroundCondition::kHighGrass);
  EXPECT_EQ(a.limit_deg, b.limit_deg);  // the same machine: bit-identical
  EXPECT_EQ(a.runs.size(), b.runs.size());
  ClimbOptions o;
  o.speed = 0.0;
  EXPECT_THROW(measureClimbLimit(c, GroundCondition::kBare, o), std::invalid_argument);
  o = ClimbOptions{};
  o.tolerance_deg = 0.0;
  EXPECT_THROW(measureClimbLimit(c, GroundCondition::kBare, o), std::invalid_argument);
  EXPECT_THROW(driveUphill(c, GroundCondition::kBare, -1.0), std::invalid_argument);
  EXPECT_EQ(parseGroundCondition("high_grass"), GroundCondition::kHighGrass);
  EXPECT_EQ(groundConditionName(GroundCondition::kBare), "bare");
  EXPECT_THROW(parseGroundCondition("mud"), std::invalid_argument);
}

TEST(ClimbLimit, TableAddsTheAskedSlopesOnceInOrder) {
  const SimConfig c = testConfig();
  ClimbOptions o;
  o.tolerance_deg = 3.0;  // a short bisection: the table, not the limit, is under test
  const ClimbLimit limit = measureClimbLimit(c, GroundCondition::kBare, o);
  // 0 and max_deg are always driven by the bisection; 10 never is (45 / 2^n).
  const ClimbLimit table = measureClimbTable(c, GroundCondition::kBare, o, {10.0, 0.0, 10.0, o.max_deg});
  EXPECT_EQ(table.limit_deg, limit.limit_deg);
  EXPECT_EQ(table.failed_deg, limit.failed_deg);
  ASSERT_EQ(table.runs.size(), limit.runs.size() + 1);
  for (std::size_t k = 1; k < table.runs.size(); ++k) EXPECT_LT(table.runs[k - 1].slope_deg, table.runs[k].slope_deg);
  EXPECT_EQ(table.runs.front().slope_deg, 0.0);
  EXPECT_EQ(table.runs[1].slope_deg, 10.0);
  EXPECT_TRUE(table.runs[1].progress);
  EXPECT_THROW(measureClimbTable(c, GroundCondition::kBare, o, {81.0}), std::invalid_argument);
}

TEST(ClimbLimit, ConditionListsAreCommaSeparatedNames) {
  EXPECT_EQ(parseGroundConditions("bare,high_grass"),
            (std::vector<GroundCondition>{GroundCondition::kBare, GroundCondition::kHighGrass}));
  EXPECT_EQ(parseGroundConditions("high_grass"), std::vector<GroundCondition>{GroundCondition::kHighGrass});
  for (const std::string bad : {"bare,mud", "", "bare,", ",bare"}) {
    try {
      parseGroundConditions(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("unknown ground condition '"), std::string::npos) << e.what();
    }
  }
}

TEST(ClimbLimit, SurveyGoesThroughConditionsThenSpeedsAndChecksFirst) {
  ClimbSurvey q;
  q.speeds = {0.5, 0.8};
  q.slopes = {10.0};
  q.options.tolerance_deg = 5.0;
  std::vector<std::pair<GroundCondition, double>> seen;
  measureClimbSurvey(testConfig(), q, [&](const ClimbLimit& l) {
    seen.emplace_back(l.condition, l.speed);
    EXPECT_EQ(std::count_if(l.runs.begin(), l.runs.end(), [](const SlopeRun& r) { return r.slope_deg == 10.0; }), 1);
  });
  const std::vector<std::pair<GroundCondition, double>> order{{GroundCondition::kBare, 0.5},
                                                              {GroundCondition::kBare, 0.8},
                                                              {GroundCondition::kHighGrass, 0.5},
                                                              {GroundCondition::kHighGrass, 0.8}};
  EXPECT_EQ(seen, order);
  // A bad value anywhere stops the survey before its first drive.
  int calls = 0;
  q.speeds = {0.5, 9.0};
  EXPECT_THROW(measureClimbSurvey(testConfig(), q, [&](const ClimbLimit&) { ++calls; }), std::invalid_argument);
  q.speeds = {0.5};
  q.slopes = {10.0, 81.0};
  EXPECT_THROW(measureClimbSurvey(testConfig(), q, [&](const ClimbLimit&) { ++calls; }), std::invalid_argument);
  EXPECT_EQ(calls, 0);
}
