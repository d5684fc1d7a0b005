// Small builders of semantic points for the tests.
#pragma once

#include <cstdint>

#include "trav_costmap/core/point_types.hpp"
#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::test {

/// A point of class `cls` with that class's display colour.
inline SemanticPoint point(double x, double y, double z, std::uint8_t cls = semantic::kGround) {
  SemanticPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z);
  p.rgba = packedColor(cls);
  p.label = cls;
  return p;
}

}  // namespace trav_costmap::test
