// LocalGrid: a robot-centred 2-D grid whose cells carry the semantic and geometric features that the
// traversability network reads (launch_docs/method.md §1, §4).
//
// Geometry follows costmap_2d: `origin` is the corner of cell (0, 0) with the smallest x and y; cell
// (ix, iy) spans [origin_x + ix*res, origin_x + (ix+1)*res) × [origin_y + iy*res, ...). Storage is
// row-major in y: index = iy * cols + ix. Each layer is one contiguous float plane.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace trav_costmap {

/// Size and placement of a grid in the robot frame.
struct GridGeometry {
  double size_x = 10.0;      ///< extent along x [m]
  double size_y = 10.0;      ///< extent along y [m]
  double resolution = 0.1;   ///< cell edge [m/cell]
  double origin_x = -5.0;    ///< x of the grid's minimum corner in the robot frame [m]
  double origin_y = -5.0;    ///< y of the grid's minimum corner in the robot frame [m]

  /// A size_x × size_y grid centred on the robot.
  static GridGeometry centered(double size_x, double size_y, double resolution);

  /// @throw std::invalid_argument naming the parameter when a size or the resolution is not a
  ///        positive finite number, an origin is not finite, or the grid would exceed 2^26 cells.
  void validate() const;

  /// Cells along x and y: ceil(size / resolution), so the grid covers at least the asked extent.
  int cols() const;
  int rows() const;

  /// True when both describe the same cells (same counts, resolution and origin).
  bool sameCells(const GridGeometry& other) const {
    return cols() == other.cols() && rows() == other.rows() && resolution == other.resolution &&
           origin_x == other.origin_x && origin_y == other.origin_y;
  }
};

/// Per-cell layers. Values of unknown cells (count == 0) are NaN in every float layer except kCount.
enum class GridLayer : int {
  kCount = 0,       ///< number of points in the cell
  kSemantic,        ///< majority semantic class id (0 where every point is unknown)
  kRed,             ///< mean display colour of the classes of the cell's points, 0..255 (from the
                    ///< labels, never the cloud's rgb; see grid_features.hpp)
  kGreen,
  kBlue,
  kMeanZ,           ///< mean point height [m]
  kSlope,           ///< angle between the window normal and e_z [deg], 0..90
  kFlatness,        ///< sqrt(Σ (n·(p − p̄))² / (N + 1)) over the cell's points [m]
  kHeightDiff,      ///< max n·(p − p̄) − min n·(p − p̄) over the cell's points [m]
  kNormalX,         ///< unit normal of the window (n_z ≥ 0)
  kNormalY,
  kNormalZ,
  kGroundZ,         ///< the ground beneath the cell: the lowest height the cone of the cells within
                    ///< ground_reach allows (grid_features.hpp, "Vertical structure") [m]
  kMinZ,            ///< lowest kept point [m]
  kStackTopZ,       ///< highest point of the cell's stack: the points above its lowest one with no
                    ///< vertical gap wider than stack_max_gap (grid_features.hpp) [m]
  kNumLayers
};

/// Layer name for pictures and logs ("slope", "height_diff", ...).
std::string_view gridLayerName(GridLayer layer);

class LocalGrid {
 public:
  LocalGrid() : LocalGrid(GridGeometry{}) {}
  /// @throw std::invalid_argument for an invalid geometry (see GridGeometry::validate).
  explicit LocalGrid(const GridGeometry& geometry);

  const GridGeometry& geometry() const { return geometry_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  std::size_t numCells() const { return static_cast<std::size_t>(cols_) * rows_; }
  double resolution() const { return geometry_.resolution; }

  /// Cell containing (x, y) [m, robot frame]; false when the point is outside the grid or not finite.
  bool cellOf(double x, double y, int& ix, int& iy) const;
  /// Centre of cell (ix, iy) [m, robot frame].
  Eigen::Vector2d cellCenter(int ix, int iy) const;
  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < cols_ && iy < rows_; }
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * cols_ + ix; }

  float* layer(GridLayer l) { return data_.data() + static_cast<std::size_t>(l) * numCells(); }
  const float* layer(GridLayer l) const {
    return data_.data() + static_cast<std::size_t>(l) * numCells();
  }
  float at(GridLayer l, int ix, int iy) const { return layer(l)[index(ix, iy)]; }

  /// True where the cell holds at least one point.
  bool known(int ix, int iy) const { return at(GridLayer::kCount, ix, iy) > 0.0f; }
  std::size_t numKnownCells() const;

  /// Marks every cell unknown (count 0, NaN features) without reallocating.
  void clear();

 private:
  GridGeometry geometry_;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<float> data_;  // kNumLayers planes of cols_ * rows_ floats
};

}  // namespace trav_costmap
