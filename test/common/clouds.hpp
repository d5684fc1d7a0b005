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

/// A point with any label (also ids outside the table) and an explicit colour (0x00RRGGBB).
inline SemanticPoint point(double x, double y, double z, std::uint32_t label, std::uint32_t rgb) {
  SemanticPoint p = point(x, y, z);
  p.rgba = rgb;
  p.label = label;
  return p;
}

}  // namespace trav_costmap::test
