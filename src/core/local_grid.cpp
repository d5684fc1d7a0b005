#include "trav_costmap/core/local_grid.hpp"

#include "trav_costmap/core/checks.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace trav_costmap {
namespace {

int cellsAlong(double size, double resolution) {
  // A tiny tolerance so that 10.0 / 0.1 gives 100 cells, not 101.
  return static_cast<int>(std::ceil(size / resolution - 1e-9));
}

}  // namespace

GridGeometry GridGeometry::centered(double size_x, double size_y, double resolution) {
  GridGeometry g;
  g.size_x = size_x;
  g.size_y = size_y;
  g.resolution = resolution;
  g.origin_x = -0.5 * size_x;
  g.origin_y = -0.5 * size_y;
  return g;
}

void GridGeometry::validate() const {
  requirePositive(resolution, "GridGeometry: resolution [m]");
  requirePositive(size_x, "GridGeometry: size_x [m]");
  requirePositive(size_y, "GridGeometry: size_y [m]");
  if (!std::isfinite(origin_x) || !std::isfinite(origin_y)) {
    throw std::invalid_argument("GridGeometry: origin_x and origin_y must be finite [m]");
  }
  const double cells = static_cast<double>(cellsAlong(size_x, resolution)) *
                       static_cast<double>(cellsAlong(size_y, resolution));
  if (cells > static_cast<double>(1 << 26)) {
    throw std::invalid_argument("GridGeometry: size_x/size_y/resolution give " +
                                std::to_string(cells) + " cells, more than the limit of 2^26");
  }
}

int GridGeometry::cols() const { return cellsAlong(size_x, resolution); }
int GridGeometry::rows() const { return cellsAlong(size_y, resolution); }

std::string_view gridLayerName(GridLayer layer) {
  switch (layer) {
    case GridLayer::kCount: return "count";
    case GridLayer::kSemantic: return "semantic";
    case GridLayer::kRed: return "red";
    case GridLayer::kGreen: return "green";
    case GridLayer::kBlue: return "blue";
    case GridLayer::kMeanZ: return "mean_z";
    case GridLayer::kSlope: return "slope";
    case GridLayer::kFlatness: return "flatness";
    case GridLayer::kHeightDiff: return "height_diff";
    case GridLayer::kNormalX: return "normal_x";
    case GridLayer::kNormalY: return "normal_y";
    case GridLayer::kNormalZ: return "normal_z";
    case GridLayer::kGroundZ: return "ground_z";
    case GridLayer::kMinZ: return "min_z";
    case GridLayer::kStackTopZ: return "stack_top_z";
    case GridLayer::kNumLayers: break;
  }
  return "invalid";
}

LocalGrid::LocalGrid(const GridGeometry& geometry) : geometry_(geometry) {
  geometry_.validate();
  cols_ = geometry_.cols();
  rows_ = geometry_.rows();
  data_.resize(static_cast<std::size_t>(GridLayer::kNumLayers) * numCells());
  clear();
}

bool LocalGrid::cellOf(double x, double y, int& ix, int& iy) const {
  const double fx = (x - geometry_.origin_x) / geometry_.resolution;
  const double fy = (y - geometry_.origin_y) / geometry_.resolution;
  // The comparisons are false for NaN, so non-finite input is rejected here too.
  if (!(fx >= 0.0 && fy >= 0.0 && fx < cols_ && fy < rows_)) return false;
  ix = static_cast<int>(fx);
  iy = static_cast<int>(fy);
  return true;
}

Eigen::Vector2d LocalGrid::cellCenter(int ix, int iy) const {
  return {geometry_.origin_x + (ix + 0.5) * geometry_.resolution,
          geometry_.origin_y + (iy + 0.5) * geometry_.resolution};
}

std::size_t LocalGrid::numKnownCells() const {
  std::size_t n = 0;
  const float* count = layer(GridLayer::kCount);
  for (std::size_t i = 0; i < numCells(); ++i) n += count[i] > 0.0f;
  return n;
}

void LocalGrid::clear() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::fill(data_.begin(), data_.end(), nan);
  std::fill(layer(GridLayer::kCount), layer(GridLayer::kCount) + numCells(), 0.0f);
}

}  // namespace trav_costmap
