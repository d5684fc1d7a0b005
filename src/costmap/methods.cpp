#include "trav_costmap/costmap/methods.hpp"

#include <stdexcept>

namespace trav_costmap {

std::unique_ptr<TraversabilityMethod> makeMethod(const MethodConfig& config) {
  if (config.method == "tns") {
    TnsConfig tns = config.tns;
    tns.lethal_classes = config.lethal_classes;
    return std::make_unique<TnsMethod>(tns);
  }
  throw std::invalid_argument("unknown traversability method '" + config.method + "' (available: tns)");
}

}  // namespace trav_costmap
