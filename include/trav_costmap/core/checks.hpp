// Checks of configuration values, with the error message every part uses: it names the value.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace trav_costmap {

/// @throw std::invalid_argument "<what> must be a positive finite number, got <v>" otherwise.
inline void requirePositive(double v, const std::string& what) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(what + " must be a positive finite number, got " + std::to_string(v));
  }
}

}  // namespace trav_costmap
