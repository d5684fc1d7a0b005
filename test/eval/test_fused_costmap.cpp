#include <gtest/gtest.h>

#include <cmath>

#include "trav_costmap/eval/footprint_guard.hpp"
#include "trav_costmap/eval/fused_costmap.hpp"

using namespace trav_costmap;
using namespace trav_costmap::eval;

namespace {
WorldGrid grid20() { return {200, 200, 0.1, -10.0, -10.0}; }  // 20 m × 20 m
}

TEST(FusedCostmap, MeanOfObservationsAtTheRightWorldCells) {
  FusedCostmap fused(grid20());
  TraversabilityGrid local(GridGeometry::centered(2.0, 2.0, 0.1));
  for (std::size_t i = 0; i < local.numCells(); ++i) local.set(i, 0.2f);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(3.0, 4.0, 0.0);
  fused.add(local, pose);
  for (std::size_t i = 0; i < local.numCells(); ++i) local.set(i, 0.6f);
  local.setLethal(local.index(10, 10));  // the cell at (+0.05, +0.05) in the local frame
  fused.add(local, pose);
  EXPECT_EQ(fused.observed(), 400u);
  const auto m = fused.mean();
  const WorldGrid g = grid20();
  int c, r;
  ASSERT_TRUE(g.cellOf(3.55, 4.25, c, r));
  EXPECT_NEAR(m[std::size_t(r) * g.cols + c], 0.4f, 1e-6);
  ASSERT_TRUE(g.cellOf(3.05, 4.05, c, r));
  EXPECT_NEAR(m[std::size_t(r) * g.cols + c], 0.1f, 1e-6);  // mean of 0.2 and lethal 0
  EXPECT_EQ(fused.latestLethal()[std::size_t(r) * g.cols + c], 1u);
  ASSERT_TRUE(g.cellOf(5.5, 4.0, c, r));
  EXPECT_TRUE(std::isnan(m[std::size_t(r) * g.cols + c]));  // never seen
  // A 90° turn maps the local +x axis onto world +y.
  FusedCostmap turned(grid20());
  TraversabilityGrid strip(GridGeometry{1.0, 0.1, 0.1, 1.0, -0.05});
  for (std::size_t i = 0; i < strip.numCells(); ++i) strip.set(i, 1.0f);
  turned.add(strip, Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())));
  ASSERT_TRUE(g.cellOf(0.0, 1.55, c, r));
  EXPECT_FLOAT_EQ(turned.mean()[std::size_t(r) * g.cols + c], 1.0f);
  ASSERT_TRUE(g.cellOf(1.55, 0.0, c, r));
  EXPECT_TRUE(std::isnan(turned.mean()[std::size_t(r) * g.cols + c]));
}

TEST(GridPlanner, GoesAroundAWallAndKeepsItsDistance) {
  const WorldGrid g = grid20();
  std::vector<float> t(g.size(), 1.0f);
  std::vector<std::uint8_t> lethal(g.size(), 0);
  // A wall along x = 0 from y = −6 to y = +6.
  for (int r = 0; r < g.rows; ++r) {
    const double y = g.centre(0, r).y();
    if (std::abs(y) < 6.0) lethal[std::size_t(r) * g.cols + 100] = 1;
  }
  PlannerConfig pc;
  GridPlanner planner(g, pc);
  planner.setMap(t, lethal);
  const auto path = planner.plan({-3.0, 0.0}, {3.0, 0.0});
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), Eigen::Vector2d(-3.0, 0.0));
  EXPECT_EQ(path.back(), Eigen::Vector2d(3.0, 0.0));
  // It must pass an end of the wall: length ≥ 2·sqrt(3² + 6²) ≈ 13.4 m.
  EXPECT_GT(pathLength(path), 13.0);
  // 8-connected paths are up to 8 % longer than the straight ones, and the inflation keeps it off
  // the wall's end: allow 18 m.
  EXPECT_LT(pathLength(path), 18.0);
  for (const auto& p : path) {
    int c, r;
    ASSERT_TRUE(g.cellOf(p.x(), p.y(), c, r));
    EXPECT_FALSE(planner.blocked(c, r)) << p.transpose();
    // Clear of the wall by the inscribed radius.
    if (std::abs(p.y()) < 6.0) {
      EXPECT_GT(std::abs(p.x()), pc.inscribed_radius - 0.1);
    }
  }
  // Closing the wall into a box around the goal leaves no path.
  for (int c = 100; c < 200; ++c) {
    lethal[std::size_t(40) * g.cols + c] = 1;   // y ≈ −6
    lethal[std::size_t(159) * g.cols + c] = 1;  // y ≈ +6
  }
  for (int r = 40; r < 160; ++r) lethal[std::size_t(r) * g.cols + 100] = 1;
  planner.setMap(t, lethal);
  EXPECT_TRUE(planner.plan({-3.0, 0.0}, {3.0, 0.0}).empty());
}

TEST(GridPlanner, PrefersACheapDetourOverRoughGroundAndPlansThroughUnknown) {
  const WorldGrid g = grid20();
  std::vector<float> t(g.size(), 1.0f);
  std::vector<std::uint8_t> lethal(g.size(), 0);
  // A rough band (t = 0.1) 1 m wide across the straight line, with a smooth gap 3 m off it.
  for (int r = 0; r < g.rows; ++r)
    for (int c = 95; c < 105; ++c)
      if (std::abs(g.centre(c, r).y() - 3.0) > 0.5) t[std::size_t(r) * g.cols + c] = 0.1f;
  GridPlanner planner(g);
  planner.setMap(t, lethal);
  const auto path = planner.plan({-4.0, 0.0}, {4.0, 0.0});
  ASSERT_FALSE(path.empty());
  bool through_gap = false;
  for (const auto& p : path)
    if (std::abs(p.x()) < 0.4) through_gap = std::abs(p.y() - 3.0) < 0.6;
  EXPECT_TRUE(through_gap);
  // Unknown cells are planned through at the assumed traversability.
  std::vector<float> unknown(g.size(), NAN);
  planner.setMap(unknown, lethal);
  const auto straight = planner.plan({-4.0, 0.0}, {4.0, 0.0});
  ASSERT_FALSE(straight.empty());
  EXPECT_NEAR(pathLength(straight), 8.0, 0.3);
  EXPECT_THROW(planner.setMap({1.0f}, lethal), std::invalid_argument);
  EXPECT_TRUE(planner.plan({-40.0, 0.0}, {4.0, 0.0}).empty());  // start off the map
}

TEST(FootprintGuard, KeepsClearCommandsAndSteersAroundAWall) {
  const WorldGrid grid{100, 100, 0.1, 0.0, 0.0};  // 10 m × 10 m
  std::vector<std::uint8_t> lethal(grid.size(), 0);
  // A wall across x = 6.0 .. 6.2 for y in 3 .. 7: straight ahead of a robot at (5, 5) facing +x.
  for (int r = 30; r < 70; ++r)
    for (int c = 60; c < 62; ++c) lethal[std::size_t(r) * grid.cols + c] = 1;
  FootprintGuard guard(grid);
  guard.setLethal(lethal);
  const Eigen::Vector2d at(5.0, 5.0);
  // Facing away from the wall: the wanted command is kept.
  const auto away = guard.command(at, M_PI, {0.8, 0.1});
  EXPECT_FALSE(guard.replaced());
  EXPECT_DOUBLE_EQ(away.first, 0.8);
  EXPECT_DOUBLE_EQ(away.second, 0.1);
  // Facing the wall 1 m away: straight on would touch it within the horizon; the replacement is
  // clear: half the speed (0.48 m in the horizon) leaves 2 cm.
  EXPECT_FALSE(guard.rolloutClear(at, 0.0, 0.8, 0.0));
  const auto [v, w] = guard.command(at, 0.0, {0.8, 0.0});
  EXPECT_TRUE(guard.replaced());
  EXPECT_TRUE(guard.rolloutClear(at, 0.0, v, w));
  EXPECT_DOUBLE_EQ(v, 0.4);
  EXPECT_DOUBLE_EQ(w, 0.0);
  // 0.2 m closer, half speed straight on touches too: it turns away at half speed.
  const Eigen::Vector2d nearer(5.2, 5.0);
  const auto [v2, w2] = guard.command(nearer, 0.0, {0.8, 0.0});
  EXPECT_TRUE(guard.replaced());
  EXPECT_TRUE(guard.rolloutClear(nearer, 0.0, v2, w2));
  EXPECT_GT(std::abs(w2), 0.3);
  // Nose against the wall (0.1 m of air): no forward candidate is clear; turning in place is.
  const Eigen::Vector2d close(5.4, 5.0);
  ASSERT_TRUE(guard.footprintClear(close, 0.0));
  const auto turn = guard.command(close, 0.0, {0.8, 0.0});
  EXPECT_TRUE(guard.replaced());
  EXPECT_DOUBLE_EQ(turn.first, 0.0);
  EXPECT_NE(turn.second, 0.0);
  EXPECT_THROW(FootprintGuard(grid, FootprintGuardConfig{0.0}), std::invalid_argument);
  EXPECT_THROW(guard.setLethal(std::vector<std::uint8_t>(3)), std::invalid_argument);
}
