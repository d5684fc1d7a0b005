// Reference grid features: the paper's procedure taken literally. An octree over the kept points
// answers a box query per cell and per window; PCA and the per-cell sums run on the retrieved points.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <pcl/common/centroid.h>
#include <pcl/octree/octree_search.h>

#include "../grid_features_common.hpp"
#include "grid_features_reference.hpp"

namespace trav_costmap {

GridStats computeGridFeaturesReference(const SemanticCloud& cloud, const GridGeometry& geometry,
                                       const GridFeatureConfig& config, LocalGrid& grid) {
  geometry.validate();
  config.validate(geometry.resolution);
  grid = LocalGrid(geometry);
  GridStats stats;
  stats.input_points = cloud.size();

  // Keep the points the fast path keeps, in the same order; the overhangs by the same code.
  std::vector<std::int32_t> point_cell(cloud.size(), -1);
  detail::VerticalStructure vertical;
  vertical.begin(cloud.size(), grid.numCells());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    int ix, iy;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++stats.dropped_nonfinite;
    } else if (p.z > config.max_height) {
      ++stats.dropped_too_high;
    } else if (!grid.cellOf(p.x, p.y, ix, iy)) {
      ++stats.dropped_outside;
    } else {
      point_cell[i] = static_cast<std::int32_t>(grid.index(ix, iy));
      vertical.addPoint(i, grid.index(ix, iy), p.z);
    }
  }
  stats.dropped_overhang = vertical.run(point_cell, grid.cols(), grid.rows(), geometry.resolution, config);
  auto kept = std::make_shared<SemanticCloud>();
  kept->reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (point_cell[i] < 0) continue;
    kept->push_back(cloud[i]);
    if (!isValidClassId(cloud[i].label)) ++stats.unknown_label_points;
  }
  stats.used_points = kept->size();
  if (kept->empty()) return stats;

  float zmin = std::numeric_limits<float>::infinity(), zmax = -zmin;
  for (const auto& p : *kept) {
    zmin = std::min(zmin, p.z);
    zmax = std::max(zmax, p.z);
  }

  pcl::octree::OctreePointCloudSearch<SemanticPoint> octree(geometry.resolution);
  octree.setInputCloud(kept);
  octree.addPointsFromInputCloud();

  const double res = geometry.resolution;
  const int k = config.halfWindowCells(res);
  // Box queries are padded by a small margin and the result filtered by cell membership, so a point
  // on a cell boundary belongs to exactly the cell that LocalGrid::cellOf assigns it.
  const double pad = 1e-3 * res;
  auto query = [&](int ix0, int iy0, int ix1, int iy1, std::vector<int>& out) {
    std::vector<int> found;
    const Eigen::Vector3f lo(geometry.origin_x + ix0 * res - pad, geometry.origin_y + iy0 * res - pad,
                             zmin - 1.0f);
    const Eigen::Vector3f hi(geometry.origin_x + (ix1 + 1) * res + pad,
                             geometry.origin_y + (iy1 + 1) * res + pad, zmax + 1.0f);
    octree.boxSearch(lo, hi, found);
    out.clear();
    for (int i : found) {
      int cx, cy;
      const auto& p = (*kept)[i];
      if (grid.cellOf(p.x, p.y, cx, cy) && cx >= ix0 && cx <= ix1 && cy >= iy0 && cy <= iy1) {
        out.push_back(i);
      }
    }
  };

  std::vector<int> cell_idx, window_idx;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      query(ix, iy, ix, iy, cell_idx);
      if (cell_idx.empty()) continue;
      ++stats.known_cells;
      query(std::max(0, ix - k), std::max(0, iy - k), std::min(grid.cols() - 1, ix + k),
            std::min(grid.rows() - 1, iy + k), window_idx);

      Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
      if (static_cast<int>(window_idx.size()) >= config.min_normal_points) {
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        Eigen::Vector4d centroid = Eigen::Vector4d::Zero();
        pcl::computeMeanAndCovarianceMatrix(*kept, window_idx, cov, centroid);
        eig.compute(cov);
        if (!detail::degenerateSpread(eig.eigenvalues())) n = detail::orientUp(eig.eigenvectors().col(0));
      }

      // The cell's own points: centroid, then the paper's flatness and height difference.
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      std::array<double, 3> rgb{0, 0, 0};
      std::array<std::uint32_t, kNumSemanticClasses> counts{};
      for (int i : cell_idx) {
        const auto& p = (*kept)[i];
        mean += p.getVector3fMap().cast<double>();
        const auto c = detail::classColor(p.label);
        for (int j = 0; j < 3; ++j) rgb[j] += c[j];
        ++counts[isValidClassId(p.label) ? p.label : semantic::kUnknown];
      }
      const double N = static_cast<double>(cell_idx.size());
      mean /= N;
      double ss = 0.0, dmin = std::numeric_limits<double>::infinity(), dmax = -dmin;
      for (int i : cell_idx) {
        const double d = n.dot((*kept)[i].getVector3fMap().cast<double>() - mean);
        ss += d * d;
        dmin = std::min(dmin, d);
        dmax = std::max(dmax, d);
      }

      const std::size_t c = grid.index(ix, iy);
      grid.layer(GridLayer::kCount)[c] = static_cast<float>(N);
      grid.layer(GridLayer::kSemantic)[c] = static_cast<float>(detail::majorityClass(counts.data()));
      grid.layer(GridLayer::kRed)[c] = static_cast<float>(rgb[0] / N);
      grid.layer(GridLayer::kGreen)[c] = static_cast<float>(rgb[1] / N);
      grid.layer(GridLayer::kBlue)[c] = static_cast<float>(rgb[2] / N);
      grid.layer(GridLayer::kMeanZ)[c] = static_cast<float>(mean.z());
      grid.layer(GridLayer::kSlope)[c] = static_cast<float>(detail::slopeDegrees(n));
      grid.layer(GridLayer::kFlatness)[c] = static_cast<float>(std::sqrt(ss / (N + 1.0)));
      grid.layer(GridLayer::kHeightDiff)[c] = static_cast<float>(dmax - dmin);
      grid.layer(GridLayer::kNormalX)[c] = static_cast<float>(n.x());
      grid.layer(GridLayer::kNormalY)[c] = static_cast<float>(n.y());
      grid.layer(GridLayer::kNormalZ)[c] = static_cast<float>(n.z());
    }
  }
  vertical.writeLayers(grid);
  return stats;
}

}  // namespace trav_costmap
