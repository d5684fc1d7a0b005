// GlobalMap: accumulates many semantic clouds, each with the robot's pose, into one voxel map of the
// world, and answers box queries with the voxels' points. It is what training-data extraction cuts
// 1 m × 1 m patches from (launch_docs/method.md §5, paper "Costmap Prediction").
//
// Each voxel keeps the centroid of the points that fell into it (not the voxel centre, so geometric
// features keep sub-voxel detail), their mean colour and a histogram of their classes (the voxel's
// class is the majority, same rule as the grid). Voxels live in a hash map keyed by their integer
// coordinates, and a second hash map lists the voxels of each (x, y) column, so a box query visits
// only the columns under the box. We use this instead of OctoMap's OcTree because training
// extraction needs neither occupancy probabilities nor free-space ray casting, both of which make
// inserting 300,000-point frames slow, and it keeps sub-voxel centroids. The accumulating input of
// the costmap, with ray casting, is SemanticOctoMap (semantic_octomap.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "trav_costmap/core/point_types.hpp"
#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap {

struct GlobalMapConfig {
  double voxel_size = 0.05;  ///< voxel edge [m]
  /// Points with z above this in the robot frame are not inserted (no contact possible) [m].
  double max_height = std::numeric_limits<double>::infinity();

  /// @throw std::invalid_argument naming the parameter for a non-positive or non-finite voxel_size
  ///        or a NaN max_height.
  void validate() const;
};

class GlobalMap {
 public:
  /// @throw std::invalid_argument for an invalid config.
  explicit GlobalMap(const GlobalMapConfig& config = {});

  /// Inserts a cloud given in the robot frame, with map_from_robot the robot's pose in the map frame.
  /// Non-finite points and points above max_height are skipped. Returns the number inserted.
  std::size_t insert(const SemanticCloud& cloud_in_robot, const Eigen::Isometry3d& map_from_robot);

  /// One point per voxel whose centroid lies in the axis-aligned box [lo, hi] (map frame): the
  /// centroid, the mean colour, and the majority label.
  SemanticCloud queryBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;

  std::size_t numVoxels() const { return voxels_.size(); }
  std::size_t numInsertedPoints() const { return inserted_points_; }
  const GlobalMapConfig& config() const { return config_; }
  void clear();

 private:
  struct Voxel {
    double sx = 0, sy = 0, sz = 0;
    double r = 0, g = 0, b = 0;
    std::uint32_t n = 0;
    std::array<std::uint32_t, kNumSemanticClasses> classes{};
  };
  static std::uint64_t key3(std::int64_t i, std::int64_t j, std::int64_t k);
  static std::uint64_t key2(std::int64_t i, std::int64_t j);
  SemanticPoint toPoint(const Voxel& v) const;

  GlobalMapConfig config_;
  std::vector<Voxel> voxels_;
  std::unordered_map<std::uint64_t, std::uint32_t> voxel_of_key_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> column_voxels_;
  std::size_t inserted_points_ = 0;
};

}  // namespace trav_costmap
