#include "trav_costmap/costmap/network_method.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "stage_timer.hpp"

namespace trav_costmap {
namespace {
using detail::Clock;
using detail::msSince;

}  // namespace

void selectSeenPatches(const std::vector<float>& valid, const std::vector<std::int32_t>& sequences, int length,
                       PatchSubset& out) {
  if (length < 1 || sequences.size() != valid.size() * static_cast<std::size_t>(length)) {
    throw std::invalid_argument("selectSeenPatches: " + std::to_string(sequences.size()) + " sequence indices for " +
                                std::to_string(valid.size()) + " patches of length " + std::to_string(length));
  }
  out.patches.clear();
  out.sequences.clear();
  out.outputs.clear();
  constexpr std::int32_t kNone = -1;
  out.slot.assign(valid.size(), kNone);
  std::int32_t empty_slot = kNone;  // the one patch standing for all empty ones
  for (std::size_t p = 0; p < valid.size(); ++p) {
    if (!(valid[p] > 0.0f)) continue;
    out.outputs.push_back(static_cast<std::int32_t>(p));
    for (int k = 0; k < length; ++k) {
      const std::int32_t q = sequences[p * static_cast<std::size_t>(length) + k];
      if (q < 0 || static_cast<std::size_t>(q) >= valid.size())
        throw std::invalid_argument("selectSeenPatches: patch index " + std::to_string(q) + " outside the layout");
      std::int32_t& s = valid[q] > 0.0f ? out.slot[q] : empty_slot;
      if (s == kNone) {
        s = static_cast<std::int32_t>(out.patches.size());
        out.patches.push_back(q);
      }
      out.sequences.push_back(s);
    }
  }
}

NetworkMethod::NetworkMethod(const NetworkMethodConfig& config)
    : config_(config), net_(std::make_unique<nn::CostNet>(nn::CostNet::fromFile(config.weights_path, config.num_threads))) {
  const auto& c = net_->config();
  if (c.in_channels != kPatchChannels) {
    throw std::invalid_argument("NetworkMethod: '" + config.weights_path + "' expects " + std::to_string(c.in_channels) +
                                " patch channels, the grid provides " + std::to_string(kPatchChannels));
  }
  if (!(config.sparse_patch_traversability <= 1.0f))  // NaN too
    throw std::invalid_argument("NetworkMethod: sparse_patch_traversability must be in [0, 1], or negative for the "
                                "mean of the patches, got " + std::to_string(config.sparse_patch_traversability));
  length_ = config.use_lstm && c.use_lstm ? c.seq_len : 1;
  if (config.use_calibration && !net_->outputCalibration().empty())
    calibration_ = OutputCalibration::fromJson(net_->outputCalibration(), config.weights_path);
}

void NetworkMethod::checkGeometry(const GridGeometry& geometry) const {
  const PatchLayout layout(geometry, config_.patches);
  const int expected = net_->config().patch_size;
  if (layout.patchCells() != expected) {
    throw std::invalid_argument("NetworkMethod: the weights '" + config_.weights_path + "' take " +
                                std::to_string(expected) + " x " + std::to_string(expected) + "-cell patches, but patch_size " +
                                std::to_string(config_.patches.patch_size) + " m on the grid's " +
                                std::to_string(geometry.resolution) + " m cells gives " +
                                std::to_string(layout.patchCells()) + " (set patch_size to " +
                                std::to_string(expected * geometry.resolution) + " m or use weights of that patch)");
  }
}

std::vector<std::int32_t> NetworkMethod::lineSequences(const PatchLayout& layout, int length) {
  std::vector<std::int32_t> seq;
  seq.reserve(layout.size() * static_cast<std::size_t>(length));
  const double stride = layout.strideCells() * layout.geometry().resolution;
  const Eigen::Vector2d first = layout.center(0);
  for (std::size_t p = 0; p < layout.size(); ++p) {
    const Eigen::Vector2d c = layout.center(p);
    const double r = c.norm();
    const Eigen::Vector2d dir = r > 1e-9 ? Eigen::Vector2d(c / r) : Eigen::Vector2d::UnitX();
    for (int k = 0; k < length; ++k) {
      // Steps that would pass the robot stay at the robot: the line starts there.
      const Eigen::Vector2d q = c - std::min((length - 1 - k) * stride, r) * dir;
      const int px = std::clamp(static_cast<int>(std::lround((q.x() - first.x()) / stride)), 0, layout.patchesX() - 1);
      const int py = std::clamp(static_cast<int>(std::lround((q.y() - first.y()) / stride)), 0, layout.patchesY() - 1);
      seq.push_back(k == length - 1 ? static_cast<std::int32_t>(p) : static_cast<std::int32_t>(py * layout.patchesX() + px));
    }
  }
  return seq;
}

void NetworkMethod::predict(const LocalGrid& grid, const Velocity& velocity, TraversabilityGrid& out,
                            StageTimes& times) {
  if (!layout_ || !layout_->geometry().sameCells(grid.geometry())) {
    checkGeometry(grid.geometry());
    layout_ = std::make_unique<PatchLayout>(grid.geometry(), config_.patches);
    sequences_ = lineSequences(*layout_, length_);
    predictions_.assign(layout_->size(), 0.0f);
    net_->reserve(layout_->size(), layout_->size());
    const std::size_t n = layout_->size(), length = static_cast<std::size_t>(length_);
    subset_.patches.reserve(n);
    subset_.outputs.reserve(n);
    subset_.sequences.reserve(n * length);
    subset_.slot.reserve(n);
    subset_patches_.reserve(n * layout_->patchFloats());
    subset_predictions_.reserve(n);
  }
  auto t0 = Clock::now();
  extractPatches(grid, *layout_, patches_);
  times.add("patches", msSince(t0));

  patchValidShares(patches_, *layout_, valid_);

  t0 = Clock::now();
  if (config_.skip_unseen_patches)
    runSeen(velocity);
  else
    runAll(velocity);
  if (calibration_) calibration_->apply(predictions_.data(), predictions_.size());
  times.add("inference", msSince(t0));

  t0 = Clock::now();
  averagePatchPredictions(grid, *layout_, predictions_, config_.lethal_classes, out, &valid_, config_.min_patch_valid,
                          config_.sparse_patch_traversability);
  times.add("averaging", msSince(t0));
}

void NetworkMethod::runAll(const Velocity& velocity) {
  nn::PatchBatch batch{patches_.data(), layout_->size(), kPatchChannels, layout_->patchCells(), layout_->patchCells()};
  nn::SequenceBatch seq{sequences_.data(), layout_->size(), length_};
  net_->predict(batch, velocity, seq, predictions_.data());
  patches_run_ = layout_->size();
}

void NetworkMethod::runSeen(const Velocity& velocity) {
  selectSeenPatches(valid_, sequences_, length_, subset_);
  // Predictions nobody reads stay NaN, which the averaging skips.
  std::fill(predictions_.begin(), predictions_.end(), std::numeric_limits<float>::quiet_NaN());
  patches_run_ = subset_.patches.size();
  if (subset_.outputs.empty()) return;
  const std::size_t floats = layout_->patchFloats();
  subset_patches_.resize(subset_.patches.size() * floats);
  for (std::size_t i = 0; i < subset_.patches.size(); ++i)
    std::memcpy(subset_patches_.data() + i * floats, patches_.data() + std::size_t(subset_.patches[i]) * floats,
                floats * sizeof(float));
  subset_predictions_.resize(subset_.outputs.size());
  nn::PatchBatch batch{subset_patches_.data(), subset_.patches.size(), kPatchChannels, layout_->patchCells(),
                       layout_->patchCells()};
  nn::SequenceBatch seq{subset_.sequences.data(), subset_.outputs.size(), length_};
  net_->predict(batch, velocity, seq, subset_predictions_.data());
  for (std::size_t j = 0; j < subset_.outputs.size(); ++j) predictions_[subset_.outputs[j]] = subset_predictions_[j];
}

}  // namespace trav_costmap
