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

GridStats GridFeatureExtractor::compute(const SemanticCloud& cloud, LocalGrid& grid) {
  if (!grid.geometry().sameCells(geometry_)) {
    grid = LocalGrid(geometry_);
  } else {
    grid.clear();
  }
  const std::size_t cells = grid.numCells();
  const double res = geometry_.resolution;
  // Moments are taken about the grid centre, so coordinates stay small and Σppᵀ/N − μμᵀ keeps its
  // precision in double.
  const double cx = geometry_.origin_x + 0.5 * cols_ * res;
  const double cy = geometry_.origin_y + 0.5 * rows_ * res;

  std::fill(cell_moments_.begin(), cell_moments_.end(), Moments{});
  std::fill(class_counts_.begin(), class_counts_.end(), 0u);
  std::fill(color_sums_.begin(), color_sums_.end(), 0.0);
  point_cell_.resize(cloud.size());

  GridStats stats;
  stats.input_points = cloud.size();

  // Pass 1: bin the points, accumulate per-cell moments, colour and class counts.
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
    ++stats.used_points;
    const double x = p.x - cx, y = p.y - cy, z = p.z;
    Moments& m = cell_moments_[c];
    m.n += 1.0;
    m.sx += x; m.sy += y; m.sz += z;
    m.sxx += x * x; m.sxy += x * y; m.sxz += x * z;
    m.syy += y * y; m.syz += y * z; m.szz += z * z;
    std::uint32_t label = p.label;
    if (!isValidClassId(label)) {
      ++stats.unknown_label_points;
      label = semantic::kUnknown;
    }
    ++class_counts_[c * kNumSemanticClasses + label];
    const auto rgb = detail::classColor(label);
    color_sums_[3 * c] += rgb[0];
    color_sums_[3 * c + 1] += rgb[1];
    color_sums_[3 * c + 2] += rgb[2];
  }

  // Pass 2a: window sums along x (clipped at the border), then along y inside the cell loop.
  const int k = config_.halfWindowCells(res);
  auto add = [](Moments& a, const Moments& b) {
    a.n += b.n; a.sx += b.sx; a.sy += b.sy; a.sz += b.sz;
    a.sxx += b.sxx; a.sxy += b.sxy; a.sxz += b.sxz; a.syy += b.syy; a.syz += b.syz; a.szz += b.szz;
  };
  for (int iy = 0; iy < rows_; ++iy) {
    const Moments* row = &cell_moments_[static_cast<std::size_t>(iy) * cols_];
    Moments* out = &row_sums_[static_cast<std::size_t>(iy) * cols_];
    for (int ix = 0; ix < cols_; ++ix) {
      Moments s{};
      const int x0 = std::max(0, ix - k), x1 = std::min(cols_ - 1, ix + k);
      for (int x = x0; x <= x1; ++x) add(s, row[x]);
      out[ix] = s;
    }
  }

  float* count_l = grid.layer(GridLayer::kCount);
  float* sem_l = grid.layer(GridLayer::kSemantic);
  float* r_l = grid.layer(GridLayer::kRed);
  float* g_l = grid.layer(GridLayer::kGreen);
  float* b_l = grid.layer(GridLayer::kBlue);
  float* z_l = grid.layer(GridLayer::kMeanZ);
  float* slope_l = grid.layer(GridLayer::kSlope);
  float* flat_l = grid.layer(GridLayer::kFlatness);
  float* nx_l = grid.layer(GridLayer::kNormalX);
  float* ny_l = grid.layer(GridLayer::kNormalY);
  float* nz_l = grid.layer(GridLayer::kNormalZ);

  // Pass 2b: per known cell, the window normal, flatness, colour, class.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  for (int iy = 0; iy < rows_; ++iy) {
    const int y0 = std::max(0, iy - k), y1 = std::min(rows_ - 1, iy + k);
    for (int ix = 0; ix < cols_; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * cols_ + ix;
      const Moments& cm = cell_moments_[c];
      if (cm.n == 0.0) continue;
      ++stats.known_cells;
      Moments w{};
      for (int y = y0; y <= y1; ++y) add(w, row_sums_[static_cast<std::size_t>(y) * cols_ + ix]);

      Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
      if (w.n >= config_.min_normal_points) {
        const double inv = 1.0 / w.n;
        const Eigen::Vector3d mu(w.sx * inv, w.sy * inv, w.sz * inv);
        Eigen::Matrix3d cov;
        cov << w.sxx * inv, w.sxy * inv, w.sxz * inv,
               w.sxy * inv, w.syy * inv, w.syz * inv,
               w.sxz * inv, w.syz * inv, w.szz * inv;
        cov -= mu * mu.transpose();
        eig.computeDirect(cov);
        if (!detail::degenerateSpread(eig.eigenvalues())) n = detail::orientUp(eig.eigenvectors().col(0));
      }

      // Σ (n·(p − p̄))² = nᵀ S n − (n·Σp)² / N over the cell's own points.
      const Eigen::Vector3d sp(cm.sx, cm.sy, cm.sz);
      Eigen::Matrix3d S;
      S << cm.sxx, cm.sxy, cm.sxz, cm.sxy, cm.syy, cm.syz, cm.sxz, cm.syz, cm.szz;
      const double proj_sum = n.dot(sp);
      const double ss = std::max(0.0, n.dot(S * n) - proj_sum * proj_sum / cm.n);

      count_l[c] = static_cast<float>(cm.n);
      sem_l[c] = static_cast<float>(detail::majorityClass(&class_counts_[c * kNumSemanticClasses]));
      r_l[c] = static_cast<float>(color_sums_[3 * c] / cm.n);
      g_l[c] = static_cast<float>(color_sums_[3 * c + 1] / cm.n);
      b_l[c] = static_cast<float>(color_sums_[3 * c + 2] / cm.n);
      z_l[c] = static_cast<float>(cm.sz / cm.n);
      slope_l[c] = static_cast<float>(detail::slopeDegrees(n));
      flat_l[c] = static_cast<float>(std::sqrt(ss / (cm.n + 1.0)));
      normals_[3 * c] = n.x();
      normals_[3 * c + 1] = n.y();
      normals_[3 * c + 2] = n.z();
      nx_l[c] = static_cast<float>(n.x());
      ny_l[c] = static_cast<float>(n.y());
      nz_l[c] = static_cast<float>(n.z());
      proj_min_[c] = std::numeric_limits<double>::infinity();
      proj_max_[c] = -std::numeric_limits<double>::infinity();
    }
  }

  // Pass 3: extremes of n·p per cell give the height difference (p̄ cancels in max − min).
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t c = point_cell_[i];
    if (c < 0) continue;
    const SemanticPoint& p = cloud[i];
    const double* n = &normals_[3 * static_cast<std::size_t>(c)];
    const double d = n[0] * (p.x - cx) + n[1] * (p.y - cy) + n[2] * static_cast<double>(p.z);
    proj_min_[c] = std::min(proj_min_[c], d);
    proj_max_[c] = std::max(proj_max_[c], d);
  }
  float* h_l = grid.layer(GridLayer::kHeightDiff);
  for (std::size_t c = 0; c < cells; ++c) {
    if (count_l[c] > 0.0f) h_l[c] = static_cast<float>(proj_max_[c] - proj_min_[c]);
  }
  return stats;
}

}  // namespace trav_costmap
