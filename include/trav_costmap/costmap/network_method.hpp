// The learned method: the local grid's 1 m patches every 0.2 m through CostNet, batched, and the
// mean over the patches covering each cell (launch_docs/method.md §5, §8).
//
// The LSTM's sequence at inference: the network was trained on T patches met one after another
// while driving. For each patch p, the sequence is the T patches on the straight line from the
// robot (the grid centre) towards p, one patch stride apart, ending at p (oldest first: nearest the
// robot first), each snapped to the nearest patch of the layout; for patches closer to the robot
// than T − 1 strides the first steps repeat the patch at the robot rather than pass behind it. CNN features are computed once per
// patch and shared by every sequence that uses it. With use_lstm = false every sequence is p alone.
//
// Only what the costmap reads is computed: the averaging reads the predictions of patches that
// cover at least one known cell, so only those sequences run, and a patch with no known cell is
// all zeros (every channel, the valid mask included), so every such patch in a sequence shares the
// CNN features of one of them. Under a camera that sees the front of the grid this is about a
// third of the frame's patches; a 360° lidar sees them all. The result is the full batch's, up to
// float rounding in the batched products (skip_unseen_patches = false runs every patch: the
// reference for tests and the benchmark's anchor).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "trav_costmap/costmap/output_calibration.hpp"
#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/nn/cost_net.hpp"

namespace trav_costmap {

struct NetworkMethodConfig {
  std::string weights_path;
  int num_threads = 2;
  bool use_lstm = true;  ///< false: sequences of length 1 (the network must have been trained so, or
                         ///< have an LSTM that then sees one step)
  PatchConfig patches;
  ClassMask lethal_classes = impassableClassesFromTable();
  /// Cells average only patches with at least this share of known cells where they have any (the
  /// data set's min_patch_valid: the network never saw emptier patches); 0 averages every patch.
  float min_patch_valid = 0.5f;
  /// t of a known cell that only patches below min_patch_valid cover, in [0, 1]; negative: the mean
  /// of those patches. The network's predictions there are outside its training data; such cells lie
  /// at the edges of what the sensor sees, among them the rims of obstacles with the ground behind
  /// them hidden (launch_docs/method.md §8); 0 treats them as the hardest terrain.
  float sparse_patch_traversability = 0.0f;
  /// Run the network only on the patches the costmap reads (see the top of this file); false runs
  /// every patch of the layout, with the same costmap up to float rounding.
  bool skip_unseen_patches = true;
  /// Turn the network's output into the calibrated t of the weights' metadata
  /// (costmap/output_calibration.hpp) before the averaging. Weights without a calibration are used
  /// as they are, either way (say so: NetworkMethod::calibration() is then null).
  bool use_calibration = true;
};

/// The part of a frame's patch batch that the costmap reads (see the top of this file).
struct PatchSubset {
  std::vector<std::int32_t> patches;    ///< layout index of each patch to run, in run order
  std::vector<std::int32_t> sequences;  ///< outputs.size() × length indices into `patches`
  std::vector<std::int32_t> outputs;    ///< layout index each sequence predicts
  std::vector<std::int32_t> slot;       ///< scratch: layout index -> index into `patches`, or -1
};

/// Selects the outputs with a valid share above 0 and the patches their sequences need, one
/// shared patch standing for every patch with no known cell. `sequences` holds valid.size() ×
/// length layout indices (NetworkMethod::lineSequences). @throw std::invalid_argument on sizes that
/// do not match.
void selectSeenPatches(const std::vector<float>& valid, const std::vector<std::int32_t>& sequences, int length,
                       PatchSubset& out);

class NetworkMethod : public TraversabilityMethod {
 public:
  /// Loads the weights. @throw nn::WeightsError naming the file and tensor; std::invalid_argument
  ///        when the network's patch shape does not match the patch configuration.
  explicit NetworkMethod(const NetworkMethodConfig& config);
  std::string name() const override { return "network"; }
  void predict(const LocalGrid& grid, const Velocity& velocity, TraversabilityGrid& out, StageTimes& times) override;
  /// @throw std::invalid_argument when patch_size on this grid's resolution gives another number of
  ///        cells than the weights' patches have.
  void checkGeometry(const GridGeometry& geometry) const override;

  const nn::CostNet& net() const { return *net_; }
  /// The calibration applied to the network's output, or null (none in the file, or not used).
  const OutputCalibration* calibration() const { return calibration_ ? &*calibration_ : nullptr; }
  /// The sequences used for `layout` (count × length indices), exposed for tests.
  static std::vector<std::int32_t> lineSequences(const PatchLayout& layout, int length);
  /// Patches the last predict() ran through the network (the layout's size without skipping).
  std::size_t patchesRun() const { return patches_run_; }

 private:
  NetworkMethodConfig config_;
  std::unique_ptr<nn::CostNet> net_;
  std::unique_ptr<PatchLayout> layout_;  // built for the first grid's geometry
  std::vector<std::int32_t> sequences_;
  int length_ = 1;
  std::vector<float> patches_, predictions_, valid_;
  PatchSubset subset_;
  std::vector<float> subset_patches_, subset_predictions_;
  std::size_t patches_run_ = 0;
  std::optional<OutputCalibration> calibration_;

  void runAll(const Velocity& velocity);
  void runSeen(const Velocity& velocity);
};

}  // namespace trav_costmap
