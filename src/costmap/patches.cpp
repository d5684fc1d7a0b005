#include "trav_costmap/costmap/patches.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trav_costmap {
namespace {

int wholeCells(double length, double resolution, const char* name) {
  const double cells = length / resolution;
  const long rounded = std::lround(cells);
  if (!std::isfinite(cells) || rounded < 1 || std::abs(cells - rounded) > 1e-6) {
    throw std::invalid_argument(std::string("PatchConfig: ") + name + " (" + std::to_string(length) +
                                " m) must be a positive whole number of " + std::to_string(resolution) + " m cells");
  }
  return static_cast<int>(rounded);
}


}  // namespace

ClassMask impassableClassesFromTable() {
  ClassMask m{};
  for (const auto& c : kSemanticClasses) m[c.id] = c.passability == Passability::kImpassable;
  return m;
}

ClassMask classMaskFromNames(const std::vector<std::string>& names) {
  ClassMask m{};
  for (const auto& n : names) {
    const auto id = semanticClassByName(n);
    if (!id) throw std::invalid_argument("unknown semantic class name '" + n + "'");
    m[*id] = true;
  }
  return m;
}

PatchLayout::PatchLayout(const GridGeometry& geometry, const PatchConfig& config) : geometry_(geometry) {
  geometry_.validate();
  cols_ = geometry_.cols();
  rows_ = geometry_.rows();
  patch_cells_ = wholeCells(config.patch_size, geometry_.resolution, "patch_size");
  stride_cells_ = wholeCells(config.stride, geometry_.resolution, "stride");
  if (patch_cells_ > cols_ || patch_cells_ > rows_) {
    throw std::invalid_argument("PatchConfig: patch_size (" + std::to_string(config.patch_size) +
                                " m) is larger than the grid");
  }
  patches_x_ = (cols_ - patch_cells_) / stride_cells_ + 1;
  patches_y_ = (rows_ - patch_cells_) / stride_cells_ + 1;
}

Eigen::Vector2d PatchLayout::center(std::size_t p) const {
  const double half = 0.5 * patch_cells_ * geometry_.resolution;
  return {geometry_.origin_x + firstCellX(p) * geometry_.resolution + half,
          geometry_.origin_y + firstCellY(p) * geometry_.resolution + half};
}

void extractPatches(const LocalGrid& grid, const PatchLayout& layout, std::vector<float>& out) {
  if (!grid.geometry().sameCells(layout.geometry())) {
    throw std::invalid_argument("extractPatches: the grid's geometry differs from the patch layout's");
  }
  out.resize(layout.size() * layout.patchFloats());
  const int P = layout.patchCells();
  const std::size_t plane = static_cast<std::size_t>(P) * P;
  const float* count = grid.layer(GridLayer::kCount);
  const GridLayer source[6] = {GridLayer::kRed, GridLayer::kGreen, GridLayer::kBlue,
                               GridLayer::kSlope, GridLayer::kFlatness, GridLayer::kHeightDiff};
  const float scale[6] = {1.0f / 255, 1.0f / 255, 1.0f / 255, 1.0f, 1.0f, 1.0f};
  for (std::size_t p = 0; p < layout.size(); ++p) {
    float* dst = out.data() + p * layout.patchFloats();
    const int x0 = layout.firstCellX(p), y0 = layout.firstCellY(p);
    for (int y = 0; y < P; ++y) {
      for (int x = 0; x < P; ++x) {
        const std::size_t cell = grid.index(x0 + x, y0 + y);
        const std::size_t k = static_cast<std::size_t>(y) * P + x;
        const bool known = count[cell] > 0.0f;
        for (int c = 0; c < 6; ++c) dst[c * plane + k] = known ? grid.layer(source[c])[cell] * scale[c] : 0.0f;
        dst[6 * plane + k] = known ? 1.0f : 0.0f;
      }
    }
  }
}

void patchValidShares(const std::vector<float>& patches, const PatchLayout& layout, std::vector<float>& out) {
  const std::size_t floats = layout.patchFloats(), plane = std::size_t(layout.patchCells()) * layout.patchCells();
  if (patches.size() != layout.size() * floats) {
    throw std::invalid_argument("patchValidShares: " + std::to_string(patches.size()) + " floats for " +
                                std::to_string(layout.size()) + " patches");
  }
  out.resize(layout.size());
  for (std::size_t p = 0; p < layout.size(); ++p) {
    const float* valid = patches.data() + p * floats + static_cast<std::size_t>(PatchChannel::kValid) * plane;
    float sum = 0.0f;
    for (std::size_t i = 0; i < plane; ++i) sum += valid[i];
    out[p] = sum / float(plane);
  }
}

void averagePatchPredictions(const LocalGrid& grid, const PatchLayout& layout, const std::vector<float>& predictions,
                             const ClassMask& lethal_classes, TraversabilityGrid& out,
                             const std::vector<float>* patch_valid, float min_valid, float sparse_patch_t) {
  if (!(sparse_patch_t <= 1.0f)) {  // NaN too
    throw std::invalid_argument("averagePatchPredictions: sparse_patch_t must be in [0, 1] or negative, got " +
                                std::to_string(sparse_patch_t));
  }
  if (patch_valid && patch_valid->size() != layout.size()) {
    throw std::invalid_argument("averagePatchPredictions: " + std::to_string(patch_valid->size()) +
                                " valid shares for " + std::to_string(layout.size()) + " patches");
  }
  if (!grid.geometry().sameCells(layout.geometry())) {
    throw std::invalid_argument("averagePatchPredictions: the grid's geometry differs from the patch layout's");
  }
  if (predictions.size() != layout.size()) {
    throw std::invalid_argument("averagePatchPredictions: " + std::to_string(predictions.size()) +
                                " predictions for " + std::to_string(layout.size()) + " patches");
  }
  if (!out.geometry().sameCells(grid.geometry())) out = TraversabilityGrid(grid.geometry());
  const int cols = grid.cols(), rows = grid.rows(), P = layout.patchCells();
  // Two sums per cell: over the well-known patches, and over all (the fallback).
  std::vector<float> sum(grid.numCells(), 0.0f), sum_all(grid.numCells(), 0.0f);
  std::vector<std::uint16_t> n(grid.numCells(), 0), n_all(grid.numCells(), 0);
  for (std::size_t p = 0; p < layout.size(); ++p) {
    const float v = predictions[p];
    if (std::isnan(v)) continue;
    const bool good = !patch_valid || (*patch_valid)[p] >= min_valid;
    const int x0 = layout.firstCellX(p), y0 = layout.firstCellY(p);
    for (int y = y0; y < y0 + P; ++y) {
      for (int x = x0; x < x0 + P; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * cols + x;
        sum_all[i] += v;
        ++n_all[i];
        if (good) {
          sum[i] += v;
          ++n[i];
        }
      }
    }
  }
  const float* count = grid.layer(GridLayer::kCount);
  const float* sem = grid.layer(GridLayer::kSemantic);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * cols + x;
      if (count[i] <= 0.0f) {
        out.setUnknown(i);
      } else if (lethal_classes[static_cast<std::size_t>(sem[i])]) {
        out.setLethal(i);
      } else if (n[i] > 0) {
        out.set(i, std::clamp(sum[i] / n[i], 0.0f, 1.0f));
      } else if (n_all[i] > 0) {  // only mostly empty patches: outside what the network was trained on
        out.set(i, sparse_patch_t >= 0.0f ? sparse_patch_t : std::clamp(sum_all[i] / n_all[i], 0.0f, 1.0f));
      } else {
        out.setUnknown(i);
      }
    }
  }
}

}  // namespace trav_costmap
