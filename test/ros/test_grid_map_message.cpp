// TraversabilityGrid → grid_map_msgs/GridMap: grid_map's layout (column-major, index 0 at the
// maximum x and y corner) checked against grid_map_core's getIndexFromPosition, written out here.
#include <gtest/gtest.h>

#include <cmath>

#include "trav_costmap/ros/grid_map_message.hpp"

using namespace trav_costmap;

namespace {

/// A 1.0 × 0.6 m grid at 0.1 m (10 × 6 cells), every cell its own value; one lethal, one unknown.
TraversabilityGrid sampleGrid() {
  TraversabilityGrid grid(GridGeometry::centered(1.0, 0.6, 0.1));
  for (std::size_t k = 0; k < grid.numCells(); ++k) grid.set(k, float(k + 1) / float(grid.numCells() + 1));
  grid.setLethal(3);
  grid.setUnknown(17);
  return grid;
}

Eigen::Isometry3d poseWithYaw(double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(2.0, -1.0, 0.3));
  pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return pose;
}

/// grid_map_core's getIndexFromPosition (start index 0): index = (centre + length / 2 − p) / res,
/// false when p is outside the map.
bool gridMapIndex(const grid_map_msgs::GridMap& msg, double px, double py, int& i, int& j) {
  const auto& info = msg.info;
  const double ux = (info.pose.position.x + 0.5 * info.length_x - px) / info.resolution;
  const double uy = (info.pose.position.y + 0.5 * info.length_y - py) / info.resolution;
  i = static_cast<int>(std::floor(ux));
  j = static_cast<int>(std::floor(uy));
  return ux >= 0.0 && uy >= 0.0 && ux < info.length_x / info.resolution && uy < info.length_y / info.resolution;
}

/// Element (i, j) of a layer: column-major, i along x (rows), j along y (columns).
float element(const grid_map_msgs::GridMap& msg, int layer, int i, int j) {
  const int size_x = static_cast<int>(msg.data[layer].layout.dim[1].size);
  return msg.data[layer].data[std::size_t(j) * size_x + i];
}

/// Centre of grid cell k in the frame.
Eigen::Vector3d cellCentre(const TraversabilityGrid& grid, const Eigen::Isometry3d& pose, std::size_t k) {
  const int ix = int(k % grid.cols()), iy = int(k / grid.cols());
  const double r = grid.geometry().resolution;
  return pose * Eigen::Vector3d(grid.geometry().origin_x + (ix + 0.5) * r, grid.geometry().origin_y + (iy + 0.5) * r, 0);
}

/// Every grid cell at the grid_map index of its centre, with its value and state.
void expectEveryCellAtItsPosition(const TraversabilityGrid& grid, const Eigen::Isometry3d& pose,
                                  const grid_map_msgs::GridMap& msg) {
  for (std::size_t k = 0; k < grid.numCells(); ++k) {
    const Eigen::Vector3d p = cellCentre(grid, pose, k);
    int i = 0, j = 0;
    ASSERT_TRUE(gridMapIndex(msg, p.x(), p.y(), i, j)) << "cell " << k << " outside the grid map";
    EXPECT_EQ(element(msg, 1, i, j), float(grid.state(k))) << k;
    if (grid.state(k) == cost::CellState::kUnknown) {
      EXPECT_TRUE(std::isnan(element(msg, 0, i, j))) << k;
    } else {
      EXPECT_EQ(element(msg, 0, i, j), grid.value(k)) << k;
    }
  }
}

}  // namespace

TEST(GridMapMessage, LayoutIsGridMapRosConvertersColumnMajor) {
  const TraversabilityGrid grid = sampleGrid();
  grid_map_msgs::GridMap msg;
  ros_adapter::toGridMapMessage(grid, poseWithYaw(0.0), "odom", ros::Time(12.5), msg);
  EXPECT_EQ(msg.info.header.frame_id, "odom");
  EXPECT_EQ(msg.info.header.stamp, ros::Time(12.5));
  EXPECT_DOUBLE_EQ(msg.info.resolution, 0.1);
  EXPECT_NEAR(msg.info.length_x, 1.0, 1e-9);
  EXPECT_NEAR(msg.info.length_y, 0.6, 1e-9);
  EXPECT_NEAR(msg.info.pose.position.x, 2.0, 1e-9);  // the grid is centred on G
  EXPECT_NEAR(msg.info.pose.position.y, -1.0, 1e-9);
  EXPECT_NEAR(msg.info.pose.position.z, 0.3, 1e-9);
  EXPECT_EQ(msg.info.pose.orientation.w, 1.0);
  ASSERT_EQ(msg.layers, (std::vector<std::string>{"traversability", "state"}));
  EXPECT_EQ(msg.basic_layers, (std::vector<std::string>{"traversability"}));
  ASSERT_EQ(msg.data.size(), 2u);
  for (const auto& layer : msg.data) {
    ASSERT_EQ(layer.layout.dim.size(), 2u);
    EXPECT_EQ(layer.layout.dim[0].label, "column_index");
    EXPECT_EQ(layer.layout.dim[0].size, 6u);
    EXPECT_EQ(layer.layout.dim[0].stride, 60u);
    EXPECT_EQ(layer.layout.dim[1].label, "row_index");
    EXPECT_EQ(layer.layout.dim[1].size, 10u);
    EXPECT_EQ(layer.layout.dim[1].stride, 10u);
    EXPECT_EQ(layer.data.size(), 60u);
  }
  EXPECT_EQ(msg.outer_start_index, 0);
  EXPECT_EQ(msg.inner_start_index, 0);
  // Element 0 is the cell at maximum x and y: the grid's last cell.
  EXPECT_EQ(msg.data[0].data[0], grid.value(grid.numCells() - 1));
  expectEveryCellAtItsPosition(grid, poseWithYaw(0.0), msg);
}

TEST(GridMapMessage, QuarterTurnsKeepEveryCell) {
  const TraversabilityGrid grid = sampleGrid();
  for (const double yaw : {M_PI / 2, M_PI, -M_PI / 2}) {
    grid_map_msgs::GridMap msg;
    ros_adapter::toGridMapMessage(grid, poseWithYaw(yaw), "odom", ros::Time(1.0), msg);
    const bool swapped = std::abs(std::sin(yaw)) > 0.5;
    EXPECT_NEAR(msg.info.length_x, swapped ? 0.6 : 1.0, 1e-9) << yaw;
    EXPECT_NEAR(msg.info.length_y, swapped ? 1.0 : 0.6, 1e-9) << yaw;
    EXPECT_EQ(msg.data[0].data.size(), grid.numCells());
    expectEveryCellAtItsPosition(grid, poseWithYaw(yaw), msg);
  }
}

TEST(GridMapMessage, OtherYawsTakeTheCellUnderEachCentre) {
  const TraversabilityGrid grid = sampleGrid();
  const double yaw = 0.5;
  const Eigen::Isometry3d pose = poseWithYaw(yaw);
  grid_map_msgs::GridMap msg;
  ros_adapter::toGridMapMessage(grid, pose, "odom", ros::Time(1.0), msg);
  const double res = 0.1;
  // The axis-aligned box around the turned 1.0 × 0.6 m grid.
  EXPECT_NEAR(msg.info.length_x, std::ceil((std::cos(yaw) * 1.0 + std::sin(yaw) * 0.6) / res) * res, 1e-9);
  EXPECT_NEAR(msg.info.length_y, std::ceil((std::sin(yaw) * 1.0 + std::cos(yaw) * 0.6) / res) * res, 1e-9);
  const int size_x = int(msg.data[0].layout.dim[1].size), size_y = int(msg.data[0].layout.dim[0].size);
  int inside = 0;
  for (int j = 0; j < size_y; ++j) {
    for (int i = 0; i < size_x; ++i) {
      // grid_map_core's getPositionFromIndex, then into G and its cell.
      const Eigen::Vector3d p(msg.info.pose.position.x + 0.5 * msg.info.length_x - (i + 0.5) * res,
                              msg.info.pose.position.y + 0.5 * msg.info.length_y - (j + 0.5) * res, 0.3);
      const Eigen::Vector3d g = pose.inverse() * p;
      const int ix = int(std::floor((g.x() - grid.geometry().origin_x) / res));
      const int iy = int(std::floor((g.y() - grid.geometry().origin_y) / res));
      if (ix < 0 || iy < 0 || ix >= grid.cols() || iy >= grid.rows()) {
        EXPECT_TRUE(std::isnan(element(msg, 0, i, j))) << i << ", " << j;
        EXPECT_EQ(element(msg, 1, i, j), 0.0f) << i << ", " << j;
        continue;
      }
      ++inside;
      const std::size_t k = grid.index(ix, iy);
      EXPECT_EQ(element(msg, 1, i, j), float(grid.state(k))) << i << ", " << j;
      if (grid.state(k) != cost::CellState::kUnknown) {
        EXPECT_EQ(element(msg, 0, i, j), grid.value(k)) << i << ", " << j;
      }
    }
  }
  // About as many cells inside as the grid has (same area, same resolution).
  EXPECT_NEAR(inside, int(grid.numCells()), int(grid.numCells()) / 5);
}
