// Random weights files for tests and benchmarks (library trav_costmap_nn_testing, linked by tests
// and tools only; the engine's loaders only load). The tensors are the ones the network's loader
// reads (CostNet::tensorSpecs, FastScnn::tensorSpecs), drawn by their role.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "trav_costmap/nn/cost_net.hpp"
#include "trav_costmap/nn/fast_scnn.hpp"
#include "trav_costmap/nn/layer.hpp"
#include "trav_costmap/nn/safetensors.hpp"

namespace trav_costmap::nn::synthetic {

/// Random values for `specs`, in their order: weights He-initialised (normal, std sqrt(2 / fan-in)),
/// biases, batch-norm shifts and means normal with std 0.1, batch-norm scales and variances uniform
/// in [0.5, 1.5] (non-trivial folding), Fourier frequencies normal with std `frequency_sigma`.
std::vector<TensorToWrite> randomTensors(const std::vector<TensorSpec>& specs, std::mt19937& rng,
                                         double frequency_sigma);

/// A CostNet weights file image with random weights for `config`; load it with
/// SafetensorsFile::fromBytes. @throw WeightsError when the config is invalid
std::vector<std::uint8_t> randomCostNetWeights(const CostNetConfig& config, std::uint32_t seed);

/// The same for Fast-SCNN. @throw WeightsError when the config is invalid
std::vector<std::uint8_t> randomFastScnnWeights(const FastScnnConfig& config, std::uint32_t seed);

}  // namespace trav_costmap::nn::synthetic
