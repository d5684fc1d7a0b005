#include "trav_costmap/ros/grid_message.hpp"

#include <cmath>
#include <stdexcept>

#include <tf2_eigen/tf2_eigen.h>

#include "trav_costmap/ros/frames.hpp"

namespace trav_costmap::ros_adapter {

void toGridMessage(const TraversabilityGrid& grid, const Eigen::Isometry3d& frame_from_levelled, const std::string& frame,
                   const ros::Time& stamp, const Velocity& velocity, const std::string& method,
                   trav_costmap::TraversabilityMap& msg) {
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  toMapMetaData(grid, frame_from_levelled, stamp, msg.info);
  msg.state.resize(grid.numCells());
  msg.traversability.resize(grid.numCells());
  for (std::size_t k = 0; k < grid.numCells(); ++k) {
    msg.state[k] = static_cast<std::uint8_t>(grid.state(k));
    msg.traversability[k] = grid.value(k);
  }
  msg.linear_velocity = static_cast<float>(velocity.v);
  msg.angular_velocity = static_cast<float>(velocity.omega);
  msg.method = method;
}

namespace {

void requireFinitePose(const geometry_msgs::Pose& p) {
  const double v[7] = {p.position.x, p.position.y, p.position.z, p.orientation.x,
                       p.orientation.y, p.orientation.z, p.orientation.w};
  double norm2 = 0.0;
  for (int i = 0; i < 7; ++i) {
    if (!std::isfinite(v[i])) throw std::invalid_argument("TraversabilityMap: info.origin is not finite");
    if (i >= 3) norm2 += v[i] * v[i];
  }
  if (std::abs(norm2 - 1.0) > 1e-3) {
    throw std::invalid_argument("TraversabilityMap: info.origin.orientation is not a unit quaternion (norm^2 " +
                                std::to_string(norm2) + ")");
  }
}

}  // namespace

ReceivedGrid fromGridMessage(const trav_costmap::TraversabilityMap& msg) {
  const std::size_t n = std::size_t(msg.info.width) * msg.info.height;
  if (!(msg.info.resolution > 0.0f) || !std::isfinite(msg.info.resolution)) {
    throw std::invalid_argument("TraversabilityMap: info.resolution must be > 0, got " +
                                std::to_string(msg.info.resolution));
  }
  if (n == 0) throw std::invalid_argument("TraversabilityMap: no cells (width x height = 0)");
  if (msg.state.size() != n || msg.traversability.size() != n) {
    throw std::invalid_argument("TraversabilityMap: " + std::to_string(msg.info.width) + " x " +
                                std::to_string(msg.info.height) + " cells but " + std::to_string(msg.state.size()) +
                                " states and " + std::to_string(msg.traversability.size()) + " values");
  }
  requireFinitePose(msg.info.origin);
  const double res = msg.info.resolution;
  ReceivedGrid out;
  out.grid = TraversabilityGrid(GridGeometry{msg.info.width * res, msg.info.height * res, res, 0.0, 0.0});
  if (out.grid.numCells() != n) throw std::invalid_argument("TraversabilityMap: inconsistent geometry");
  for (std::size_t k = 0; k < n; ++k) {
    const float t = msg.traversability[k];
    switch (msg.state[k]) {
      case trav_costmap::TraversabilityMap::UNKNOWN: break;
      case trav_costmap::TraversabilityMap::LETHAL: out.grid.setLethal(k); break;
      case trav_costmap::TraversabilityMap::TRAVERSABLE:
        if (!(t >= 0.0f && t <= 1.0f)) {
          throw std::invalid_argument("TraversabilityMap: cell " + std::to_string(k) + " has traversability " +
                                      std::to_string(t) + ", outside [0, 1]");
        }
        out.grid.set(k, t);
        break;
      default:
        throw std::invalid_argument("TraversabilityMap: cell " + std::to_string(k) + " has state " +
                                    std::to_string(int(msg.state[k])) + " (0 unknown, 1 traversable, 2 lethal)");
    }
  }
  tf2::fromMsg(msg.info.origin, out.frame_from_grid);
  return out;
}

}  // namespace trav_costmap::ros_adapter
