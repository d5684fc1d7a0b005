// The navigation upper bound: the vehicle's limits from its dynamics, the oracle's costmap from the
// ground truth, and the oracle driving a trial (oracle.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/eval/experiments.hpp"
#include "trav_costmap/eval/oracle.hpp"
#include "trav_costmap/eval/oracle_grid.hpp"
#include "trav_costmap/sim/sim_config.hpp"

using namespace trav_costmap;
using namespace trav_costmap::eval;

namespace {

constexpr double kDeg = M_PI / 180.0;

sim::VehicleModel husky() { return sim::VehicleModel{}; }  // the shipped URDF's values (vehicle_model.hpp)

/// A rock at (x, 0) on the ground, `radius` wide and `height` tall.
sim::SceneObject rockAt(float x, float radius, float height) {
  sim::SceneObject rock;
  rock.shape = sim::ShapeType::kEllipsoid;
  rock.label = semantic::kRock;
  rock.center = Eigen::Vector3f(x, 0.0f, 0.0f);
  rock.size = Eigen::Vector3f(radius, radius, height);
  return rock;
}

}  // namespace

TEST(VehicleLimits, FrictionBoundsTheMeasuredClimbAndLimitsTheStart) {
  const sim::VehicleConfig v;  // μ_long 0.8, 110 N per wheel, 3 m/s²
  const sim::EventConfig e;
  const VehicleLimits l = vehicleLimits(v, husky(), e);
  // Static: 4 × 110 N exceeds friction's μ·m·g·cos θ before gravity's pull wins: tan θ = μ.
  EXPECT_NEAR(l.static_climb_deg, std::atan(0.8) / kDeg, 1e-6);  // bisection to 2^-60 rad
  // Measured on bare ground: below it (the front wheels lose their load first), far above 10°.
  const double step = sim::ClimbOptions{}.tolerance_deg;
  EXPECT_LT(l.climb_deg, l.static_climb_deg - 1.0);
  EXPECT_GT(l.climb_deg, 30.0);
  // In high grass the drag takes most of the motors' force: at the stuck rule's 0.04 m/s it climbs
  // about 4 degrees less than on bare ground.
  EXPECT_LT(l.climb_grass_deg, l.climb_deg - 2.0);
  EXPECT_GT(l.climb_grass_deg, 20.0);
  EXPECT_DOUBLE_EQ(l.climbDeg(true), l.climb_grass_deg);
  EXPECT_DOUBLE_EQ(l.climbDeg(false), l.climb_deg);
  // Starting uphill at 3 m/s²: sin θ + a / g = μ cos θ at the limit.
  const double s = l.start_deg * kDeg;
  EXPECT_NEAR(std::sin(s) + 3.0 / 9.81, 0.8 * std::cos(s), 1e-9);
  EXPECT_GT(l.start_deg, 20.0);
  EXPECT_LT(l.start_deg, l.climb_deg);
  EXPECT_DOUBLE_EQ(l.rollover_deg, 45.0);  // copied
  // Cached: the same numbers again. A stricter stuck rule (0.5 m in 5 s: 0.1 m/s) leaves less grass
  // climbable; on bare ground the grip gives out suddenly, whatever the pace.
  const VehicleLimits again = vehicleLimits(v, husky(), e);
  EXPECT_EQ(again.climb_deg, l.climb_deg);
  EXPECT_EQ(again.climb_grass_deg, l.climb_grass_deg);
  sim::EventConfig strict = e;
  strict.stuck_distance = 0.5;
  const VehicleLimits strict_limits = vehicleLimits(v, husky(), strict);
  EXPECT_LT(strict_limits.climb_grass_deg, l.climb_grass_deg - 2 * step);
  EXPECT_NEAR(strict_limits.climb_deg, l.climb_deg, 2 * step);
  strict.stuck_time = 0.0;
  EXPECT_THROW(vehicleLimits(v, husky(), strict), std::invalid_argument);
  // More drag, less grass climbed; bare ground unchanged.
  sim::VehicleConfig draggy = v;
  draggy.grass_drag = 800.0;
  const VehicleLimits d = vehicleLimits(draggy, husky(), e);
  EXPECT_LT(d.climb_grass_deg, l.climb_grass_deg - 2 * step);
  EXPECT_NEAR(d.climb_deg, l.climb_deg, 2 * step);
}

TEST(VehicleLimits, WeakMotorsLimitTheClimb) {
  sim::VehicleConfig v;
  v.motor_force = 60.0;  // 240 N for m·g ≈ 555 N
  const sim::VehicleModel m = husky();
  const VehicleLimits l = vehicleLimits(v, m, sim::EventConfig{});
  EXPECT_NEAR(std::sin(l.static_climb_deg * kDeg), 240.0 / (m.totalMass() * 9.81), 1e-9);
  EXPECT_LT(l.static_climb_deg, std::atan(0.8) / kDeg - 5.0);
  // All four wheels at the motors' limit: the measured climb is near the static one, a little
  // below because it starts from rest and near the limit the spare force accelerates it slowly
  // (24.3 deg measured against 25.6 deg here).
  EXPECT_LT(l.climb_deg, l.static_climb_deg + sim::ClimbOptions{}.tolerance_deg);
  EXPECT_GT(l.climb_deg, l.static_climb_deg - 2.5);
  v.motor_force = 0.0;
  EXPECT_THROW(vehicleLimits(v, m, sim::EventConfig{}), std::invalid_argument);
}

TEST(OracleCostmap, ObstaclesAndSlopesBeyondTheClimbAreLethalAndSteepGroundIsDear) {
  const VehicleLimits limits = vehicleLimits(sim::VehicleConfig{}, husky(), sim::EventConfig{});
  for (double tilt : {10.0, 30.0, 37.0, 42.0}) {
    const sim::World world = sim::makeFlatWorld(12.0, tilt);
    sim::GroundTruthGrid gt = sim::groundTruthGrid(world);
    const WorldGrid wg = worldGridOf(gt);
    const std::vector<float> slope = groundSlopeDeg(world.terrain(), wg, 0.3);
    const std::size_t centre = std::size_t(gt.rows / 2) * gt.cols + gt.cols / 2;
    EXPECT_NEAR(slope[centre], tilt, 0.5) << tilt;  // the terrain's normal from its 0.1 m mesh
    gt.traversable[centre + 3] = 0;                // a solid obstacle
    const OracleCostmap o = oracleCostmap(gt, slope, limits);
    EXPECT_EQ(o.lethal[centre + 3], 1) << tilt;
    if (tilt < limits.climb_deg) {
      EXPECT_EQ(o.lethal[centre], 0) << tilt;
      EXPECT_NEAR(o.traversability[centre], 1.0 - slope[centre] / limits.climb_deg, 1e-6) << tilt;
    } else {
      EXPECT_EQ(o.lethal[centre], 1) << tilt << " deg is steeper than the " << limits.climb_deg << " deg it climbs";
    }
  }
  // 37°: below the static friction bound, above what the vehicle measurably climbs.
  EXPECT_LT(37.0, limits.static_climb_deg);
  EXPECT_GT(37.0, limits.climb_deg + 1.0);
  sim::GroundTruthGrid empty;
  EXPECT_THROW(oracleCostmap(empty, {1.0f}, VehicleLimits{30.0, 20.0, 45.0}), std::invalid_argument);
}

TEST(OracleGrid, TheWorldsOracleInOneGridPlacedInTheWorldFrame) {
  // A rock at the origin (where the terrain's height is 0) on ground tilted 20°, rising along +x.
  const sim::World world = sim::makeFlatWorld(12.0, 20.0, {rockAt(0.0f, 0.5f, 0.6f)});
  const sim::SimConfig config = sim::loadSimConfig("forest", 3);
  const WorldOracle o = worldOracle(config, world, husky());
  ASSERT_EQ(o.costmap.lethal.size(), o.grid.size());
  const TraversabilityGrid g = oracleTraversabilityGrid(o);
  ASSERT_EQ(g.cols(), o.grid.cols);
  ASSERT_EQ(g.rows(), o.grid.rows);
  EXPECT_DOUBLE_EQ(g.geometry().origin_x, o.grid.x0);
  EXPECT_DOUBLE_EQ(g.geometry().origin_y, o.grid.y0);
  // Cell (ix, iy) of the grid is the world cell whose centre is (x0 + (ix + ½)·res, y0 + (iy + ½)·res).
  auto cellAt = [&](double x, double y) {
    const GridGeometry& geo = g.geometry();
    return g.index(int(std::floor((x - geo.origin_x) / geo.resolution)), int(std::floor((y - geo.origin_y) / geo.resolution)));
  };
  EXPECT_EQ(g.state(cellAt(0.0, 0.0)), cost::CellState::kLethal);         // the rock
  const std::size_t ground = cellAt(-3.0, 2.0);
  ASSERT_EQ(g.state(ground), cost::CellState::kTraversable);
  EXPECT_NEAR(g.value(ground), 1.0 - 20.0 / vehicleLimits(config.vehicle, husky(), config.events).climb_deg, 0.02);
  std::size_t known = 0, lethal = 0;
  for (std::size_t i = 0; i < g.numCells(); ++i) {
    known += g.state(i) != cost::CellState::kUnknown;
    lethal += g.state(i) == cost::CellState::kLethal;
    EXPECT_EQ(g.state(i) == cost::CellState::kLethal, o.costmap.lethal[i] != 0) << i;
  }
  EXPECT_EQ(known, g.numCells());  // the oracle knows every cell
  EXPECT_GT(lethal, 0u);
}

TEST(OracleCostmap, HighGrassHasItsOwnClimbingLimit) {
  const VehicleLimits limits = vehicleLimits(sim::VehicleConfig{}, husky(), sim::EventConfig{});
  sim::SceneObject grass;
  grass.shape = sim::ShapeType::kGrass;
  grass.label = semantic::kHighGrass;
  grass.solid = false;
  grass.size = Eigen::Vector3f(1.5f, 1.5f, 1.0f);  // a volume 1 m up and down from its centre
  grass.grass_height = 0.8f;
  // One slope between the two limits, one below both.
  const double between = 0.5 * (limits.climb_grass_deg + limits.climb_deg);
  const double below = 0.5 * limits.climb_grass_deg;
  for (double tilt : {between, below}) {
    grass.center = Eigen::Vector3f(2.0f, 0.0f, float(2.0 * std::tan(tilt * kDeg)));  // on the ground there
    const sim::World world = sim::makeFlatWorld(12.0, tilt, {grass});
    const sim::GroundTruthGrid gt = sim::groundTruthGrid(world);
    const WorldGrid wg = worldGridOf(gt);
    const std::vector<float> slope = groundSlopeDeg(world.terrain(), wg, 0.3);
    const OracleCostmap o = oracleCostmap(gt, slope, limits);
    const std::size_t in_grass = std::size_t(gt.rows / 2) * gt.cols + std::size_t((2.0 - gt.x0) / gt.resolution);
    const std::size_t bare = std::size_t(gt.rows / 2) * gt.cols + std::size_t((-2.0 - gt.x0) / gt.resolution);
    ASSERT_EQ(gt.label[in_grass], semantic::kHighGrass);
    ASSERT_NE(gt.label[bare], semantic::kHighGrass);
    EXPECT_EQ(o.lethal[bare], 0) << tilt;
    EXPECT_NEAR(o.traversability[bare], 1.0 - slope[bare] / limits.climb_deg, 1e-6) << tilt;
    // 0.15 m outside the patch: part of the footprint is in grass there.
    const std::size_t beside = std::size_t(gt.rows / 2) * gt.cols + std::size_t((0.35 - gt.x0) / gt.resolution);
    ASSERT_NE(gt.label[beside], semantic::kHighGrass);
    EXPECT_EQ(o.lethal[beside], o.lethal[in_grass]) << tilt;
    const OracleCostmap class_only = oracleCostmap(gt, slope, limits, 0.0);
    EXPECT_EQ(class_only.lethal[beside], 0) << tilt;
    EXPECT_EQ(class_only.lethal[in_grass], o.lethal[in_grass]) << tilt;
    if (tilt == between) {
      EXPECT_EQ(o.lethal[in_grass], 1) << tilt << " deg of grass is steeper than the " << limits.climb_grass_deg
                                       << " deg it climbs there";
    } else {
      EXPECT_EQ(o.lethal[in_grass], 0) << tilt;
      EXPECT_NEAR(o.traversability[in_grass], 1.0 - slope[in_grass] / limits.climb_grass_deg, 1e-6) << tilt;
      EXPECT_LT(o.traversability[in_grass], o.traversability[bare] - 0.03) << "grass is dearer at the same slope";
    }
    // Limits assembled by hand without a grass limit (the trial draw's): grass as bare ground.
    const OracleCostmap plain = oracleCostmap(gt, slope, VehicleLimits{limits.climb_deg, limits.start_deg, 90.0});
    EXPECT_EQ(plain.lethal[in_grass], 0) << tilt;
  }
  EXPECT_THROW(oracleCostmap(sim::groundTruthGrid(sim::makeFlatWorld(4.0)), std::vector<float>(1600, 0.0f), limits, -1.0),
               std::invalid_argument);
}

TEST(Oracle, DrivesAroundAnObstacleAndIsNavigationOnly) {
  const sim::World world = sim::makeFlatWorld(30.0, 0.0, {rockAt(0.0f, 1.5f, 0.8f)});
  const sim::SimConfig config = sim::loadSimConfig("forest", 3);
  EvalMethod oracle = makeEvalMethod("oracle", TRAV_SOURCE_DIR "/weights");
  EXPECT_TRUE(oracle.oracle);
  NavigationConfig nav;
  const TrialResult r = runTrial(config, world, Trial{{-6.0, 0.0}, {6.0, 0.0}, 0.0}, oracle, nav,
                                 RiskCalibration{9.81, 0.26, 0});
  EXPECT_EQ(r.outcome, "goal") << "after " << r.time << " s";
  EXPECT_GT(r.closest_obstacle, 0.3);
  EXPECT_EQ(r.frames, 0u);  // no camera: the ground truth instead
  std::vector<EvalMethod> methods{oracle};
  EXPECT_THROW(runCostmapDrive(config, "trail", methods, CostmapDriveConfig{}), std::invalid_argument);
}

TEST(FairDraw, ItsLimitsAreTheVehiclesOwn) {
  const sim::SimConfig config = sim::loadSimConfig("hill", 1);
  const TrialSelection fair = fairTrialSelection(config);
  const VehicleLimits l = vehicleLimits(config.vehicle, sim::loadVehicleModel(config.vehicle.urdf), config.events);
  EXPECT_DOUBLE_EQ(fair.max_slope_deg, l.start_deg);  // copied
  EXPECT_DOUBLE_EQ(fair.climb_deg, l.climb_deg);
  EXPECT_LT(fair.max_slope_deg, config.events.rollover_deg - 15.0);  // far from the brink
}

TEST(FairDraw, AStartOnTheBrinkIsRejected) {
  // Ground tilted 30 degrees everywhere: below the 45-degree rollover limit the old draw allowed,
  // above the 24.8 degrees the vehicle can start on.
  const sim::World world = sim::makeFlatWorld(40.0, 30.0);
  const sim::GroundTruthGrid gt = sim::groundTruthGrid(world);
  TrialSelection sel = fairTrialSelection(sim::loadSimConfig("forest", 1));
  sel.count = 1;
  sel.min_distance = 8.0, sel.max_distance = 10.0, sel.margin = 4.0;
  auto message = [&](const TrialSelection& s) {
    try {
      drawTrials(world, gt, 7, s);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("drawn");
  };
  const std::string fair = message(sel);
  EXPECT_NE(fair.find(" 0 with an easy straight line"), std::string::npos) << fair;  // none got that far
  EXPECT_EQ(fair.find(" 0 on steep ground"), std::string::npos) << fair;
  sel.max_slope_deg = 45.0;  // the old bound: the same candidates pass the slope check
  const std::string old = message(sel);
  EXPECT_NE(old.find(" 0 on steep ground"), std::string::npos) << old;
}

TEST(FairDraw, ARouteTheVehicleCannotClimbIsRejected) {
  const sim::World world = sim::World::generate(sim::loadSimConfig("forest", 100));
  TrialSelection sel;
  sel.count = 1;
  const Trial first = makeTrials(world, sim::groundTruthGrid(world), 100, sel).at(0);
  // A moat around the first start: its walls rise 2 m over 1 m (63 degrees), steeper than the
  // vehicle climbs, but no solid obstacle, so the obstacles-only draw still takes the trial.
  sim::Terrain terrain = world.terrain();
  for (int j = 0; j < terrain.ny(); ++j)
    for (int i = 0; i < terrain.nx(); ++i) {
      const double r = (Eigen::Vector2d(terrain.x0() + i * terrain.resolution(), terrain.y0() + j * terrain.resolution()) -
                        first.start).norm();
      if (r > 2.0 && r < 4.0) terrain.at(i, j) += float(2.0 * std::min(1.0, std::min(r - 2.0, 4.0 - r)));
    }
  terrain.finalize();
  const sim::World moat(terrain, world.objects(), world.trail());
  const sim::GroundTruthGrid gt = sim::groundTruthGrid(moat);
  EXPECT_EQ(makeTrials(moat, gt, 100, sel).at(0).start, first.start) << "obstacles only: the moat is no obstacle";
  sel.climb_deg = vehicleLimits(sim::VehicleConfig{}, husky(), sim::EventConfig{}).climb_deg;
  const TrialDraw fair = drawTrials(moat, gt, 100, sel);
  ASSERT_EQ(fair.trials.size(), 1u);
  EXPECT_NE(fair.trials[0].start, first.start);
  EXPECT_GE(fair.counts.not_climbable, 1u);
}

TEST(FailureCause, NamesTheGroundTheCostmapAndTheNavigator) {
  const sim::World world = sim::makeFlatWorld(10.0, 0.0, {rockAt(1.0f, 0.5f, 0.6f)});
  const sim::GroundTruthGrid gt = sim::groundTruthGrid(world);
  const WorldGrid wg = worldGridOf(gt);
  // A costmap that saw the rock lethal (t = 0) and the ground free.
  std::vector<float> t(wg.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = gt.traversable[k] ? 1.0f : 0.0f;
  FailureCause c = failureCause("collision", {0.3, 0.0}, world.terrain(), gt, wg, t, "following");
  EXPECT_EQ(c.ground_class, "ground");
  EXPECT_TRUE(c.truth_traversable);
  EXPECT_NEAR(c.slope_deg, 0.0, 0.5);  // a flat mesh's normals
  EXPECT_FLOAT_EQ(float(c.method_t), 1.0f);  // copied from the map
  EXPECT_FLOAT_EQ(float(c.obstacle_t), 0.0f);
  EXPECT_NE(c.summary.find("collision, navigator following"), std::string::npos) << c.summary;
  // A costmap that missed the rock: its cells within 1 m read high.
  std::fill(t.begin(), t.end(), 0.8f);
  c = failureCause("collision", {0.3, 0.0}, world.terrain(), gt, wg, t, "following");
  EXPECT_FLOAT_EQ(float(c.obstacle_t), 0.8f);
  // Never observed, and nothing within 1 m.
  std::fill(t.begin(), t.end(), std::nanf(""));
  c = failureCause("timeout", {-3.0, 0.0}, world.terrain(), gt, wg, t, "no_path");
  EXPECT_TRUE(std::isnan(c.method_t));
  EXPECT_TRUE(std::isnan(c.obstacle_t));
  EXPECT_NE(c.summary.find("costmap t unknown"), std::string::npos) << c.summary;
  EXPECT_THROW(failureCause("timeout", {0.0, 0.0}, world.terrain(), gt, wg, {1.0f}, "no_path"), std::invalid_argument);
}

TEST(FailureCause, EveryFailedTrialHasOneAndASuccessNone) {
  const sim::SimConfig config = sim::loadSimConfig("forest", 3);
  EvalMethod oracle = makeEvalMethod("oracle", TRAV_SOURCE_DIR "/weights");
  NavigationConfig nav;
  nav.timeout_min = 20.0;
  // Ground steeper than the vehicle climbs everywhere: the oracle finds no path and turns in place.
  const TrialResult failed = runTrial(config, sim::makeFlatWorld(30.0, 42.0), Trial{{-5.0, 0.0}, {5.0, 0.0}, 0.0},
                                      oracle, nav, RiskCalibration{9.81, 0.26, 0});
  ASSERT_FALSE(failed.success);
  ASSERT_TRUE(failed.cause.has_value()) << failed.outcome;
  EXPECT_EQ(failed.cause->navigator, "no_path");
  EXPECT_GT(failed.cause->slope_deg, 40.0);
  // The costmap under the path comes with it: the oracle's, lethal all over this slope, and the
  // window holds the start and the goal 2 m inside its edges (the robot slid off the map's edge
  // here, where the window stops).
  ASSERT_TRUE(failed.cause->costmap.has_value());
  const CostmapWindow& w = *failed.cause->costmap;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(-5.0, 0.0), Eigen::Vector2d(5.0, 0.0)}) {
    int c, r;
    ASSERT_TRUE(w.grid.cellOf(p.x(), p.y(), c, r)) << p.transpose();
    EXPECT_GE(std::min({c, r, w.grid.cols - 1 - c, w.grid.rows - 1 - r}), 19) << p.transpose();
    EXPECT_EQ(w.lethal[std::size_t(r) * w.grid.cols + c], 1) << p.transpose();
  }
  const TrialResult ok = runTrial(config, sim::makeFlatWorld(30.0, 0.0), Trial{{-5.0, 0.0}, {5.0, 0.0}, 0.0}, oracle,
                                  nav, RiskCalibration{9.81, 0.26, 0});
  EXPECT_TRUE(ok.success) << ok.outcome;
  EXPECT_FALSE(ok.cause.has_value());
}
