// Helpers shared by the networks' loaders (CostNet, FastScnn): the config JSON in __metadata__, the
// architecture/version check, finite tensors and the refusal of tensors a network does not use.
// Internal to trav_costmap_nn.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "trav_costmap/nn/layer.hpp"
#include "trav_costmap/nn/tensor_spec.hpp"
#include "trav_costmap/nn/safetensors.hpp"

namespace trav_costmap::nn::detail {

/// The config JSON object; every key must be in `keys`. @throw WeightsError naming `origin`
inline nlohmann::json parseConfig(const std::string& text, const std::string& origin, const std::set<std::string>& keys) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw WeightsError(origin + ": config is not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw WeightsError(origin + ": config is not a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!keys.count(it.key())) throw WeightsError(origin + ": config has unknown key '" + it.key() + "' (newer format?)");
  return j;
}

/// A required config key. @throw WeightsError naming `origin` and the key when absent or mistyped
template <typename T>
T getKey(const nlohmann::json& j, const char* key, const std::string& origin) {
  const auto it = j.find(key);
  if (it == j.end()) throw WeightsError(origin + ": config has no '" + key + "'");
  try {
    return it->get<T>();
  } catch (const std::exception& e) {
    throw WeightsError(origin + ": config '" + key + "' has the wrong type: " + e.what());
  }
}

/// @throw WeightsError naming `origin` unless mean and stdev hold n finite values each and stdev > 0
/// (`n_name` says what n is, e.g. "in_channels")
inline void checkNormalisation(const std::vector<float>& mean, const std::vector<float>& stdev, std::size_t n,
                               const std::string& n_name, const std::string& origin) {
  if (mean.size() != n || stdev.size() != n)
    throw WeightsError(origin + ": config: input_mean and input_std need " + n_name + " values");
  for (float s : stdev)
    if (!(s > 0) || !std::isfinite(s)) throw WeightsError(origin + ": config: input_std values must be positive");
  for (float m : mean)
    if (!std::isfinite(m)) throw WeightsError(origin + ": config: input_mean values must be finite");
}

/// @throw WeightsError unless __metadata__ names `architecture` and `version`
inline void checkArchitecture(const SafetensorsFile& f, const std::string& architecture, int version) {
  const auto& meta = f.metadata();
  const auto arch = meta.find("architecture");
  if (arch == meta.end() || arch->second != architecture)
    throw WeightsError(f.origin() + ": __metadata__ 'architecture' is '" +
                       (arch == meta.end() ? std::string("<none>") : arch->second) + "', not '" + architecture +
                       "' (another network's file?)");
  if (f.metadata("format_version") != std::to_string(version))
    throw WeightsError(f.origin() + ": format_version '" + f.metadata("format_version") + "', this build reads " +
                       std::to_string(version));
}

/// Tensor as floats with its shape checked. @throw WeightsError naming the tensor when a value is not finite
inline std::vector<float> finiteTensor(const SafetensorsFile& f, const std::string& name,
                                       const std::vector<std::int64_t>& shape) {
  std::vector<float> v = f.floats(name, shape);
  for (float x : v)
    if (!std::isfinite(x)) throw WeightsError(f.origin() + ": tensor '" + name + "' holds non-finite values");
  return v;
}

/// For a network's tensorSpecs(): appends `spec` to `specs` and returns a stand-in tensor of ones
/// (the network is built once to list what it reads; ones are valid for every role).
inline std::vector<float> recordSpec(const TensorSpec& spec, std::vector<TensorSpec>& specs) {
  std::size_t n = 1;
  for (auto d : spec.shape) n *= static_cast<std::size_t>(d);
  specs.push_back(spec);
  return std::vector<float>(n, 1.f);
}

/// @throw WeightsError naming the first tensor of `f` not in `used`
inline void refuseUnused(const SafetensorsFile& f, const std::set<std::string>& used, const std::string& network) {
  for (const auto& name : f.names())
    if (!used.count(name))
      throw WeightsError(f.origin() + ": tensor '" + name + "' is not part of " + network + " (another architecture?)");
}

}  // namespace trav_costmap::nn::detail
