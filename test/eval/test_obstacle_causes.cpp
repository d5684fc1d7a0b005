#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../common/clouds.hpp"
#include "../common/constant_method.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/eval/metrics.hpp"
#include "trav_costmap/eval/obstacle_causes.hpp"

using namespace trav_costmap;
using namespace trav_costmap::eval;
using cost::CellState;
using test::point;

namespace {

bool inSquare(double x, double y, double cx, double cy) { return std::abs(x - cx) < 0.3 && std::abs(y - cy) < 0.3; }

// Flat ground (4 points per cell) with three 0.6 m squares (6 × 6 cells) and one sparse cell:
// a 0.3 m rock labelled rock at (2, −2); a 0.3 m rock at (2, 2) labelled `missed_as` (ground: the
// segmentation missed it); high grass 0.5 m tall at (−2, 2); at (−2.05, −2.05) a cell with one point.
SemanticCloud scene(std::uint8_t missed_as) {
  SemanticCloud cloud;
  for (double x = -4.975; x < 5.0; x += 0.05) {
    for (double y = -4.975; y < 5.0; y += 0.05) {
      if (x > -2.1 && x < -2.0 && y > -2.1 && y < -2.0) {
        if (x < -2.05 && y < -2.05) cloud.push_back(point(x, y, 0.0));
        continue;
      }
      if (inSquare(x, y, 2.0, -2.0)) cloud.push_back(point(x, y, 0.3, semantic::kRock));
      else if (inSquare(x, y, 2.0, 2.0)) cloud.push_back(point(x, y, 0.3, missed_as));
      else if (inSquare(x, y, -2.0, 2.0))
        for (int k = 0; k < 6; ++k) cloud.push_back(point(x, y, 0.1 * k, semantic::kHighGrass));
      else cloud.push_back(point(x, y, 0.0));
    }
  }
  return cloud;
}

WorldGrid world20() { return {200, 200, 0.1, -10.0, -10.0}; }

// 0 on the three squares and the sparse cell, 1 elsewhere.
std::vector<std::uint8_t> truthOf(const WorldGrid& g) {
  std::vector<std::uint8_t> truth(g.size(), 1);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const Eigen::Vector2d p = g.centre(c, r);
      const bool sparse = p.x() > -2.1 && p.x() < -2.0 && p.y() > -2.1 && p.y() < -2.0;
      if (sparse || inSquare(p.x(), p.y(), 2.0, -2.0) || inSquare(p.x(), p.y(), 2.0, 2.0) || inSquare(p.x(), p.y(), -2.0, 2.0))
        truth[std::size_t(r) * g.cols + c] = 0;
    }
  return truth;
}

}  // namespace

TEST(ObstacleCauses, EachObservationGetsTheFirstCauseThatApplies) {
  const SafetyNetConfig net;  // min_points 3, high grass pushable
  const float ground = semantic::kGround, grass = semantic::kHighGrass;
  EXPECT_EQ(obstacleCauseOf(CellState::kLethal, CellState::kLethal, 1, grass, net), ObstacleCause::kLethalBeforeNet);
  EXPECT_EQ(obstacleCauseOf(CellState::kTraversable, CellState::kLethal, 9, ground, net), ObstacleCause::kSafetyNet);
  EXPECT_EQ(obstacleCauseOf(CellState::kTraversable, CellState::kTraversable, 2, grass, net), ObstacleCause::kSparse);
  EXPECT_EQ(obstacleCauseOf(CellState::kTraversable, CellState::kTraversable, 3, grass, net), ObstacleCause::kPushable);
  EXPECT_EQ(obstacleCauseOf(CellState::kTraversable, CellState::kTraversable, 3, ground, net), ObstacleCause::kBelowStep);
  SafetyNetConfig strict = net;
  strict.min_points = 1;
  strict.pushable_classes = ClassMask{};
  EXPECT_EQ(obstacleCauseOf(CellState::kTraversable, CellState::kTraversable, 2, grass, strict), ObstacleCause::kBelowStep);
  EXPECT_EQ(obstacleCauseName(ObstacleCause::kSparse), "sparse");
}

TEST(ObstacleCauses, PartsAddUpToTheMeanOnObstacleCellsAndNameWhereItComesFrom) {
  PipelineConfig config;
  SafetyNetConfig net = config.safety_net;
  net.top_reach = 0.0;  // steps alone, so that the missed rock's flat middle is below the step
  config.safety_net.enabled = false;  // the net is applied to a copy, as the evaluation does
  CostmapPipeline pipeline(config, std::make_unique<test::ConstantMethod>(/*class_rule=*/true));
  const WorldGrid g = world20();
  FusedCostmap fused(g);
  ObstacleCauseMap causes(g);
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // Frame 1: the rock at (2, 2) is missed (ground); frame 2: it is seen as a rock.
  for (std::uint8_t missed_as : {semantic::kGround, semantic::kRock}) {
    const TraversabilityGrid& before = pipeline.update(scene(missed_as), {0.8, 0.0});
    TraversabilityGrid after = before;
    applySafetyNet(pipeline.grid(), net, after);
    causes.add(pipeline.grid(), before, after, net, pose);
    fused.add(after, pose);
  }
  const std::vector<std::uint8_t> truth = truthOf(g);
  const ObstacleCauseShares s = causes.summarise(truth);
  const CostmapScores scores = scoreCostmap(fused.mean(), truth);
  ASSERT_EQ(s.cells, 3u * 36u + 1u);
  ASSERT_EQ(scores.cells - scores.traversable, s.cells);
  double sum = 0.0;
  for (std::size_t c = 0; c < kNumObstacleCauses; ++c) sum += s.part(ObstacleCause(c));
  EXPECT_NEAR(sum, scores.mean_obstacle, 1e-9);
  // Frame 1: the missed rock's border ring (20 cells) is a step, its flat middle (16) is not; frame 2:
  // all 36 are class-lethal. The middle cells are 0.9 then 0: 0.45 each.
  const double n = double(s.cells);
  EXPECT_NEAR(s.part(ObstacleCause::kBelowStep), 16 * 0.45 / n, 1e-6);
  EXPECT_NEAR(s.part(ObstacleCause::kPushable), 36 * 0.9 / n, 1e-6);
  EXPECT_NEAR(s.part(ObstacleCause::kSparse), 0.9 / n, 1e-6);
  EXPECT_EQ(s.part(ObstacleCause::kLethalBeforeNet), 0.0);
  EXPECT_EQ(s.part(ObstacleCause::kSafetyNet), 0.0);
  EXPECT_EQ(s.observations[std::size_t(ObstacleCause::kLethalBeforeNet)], 36u + 72u);
  EXPECT_EQ(s.observations[std::size_t(ObstacleCause::kSafetyNet)], 20u);
  EXPECT_EQ(s.observations[std::size_t(ObstacleCause::kBelowStep)], 16u);
  EXPECT_EQ(s.observations[std::size_t(ObstacleCause::kPushable)], 72u);
  EXPECT_EQ(s.observations[std::size_t(ObstacleCause::kSparse)], 2u);
  EXPECT_NEAR(s.observationShare(ObstacleCause::kPushable), 72.0 / 218.0, 1e-12);
  // Shares of two drives add.
  ObstacleCauseShares twice = s;
  twice += s;
  EXPECT_EQ(twice.cells, 2 * s.cells);
  EXPECT_NEAR(twice.part(ObstacleCause::kPushable), s.part(ObstacleCause::kPushable), 1e-12);
  EXPECT_THROW(causes.summarise(std::vector<std::uint8_t>(10, 0)), std::invalid_argument);
  TraversabilityGrid other(GridGeometry::centered(2.0, 2.0, 0.1));
  EXPECT_THROW(causes.add(pipeline.grid(), other, other, net, pose), std::invalid_argument);
}
