#include "trav_costmap/costmap/methods.hpp"

#include <filesystem>
#include <stdexcept>

#include "trav_costmap/costmap/network_method.hpp"

namespace trav_costmap {

std::unique_ptr<TraversabilityMethod> makeMethod(const MethodConfig& config) {
  if (config.method == "tns") {
    TnsConfig tns = config.tns;
    tns.lethal_classes = config.lethal_classes;
    return std::make_unique<TnsMethod>(tns);
  }
  if (config.method == "network") {
    if (config.weights_path.empty()) throw std::invalid_argument("method 'network' needs weights_path");
    if (!std::filesystem::exists(config.weights_path))
      throw std::invalid_argument("method 'network': the weights file '" + config.weights_path +
                                  "' does not exist (method 'tns' needs none)");
    NetworkMethodConfig n;
    n.weights_path = config.weights_path;
    n.num_threads = config.num_threads;
    n.use_lstm = config.use_lstm;
    n.patches = config.patches;
    n.lethal_classes = config.lethal_classes;
    if (!(config.min_patch_valid >= 0.0f && config.min_patch_valid <= 1.0f))
      throw std::invalid_argument("min_patch_valid must be in [0, 1], got " + std::to_string(config.min_patch_valid));
    n.min_patch_valid = config.min_patch_valid;
    n.sparse_patch_traversability = config.sparse_patch_traversability;
    n.skip_unseen_patches = config.skip_unseen_patches;
    return std::make_unique<NetworkMethod>(n);
  }
  throw std::invalid_argument("unknown traversability method '" + config.method + "' (available: tns, network)");
}

}  // namespace trav_costmap
