// The tensors a network reads from its weights file, by name, shape and role: what
// CostNet::tensorSpecs and FastScnn::tensorSpecs list, so that tests and tools can write a weights
// file of the right layout (nn/testing/random_weights.hpp) without running the network.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace trav_costmap::nn {

/// What a weights tensor is for: how tests and tools draw random values for it
/// (nn/testing/random_weights.hpp), nothing else.
enum class TensorRole {
  Weight,       ///< convolution, linear or LSTM weight matrix (He initialisation)
  Bias,         ///< additive bias
  NormScale,    ///< batch norm gamma
  NormShift,    ///< batch norm beta
  NormMean,     ///< batch norm running mean
  NormVariance, ///< batch norm running variance (> 0)
  Frequencies,  ///< Fourier feature frequencies (CostNet's fourier_b)
};

/// One tensor a network reads from its weights file: name, shape and role.
struct TensorSpec {
  std::string name;
  std::vector<std::int64_t> shape;
  TensorRole role = TensorRole::Weight;
};

}  // namespace trav_costmap::nn
