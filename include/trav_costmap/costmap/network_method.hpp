// The learned method: the local grid's 1 m patches every 0.2 m through CostNet, batched, and the
// mean over the patches covering each cell (launch_docs/method.md §5, §8).
//
// The LSTM's sequence at inference: the network was trained on T patches met one after another
// while driving. For each patch p, the sequence is the T patches on the straight line from the
// robot (the grid centre) towards p, one patch stride apart, ending at p (oldest first: nearest the
// robot first), each snapped to the nearest patch of the layout; for patches closer to the robot
// than T − 1 strides the first steps repeat the patch at the robot rather than pass behind it. CNN features are computed once per
// patch and shared by every sequence that uses it. With use_lstm = false every sequence is p alone.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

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
};

class NetworkMethod : public TraversabilityMethod {
 public:
  /// Loads the weights. @throw nn::WeightsError naming the file and tensor; std::invalid_argument
  ///        when the network's patch shape does not match the patch configuration.
  explicit NetworkMethod(const NetworkMethodConfig& config);
  std::string name() const override { return "network"; }
  void predict(const LocalGrid& grid, const Velocity& velocity, TraversabilityGrid& out, StageTimes& times) override;

  const nn::CostNet& net() const { return *net_; }
  /// The sequences used for `layout` (count × length indices), exposed for tests.
  static std::vector<std::int32_t> lineSequences(const PatchLayout& layout, int length);

 private:
  NetworkMethodConfig config_;
  std::unique_ptr<nn::CostNet> net_;
  std::unique_ptr<PatchLayout> layout_;  // built for the first grid's geometry
  std::vector<std::int32_t> sequences_;
  int length_ = 1;
  std::vector<float> patches_, predictions_, valid_;
};

}  // namespace trav_costmap
