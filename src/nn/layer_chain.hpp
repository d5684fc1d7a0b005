// LayerChain: a network part written as a list of layers (nn/layer.hpp) run one after another, with
// its buffers planned once per input shape. Internal to trav_costmap_nn.
#pragma once

#include <memory>
#include <vector>

#include "trav_costmap/nn/layer.hpp"

namespace trav_costmap::nn {

/// Step 0 reads the chain's input, step i > 0 reads step i-1's output; a step may add the input of
/// an earlier step (a residual connection). A kept step's output has a buffer of its own and stays
/// readable until the next run() (output()); the outputs of the other steps take turns in two shared
/// buffers, so a chain needs no more memory than its hand-wired form.
class LayerChain {
 public:
  static constexpr int kNoResidual = -1;

  /// Appends `layer`. `keep`: its output stays readable (a stage, another branch's input).
  /// `residual_input_of`: add the input of that step (this one or an earlier one, which must be
  /// step 0, reading the chain's input, or follow a kept step), or kNoResidual.
  /// @throw std::invalid_argument naming the layer when the residual cannot be read or the layer
  ///        takes none
  void add(std::unique_ptr<Layer> layer, bool keep = false, int residual_input_of = kNoResidual);
  /// Index the next add() gets.
  int next() const { return static_cast<int>(steps_.size()); }
  const Layer& layer(int step) const { return *steps_[static_cast<std::size_t>(step)].layer; }

  /// Shape of step `last`'s output (-1: the last step's) for an input of shape `in`.
  /// @throw std::invalid_argument naming the first layer that cannot take its input
  Shape outShape(const Shape& in, int last = -1) const;
  /// Multiply-adds of one run() on `in`. @throw as outShape()
  double macs(const Shape& in) const;

  /// Sizes the buffers for inputs of shape `in` run with `workers` threads (allocates; nothing to do
  /// when both are unchanged). @throw as outShape(), or when a residual's shape differs from its step's output
  void plan(const Shape& in, int workers);
  /// Runs every step on `in` (of plan()'s shape). Allocation-free. Returns the last step's output.
  const float* run(const float* in, ThreadPool* pool);
  /// Output of kept step `step` of the last run() (empty before the first plan()), and its shape.
  const std::vector<float>& output(int step) const;
  Shape outputShape(int step) const { return steps_[static_cast<std::size_t>(step)].out; }

 private:
  struct Step {
    std::unique_ptr<Layer> layer;
    bool keep = false;
    int residual_input_of = kNoResidual;
    Shape in, out;       ///< planned shapes
    std::size_t buffer = 0;  ///< index into buffers_: 0, 1 shared; >= 2 the step's own
  };
  const float* inputOf(int step, const float* chain_input) const;

  std::vector<Step> steps_;
  std::vector<std::vector<float>> buffers_;
  std::vector<float> scratch_;
  Shape planned_;
  int planned_workers_ = 0;
};

}  // namespace trav_costmap::nn
