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

/// Calls f(x, y) on a 0.05 m lattice over [-5, 5] m × [-5, 5] m, x outer: 4 points per 0.1 m cell
/// of a grid aligned with the origin.
template <typename F>
void forEachLatticePoint(F&& f) {
  for (double x = -4.975; x < 5.0; x += 0.05)
    for (double y = -4.975; y < 5.0; y += 0.05) f(x, y);
}

}  // namespace trav_costmap::test
