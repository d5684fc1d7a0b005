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

TEST(VehicleLimits, FrictionLimitsTheClimbAndTheStart) {
  const sim::VehicleConfig v;  // μ_long 0.8, 110 N per wheel, 3 m/s²
  const sim::EventConfig e;
  const VehicleLimits l = vehicleLimits(v, husky(), e);
  // 4 × 110 N exceeds friction's μ·m·g·cos θ before gravity's pull wins: tan θ = μ.
  EXPECT_NEAR(l.climb_deg, std::atan(0.8) / kDeg, 1e-6);  // bisection to 2^-60 rad
  // Starting uphill at 3 m/s²: sin θ + a / g = μ cos θ at the limit.
  const double s = l.start_deg * kDeg;
  EXPECT_NEAR(std::sin(s) + 3.0 / 9.81, 0.8 * std::cos(s), 1e-9);
  EXPECT_GT(l.start_deg, 20.0);
  EXPECT_LT(l.start_deg, l.climb_deg);
  EXPECT_DOUBLE_EQ(l.rollover_deg, 45.0);  // copied
}

TEST(VehicleLimits, WeakMotorsLimitTheClimb) {
  sim::VehicleConfig v;
  v.motor_force = 60.0;  // 240 N for m·g ≈ 555 N
  const sim::VehicleModel m = husky();
  const VehicleLimits l = vehicleLimits(v, m, sim::EventConfig{});
  EXPECT_NEAR(std::sin(l.climb_deg * kDeg), 240.0 / (m.totalMass() * 9.81), 1e-9);
  EXPECT_LT(l.climb_deg, std::atan(0.8) / kDeg - 5.0);
  v.motor_force = 0.0;
  EXPECT_THROW(vehicleLimits(v, m, sim::EventConfig{}), std::invalid_argument);
}

TEST(OracleCostmap, ObstaclesAndSlopesBeyondTheClimbAreLethalAndSteepGroundIsDear) {
  for (double tilt : {10.0, 30.0, 42.0}) {
    const sim::World world = sim::makeFlatWorld(12.0, tilt);
    sim::GroundTruthGrid gt = sim::groundTruthGrid(world);
    const WorldGrid wg = worldGridOf(gt);
    const std::vector<float> slope = groundSlopeDeg(world.terrain(), wg, 0.3);
    const std::size_t centre = std::size_t(gt.rows / 2) * gt.cols + gt.cols / 2;
    EXPECT_NEAR(slope[centre], tilt, 0.5) << tilt;  // the terrain's normal from its 0.1 m mesh
    gt.traversable[centre + 3] = 0;                // a solid obstacle
    const VehicleLimits limits = vehicleLimits(sim::VehicleConfig{}, husky(), sim::EventConfig{});
    const OracleCostmap o = oracleCostmap(gt, slope, limits);
    EXPECT_EQ(o.lethal[centre + 3], 1) << tilt;
    if (tilt < limits.climb_deg) {
      EXPECT_EQ(o.lethal[centre], 0) << tilt;
      EXPECT_NEAR(o.traversability[centre], 1.0 - slope[centre] / limits.climb_deg, 1e-6) << tilt;
    } else {
      EXPECT_EQ(o.lethal[centre], 1) << tilt << " deg is steeper than the " << limits.climb_deg << " deg it climbs";
    }
  }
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
