#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "trav_costmap/core/local_grid.hpp"

using namespace trav_costmap;

TEST(LocalGrid, DefaultIsTenMetresAtTenCentimetres) {
  LocalGrid grid;
  EXPECT_EQ(grid.cols(), 100);
  EXPECT_EQ(grid.rows(), 100);
  EXPECT_DOUBLE_EQ(grid.resolution(), 0.1);
  EXPECT_EQ(grid.numKnownCells(), 0u);
  const Eigen::Vector2d c = grid.cellCenter(0, 0);
  EXPECT_NEAR(c.x(), -4.95, 1e-12);
  EXPECT_NEAR(c.y(), -4.95, 1e-12);
}

TEST(LocalGrid, CellOfUsesHalfOpenCells) {
  LocalGrid grid(GridGeometry::centered(2.0, 1.0, 0.5));
  ASSERT_EQ(grid.cols(), 4);
  ASSERT_EQ(grid.rows(), 2);
  int ix = -1, iy = -1;
  EXPECT_TRUE(grid.cellOf(-1.0, -0.5, ix, iy));  // the minimum corner is inside
  EXPECT_EQ(ix, 0);
  EXPECT_EQ(iy, 0);
  EXPECT_TRUE(grid.cellOf(0.0, 0.0, ix, iy));
  EXPECT_EQ(ix, 2);
  EXPECT_EQ(iy, 1);
  EXPECT_FALSE(grid.cellOf(1.0, 0.0, ix, iy));  // the maximum edge is outside
  EXPECT_FALSE(grid.cellOf(0.0, 0.5, ix, iy));
  EXPECT_FALSE(grid.cellOf(std::numeric_limits<double>::quiet_NaN(), 0.0, ix, iy));
  EXPECT_FALSE(grid.cellOf(0.0, std::numeric_limits<double>::infinity(), ix, iy));
}

TEST(LocalGrid, NonCentredOrigin) {
  GridGeometry g;
  g.size_x = 4.0;
  g.size_y = 2.0;
  g.origin_x = 1.0;  // a grid in front of the robot
  g.origin_y = -1.0;
  LocalGrid grid(g);
  int ix, iy;
  EXPECT_FALSE(grid.cellOf(0.5, 0.0, ix, iy));
  ASSERT_TRUE(grid.cellOf(1.05, 0.95, ix, iy));
  EXPECT_EQ(ix, 0);
  EXPECT_EQ(iy, 19);
}

TEST(LocalGrid, InvalidGeometryNamesTheParameter) {
  auto message = [](GridGeometry g) {
    try {
      LocalGrid grid(g);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  GridGeometry g;
  g.resolution = 0.0;
  EXPECT_NE(message(g).find("resolution"), std::string::npos);
  g.resolution = -0.1;
  EXPECT_NE(message(g).find("resolution"), std::string::npos);
  g = GridGeometry{};
  g.size_x = -10;
  EXPECT_NE(message(g).find("size_x"), std::string::npos);
  g = GridGeometry{};
  g.origin_y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(g).find("origin"), std::string::npos);
  g = GridGeometry{};
  g.resolution = 1e-5;  // 10^12 cells
  EXPECT_NE(message(g).find("cells"), std::string::npos);
}

TEST(LocalGrid, ClearMarksEverythingUnknown) {
  LocalGrid grid(GridGeometry::centered(1.0, 1.0, 0.5));
  grid.layer(GridLayer::kCount)[1] = 3.0f;
  grid.layer(GridLayer::kSlope)[1] = 10.0f;
  EXPECT_EQ(grid.numKnownCells(), 1u);
  grid.clear();
  EXPECT_EQ(grid.numKnownCells(), 0u);
  EXPECT_TRUE(std::isnan(grid.layer(GridLayer::kSlope)[1]));
}

TEST(LocalGrid, LayerNames) {
  EXPECT_EQ(gridLayerName(GridLayer::kHeightDiff), "height_diff");
  EXPECT_EQ(gridLayerName(GridLayer::kSlope), "slope");
}
