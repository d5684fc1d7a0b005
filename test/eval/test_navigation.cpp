// The whole system end to end: simulator → camera cloud → grid → method (the shipped weights, or
// TNS) → costmap → A* planner → path follower drives the Husky around a rock field to its goal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/costmap/safety_net.hpp"
#include "trav_costmap/eval/experiments.hpp"
#include "trav_costmap/sim/simulator.hpp"

using namespace trav_costmap;
using namespace trav_costmap::eval;

namespace {

// Flat ground with a field of rocks across the straight line from (−7, 0) to (7, 0): rocks 0.5 m in
// radius every 1.2 m from y = −3.6 to y = +3.6 (gaps of 0.2 m, narrower than the robot) in two
// staggered rows, so the only ways through lie around the field's ends.
sim::World rockField() {
  std::vector<sim::SceneObject> rocks;
  for (int row = 0; row < 2; ++row) {
    for (int k = 0; k < 7; ++k) {
      sim::SceneObject o;
      o.shape = sim::ShapeType::kEllipsoid;
      o.label = semantic::kRock;
      o.center = Eigen::Vector3f(row * 0.9f, -3.6f + 1.2f * k + 0.6f * row, 0.0f);
      o.size = Eigen::Vector3f(0.5f, 0.5f, 0.6f);
      rocks.push_back(o);
    }
  }
  return sim::makeFlatWorld(30.0, 0.0, rocks);
}

TrialResult drive(const std::string& method_name) {
  const sim::SimConfig config = sim::loadSimConfig("forest", 3);
  EvalMethod method = makeEvalMethod(method_name, TRAV_SOURCE_DIR "/weights", 2);
  NavigationConfig nav;
  nav.timeout_min = 60.0;
  const Trial trial{{-7.0, 0.0}, {7.0, 0.0}, 0.0};
  return runTrial(config, rockField(), trial, method, nav, RiskCalibration{9.81, 0.26, 0});
}

void expectArrivedAroundTheField(const TrialResult& r) {
  EXPECT_TRUE(r.success) << r.method << ": " << r.outcome << " after " << r.time << " s";
  EXPECT_EQ(r.outcome, "goal");
  // Around, not through: the field spans |y| ≤ 4.1 m, so the path must leave the straight line.
  double max_abs_y = 0.0;
  for (const auto& p : r.trajectory) max_abs_y = std::max(max_abs_y, std::abs(p.y()));
  EXPECT_GT(max_abs_y, 4.1) << r.method;
  // The way around one end of the field is about 17 m. The calibrated costmap makes the field's
  // rims (patches holding rock) dearer per metre than open ground (t 0.47 against 0.98: cost per
  // metre 3.7 against 1.1 with the planner's cost_factor of 5), so ours keeps off the field: 21.2 m
  // with the shipped weights (29.7 m with the cost_factor of 15 the planner had before the
  // calibration). 26 m still fails a robot that wanders, circles the field or keeps 3 m off it.
  ::testing::Test::RecordProperty("length_m_" + r.method, std::to_string(r.length));
  EXPECT_GT(r.length, 14.0);
  EXPECT_LT(r.length, 26.0);
  EXPECT_GT(r.frames, 10u);
  EXPECT_GT(r.stability, 0.0);
  EXPECT_LE(r.stability, 1.0);
  // Flat ground: the body tilts only as far as its suspension lets it while turning.
  EXPECT_GT(r.max_tilt_deg, 0.0);
  EXPECT_LT(r.max_tilt_deg, 10.0);
}

}  // namespace

TEST(Navigation, OursDrivesAroundARockFieldWithoutCollision) { expectArrivedAroundTheField(drive("ours")); }

TEST(Navigation, TnsDrivesAroundARockFieldWithoutCollision) { expectArrivedAroundTheField(drive("tns")); }

TEST(Navigation, TrialsStayOffGroundSteeperThanTheRolloverLimit) {
  const sim::World world = sim::World::generate(sim::loadSimConfig("forest", 100));
  TrialSelection sel;
  sel.count = 3;
  const auto before = makeTrials(world, sim::groundTruthGrid(world), 100, sel);
  ASSERT_EQ(before.size(), 3u);
  // A pit 1 m deep whose wall runs 0.3 m beside the first trial's start: ground far steeper than
  // the 45-degree rollover limit within the vehicle's reach, while the start itself stays level.
  sim::Terrain terrain = world.terrain();
  const Eigen::Vector2d s = before[0].start;
  for (int j = 0; j < terrain.ny(); ++j)
    for (int i = 0; i < terrain.nx(); ++i) {
      const double x = terrain.x0() + i * terrain.resolution(), y = terrain.y0() + j * terrain.resolution();
      if (std::abs(x - s.x()) < 1.0 && y > s.y() + 0.3 && y < s.y() + 1.5) terrain.at(i, j) -= 1.0f;
    }
  terrain.finalize();
  const sim::World pit(terrain, world.objects(), world.trail());
  const auto gt = sim::groundTruthGrid(pit);
  const auto after = makeTrials(pit, gt, 100, sel);
  ASSERT_EQ(after.size(), 3u);
  EXPECT_NE(after[0].start, s);
  auto steepest = [&](const Eigen::Vector2d& p) {
    double deg = 0;
    for (double dy = -0.6; dy <= 0.6; dy += 0.05)
      for (double dx = -0.6; dx <= 0.6; dx += 0.05)
        if (dx * dx + dy * dy <= 0.36)
          deg = std::max(deg, std::acos(double(terrain.normal(float(p.x() + dx), float(p.y() + dy)).z())) * 180 / M_PI);
    return deg;
  };
  EXPECT_GT(steepest(s), 60.0);
  for (const Trial& t : after) {
    EXPECT_LE(steepest(t.start), sel.max_slope_deg + 1.0);
    EXPECT_LE(steepest(t.goal), sel.max_slope_deg + 1.0);
  }
  // Only the slope rule moved it: with the limit at 90 degrees the first start is drawn again.
  sel.max_slope_deg = 90.0;
  EXPECT_EQ(makeTrials(pit, gt, 100, sel)[0].start, s);
  sel.max_slope_deg = 0.0;
  EXPECT_THROW(makeTrials(pit, gt, 100, sel), std::invalid_argument);
}

TEST(Navigation, TrialsAreClearBlockedAndReproducible) {
  const sim::SimConfig config = sim::loadSimConfig("forest", 100);
  const sim::World world = sim::World::generate(config);
  const auto gt = sim::groundTruthGrid(world);
  TrialSelection sel;
  sel.count = 4;
  const auto a = makeTrials(world, gt, 100, sel), b = makeTrials(world, gt, 100, sel);
  ASSERT_EQ(a.size(), 4u);
  const WorldGrid g = worldGridOf(gt);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].start, b[i].start);
    EXPECT_EQ(a[i].goal, b[i].goal);
    const double d = (a[i].goal - a[i].start).norm();
    EXPECT_GE(d, sel.min_distance);
    EXPECT_LE(d, sel.max_distance);
    int c, r;
    ASSERT_TRUE(g.cellOf(a[i].start.x(), a[i].start.y(), c, r));
    EXPECT_EQ(gt.traversable[std::size_t(r) * gt.cols + c], 1);
  }
  EXPECT_NE(makeTrials(world, gt, 101, sel)[0].start, a[0].start);
  sel.count = 1;
  sel.min_distance = sel.max_distance = 100.0;  // longer than the 60 m map's diagonal
  EXPECT_THROW(makeTrials(world, gt, 100, sel), std::runtime_error);
}

TEST(EvalMethods, OctomapVariantsAccumulateAndJudgeCellsFromOnePoint) {
  const EvalMethod plain = makeEvalMethod("ours_seg", TRAV_SOURCE_DIR "/weights", 1);
  EXPECT_FALSE(plain.accumulate_octomap);
  EXPECT_EQ(pipelineConfigOf(plain).safety_net.min_points, SafetyNetConfig{}.min_points);

  const EvalMethod m = makeEvalMethod("ours_seg_octomap_no_safety_net", TRAV_SOURCE_DIR "/weights", 1);
  EXPECT_TRUE(m.accumulate_octomap);
  EXPECT_FALSE(m.safety_net);
  EXPECT_FALSE(m.segmenter_weights.empty());
  EXPECT_EQ(pipelineConfigOf(makeEvalMethod("ours_octomap", TRAV_SOURCE_DIR "/weights", 1)).safety_net.min_points,
            kMapCloudMinPoints);
  // The baselines run as published: no accumulating variant.
  EXPECT_THROW(makeEvalMethod("tns_octomap", TRAV_SOURCE_DIR "/weights", 1), std::invalid_argument);
  EXPECT_THROW(makeEvalMethod("hdif_octomap", TRAV_SOURCE_DIR "/weights", 1), std::invalid_argument);
  EXPECT_THROW(makeEvalMethod("_octomap", TRAV_SOURCE_DIR "/weights", 1), std::invalid_argument);
}

TEST(EvalMethods, AnAccumulatingMethodKeepsWhatEarlierFramesSaw) {
  // The camera sees a wedge ahead; a grid drawn from the map also covers ground the robot has
  // passed and the edge of earlier views, so the fused map of the accumulating variant observes
  // more cells than the per-frame one on the same frames (about 15 % more on this drive; the same
  // method without the map observes exactly as many).
  const sim::SimConfig config = sim::loadSimConfig("forest", 3);
  std::vector<EvalMethod> methods{makeEvalMethod("ours", TRAV_SOURCE_DIR "/weights", 2),
                                  makeEvalMethod("ours_octomap", TRAV_SOURCE_DIR "/weights", 2)};
  CostmapDriveConfig drive;
  drive.duration = 6.0;
  drive.snapshot_time = 1e9;
  const CostmapDriveResult r = runCostmapDrive(config, "trail", methods, drive);
  ASSERT_EQ(r.fused.size(), 2u);
  ASSERT_GT(r.frames, 10u);
  const std::size_t per_frame = r.fused[0].observed(), accumulated = r.fused[1].observed();
  EXPECT_GT(per_frame, 500u);
  EXPECT_GT(double(accumulated), 1.05 * double(per_frame)) << per_frame << " cells per frame against " << accumulated;
}
