#include "trav_costmap/ros/grid_map_message.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trav_costmap::ros_adapter {

namespace {

/// Cells of `resolution` that cover `length` (a length that is a whole number of cells up to
/// rounding gives exactly that number).
int cellsCovering(double length, double resolution) {
  return std::max(1, static_cast<int>(std::ceil(length / resolution - 1e-6)));
}

/// One layer as grid_map_ros' matrixEigenCopyToMultiArrayMessage writes a column-major
/// grid_map::Matrix of size_x rows and size_y columns.
std_msgs::Float32MultiArray columnMajorLayer(int size_x, int size_y) {
  std_msgs::Float32MultiArray array;
  array.layout.dim.resize(2);
  array.layout.dim[0].label = "column_index";
  array.layout.dim[0].size = static_cast<std::uint32_t>(size_y);
  array.layout.dim[0].stride = static_cast<std::uint32_t>(size_x * size_y);
  array.layout.dim[1].label = "row_index";
  array.layout.dim[1].size = static_cast<std::uint32_t>(size_x);
  array.layout.dim[1].stride = static_cast<std::uint32_t>(size_x);
  array.layout.data_offset = 0;
  array.data.assign(std::size_t(size_x) * size_y, std::numeric_limits<float>::quiet_NaN());
  return array;
}

/// The axis-aligned box in the frame around the grid turned by G's yaw (cos c, sin s).
struct AlignedMap {
  int size_x = 0, size_y = 0;
  double c = 1.0, s = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
};

AlignedMap alignedMap(const TraversabilityGrid& grid, const Eigen::Isometry3d& frame_from_g) {
  const GridGeometry& geometry = grid.geometry();
  const double res = geometry.resolution;
  const double length_x = grid.cols() * res, length_y = grid.rows() * res;
  AlignedMap map;
  map.centre =
      frame_from_g * Eigen::Vector3d(geometry.origin_x + 0.5 * length_x, geometry.origin_y + 0.5 * length_y, 0.0);
  const Eigen::Matrix3d rotation = frame_from_g.rotation();
  const double yaw = std::atan2(rotation(1, 0), rotation(0, 0));
  map.c = std::cos(yaw);
  map.s = std::sin(yaw);
  map.size_x = cellsCovering(std::abs(map.c) * length_x + std::abs(map.s) * length_y, res);
  map.size_y = cellsCovering(std::abs(map.s) * length_x + std::abs(map.c) * length_y, res);
  return map;
}

void fillInfo(const AlignedMap& map, double res, const std::string& frame, const ros::Time& stamp,
              grid_map_msgs::GridMapInfo& info) {
  info.header.frame_id = frame;
  info.header.stamp = stamp;
  info.resolution = res;
  info.length_x = map.size_x * res;
  info.length_y = map.size_y * res;
  info.pose.position.x = map.centre.x();
  info.pose.position.y = map.centre.y();
  info.pose.position.z = map.centre.z();
  info.pose.orientation.x = info.pose.orientation.y = info.pose.orientation.z = 0.0;
  info.pose.orientation.w = 1.0;
}

}  // namespace

void toGridMapMessage(const TraversabilityGrid& grid, const Eigen::Isometry3d& frame_from_g, const std::string& frame,
                      const ros::Time& stamp, grid_map_msgs::GridMap& msg) {
  const double res = grid.geometry().resolution;
  const AlignedMap map = alignedMap(grid, frame_from_g);
  fillInfo(map, res, frame, stamp, msg.info);
  msg.layers = {kGridMapTraversabilityLayer, kGridMapStateLayer};
  msg.basic_layers = {kGridMapTraversabilityLayer};
  msg.outer_start_index = 0;
  msg.inner_start_index = 0;
  msg.data.assign(2, columnMajorLayer(map.size_x, map.size_y));
  std::vector<float>& t = msg.data[0].data;
  std::vector<float>& state = msg.data[1].data;
  std::fill(state.begin(), state.end(), static_cast<float>(cost::CellState::kUnknown));
  // grid_map index (i, j) counts from the maximum x and y corner; its centre's offset from the map
  // centre, turned into G (the transposed yaw), gives the grid cell it lies in.
  for (int j = 0; j < map.size_y; ++j) {
    const double dy = (0.5 * map.size_y - 0.5 - j) * res;
    for (int i = 0; i < map.size_x; ++i) {
      const double dx = (0.5 * map.size_x - 0.5 - i) * res;
      const int ix = static_cast<int>(std::floor((map.c * dx + map.s * dy) / res + 0.5 * grid.cols()));
      const int iy = static_cast<int>(std::floor((-map.s * dx + map.c * dy) / res + 0.5 * grid.rows()));
      if (ix < 0 || iy < 0 || ix >= grid.cols() || iy >= grid.rows()) continue;
      const std::size_t k = grid.index(ix, iy);
      const std::size_t m = std::size_t(j) * map.size_x + i;
      t[m] = grid.value(k);
      state[m] = static_cast<float>(grid.state(k));
    }
  }
}

}  // namespace trav_costmap::ros_adapter
