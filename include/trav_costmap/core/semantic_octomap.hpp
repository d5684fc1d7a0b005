// SemanticOctoMap: an accumulating semantic map of the world built on OctoMap
// (octomap::OccupancyOcTreeBase with a node of our own). Every leaf keeps OctoMap's occupancy
// log-odds plus a class histogram (one count per class of semantic_classes.hpp) and the mean colour
// of the points that hit it. Clouds are inserted with their sensor origin: OctoMap casts a ray from
// the origin to every point, so the cells the rays cross become free, and a thing that moved away
// is cleared after a few scans that see through where it was. The local grid's cloud is then drawn
// from the occupied leaves around the robot (extractCloud).
//
// A real lidar gives sparse rings far from the robot; accumulating scans fills the cells between the
// rings (launch_docs/grid_features.md, "Accumulating input"). The plain GlobalMap (global_map.hpp)
// stays what training extraction uses: it keeps sub-voxel centroids and needs no ray casting.
//
// OctoMap stays private to core: this header names no OctoMap type.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/core/point_types.hpp"

namespace trav_costmap {

struct SemanticOctoMapConfig {
  double resolution = 0.1;  ///< leaf edge [m]
  /// Rays longer than this are cut there (the cells up to it are cleared, the end point is not
  /// inserted); a value <= 0 means no limit [m].
  double max_range = 30.0;
  double prob_hit = 0.7;     ///< occupancy probability a hit gives a cell (OctoMap's default)
  double prob_miss = 0.4;    ///< occupancy probability a ray passing through gives a cell
  double clamp_min = 0.12;   ///< lower clamp of the occupancy probability
  double clamp_max = 0.97;   ///< upper clamp of the occupancy probability

  /// @throw std::invalid_argument naming the parameter: resolution not finite and > 0, a
  ///        probability outside (0, 1), prob_hit <= 0.5, prob_miss >= 0.5, clamp_min >= clamp_max,
  ///        non-finite max_range.
  void validate() const;
};

/// What one insertCloud did with the points of its cloud.
struct OctoMapInsertStats {
  std::size_t inserted = 0;           ///< points that hit a cell (class vote and occupancy)
  std::size_t skipped_nonfinite = 0;  ///< NaN/inf coordinates, dropped
  std::size_t beyond_range = 0;       ///< farther than max_range: their ray clears, no hit
};

/// The half extent of the box around the robot (levelled frame, robot at the origin) that covers
/// the local grid `g`, and in z as high and deep as any point can matter (at least 5 m): what
/// localCloud is asked for when the grid's cloud comes from the map.
Eigen::Vector3d gridHalfExtent(const GridGeometry& g);

/// The safety net's min_points for a cloud drawn from the map: each point stands for every hit of
/// its leaf, so a cell is judged from one point on.
inline constexpr int kMapCloudMinPoints = 1;

class SemanticOctoMap {
 public:
  /// @throw std::invalid_argument for an invalid config.
  explicit SemanticOctoMap(const SemanticOctoMapConfig& config = {});
  ~SemanticOctoMap();
  SemanticOctoMap(SemanticOctoMap&&) noexcept;
  SemanticOctoMap& operator=(SemanticOctoMap&&) noexcept;

  /// Integrates a cloud given in the map (odom) frame, seen from sensor_origin (map frame): free
  /// space along every ray, a hit at every end point, and each point's class and colour voted into
  /// the hit leaf. Labels outside the class table vote "unknown".
  /// @throw std::invalid_argument for a non-finite sensor_origin.
  OctoMapInsertStats insertCloud(const SemanticCloud& cloud_in_map, const Eigen::Vector3d& sensor_origin);

  /// One point per occupied leaf whose centre lies in the box centre ± half_extent (map frame): the
  /// mean position of the points that hit the leaf (its centre when none did, as for leaves read
  /// from a .bt file; so the heights keep their sub-leaf detail), the majority class (most votes among the known classes, ties to the smaller id,
  /// "unknown" when none) and that class's display colour (not the mean colour, so the network sees
  /// the semantic colours it was trained on).
  /// @throw std::invalid_argument for a non-finite centre or a negative/non-finite half_extent.
  SemanticCloud extractCloud(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extent) const;

  /// The accumulating input of the costmap: the cloud (levelled robot frame, sensor at
  /// sensor_in_levelled) goes into the map through odom_from_levelled, and the occupied leaves in
  /// the box robot ± half_extent (levelled axes, robot at the levelled origin) come back as the
  /// local cloud, in the levelled frame. `stats` (optional) receives what insertCloud did.
  SemanticCloud accumulate(const SemanticCloud& cloud_in_levelled, const Eigen::Isometry3d& odom_from_levelled,
                           const Eigen::Vector3d& sensor_in_levelled, const Eigen::Vector3d& half_extent,
                           OctoMapInsertStats* stats = nullptr);

  /// The occupied leaves in the box robot ± half_extent (levelled axes, the robot at the levelled
  /// origin, placed in the map by odom_from_levelled), as extractCloud gives them but in the
  /// levelled frame: the local cloud of a robot at that pose.
  SemanticCloud localCloud(const Eigen::Isometry3d& odom_from_levelled, const Eigen::Vector3d& half_extent) const;

  /// Writes the map: a ".ot" file keeps occupancy, histograms and colours (OctoMap's full format with
  /// this tree's type); a ".bt" file keeps occupancy only (OctoMap's compact binary format).
  /// @throw std::runtime_error naming the file when the extension is neither or writing fails.
  void write(const std::string& path) const;

  /// Reads a map written by write() (".ot") or any OctoMap binary occupancy map (".bt"; its leaves
  /// have no class, so they come out "unknown"). max_range and the probabilities come from `config`,
  /// the resolution from the file.
  /// @throw std::runtime_error naming the file when it cannot be read or holds another tree type.
  static SemanticOctoMap read(const std::string& path, const SemanticOctoMapConfig& config = {});

  std::size_t numOccupiedLeaves() const;
  /// Mean colour (0x00RRGGBB) and majority class of the leaf containing `point`; false when there is
  /// no leaf there.
  bool leafAt(const Eigen::Vector3d& point, std::uint32_t& rgb, std::uint32_t& label, bool& occupied) const;
  const SemanticOctoMapConfig& config() const { return config_; }
  void clear();

 private:
  struct Tree;
  SemanticOctoMapConfig config_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace trav_costmap
