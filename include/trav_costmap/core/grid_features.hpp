// Filling a LocalGrid from a semantic point cloud: point count, majority class, mean class colour, and the
// paper's slope, flatness and height difference per cell (launch_docs/method.md §4).
//
// Two implementations compute the same numbers:
//  - GridFeatureExtractor (fast, O(points + cells)): per-cell moments (count, Σp, Σppᵀ) are summed over
//    the window with a separable box sum, which gives the window's covariance, hence its PCA normal,
//    exactly; flatness comes from the cell's own moments, height difference from one more pass over
//    the points. Buffers are kept between calls, so a steady stream of frames does not allocate.
//  - computeGridFeaturesReference: retrieves each window's and each cell's points with a PCL octree
//    and runs PCL/Eigen PCA on them, point by point, as the paper describes. Slow; for tests and
//    benchmarks, so it lives in the test-only library trav_costmap_core_testing
//    (src/core/testing/grid_features_reference.hpp).
//
// Conventions shared by both:
//  - Points are dropped, and counted, when not finite, when z > max_height (no contact possible),
//    or when outside the grid. Dropped points contribute to nothing, also not to the windows of the
//    border cells: a border cell's window is clipped to the grid.
//  - The window of a cell is the square of (2k+1) × (2k+1) cells centred on it, 2k+1 being the odd
//    count nearest to window_size / resolution, k = floor(round(window_size / resolution) / 2)
//    (0.5 m at 0.1 m gives 5 × 5 cells, exactly the paper's 0.5 m square; an even ratio such as
//    0.4 m rounds up to 5 cells). A point belongs to the cell its (x, y) falls in.
//  - The normal is the eigenvector of the smallest eigenvalue of the window's covariance, flipped so
//    that n_z ≥ 0. With fewer than min_normal_points points in the window, or a covariance whose two
//    smallest eigenvalues cannot be told apart (a line or a single point), the normal is e_z (slope 0).
//  - Majority class: the most frequent valid class id other than 0 (unknown); ties go to the smaller
//    id; 0 only when every point is unknown. Labels outside the table count as unknown.
//  - Colour: the mean over the cell's points of their class's display colour (semantic_classes.hpp),
//    taken from the label, never from the point's rgb: a real cloud's rgb is camera colour, which
//    the network never saw, so two clouds that differ only in rgb give the same grid. A cloud whose
//    rgb is the display colour of its label (the simulator's, the segmentation node's) gives the
//    same colour layers as the rgb would.
//
// Vertical structure (both implementations, one shared code path, detail::VerticalStructure):
//  - The ground beneath cell c is the lowest height that the cells j within ground_reach (a square,
//    Chebyshev distance) allow along a cone of ground_slope_deg:
//        g_c = min_j ( zmin_j + tan(ground_slope) · r · (|dx_cj| + |dy_cj|) )
//    with zmin_j the lowest point of cell j, r the resolution, and j = c included (so g_c ≤ zmin_c).
//    A cell that holds only canopy takes its ground from the ground seen beside it; on terrain no
//    steeper than ground_slope the cone never reaches below a cell's own lowest point.
//  - The cell's points are put into 0.1 m bins of height above g_c (kStackBin; 64 bins, the last one
//    takes everything higher). The cell's stack is the run of bins from its lowest point upwards in
//    which no gap of empty bins is wider than stack_max_gap (to the bin: a gap of round(stack_max_gap
//    / 0.1) empty bins still joins). kStackTopZ is the highest point in the stack.
//  - Overhangs (overhang_height H > 0): in a cell whose lowest point lies within H of g_c, the points
//    more than H above g_c and outside the stack are an overhang seen over the ground (canopy,
//    branches), with free space below it down to the stack. A cell whose points all lie more than H
//    above g_c (a hanging cell: the ground beneath is hidden) is an overhang when it joins such a
//    cell across the 8 neighbours, directly or through other hanging cells, and its lowest point
//    lies no lower than that overhang's bottom less stack_max_gap. Overhang points are dropped (and
//    counted in dropped_overhang): they count in no feature of the cell (mean height, class, slope,
//    ...), and a hanging cell that is an overhang becomes unknown. A trunk, a wall or tall grass
//    keeps its whole stack. Hanging cells that join no seen overhang keep their points: the top of
//    a bush or a rock seen from its side, or the upper side of a drop-off, are not told from canopy
//    by their own points, and a wrong drop would hide an obstacle. H = 0 keeps every point.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/core/point_types.hpp"

namespace trav_costmap {

struct GridFeatureConfig;

namespace detail {
/// Height bins of a cell's points above its ground [m]; 64 bins, the last takes everything higher.
inline constexpr double kStackBin = 0.1;

/// The vertical structure's pass (see above), shared by both implementations. Not thread-safe;
/// buffers are kept between calls.
class VerticalStructure {
 public:
  /// Starts a cloud of `points` points on a grid of `cells` cells; then addPoint(i, cell, z) for
  /// each point i that a cell keeps.
  void begin(std::size_t points, std::size_t cells);
  void addPoint(std::size_t i, std::size_t cell, float z) {
    point_z_[i] = z;
    cell_min_[cell] = std::min(cell_min_[cell], z);
    cell_max_[cell] = std::max(cell_max_[cell], z);
  }
  /// Per point i with point_cell[i] >= 0 (its cell in a cols × rows grid, added with addPoint):
  /// finds each cell's ground, stack and overhangs, sets point_cell[i] = -1 for the points dropped
  /// as overhangs, and returns how many it dropped.
  std::size_t run(std::vector<std::int32_t>& point_cell, int cols, int rows, double resolution,
                  const GridFeatureConfig& config);
  /// Writes kGroundZ, kMinZ and kStackTopZ of the cells that kept points (count > 0 in `grid`).
  void writeLayers(LocalGrid& grid) const;
  /// After run: the dropped points (index, cell), and whether a cell lost any.
  const std::vector<std::pair<std::size_t, std::size_t>>& dropped() const { return dropped_; }
  bool lostPoints(std::size_t cell) const { return reference_[cell] < std::numeric_limits<float>::infinity(); }

 private:
  std::vector<float> point_z_;             // the points' heights, packed (the passes read only these)
  std::vector<float> cell_min_;            // lowest point of each cell, before the drop; +inf if none
  std::vector<float> cell_max_;            // highest point of each cell, before the drop
  std::vector<std::uint8_t> split_;        // the cell has points above its stack
  std::vector<float> row_min_;             // the cone's minimum along x
  std::vector<float> ground_;              // g_c
  std::vector<std::uint64_t> occupancy_;   // bit b: a point in bin b above g_c
  std::vector<std::int8_t> top_bin_;       // the stack's highest bin
  std::vector<float> stack_top_;           // the stack's highest point
  std::vector<float> overhang_bottom_;     // lowest overhang point of a cell with ground; +inf if none
  std::vector<float> reference_;           // overhang cells: the bottom of the overhang seen over ground
  std::vector<std::size_t> queue_;
  std::vector<std::pair<std::size_t, std::size_t>> dropped_;
};

}  // namespace detail

struct GridFeatureConfig {
  double window_size = 0.5;  ///< edge of the square used for the normal [m]; ≥ one cell
  double max_height = 2.0;   ///< points with z above this [m, robot frame] are dropped
  int min_normal_points = 3;  ///< fewer points in a window give the default normal e_z
  /// Points higher than this above the ground and apart from the stack of the ground are overhangs,
  /// dropped [m]; 0: none dropped. 0.6: the Husky-like vehicle's highest part, its camera, is 0.56 m
  /// above the ground (urdf/husky_like.urdf), and the vehicle passes under what is higher.
  double overhang_height = 0.6;
  double ground_reach = 0.5;       ///< cells up to this far along x and y give a cell its ground [m]
  double ground_slope_deg = 45.0;  ///< the cone's slope: terrain up to this steep is ground [deg]
  /// The widest vertical gap inside a stack [m]: a sparse lidar's rings are 0.1–0.35 m apart on a
  /// trunk 3–10 m away; a gap wider than this separates an overhang from what stands below it.
  double stack_max_gap = 0.4;

  /// Half window in cells, k = floor(round(window_size / resolution) / 2).
  int halfWindowCells(double resolution) const;

  /// @throw std::invalid_argument naming the parameter: window_size smaller than one cell of
  ///        `resolution` or not finite, max_height not finite, min_normal_points < 3,
  ///        overhang_height outside {0} ∪ [0.1, 10] m, ground_reach outside [0, 2] m,
  ///        ground_slope_deg outside [0, 80], stack_max_gap outside [0, 2] m.
  void validate(double resolution) const;
};

/// What happened to the points of one cloud.
struct GridStats {
  std::size_t input_points = 0;
  std::size_t used_points = 0;
  std::size_t dropped_nonfinite = 0;
  std::size_t dropped_too_high = 0;
  std::size_t dropped_outside = 0;
  std::size_t dropped_overhang = 0;      ///< above overhang_height, apart from the ground's stack
  std::size_t unknown_label_points = 0;  ///< used, with a label outside the class table
  std::size_t known_cells = 0;

  std::string toJson() const;
};

/// The fast implementation. Not thread-safe: use one extractor per thread.
class GridFeatureExtractor {
 public:
  /// @throw std::invalid_argument for an invalid geometry or config.
  GridFeatureExtractor(const GridGeometry& geometry, const GridFeatureConfig& config = {});

  const GridGeometry& geometry() const { return geometry_; }
  const GridFeatureConfig& config() const { return config_; }

  /// Fills `grid` (re-shaped to this extractor's geometry if needed) from `cloud`.
  GridStats compute(const SemanticCloud& cloud, LocalGrid& grid);

 private:
  struct Moments {
    double n, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz;
    void add(const Moments& b) {
      n += b.n; sx += b.sx; sy += b.sy; sz += b.sz;
      sxx += b.sxx; sxy += b.sxy; sxz += b.sxz; syy += b.syy; syz += b.syz; szz += b.szz;
    }
  };
  struct FeatureLayers;  // the output layers' pointers (grid_features.cpp)
  /// Pass 1: bins the points; each cell's moments about (cx, cy), class counts and colour sums.
  void binPoints(const SemanticCloud& cloud, const LocalGrid& grid, double cx, double cy, GridStats& stats);
  /// Pass 2a: window sums along x (clipped at the border) of `half_window` cells each side.
  void sumRowWindows(int half_window);
  /// Pass 2b: per known cell, the window normal (window sums along y of the row sums), then the
  /// cell's features.
  void computeCellFeatures(int half_window, LocalGrid& grid, GridStats& stats);
  /// The window's plane normal (up), e_z when the window is too sparse or degenerate.
  Eigen::Vector3d windowNormal(const Moments& window) const;
  void writeCellFeatures(std::size_t c, const Moments& cell, const Eigen::Vector3d& n, const FeatureLayers& out);
  /// Pass 3: extremes of n·p per cell give the height difference (p̄ cancels in max − min).
  void computeHeightDifferences(const SemanticCloud& cloud, double cx, double cy, LocalGrid& grid);
  GridGeometry geometry_;
  GridFeatureConfig config_;
  int cols_, rows_;
  std::vector<std::int32_t> point_cell_;        // cell index of each point, -1 if dropped
  std::vector<Moments> cell_moments_;           // per cell
  std::vector<Moments> row_sums_;               // window sums along x
  std::vector<std::uint32_t> class_counts_;     // kNumSemanticClasses per cell
  std::vector<double> color_sums_;              // 3 per cell
  std::vector<double> proj_min_, proj_max_;     // per cell, n·p extremes
  std::vector<double> normals_;                 // 3 per cell, the window normal in double
  detail::VerticalStructure vertical_;          // ground, stacks, overhangs
};

}  // namespace trav_costmap
