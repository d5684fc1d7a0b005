// WorldCostmap: the ROS-free logic of the costmap_2d layer (placement, decay, combination rules,
// clearing, footprint, rolling window), checked here so CI checks it without the navigation stack.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "trav_costmap/costmap/world_costmap.hpp"

using namespace trav_costmap;

namespace {

/// A 2 m × 2 m frame centred on its origin, every cell t.
TraversabilityGrid uniformFrame(float t) {
  TraversabilityGrid g(GridGeometry::centered(2.0, 2.0, 0.1));
  for (std::size_t k = 0; k < g.numCells(); ++k) g.set(k, t);
  return g;
}

Eigen::Isometry3d at(double x, double y, double yaw = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

std::size_t cellAt(const WorldCostmap& m, double x, double y) {
  int i = -1, j = -1;
  EXPECT_TRUE(m.worldToCell(x, y, i, j)) << x << ", " << y;
  return m.index(i, j);
}

}  // namespace

TEST(WorldCostmap, PlacesOnlyTheObservedCellsAtTheirWorldPlace) {
  WorldCostmap m(100, 100, 0.1, -5.0, -5.0);
  TraversabilityGrid frame = uniformFrame(0.25f);
  frame.setUnknown(frame.index(15, 10));  // local (+0.55, +0.05)
  frame.setLethal(frame.index(10, 15));   // local (+0.05, +0.55)
  // Turned by 90°: local +x is world +y.
  const CellBounds b = m.place(frame, at(1.0, 2.0, M_PI / 2), 7.0);
  EXPECT_FALSE(b.empty());
  EXPECT_EQ(m.numKnown(), 400u - 1u);
  EXPECT_FLOAT_EQ(m.value(cellAt(m, 1.0 - 0.35, 2.0 + 0.25)), 0.25f);
  EXPECT_EQ(m.state(cellAt(m, 1.0 - 0.55, 2.0 + 0.05)), cost::CellState::kLethal);
  EXPECT_EQ(m.state(cellAt(m, 1.0 - 0.05, 2.0 + 0.55)), cost::CellState::kUnknown);
  EXPECT_DOUBLE_EQ(m.observedAt(cellAt(m, 1.0, 2.0)), 7.0);
  EXPECT_EQ(m.state(cellAt(m, 3.0, 2.0)), cost::CellState::kUnknown);  // outside the frame
  // A later frame overwrites what it observes and keeps the rest.
  TraversabilityGrid strip(GridGeometry{0.5, 0.5, 0.1, 0.0, 0.0});
  for (std::size_t k = 0; k < strip.numCells(); ++k) strip.set(k, 0.75f);
  m.place(strip, at(1.0, 2.0), 8.0);
  EXPECT_FLOAT_EQ(m.value(cellAt(m, 1.25, 2.25)), 0.75f);
  EXPECT_FLOAT_EQ(m.value(cellAt(m, 0.75, 1.75)), 0.25f);
  // Frames partly or wholly outside the grid are cut, not written out of range.
  m.place(uniformFrame(0.5f), at(4.9, -4.9), 9.0);
  EXPECT_FLOAT_EQ(m.value(cellAt(m, 4.95, -4.95)), 0.5f);
  EXPECT_TRUE(m.place(uniformFrame(0.5f), at(40.0, 0.0), 9.0).empty());
}

TEST(WorldCostmap, LethalThresholdAppliesToStoredCellsAtReadTime) {
  WorldCostmap m(20, 20, 0.1, 0.0, 0.0);
  m.place(uniformFrame(0.3f), at(1.0, 1.0), 1.0);
  const std::size_t k = cellAt(m, 1.0, 1.0);
  EXPECT_EQ(m.cost(k, 0.0f), cost::toCostmapCost(cost::CellState::kTraversable, 0.3f));
  EXPECT_EQ(m.cost(k, 0.4f), cost::kLethal);  // a threshold set after the frame arrived
  EXPECT_EQ(m.cost(k, 0.2f), cost::toCostmapCost(cost::CellState::kTraversable, 0.3f));
}

TEST(WorldCostmap, DecayReturnsOldCellsToUnknownNotFree) {
  WorldCostmap m(100, 100, 0.1, -5.0, -5.0);
  m.place(uniformFrame(0.9f), at(-2.0, 0.0), 1.0);
  m.place(uniformFrame(0.9f), at(2.0, 0.0), 5.0);
  EXPECT_TRUE(m.decay(6.0, 0.0).empty());  // decay off
  const CellBounds b = m.decay(6.0, 2.0);
  EXPECT_FALSE(b.empty());
  EXPECT_EQ(m.state(cellAt(m, -2.0, 0.0)), cost::CellState::kUnknown);
  EXPECT_EQ(m.state(cellAt(m, 2.0, 0.0)), cost::CellState::kTraversable);
  // Unknown cells are never written below, whether or not unknown space is tracked.
  std::vector<std::uint8_t> master(m.numCells(), 77);
  m.combineInto(master.data(), m.all(), Combination::kOverwrite, 0.0f);
  EXPECT_EQ(master[cellAt(m, -2.0, 0.0)], 77);
  EXPECT_EQ(m.cost(cellAt(m, -2.0, 0.0), 0.0f, /*track_unknown=*/false), cost::kFreeSpace);
  EXPECT_EQ(m.cost(cellAt(m, -2.0, 0.0), 0.0f, /*track_unknown=*/true), cost::kNoInformation);
}

TEST(WorldCostmap, CombinationRulesMatchCostmap2d) {
  WorldCostmap m(3, 1, 0.1, 0.0, 0.0);
  TraversabilityGrid frame(GridGeometry{0.3, 0.1, 0.1, 0.0, 0.0});
  frame.set(0, 0.5f);  // cost 126
  frame.set(1, 0.5f);
  // cell 2 unknown
  m.place(frame, Eigen::Isometry3d::Identity(), 1.0);
  const std::uint8_t c = cost::toCostmapCost(cost::CellState::kTraversable, 0.5f);
  {
    std::vector<std::uint8_t> master{200, cost::kNoInformation, 10};
    m.combineInto(master.data(), m.all(), Combination::kOverwrite, 0.0f);
    EXPECT_EQ(master, (std::vector<std::uint8_t>{c, c, 10}));
  }
  {
    std::vector<std::uint8_t> master{200, cost::kNoInformation, 10};
    m.combineInto(master.data(), m.all(), Combination::kMaximum, 0.0f);
    EXPECT_EQ(master, (std::vector<std::uint8_t>{200, c, 10}));
  }
  {
    std::vector<std::uint8_t> master{200, cost::kNoInformation, 10};
    m.combineInto(master.data(), m.all(), Combination::kNothing, 0.0f);
    EXPECT_EQ(master, (std::vector<std::uint8_t>{200, cost::kNoInformation, 10}));
  }
  {  // only inside the bounds
    std::vector<std::uint8_t> master{200, 0, 10};
    m.combineInto(master.data(), {1, 0, 2, 1}, Combination::kOverwrite, 0.0f);
    EXPECT_EQ(master, (std::vector<std::uint8_t>{200, c, 10}));
  }
}

TEST(WorldCostmap, CombinationFromParameters) {
  EXPECT_EQ(combinationFromInt(0), Combination::kOverwrite);
  EXPECT_EQ(combinationFromInt(1), Combination::kMaximum);
  EXPECT_EQ(combinationFromInt(99), Combination::kNothing);
  EXPECT_EQ(combinationFromName("max"), Combination::kMaximum);
  EXPECT_EQ(combinationFromName("maximum"), Combination::kMaximum);
  EXPECT_EQ(combinationFromName("overwrite"), Combination::kOverwrite);
  EXPECT_EQ(combinationFromName("nothing"), Combination::kNothing);
  for (int bad : {-1, 2, 3, 98, 100}) {
    try {
      combinationFromInt(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::to_string(bad)), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(combinationFromName("Max"), std::invalid_argument);
  EXPECT_THROW(combinationFromName(""), std::invalid_argument);
}

TEST(WorldCostmap, ClearAreaKeepsTheInsideLikeClearCostmapRecovery) {
  WorldCostmap m(20, 20, 0.1, 0.0, 0.0);
  m.place(uniformFrame(0.6f), at(1.0, 1.0), 1.0);
  ASSERT_EQ(m.numKnown(), 400u);
  // Cells strictly inside (4, 4)–(10, 10) are kept: 5 × 5 of them.
  const CellBounds b = m.clearArea(4, 4, 10, 10, false);
  EXPECT_FALSE(b.empty());
  EXPECT_EQ(m.numKnown(), 25u);
  EXPECT_EQ(m.state(m.index(5, 5)), cost::CellState::kTraversable);
  EXPECT_EQ(m.state(m.index(4, 5)), cost::CellState::kUnknown);
  WorldCostmap inv(20, 20, 0.1, 0.0, 0.0);
  inv.place(uniformFrame(0.6f), at(1.0, 1.0), 1.0);
  inv.clearArea(4, 4, 10, 10, true);
  EXPECT_EQ(inv.numKnown(), 400u - 25u);
}

TEST(WorldCostmap, FootprintClearingMarksTheCellsUnderTheRobotFree) {
  WorldCostmap m(40, 40, 0.1, -2.0, -2.0);
  TraversabilityGrid frame = uniformFrame(0.2f);
  frame.setLethal(frame.index(10, 10));  // a wrong lethal cell where the robot now stands
  m.place(frame, at(0.0, 0.0), 1.0);
  // A 1.0 × 0.6 m footprint turned by 30°.
  std::vector<Eigen::Vector2d> fp;
  const Eigen::Rotation2Dd R(M_PI / 6);
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(0.5, 0.3), Eigen::Vector2d(0.5, -0.3), Eigen::Vector2d(-0.5, -0.3),
                                   Eigen::Vector2d(-0.5, 0.3)})
    fp.push_back(R * c);
  const CellBounds b = m.clearPolygon(fp, 2.0);
  EXPECT_FALSE(b.empty());
  // The wrong lethal cell is free; the observed rough cells keep their traversability.
  EXPECT_EQ(m.state(cellAt(m, 0.05, 0.05)), cost::CellState::kTraversable);
  EXPECT_FLOAT_EQ(m.value(cellAt(m, 0.05, 0.05)), 1.0f);
  EXPECT_FLOAT_EQ(m.value(cellAt(m, 0.35, 0.05)), 0.2f);
  // An empty map: the footprint's unknown cells become free, the ones outside stay unknown.
  WorldCostmap blank(40, 40, 0.1, -2.0, -2.0);
  blank.clearPolygon(fp, 2.0);
  const Eigen::Vector2d inside = R * Eigen::Vector2d(0.4, 0.2), outside = R * Eigen::Vector2d(0.8, 0.0);
  EXPECT_FLOAT_EQ(blank.value(cellAt(blank, inside.x(), inside.y())), 1.0f);
  EXPECT_DOUBLE_EQ(blank.observedAt(cellAt(blank, inside.x(), inside.y())), 2.0);
  EXPECT_EQ(blank.state(cellAt(blank, outside.x(), outside.y())), cost::CellState::kUnknown);
  // The footprint's area (0.6 m²) in 0.01 m² cells, plus the outline's cells.
  EXPECT_GE(blank.numKnown(), 60u);
  EXPECT_LE(blank.numKnown(), 100u);
}

TEST(WorldCostmap, FootprintClearingFreesCellsTheThresholdMadeLethal) {
  // t = 0.2 under the robot and a lethal threshold of 0.3: those cells render 254, and a local
  // planner would reject every trajectory from where the robot stands.
  const float threshold = 0.3f;
  WorldCostmap m(40, 40, 0.1, -2.0, -2.0);
  TraversabilityGrid frame = uniformFrame(0.2f);
  frame.set(frame.index(13, 10), 0.6f);  // local (+0.35, +0.05): above the threshold
  m.place(frame, at(0.0, 0.0), 1.0);
  ASSERT_EQ(m.cost(cellAt(m, 0.05, 0.05), threshold), cost::kLethal);
  const std::vector<Eigen::Vector2d> fp{{0.5, 0.3}, {0.5, -0.3}, {-0.5, -0.3}, {-0.5, 0.3}};
  EXPECT_FALSE(m.clearPolygon(fp, 2.0, threshold).empty());
  EXPECT_FLOAT_EQ(m.value(cellAt(m, 0.05, 0.05)), 1.0f);
  EXPECT_EQ(m.cost(cellAt(m, 0.05, 0.05), threshold), cost::kFreeSpace);
  EXPECT_DOUBLE_EQ(m.observedAt(cellAt(m, 0.05, 0.05)), 2.0);
  // Rough but not lethal at this threshold: kept.
  EXPECT_FLOAT_EQ(m.value(cellAt(m, 0.35, 0.05)), 0.6f);
  // Outside the footprint the threshold still makes the 0.2 cells lethal.
  EXPECT_EQ(m.cost(cellAt(m, 0.85, 0.05), threshold), cost::kLethal);
  // Without a threshold, t = 0.2 is rough ground and stays.
  WorldCostmap plain(40, 40, 0.1, -2.0, -2.0);
  plain.place(frame, at(0.0, 0.0), 1.0);
  plain.clearPolygon(fp, 2.0);
  EXPECT_FLOAT_EQ(plain.value(cellAt(plain, 0.05, 0.05)), 0.2f);
}

TEST(WorldCostmap, AKnownCellWithoutANumberIsPlacedAsLethal) {
  // Under the maximum combination such a cell would otherwise write NO_INFORMATION (255) over a
  // lower layer's LETHAL_OBSTACLE (254).
  WorldCostmap m(40, 40, 0.1, -2.0, -2.0);
  TraversabilityGrid frame = uniformFrame(0.5f);
  frame.set(frame.index(10, 10), std::nanf(""));
  frame.set(frame.index(11, 10), std::numeric_limits<float>::infinity());
  m.place(frame, at(0.0, 0.0), 1.0);
  for (double x : {0.05, 0.15}) {
    const std::size_t k = cellAt(m, x, 0.05);
    EXPECT_EQ(m.state(k), cost::CellState::kLethal) << x;
    EXPECT_FLOAT_EQ(m.value(k), 0.0f) << x;
  }
  std::vector<std::uint8_t> master(m.numCells(), cost::kLethal);
  m.combineInto(master.data(), m.all(), Combination::kMaximum, 0.0f);
  for (std::uint8_t c : master) ASSERT_NE(c, cost::kNoInformation);
}

TEST(WorldCostmap, MovingTheOriginKeepsCellsAtTheirWorldPlace) {
  for (const auto& shift : {Eigen::Vector2d(0.3, 0.0), Eigen::Vector2d(-0.3, 0.0), Eigen::Vector2d(0.0, 0.5),
                            Eigen::Vector2d(0.0, -0.5), Eigen::Vector2d(0.7, -0.4), Eigen::Vector2d(-0.2, 0.9)}) {
    WorldCostmap m(30, 20, 0.1, -1.5, -1.0);
    // A distinct value per world cell, so a wrong shift shows.
    for (int j = 0; j < 20; ++j) {
      for (int i = 0; i < 30; ++i) {
        TraversabilityGrid one(GridGeometry{0.1, 0.1, 0.1, 0.0, 0.0});
        one.set(0, float(j * 30 + i) / 600.0f);
        m.place(one, at(m.cellCentre(i, j).x() - 0.05, m.cellCentre(i, j).y() - 0.05), 1.0);
      }
    }
    ASSERT_EQ(m.numKnown(), 600u);
    WorldCostmap before = m;
    // A hair beyond whole cells: costmap_2d truncates the shift towards zero, and so must this.
    m.moveOrigin(-1.5 + shift.x() + std::copysign(1e-9, shift.x()), -1.0 + shift.y() + std::copysign(1e-9, shift.y()));
    EXPECT_NEAR(m.originX(), -1.5 + shift.x(), 1e-9);
    EXPECT_NEAR(m.originY(), -1.0 + shift.y(), 1e-9);
    std::size_t known = 0;
    for (int j = 0; j < 20; ++j) {
      for (int i = 0; i < 30; ++i) {
        const Eigen::Vector2d c = m.cellCentre(i, j);
        int bi, bj;
        const std::size_t k = m.index(i, j);
        if (before.worldToCell(c.x(), c.y(), bi, bj)) {
          EXPECT_FLOAT_EQ(m.value(k), before.value(before.index(bi, bj))) << "shift " << shift.transpose();
          ++known;
        } else {
          EXPECT_EQ(m.state(k), cost::CellState::kUnknown) << "shift " << shift.transpose();
        }
      }
    }
    EXPECT_EQ(m.numKnown(), known);
  }
  WorldCostmap truncated(10, 10, 0.1, 0.0, 0.0);
  truncated.moveOrigin(-0.25, 0.19);  // −2.5 and 1.9 cells: −2 and 1, as Costmap2D::updateOrigin
  EXPECT_NEAR(truncated.originX(), -0.2, 1e-12);
  EXPECT_NEAR(truncated.originY(), 0.1, 1e-12);
  WorldCostmap far(10, 10, 0.1, 0.0, 0.0);
  far.place(uniformFrame(0.5f), at(0.5, 0.5), 1.0);
  far.moveOrigin(5.0, 0.0);
  EXPECT_EQ(far.numKnown(), 0u);
}

TEST(WorldCostmap, AnUnsizedCostmapDoesNothing) {
  WorldCostmap empty;
  EXPECT_EQ(empty.numCells(), 0u);
  EXPECT_TRUE(empty.place(uniformFrame(0.5f), at(0.0, 0.0), 1.0).empty());
  EXPECT_TRUE(empty.decay(10.0, 1.0).empty());
  EXPECT_TRUE(empty.clearArea(0, 0, 5, 5, false).empty());
  EXPECT_TRUE(empty.clearPolygon({{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}}, 1.0).empty());
  empty.moveOrigin(3.0, 4.0);
  empty.renderCosts(nullptr, empty.all(), 0.0f, true);
  EXPECT_EQ(empty.numKnown(), 0u);
}

TEST(WorldCostmap, RejectsAnEmptyGeometry) {
  EXPECT_THROW(WorldCostmap(0, 10, 0.1, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(WorldCostmap(10, 10, 0.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(WorldCostmap(10, 10, 0.1, std::nan(""), 0.0), std::invalid_argument);
}
