// Random weights files for tests and benchmarks (random_weights.hpp).
#include "random_weights.hpp"

#include <cmath>
#include <string>

namespace trav_costmap::nn::synthetic {

std::vector<TensorToWrite> randomTensors(const std::vector<TensorSpec>& specs, std::mt19937& rng,
                                         double frequency_sigma) {
  std::vector<TensorToWrite> tensors;
  for (const TensorSpec& spec : specs) {
    std::size_t n = 1;
    for (auto d : spec.shape) n *= static_cast<std::size_t>(d);
    const std::size_t fan_in = spec.shape.size() > 1 ? n / static_cast<std::size_t>(spec.shape[0]) : 1;
    const float he_std = std::sqrt(2.0f / static_cast<float>(fan_in));
    std::vector<float> v(n);
    std::normal_distribution<float> normal(0.f, 1.f);
    std::uniform_real_distribution<float> uniform(0.5f, 1.5f);
    for (auto& x : v) {
      switch (spec.role) {
        case TensorRole::Weight: x = normal(rng) * he_std; break;
        case TensorRole::NormScale:
        case TensorRole::NormVariance: x = uniform(rng); break;
        case TensorRole::Bias:
        case TensorRole::NormShift:
        case TensorRole::NormMean: x = 0.1f * normal(rng); break;
        case TensorRole::Frequencies: x = normal(rng) * static_cast<float>(frequency_sigma); break;
      }
    }
    tensors.push_back({spec.name, spec.shape, std::move(v), {}, DType::F32});
  }
  return tensors;
}

std::vector<std::uint8_t> randomCostNetWeights(const CostNetConfig& config, std::uint32_t seed) {
  const std::vector<TensorSpec> specs = CostNet::tensorSpecs(config);  // validates the config
  std::mt19937 rng(seed);
  return writeSafetensors(randomTensors(specs, rng, config.fourier_sigma),
                          {{"architecture", CostNet::kArchitecture},
                           {"format_version", std::to_string(CostNet::kFormatVersion)},
                           {"config", config.toJson()}});
}

std::vector<std::uint8_t> randomFastScnnWeights(const FastScnnConfig& config, std::uint32_t seed) {
  const std::vector<TensorSpec> specs = FastScnn::tensorSpecs(config);  // validates the config
  std::mt19937 rng(seed);
  return writeSafetensors(randomTensors(specs, rng, 0.0),
                          {{"architecture", FastScnn::kArchitecture},
                           {"format_version", std::to_string(FastScnn::kFormatVersion)},
                           {"config", config.toJson()}});
}

}  // namespace trav_costmap::nn::synthetic
