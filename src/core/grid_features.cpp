#include "trav_costmap/core/grid_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "grid_features_common.hpp"

namespace trav_costmap {

int GridFeatureConfig::halfWindowCells(double resolution) const {
  // The odd cell count nearest to window_size / resolution (ties round up): 0.5 m at 0.1 m is 5.
  return static_cast<int>(std::lround(window_size / resolution)) / 2;
}

void GridFeatureConfig::validate(double resolution) const {
  if (!std::isfinite(window_size) || window_size < resolution * (1.0 - 1e-9)) {
    throw std::invalid_argument("GridFeatureConfig: window_size must be at least one cell (" +
                                std::to_string(resolution) + " m), got " +
                                std::to_string(window_size));
  }
  if (!std::isfinite(max_height)) {
    throw std::invalid_argument("GridFeatureConfig: max_height must be finite [m]");
  }
  if (!(overhang_height == 0.0 || (overhang_height >= 0.1 && overhang_height <= 10.0))) {
    throw std::invalid_argument("GridFeatureConfig: overhang_height must be 0 or lie in [0.1, 10] m, got " +
                                std::to_string(overhang_height));
  }
  if (!(ground_reach >= 0.0 && ground_reach <= 2.0)) {
    throw std::invalid_argument("GridFeatureConfig: ground_reach must lie in [0, 2] m, got " +
                                std::to_string(ground_reach));
  }
  if (!(ground_slope_deg >= 0.0 && ground_slope_deg <= 80.0)) {
    throw std::invalid_argument("GridFeatureConfig: ground_slope_deg must lie in [0, 80], got " +
                                std::to_string(ground_slope_deg));
  }
  if (!(stack_max_gap >= 0.0 && stack_max_gap <= 2.0)) {
    throw std::invalid_argument("GridFeatureConfig: stack_max_gap must lie in [0, 2] m, got " +
                                std::to_string(stack_max_gap));
  }
  if (min_normal_points < 3) {
    throw std::invalid_argument("GridFeatureConfig: min_normal_points must be at least 3, got " +
                                std::to_string(min_normal_points));
  }
}

std::string GridStats::toJson() const {
  std::ostringstream s;
  s << "{\"input_points\": " << input_points << ", \"used_points\": " << used_points
    << ", \"dropped_nonfinite\": " << dropped_nonfinite
    << ", \"dropped_too_high\": " << dropped_too_high
    << ", \"dropped_outside\": " << dropped_outside
    << ", \"dropped_overhang\": " << dropped_overhang
    << ", \"unknown_label_points\": " << unknown_label_points
    << ", \"known_cells\": " << known_cells << "}";
  return s.str();
}

GridFeatureExtractor::GridFeatureExtractor(const GridGeometry& geometry,
                                           const GridFeatureConfig& config)
    : geometry_(geometry), config_(config) {
  geometry_.validate();
  config_.validate(geometry_.resolution);
  cols_ = geometry_.cols();
  rows_ = geometry_.rows();
  const std::size_t cells = static_cast<std::size_t>(cols_) * rows_;
  cell_moments_.resize(cells);
  row_sums_.resize(cells);
  class_counts_.resize(cells * kNumSemanticClasses);
  color_sums_.resize(cells * 3);
  proj_min_.resize(cells);
  proj_max_.resize(cells);
  normals_.resize(cells * 3);
}

struct GridFeatureExtractor::FeatureLayers {
  explicit FeatureLayers(LocalGrid& grid)
      : count(grid.layer(GridLayer::kCount)), semantic(grid.layer(GridLayer::kSemantic)),
        red(grid.layer(GridLayer::kRed)), green(grid.layer(GridLayer::kGreen)), blue(grid.layer(GridLayer::kBlue)),
        mean_z(grid.layer(GridLayer::kMeanZ)), slope(grid.layer(GridLayer::kSlope)),
        flatness(grid.layer(GridLayer::kFlatness)), normal_x(grid.layer(GridLayer::kNormalX)),
        normal_y(grid.layer(GridLayer::kNormalY)), normal_z(grid.layer(GridLayer::kNormalZ)) {}
  float *count, *semantic, *red, *green, *blue, *mean_z, *slope, *flatness, *normal_x, *normal_y, *normal_z;
};

GridStats GridFeatureExtractor::compute(const SemanticCloud& cloud, LocalGrid& grid) {
  if (!grid.geometry().sameCells(geometry_)) {
    grid = LocalGrid(geometry_);
  } else {
    grid.clear();
  }
  const double res = geometry_.resolution;
  // Moments are taken about the grid centre, so coordinates stay small and Σppᵀ/N − μμᵀ keeps its
  // precision in double.
  const double cx = geometry_.origin_x + 0.5 * cols_ * res;
  const double cy = geometry_.origin_y + 0.5 * rows_ * res;
  GridStats stats;
  stats.input_points = cloud.size();
  binPoints(cloud, grid, cx, cy, stats);
  const int k = config_.halfWindowCells(res);
  sumRowWindows(k);
  computeCellFeatures(k, grid, stats);
  computeHeightDifferences(cloud, cx, cy, grid);
  vertical_.writeLayers(grid);
  return stats;
}

void GridFeatureExtractor::binPoints(const SemanticCloud& cloud, const LocalGrid& grid, double cx, double cy,
                                     GridStats& stats) {
  std::fill(cell_moments_.begin(), cell_moments_.end(), Moments{});
  std::fill(class_counts_.begin(), class_counts_.end(), 0u);
  std::fill(color_sums_.begin(), color_sums_.end(), 0.0);
  point_cell_.resize(cloud.size());
  vertical_.begin(cloud.size(), cell_moments_.size());
  auto accumulate = [&](const SemanticPoint& p, std::size_t c) {
    const double x = p.x - cx, y = p.y - cy, z = p.z;
    Moments& m = cell_moments_[c];
    m.n += 1.0;
    m.sx += x; m.sy += y; m.sz += z;
    m.sxx += x * x; m.sxy += x * y; m.sxz += x * z;
    m.syy += y * y; m.syz += y * z; m.szz += z * z;
    const std::uint32_t label = isValidClassId(p.label) ? p.label : semantic::kUnknown;
    ++class_counts_[c * kNumSemanticClasses + label];
    const auto rgb = detail::classColor(label);
    color_sums_[3 * c] += rgb[0];
    color_sums_[3 * c + 1] += rgb[1];
    color_sums_[3 * c + 2] += rgb[2];
  };
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const SemanticPoint& p = cloud[i];
    point_cell_[i] = -1;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++stats.dropped_nonfinite;
      continue;
    }
    if (p.z > config_.max_height) {
      ++stats.dropped_too_high;
      continue;
    }
    int ix, iy;
    if (!grid.cellOf(p.x, p.y, ix, iy)) {
      ++stats.dropped_outside;
      continue;
    }
    const std::size_t c = grid.index(ix, iy);
    point_cell_[i] = static_cast<std::int32_t>(c);
    vertical_.addPoint(i, c, p.z);
    ++stats.used_points;
    if (!isValidClassId(p.label)) ++stats.unknown_label_points;
    accumulate(p, c);
  }
  // Overhangs are rare: the cells that lost points are summed again from their kept points, in the
  // same order, so a cell's sums never depend on what was dropped from it.
  stats.dropped_overhang = vertical_.run(point_cell_, cols_, rows_, geometry_.resolution, config_);
  if (stats.dropped_overhang == 0) return;
  stats.used_points -= stats.dropped_overhang;
  for (const auto& [i, c] : vertical_.dropped()) {
    if (!isValidClassId(cloud[i].label)) --stats.unknown_label_points;
    cell_moments_[c] = Moments{};
    std::fill_n(&class_counts_[c * kNumSemanticClasses], kNumSemanticClasses, 0u);
    std::fill_n(&color_sums_[3 * c], 3, 0.0);
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t c = point_cell_[i];
    if (c >= 0 && vertical_.lostPoints(static_cast<std::size_t>(c))) accumulate(cloud[i], static_cast<std::size_t>(c));
  }
}

void GridFeatureExtractor::sumRowWindows(int half_window) {
  const int k = half_window;
  for (int iy = 0; iy < rows_; ++iy) {
    const Moments* row = &cell_moments_[static_cast<std::size_t>(iy) * cols_];
    Moments* out = &row_sums_[static_cast<std::size_t>(iy) * cols_];
    for (int ix = 0; ix < cols_; ++ix) {
      Moments s{};
      const int x0 = std::max(0, ix - k), x1 = std::min(cols_ - 1, ix + k);
      for (int x = x0; x <= x1; ++x) s.add(row[x]);
      out[ix] = s;
    }
  }
}

void GridFeatureExtractor::computeCellFeatures(int half_window, LocalGrid& grid, GridStats& stats) {
  const int k = half_window;
  const FeatureLayers out(grid);
  for (int iy = 0; iy < rows_; ++iy) {
    const int y0 = std::max(0, iy - k), y1 = std::min(rows_ - 1, iy + k);
    for (int ix = 0; ix < cols_; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * cols_ + ix;
      const Moments& cm = cell_moments_[c];
      if (cm.n == 0.0) continue;
      ++stats.known_cells;
      Moments w{};
      for (int y = y0; y <= y1; ++y) w.add(row_sums_[static_cast<std::size_t>(y) * cols_ + ix]);
      writeCellFeatures(c, cm, windowNormal(w), out);
    }
  }
}

Eigen::Vector3d GridFeatureExtractor::windowNormal(const Moments& w) const {
  if (!(w.n >= config_.min_normal_points)) return Eigen::Vector3d::UnitZ();
  const double inv = 1.0 / w.n;
  const Eigen::Vector3d mu(w.sx * inv, w.sy * inv, w.sz * inv);
  Eigen::Matrix3d cov;
  cov << w.sxx * inv, w.sxy * inv, w.sxz * inv,
         w.sxy * inv, w.syy * inv, w.syz * inv,
         w.sxz * inv, w.syz * inv, w.szz * inv;
  cov -= mu * mu.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  if (detail::degenerateSpread(eig.eigenvalues())) return Eigen::Vector3d::UnitZ();
  return detail::orientUp(eig.eigenvectors().col(0));
}

void GridFeatureExtractor::writeCellFeatures(std::size_t c, const Moments& cm, const Eigen::Vector3d& n,
                                             const FeatureLayers& out) {
  // Σ (n·(p − p̄))² = nᵀ S n − (n·Σp)² / N over the cell's own points.
  const Eigen::Vector3d sp(cm.sx, cm.sy, cm.sz);
  Eigen::Matrix3d S;
  S << cm.sxx, cm.sxy, cm.sxz, cm.sxy, cm.syy, cm.syz, cm.sxz, cm.syz, cm.szz;
  const double proj_sum = n.dot(sp);
  const double ss = std::max(0.0, n.dot(S * n) - proj_sum * proj_sum / cm.n);

  out.count[c] = static_cast<float>(cm.n);
  out.semantic[c] = static_cast<float>(detail::majorityClass(&class_counts_[c * kNumSemanticClasses]));
  out.red[c] = static_cast<float>(color_sums_[3 * c] / cm.n);
  out.green[c] = static_cast<float>(color_sums_[3 * c + 1] / cm.n);
  out.blue[c] = static_cast<float>(color_sums_[3 * c + 2] / cm.n);
  out.mean_z[c] = static_cast<float>(cm.sz / cm.n);
  out.slope[c] = static_cast<float>(detail::slopeDegrees(n));
  out.flatness[c] = static_cast<float>(std::sqrt(ss / (cm.n + 1.0)));
  normals_[3 * c] = n.x();
  normals_[3 * c + 1] = n.y();
  normals_[3 * c + 2] = n.z();
  out.normal_x[c] = static_cast<float>(n.x());
  out.normal_y[c] = static_cast<float>(n.y());
  out.normal_z[c] = static_cast<float>(n.z());
  proj_min_[c] = std::numeric_limits<double>::infinity();
  proj_max_[c] = -std::numeric_limits<double>::infinity();
}

void GridFeatureExtractor::computeHeightDifferences(const SemanticCloud& cloud, double cx, double cy,
                                                    LocalGrid& grid) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t c = point_cell_[i];
    if (c < 0) continue;
    const SemanticPoint& p = cloud[i];
    const double* n = &normals_[3 * static_cast<std::size_t>(c)];
    const double d = n[0] * (p.x - cx) + n[1] * (p.y - cy) + n[2] * static_cast<double>(p.z);
    proj_min_[c] = std::min(proj_min_[c], d);
    proj_max_[c] = std::max(proj_max_[c], d);
  }
  const float* count = grid.layer(GridLayer::kCount);
  float* height_diff = grid.layer(GridLayer::kHeightDiff);
  for (std::size_t c = 0; c < grid.numCells(); ++c) {
    if (count[c] > 0.0f) height_diff[c] = static_cast<float>(proj_max_[c] - proj_min_[c]);
  }
}

}  // namespace trav_costmap
