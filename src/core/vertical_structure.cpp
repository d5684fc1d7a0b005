#include "trav_costmap/core/grid_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trav_costmap::detail {
namespace {

int lowestBit(std::uint64_t v) { return __builtin_ctzll(v); }  // v != 0

int binOf(float h) {
  const float b = h * float(1.0 / kStackBin);
  if (!(b > 0.0f)) return 0;  // a point a rounding below its ground
  return b >= 63.0f ? 63 : int(b);
}

}  // namespace

void VerticalStructure::begin(std::size_t points, std::size_t cells) {
  point_z_.resize(points);
  cell_min_.assign(cells, std::numeric_limits<float>::infinity());
  cell_max_.assign(cells, -std::numeric_limits<float>::infinity());
}

std::size_t VerticalStructure::run(std::vector<std::int32_t>& point_cell, int cols, int rows, double resolution,
                                   const GridFeatureConfig& config) {
  const std::size_t cells = std::size_t(cols) * std::size_t(rows);
  const float inf = std::numeric_limits<float>::infinity();
  occupancy_.assign(cells, 0);
  top_bin_.resize(cells);
  split_.assign(cells, 0);
  stack_top_.resize(cells);
  row_min_.resize(cells);
  ground_.resize(cells);
  // cell_min_: the lowest point of each cell, from addPoint.

  // g_c = min over the square of half side n of zmin_j + a (|dx| + |dy|): separable, x then y.
  const int n = int(std::lround(config.ground_reach / resolution));
  const float a = float(resolution * std::tan(config.ground_slope_deg * M_PI / 180.0));
  for (int iy = 0; iy < rows; ++iy) {
    const float* in = &cell_min_[std::size_t(iy) * std::size_t(cols)];
    float* out = &row_min_[std::size_t(iy) * std::size_t(cols)];
    for (int ix = 0; ix < cols; ++ix) {
      float m = in[ix];
      const int x0 = std::max(0, ix - n), x1 = std::min(cols - 1, ix + n);
      for (int x = x0; x <= x1; ++x) m = std::min(m, in[x] + a * float(std::abs(x - ix)));
      out[ix] = m;
    }
  }
  for (int iy = 0; iy < rows; ++iy) {
    const int y0 = std::max(0, iy - n), y1 = std::min(rows - 1, iy + n);
    for (int ix = 0; ix < cols; ++ix) {
      const std::size_t c = std::size_t(iy) * std::size_t(cols) + std::size_t(ix);
      if (cell_min_[c] == inf) continue;  // no points: no ground needed
      float m = row_min_[c];
      for (int y = y0; y <= y1; ++y)
        m = std::min(m, row_min_[std::size_t(y) * std::size_t(cols) + std::size_t(ix)] + a * float(std::abs(y - iy)));
      ground_[c] = m;
    }
  }

  // Occupied height bins, then each cell's stack: from its lowest bin up to the first gap of more
  // than max_gap empty bins.
  for (std::size_t i = 0; i < point_cell.size(); ++i) {
    const std::int32_t c = point_cell[i];
    if (c >= 0) occupancy_[std::size_t(c)] |= std::uint64_t(1) << binOf(point_z_[i] - ground_[std::size_t(c)]);
  }
  const int max_gap = int(std::lround(config.stack_max_gap / kStackBin));
  bool any_split = false;
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint64_t occ = occupancy_[c];
    if (occ == 0) continue;
    int top = lowestBit(occ);
    while (top < 63) {
      const std::uint64_t above = occ >> (top + 1);
      if (above == 0) break;
      const int gap = lowestBit(above);
      if (gap > max_gap) break;
      top += gap + 1;
    }
    top_bin_[c] = std::int8_t(top);
    // Most cells are one stack: its top is the cell's highest point.
    split_[c] = top < 63 && (occ >> (top + 1)) != 0;
    stack_top_[c] = split_[c] ? -inf : cell_max_[c];
    any_split = any_split || split_[c];
  }

  // Overhangs seen over the ground: in a cell whose stack starts within H of its ground, the points
  // more than H above the ground and outside the stack; their lowest height per cell.
  const float H = float(config.overhang_height);
  overhang_bottom_.assign(cells, inf);
  for (std::size_t i = 0; any_split && i < point_cell.size(); ++i) {
    const std::int32_t ci = point_cell[i];
    if (ci < 0 || !split_[std::size_t(ci)]) continue;
    const std::size_t c = std::size_t(ci);
    const float z = point_z_[i], h = z - ground_[c];
    if (binOf(h) <= top_bin_[c]) {
      stack_top_[c] = std::max(stack_top_[c], z);
    } else if (H > 0.0f && h > H && cell_min_[c] - ground_[c] <= H) {
      overhang_bottom_[c] = std::min(overhang_bottom_[c], z);
    }
  }
  dropped_.clear();
  reference_.assign(cells, inf);  // per overhang cell: the bottom of the overhang it joins
  if (!(H > 0.0f)) return 0;
  if (std::all_of(overhang_bottom_.begin(), overhang_bottom_.end(), [inf](float b) { return b == inf; }))
    return 0;  // no overhang seen over the ground, so none at all

  // Cells whose points all lie more than H above their ground (no ground of their own) are
  // overhangs when they join, across the 8 neighbours, an overhang seen over the ground, and lie no
  // lower than its bottom less the gap: canopy whose ground is hidden. Others (the top of a bush or
  // a rock seen from its side, the upper side of a drop-off) keep their points.
  const float gap = float(config.stack_max_gap);
  queue_.clear();
  for (std::size_t c = 0; c < cells; ++c) {
    if (overhang_bottom_[c] < inf) {
      reference_[c] = overhang_bottom_[c];
      queue_.push_back(c);
    }
  }
  for (std::size_t q = 0; q < queue_.size(); ++q) {
    const std::size_t c = queue_[q];
    const int cx = int(c % std::size_t(cols)), cy = int(c / std::size_t(cols));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = cx + dx, jy = cy + dy;
        if (jx < 0 || jy < 0 || jx >= cols || jy >= rows) continue;
        const std::size_t j = std::size_t(jy) * std::size_t(cols) + std::size_t(jx);
        if (reference_[j] < inf || cell_min_[j] == inf || !(cell_min_[j] - ground_[j] > H)) continue;
        if (cell_min_[j] < reference_[c] - gap) continue;
        reference_[j] = reference_[c];
        queue_.push_back(j);
      }
    }
  }

  std::size_t dropped = 0;
  for (std::size_t i = 0; i < point_cell.size(); ++i) {
    const std::int32_t ci = point_cell[i];
    if (ci < 0) continue;
    const std::size_t c = std::size_t(ci);
    if (!(reference_[c] < inf)) continue;
    const float h = point_z_[i] - ground_[c];
    // A hanging cell drops all its points; a cell with ground those above H outside its stack.
    if (cell_min_[c] - ground_[c] > H || (h > H && binOf(h) > top_bin_[c])) {
      point_cell[i] = -1;
      dropped_.emplace_back(i, c);
      ++dropped;
    }
  }
  return dropped;
}

void VerticalStructure::writeLayers(LocalGrid& grid) const {
  const float* count = grid.layer(GridLayer::kCount);
  float* ground = grid.layer(GridLayer::kGroundZ);
  float* min_z = grid.layer(GridLayer::kMinZ);
  float* stack_top = grid.layer(GridLayer::kStackTopZ);
  for (std::size_t c = 0; c < grid.numCells(); ++c) {
    if (!(count[c] > 0.0f)) continue;
    ground[c] = ground_[c];
    min_z[c] = cell_min_[c];  // a cell that keeps points keeps its lowest one
    stack_top[c] = stack_top_[c];
  }
}

}  // namespace trav_costmap::detail
