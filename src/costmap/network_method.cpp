#include "trav_costmap/costmap/network_method.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "stage_timer.hpp"

namespace trav_costmap {
namespace {
using detail::Clock;
using detail::msSince;

}  // namespace

NetworkMethod::NetworkMethod(const NetworkMethodConfig& config)
    : config_(config), net_(std::make_unique<nn::CostNet>(nn::CostNet::fromFile(config.weights_path, config.num_threads))) {
  const auto& c = net_->config();
  if (c.in_channels != kPatchChannels) {
    throw std::invalid_argument("NetworkMethod: '" + config.weights_path + "' expects " + std::to_string(c.in_channels) +
                                " patch channels, the grid provides " + std::to_string(kPatchChannels));
  }
  length_ = config.use_lstm && c.use_lstm ? c.seq_len : 1;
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
    layout_ = std::make_unique<PatchLayout>(grid.geometry(), config_.patches);
    if (layout_->patchCells() != net_->config().patch_size) {
      const int expected = net_->config().patch_size;
      layout_.reset();
      throw std::invalid_argument("NetworkMethod: the network takes " + std::to_string(expected) +
                                  "-cell patches, patch_size gives " +
                                  std::to_string(static_cast<int>(std::lround(config_.patches.patch_size / grid.resolution()))));
    }
    sequences_ = lineSequences(*layout_, length_);
    predictions_.assign(layout_->size(), 0.0f);
    net_->reserve(layout_->size(), layout_->size());
  }
  auto t0 = Clock::now();
  extractPatches(grid, *layout_, patches_);
  times.add("patches", msSince(t0));

  t0 = Clock::now();
  nn::PatchBatch batch{patches_.data(), layout_->size(), kPatchChannels, layout_->patchCells(), layout_->patchCells()};
  nn::SequenceBatch seq{sequences_.data(), layout_->size(), length_};
  net_->predict(batch, velocity, seq, predictions_.data());
  times.add("inference", msSince(t0));

  t0 = Clock::now();
  patchValidShares(patches_, *layout_, valid_);
  averagePatchPredictions(grid, *layout_, predictions_, config_.lethal_classes, out, &valid_, config_.min_patch_valid);
  times.add("averaging", msSince(t0));
}

}  // namespace trav_costmap
