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
//    benchmarks.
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
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/core/point_types.hpp"

namespace trav_costmap {

struct GridFeatureConfig {
  double window_size = 0.5;  ///< edge of the square used for the normal [m]; ≥ one cell
  double max_height = 2.0;   ///< points with z above this [m, robot frame] are dropped
  int min_normal_points = 3;  ///< fewer points in a window give the default normal e_z

  /// Half window in cells, k = floor(round(window_size / resolution) / 2).
  int halfWindowCells(double resolution) const;

  /// @throw std::invalid_argument naming the parameter: window_size smaller than one cell of
  ///        `resolution` or not finite, max_height not finite, min_normal_points < 3.
  void validate(double resolution) const;
};

/// What happened to the points of one cloud.
struct GridStats {
  std::size_t input_points = 0;
  std::size_t used_points = 0;
  std::size_t dropped_nonfinite = 0;
  std::size_t dropped_too_high = 0;
  std::size_t dropped_outside = 0;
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
};

/// The reference implementation (PCL octree retrieval + PCA per cell). Same conventions and output
/// as GridFeatureExtractor::compute, within floating-point rounding.
/// @throw std::invalid_argument for an invalid geometry or config.
GridStats computeGridFeaturesReference(const SemanticCloud& cloud, const GridGeometry& geometry,
                                       const GridFeatureConfig& config, LocalGrid& grid);

}  // namespace trav_costmap
