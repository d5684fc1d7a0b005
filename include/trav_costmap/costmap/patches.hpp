// Patches of the local grid, the network's input (launch_docs/method.md §5): 1 m × 1 m patches every 0.2 m
// over the 10 m × 10 m grid (46 × 46 = 2116 patches), and the way their predictions become a
// traversability per 0.1 m cell (the mean over every patch covering the cell).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"

namespace trav_costmap {

/// Channels of one patch cell, in this order. Unknown cells are 0 in every channel.
enum class PatchChannel : int {
  kRed = 0,     ///< mean class display colour / 255, 0..1 (GridLayer::kRed: from the labels)
  kGreen,
  kBlue,
  kSlope,       ///< [deg]
  kFlatness,    ///< [m]
  kHeightDiff,  ///< [m]
  kValid,       ///< 1 where the cell holds points, else 0
  kCount
};
inline constexpr int kPatchChannels = static_cast<int>(PatchChannel::kCount);

/// Which classes make a cell lethal.
using ClassMask = std::array<bool, kNumSemanticClasses>;
/// The classes the table marks impassable (rock, bush, trunk, fallen_trunk).
ClassMask impassableClassesFromTable();
/// A mask from class names ("trunk", "bush", ...). @throw std::invalid_argument for an unknown name.
ClassMask classMaskFromNames(const std::vector<std::string>& names);

struct PatchConfig {
  double patch_size = 1.0;  ///< patch edge [m], a whole number of cells
  double stride = 0.2;      ///< distance between patch centres [m], a whole number of cells
};

/// Where the patches lie on a grid. Patch p = py · patchesX() + px covers the cells
/// [px·S, px·S + P) × [py·S, py·S + P) for P cells per patch and a stride of S cells. Cells beyond
/// the last patch (when (cells − P) is not a multiple of S) are covered by no patch.
class PatchLayout {
 public:
  /// @throw std::invalid_argument naming the parameter: a patch or stride that is not a positive
  ///        whole number of cells, or a patch larger than the grid.
  PatchLayout(const GridGeometry& geometry, const PatchConfig& config = {});

  const GridGeometry& geometry() const { return geometry_; }
  int patchCells() const { return patch_cells_; }
  int strideCells() const { return stride_cells_; }
  int patchesX() const { return patches_x_; }
  int patchesY() const { return patches_y_; }
  std::size_t size() const { return static_cast<std::size_t>(patches_x_) * patches_y_; }
  /// Floats of one patch, kPatchChannels × P × P.
  std::size_t patchFloats() const { return static_cast<std::size_t>(kPatchChannels) * patch_cells_ * patch_cells_; }
  int firstCellX(std::size_t p) const { return static_cast<int>(p % patches_x_) * stride_cells_; }
  int firstCellY(std::size_t p) const { return static_cast<int>(p / patches_x_) * stride_cells_; }
  /// Centre of patch p in the robot frame [m].
  Eigen::Vector2d center(std::size_t p) const;

 private:
  GridGeometry geometry_;
  int cols_, rows_, patch_cells_, stride_cells_, patches_x_, patches_y_;
};

/// Writes every patch of `grid`, patch-major, each channel-major (C × P × P, row = y, column = x),
/// into out[layout.size() × layout.patchFloats()]. @throw std::invalid_argument when the grid's
/// geometry differs from the layout's or out has the wrong size.
void extractPatches(const LocalGrid& grid, const PatchLayout& layout, std::vector<float>& out);

/// The costmap of launch_docs/method.md §8: each cell the mean of the predictions (one per patch, in layout
/// order) of every patch covering it; cells without points unknown; cells whose majority class is in
/// `lethal_classes` lethal; cells covered by no patch unknown. NaN predictions are skipped.
/// With `patch_valid` (the share of known cells per patch, layout order), a cell averages only the
/// patches with at least `min_valid` known cells when it has any, and falls back to all its patches
/// otherwise: the network was trained on patches at least half known (DatasetConfig::
/// min_patch_valid), and the mostly empty patches at the edge of the view are outside what it saw.
/// A known cell that only such patches cover takes `sparse_patch_t` when it is in [0, 1] (the
/// network's method uses 0: launch_docs/method.md §8), the mean of those patches when it is negative.
void averagePatchPredictions(const LocalGrid& grid, const PatchLayout& layout, const std::vector<float>& predictions,
                             const ClassMask& lethal_classes, TraversabilityGrid& out,
                             const std::vector<float>* patch_valid = nullptr, float min_valid = 0.0f,
                             float sparse_patch_t = -1.0f);

/// The share of known cells of every patch extracted by extractPatches (its valid channel).
void patchValidShares(const std::vector<float>& patches, const PatchLayout& layout, std::vector<float>& out);

}  // namespace trav_costmap
