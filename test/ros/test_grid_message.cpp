// trav_costmap/TraversabilityMap round trip and its checks; ASCII log text.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "trav_costmap/ros/grid_message.hpp"
#include "trav_costmap/ros/log_text.hpp"

using namespace trav_costmap;

namespace {
trav_costmap::TraversabilityMap sampleMessage(TraversabilityGrid& grid, Eigen::Isometry3d& pose) {
  grid = TraversabilityGrid(GridGeometry::centered(1.0, 0.6, 0.1));
  for (std::size_t k = 0; k < grid.numCells(); ++k) grid.set(k, float(k % 7) / 6.0f);
  grid.setLethal(3);
  grid.setUnknown(5);
  pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(2.0, -1.0, 0.3));
  pose.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  trav_costmap::TraversabilityMap msg;
  ros_adapter::toGridMessage(grid, pose, "odom", ros::Time(12.5), Velocity{0.8, -0.3}, "network", msg);
  return msg;
}
}  // namespace

TEST(GridMessage, RoundTripKeepsEveryCellAndThePose) {
  TraversabilityGrid grid;
  Eigen::Isometry3d pose;
  const auto msg = sampleMessage(grid, pose);
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_FLOAT_EQ(msg.linear_velocity, 0.8f);
  EXPECT_EQ(msg.method, "network");
  const ros_adapter::ReceivedGrid back = ros_adapter::fromGridMessage(msg);
  ASSERT_EQ(back.grid.numCells(), grid.numCells());
  for (std::size_t k = 0; k < grid.numCells(); ++k) {
    EXPECT_EQ(back.grid.state(k), grid.state(k)) << k;
    if (grid.state(k) != cost::CellState::kUnknown) {
      EXPECT_FLOAT_EQ(back.grid.value(k), grid.value(k)) << k;
    }
  }
  // Any cell centre lands at the same world point through either description.
  const Eigen::Vector3d here = pose * Eigen::Vector3d(grid.geometry().origin_x + 0.35, grid.geometry().origin_y + 0.25, 0.0);
  const Eigen::Vector3d there = back.frame_from_grid * Eigen::Vector3d(0.35, 0.25, 0.0);
  EXPECT_NEAR((here - there).norm(), 0.0, 1e-6);
}

TEST(GridMessage, RejectsInconsistentMessagesNamingTheProblem) {
  TraversabilityGrid grid;
  Eigen::Isometry3d pose;
  auto expectError = [](const trav_costmap::TraversabilityMap& m, const std::string& words) {
    try {
      ros_adapter::fromGridMessage(m);
      ADD_FAILURE() << "accepted; expected an error about " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  auto m = sampleMessage(grid, pose);
  m.traversability.pop_back();
  expectError(m, "values");
  m = sampleMessage(grid, pose);
  m.info.resolution = 0.0f;
  expectError(m, "resolution");
  m = sampleMessage(grid, pose);
  m.state[0] = 7;
  expectError(m, "state 7");
  m = sampleMessage(grid, pose);
  m.traversability[0] = 1.5f;
  expectError(m, "outside [0, 1]");
  m = sampleMessage(grid, pose);
  m.traversability[0] = std::nanf("");
  expectError(m, "outside [0, 1]");
  m = sampleMessage(grid, pose);
  m.info.origin.orientation.w = 3.0;
  expectError(m, "unit quaternion");
  m = sampleMessage(grid, pose);
  m.info.width = 0;
  expectError(m, "no cells");
}

TEST(LogText, SymbolsBecomeAscii) {
  EXPECT_EQ(ros_adapter::asciiLog("v = 0, ω = 0; 3 × 4 ≥ 2 → ok"), "v = 0, w = 0; 3 x 4 >= 2 -> ok");
  EXPECT_EQ(ros_adapter::asciiLog("σ² 30°"), "sigma^2 30 deg");
  EXPECT_EQ(ros_adapter::asciiLog("日本"), "??");
  EXPECT_EQ(ros_adapter::asciiLog("plain"), "plain");
}
