// The safety net's column rule and the grid's overhangs (costmap/safety_net.hpp, core/grid_features.hpp
// "Vertical structure") on synthetic clouds: trunks, a pole, a wall, canopy, a tree, a hillside, high
// grass and a sparse lidar's trunk. Every obstacle point is labelled ground (the segmentation missed
// it), and the method predicts 0.9 everywhere, so only the net makes cells lethal.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "../common/clouds.hpp"
#include "../common/constant_method.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/costmap/safety_net.hpp"

using namespace trav_costmap;
using cost::CellState;

namespace {
using test::ConstantMethod;
using test::forEachLatticePoint;
using test::point;

// The ground lies 2 m below the robot (a tree downhill of it), so that canopy up to 4 m above the
// ground stays below the grid's 2 m max_height.
constexpr double kGround = -2.0;

// The net with its step rule out of reach (no step here is 5 m) and no tops: the column rule alone.
PipelineConfig columnsOnly() {
  PipelineConfig c;
  c.safety_net.max_step = 5.0;
  c.safety_net.top_reach = 0.0;
  return c;
}

struct NetRun {
  std::unique_ptr<CostmapPipeline> pipeline;
  const TraversabilityGrid* out = nullptr;

  NetRun(const PipelineConfig& config, const SemanticCloud& cloud)
      : pipeline(std::make_unique<CostmapPipeline>(config, std::make_unique<ConstantMethod>())) {
    out = &pipeline->update(cloud, {0.8, 0.0});
  }
  std::size_t cell(double x, double y) const {
    int ix, iy;
    EXPECT_TRUE(pipeline->grid().cellOf(x, y, ix, iy));
    return pipeline->grid().index(ix, iy);
  }
  CellState state(double x, double y) const { return out->state(cell(x, y)); }
  float layer(GridLayer l, double x, double y) const { return pipeline->grid().layer(l)[cell(x, y)]; }
  std::size_t lethal() const { return out->numLethal(); }
};

// Flat ground at kGround, 4 points per cell, except where `hidden` says so.
template <typename Hidden>
SemanticCloud ground(Hidden&& hidden) {
  SemanticCloud cloud;
  forEachLatticePoint([&](double x, double y) {
    if (!hidden(x, y)) cloud.push_back(point(x, y, kGround));
  });
  return cloud;
}
SemanticCloud ground() {
  return ground([](double, double) { return false; });
}

// A vertical run of points at (x, y) from `from` to `to` metres above the ground, every `step`.
void column(SemanticCloud& cloud, double x, double y, double from, double to, double step,
            std::uint8_t cls = semantic::kGround) {
  for (double h = from; h <= to + 1e-9; h += step) cloud.push_back(point(x, y, kGround + h, cls));
}

}  // namespace

TEST(ColumnRule, AThinTrunkIsLethalAndOnlyItsCell) {
  SemanticCloud cloud = ground();
  for (double dx : {-0.02, 0.02})
    for (double dy : {-0.02, 0.02}) column(cloud, 1.05 + dx, 1.05 + dy, 0.0, 3.0, 0.05);
  const NetRun run(columnsOnly(), cloud);
  EXPECT_EQ(run.state(1.05, 1.05), CellState::kLethal);
  EXPECT_EQ(run.lethal(), 1u) << "the ground beside the trunk is not a column";
  EXPECT_NEAR(run.layer(GridLayer::kGroundZ, 1.05, 1.05), kGround, 1e-6);
  EXPECT_NEAR(run.layer(GridLayer::kStackTopZ, 1.05, 1.05), kGround + 3.0, 1e-5);
  EXPECT_EQ(NetRun(PipelineConfig{}, cloud).state(1.05, 1.05), CellState::kLethal);
}

TEST(ColumnRule, APoleOnACellCornerMakesItsFourCellsLethal) {
  SemanticCloud cloud = ground();
  for (double dx : {-0.01, 0.01})
    for (double dy : {-0.01, 0.01}) column(cloud, 2.0 + dx, -2.0 + dy, 0.02, 1.2, 0.04, semantic::kUnknown);
  const NetRun run(columnsOnly(), cloud);
  for (double dx : {-0.01, 0.01})
    for (double dy : {-0.01, 0.01}) EXPECT_EQ(run.state(2.0 + dx, -2.0 + dy), CellState::kLethal);
  EXPECT_EQ(run.lethal(), 4u);
}

TEST(ColumnRule, AWallWithNoGroundSeenBesideItIsLethal) {
  // A 2 m long, 1.5 m tall wall one cell thick, with the ground around it hidden (a lidar's shadow
  // and a gap in its rings): no cell beside the wall is lower, so the step rule has nothing to
  // compare with, and the wall's cells are as high as each other along it.
  SemanticCloud cloud = ground([](double x, double y) { return std::abs(x - 3.05) < 1.0 && std::abs(y) < 2.0; });
  for (double y = -0.975; y < 1.0; y += 0.05)
    for (double x : {3.02, 3.08}) column(cloud, x, y, 0.0, 1.5, 0.05);
  const NetRun run(PipelineConfig{}, cloud);
  for (double y = -0.95; y < 1.0; y += 0.1) EXPECT_EQ(run.state(3.05, y), CellState::kLethal) << "y " << y;
  EXPECT_EQ(run.lethal(), 20u);
}

TEST(ColumnRule, ACanopyOverFlatGroundIsNotLethalNorTheGroundsHeight) {
  // A canopy disc 2.5–4 m above the ground, its points labelled ground too.
  SemanticCloud cloud = ground();
  std::size_t canopy = 0;
  forEachLatticePoint([&](double x, double y) {
    if (std::hypot(x + 2.0, y - 2.0) > 1.5) return;
    for (double h = 2.5; h <= 4.0 + 1e-9; h += 0.5, ++canopy) cloud.push_back(point(x, y, kGround + h));
  });
  const NetRun run(PipelineConfig{}, cloud);
  EXPECT_EQ(run.lethal(), 0u);
  EXPECT_EQ(run.pipeline->gridStats().dropped_overhang, canopy);
  for (double x : {-2.95, -2.05, -1.05})
    for (double y : {2.05, 1.05, 2.95}) {
      EXPECT_EQ(run.layer(GridLayer::kMeanZ, x, y), float(kGround)) << x << ", " << y;  // only the ground's points
      EXPECT_EQ(run.layer(GridLayer::kCount, x, y), 4.0f);
    }
}

TEST(ColumnRule, ATreesTrunkIsLethalAndTheCellsOfCanopyAloneAreNot) {
  // A 0.2 m trunk up into a canopy disc 2.5–4 m above the ground; behind the trunk (x 0.2–1.2 m)
  // the ground is hidden, so those cells hold canopy only.
  auto behind = [](double x, double y) { return x > 0.2 && x < 1.2 && y > 0.0 && y < 0.2; };
  SemanticCloud cloud = ground(behind);
  forEachLatticePoint([&](double x, double y) {
    if (x > 0.0 && x < 0.2 && y > 0.0 && y < 0.2) column(cloud, x, y, 0.0, 4.0, 0.1);  // the trunk
    else if (std::hypot(x - 0.1, y - 0.1) < 1.5) column(cloud, x, y, 2.5, 4.0, 0.25);   // the canopy
  });
  const NetRun plain(columnsOnly(), cloud), defaults(PipelineConfig{}, cloud);
  for (const NetRun* run : {&plain, &defaults}) {
    for (double x : {0.05, 0.15})
      for (double y : {0.05, 0.15}) EXPECT_EQ(run->state(x, y), CellState::kLethal) << x << ", " << y;
    for (double x = 0.25; x < 1.2; x += 0.1)
      EXPECT_EQ(run->state(x, 0.05), CellState::kUnknown) << "canopy alone at x " << x;
    EXPECT_EQ(run->state(0.75, 0.75), CellState::kTraversable) << "ground under the canopy";
    EXPECT_EQ(run->lethal(), 4u);
  }
}

TEST(ColumnRule, ADenseHillsideOf25DegreesHasNoLethalCell) {
  SemanticCloud cloud;
  const double rise = std::tan(25.0 * M_PI / 180.0);
  for (double x = -4.99; x < 5.0; x += 0.02)
    for (double y = -4.99; y < 5.0; y += 0.02) cloud.push_back(point(x, y, rise * (0.96 * x + 0.28 * y)));  // fall line 16° off x
  const NetRun run(PipelineConfig{}, cloud);
  EXPECT_EQ(run.lethal(), 0u);
  EXPECT_EQ(run.pipeline->gridStats().dropped_overhang, 0u);
  EXPECT_GT(run.pipeline->grid().numKnownCells(), 8000u);
  // Below the cone's 45° the ground beneath each cell is its own lowest point.
  const LocalGrid& grid = run.pipeline->grid();
  for (std::size_t i = 0; i < grid.numCells(); ++i)
    if (grid.layer(GridLayer::kCount)[i] > 0.0f)
      ASSERT_EQ(grid.layer(GridLayer::kGroundZ)[i], grid.layer(GridLayer::kMinZ)[i]) << "cell " << i;
}

TEST(ColumnRule, HighGrassLabelledSoIsLeftToTheClassRule) {
  // A 1 m square of grass 0.8 m tall: a column by its points, pushable by its class.
  auto grass = [](std::uint8_t cls) {
    SemanticCloud cloud = ground([](double x, double y) { return std::abs(x + 1.0) < 0.5 && std::abs(y + 1.0) < 0.5; });
    forEachLatticePoint([&](double x, double y) {
      if (std::abs(x + 1.0) < 0.5 && std::abs(y + 1.0) < 0.5) column(cloud, x, y, 0.0, 0.8, 0.1, cls);
    });
    return cloud;
  };
  EXPECT_EQ(NetRun(PipelineConfig{}, grass(semantic::kHighGrass)).lethal(), 0u);
  const NetRun low(columnsOnly(), grass(semantic::kLowGrass));
  EXPECT_EQ(low.lethal(), 100u) << "the same grass labelled low grass is a wall of columns";
}

TEST(ColumnRule, ASparseLidarsTrunkCounts) {
  // One ground point per cell (a lidar's ring far from the robot: the step rule's 3 points are
  // never there), a trunk with one point every 0.3 m of height, a lone return 0.7 m above one
  // ground point, and in a cell whose ground is hidden two returns 0.35 m and 0.72 m above the
  // ground (its ground from the neighbours, 0.1 m higher at 45°: 0.25 m and 0.62 m above it).
  SemanticCloud cloud;
  for (double x = -4.95; x < 5.0; x += 0.1)
    for (double y = -4.95; y < 5.0; y += 0.1)
      if (std::hypot(x + 2.05, y - 1.05) > 0.01) cloud.push_back(point(x, y, kGround));
  column(cloud, 1.05, -1.05, 0.05, 2.9, 0.3);
  cloud.push_back(point(-1.05, 1.05, kGround + 0.7));
  cloud.push_back(point(-2.05, 1.05, kGround + 0.35));
  cloud.push_back(point(-2.05, 1.05, kGround + 0.72));
  const NetRun run(PipelineConfig{}, cloud);
  EXPECT_EQ(run.state(1.05, -1.05), CellState::kLethal);
  EXPECT_EQ(run.state(-1.05, 1.05), CellState::kTraversable) << "a lone return above the robot is an overhang";
  EXPECT_EQ(run.state(-2.05, 1.05), CellState::kLethal) << "two points, from near the ground past 0.6 m";
  EXPECT_EQ(run.lethal(), 2u);

  // The same trunk as an accumulated map gives it: one point per 0.1 m leaf, the step rule from one
  // point on (kMapCloudMinPoints).
  SemanticCloud leaves;
  for (double x = -4.95; x < 5.0; x += 0.1)
    for (double y = -4.95; y < 5.0; y += 0.1) leaves.push_back(point(x, y, kGround));
  column(leaves, 1.05, -1.05, 0.1, 2.0, 0.1);
  PipelineConfig map;
  map.safety_net.min_points = kMapCloudMinPoints;
  const NetRun from_map(map, leaves);
  EXPECT_EQ(from_map.state(1.05, -1.05), CellState::kLethal);
  EXPECT_EQ(from_map.lethal(), 1u);
  PipelineConfig map_columns = columnsOnly();
  map_columns.safety_net.min_points = kMapCloudMinPoints;
  EXPECT_EQ(NetRun(map_columns, leaves).state(1.05, -1.05), CellState::kLethal);
}

TEST(ColumnRule, ParametersAndTheirRanges) {
  SemanticCloud cloud = ground();
  column(cloud, 1.05, 1.05, 0.0, 0.5, 0.05);  // 0.5 m: short of the default 0.6 m
  EXPECT_EQ(NetRun(columnsOnly(), cloud).lethal(), 0u);
  PipelineConfig low = columnsOnly();
  low.safety_net.column_height = 0.4;  // a lower robot
  EXPECT_EQ(NetRun(low, cloud).lethal(), 1u);
  PipelineConfig off = low;
  off.safety_net.column_height = 0.0;
  EXPECT_EQ(NetRun(off, cloud).lethal(), 0u);
  PipelineConfig dense = low;
  dense.safety_net.column_min_points = 100;
  EXPECT_EQ(NetRun(dense, cloud).lethal(), 0u);

  auto rejects = [](auto change) {
    PipelineConfig c;
    change(c);
    EXPECT_THROW(CostmapPipeline(c, std::make_unique<ConstantMethod>()), std::invalid_argument);
  };
  rejects([](PipelineConfig& c) { c.safety_net.column_height = 0.1; });
  rejects([](PipelineConfig& c) { c.safety_net.column_height = NAN; });
  rejects([](PipelineConfig& c) { c.safety_net.column_base = -0.1; });
  rejects([](PipelineConfig& c) { c.safety_net.column_base = 0.7; });  // not below column_height
  rejects([](PipelineConfig& c) { c.safety_net.column_min_points = 0; });
  rejects([](PipelineConfig& c) { c.features.overhang_height = 0.05; });
  rejects([](PipelineConfig& c) { c.features.overhang_height = NAN; });
  rejects([](PipelineConfig& c) { c.features.ground_reach = 3.0; });
  rejects([](PipelineConfig& c) { c.features.ground_slope_deg = 85.0; });
  rejects([](PipelineConfig& c) { c.features.stack_max_gap = -0.1; });
}
