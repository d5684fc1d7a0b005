// Choosing a traversability method by name, for the layer, the node and the tools.
#pragma once

#include <memory>
#include <string>

#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/costmap/tns.hpp"

namespace trav_costmap {

struct MethodConfig {
  /// "network" (the learned CostNet, the default everywhere: the node, the layer, the tools) or
  /// "tns" (the non-learned baseline, which needs no weights).
  std::string method = "network";
  TnsConfig tns;
  PatchConfig patches;                             ///< network: patch size and stride
  ClassMask lethal_classes = impassableClassesFromTable();
  std::string weights_path;                        ///< network: safetensors weights file
  int num_threads = 2;                             ///< network: inference threads
  bool use_lstm = true;                            ///< network: sequence path (false: last step only)
  float min_patch_valid = 0.5f;                    ///< network: see NetworkMethodConfig
  float sparse_patch_traversability = 0.0f;        ///< network: see NetworkMethodConfig
  bool skip_unseen_patches = true;                 ///< network: see NetworkMethodConfig
};

/// @throw std::invalid_argument naming the method or parameter when it cannot be built (an unknown
///        name, no weights_path or a weights file that does not exist for "network", ...).
std::unique_ptr<TraversabilityMethod> makeMethod(const MethodConfig& config);

}  // namespace trav_costmap
