// A traversability method for the costmap tests: t = 0.9 on every known cell, what a method that
// misses every obstacle says; with `class_rule`, cells of an impassable majority class are lethal.
#pragma once

#include <cstdint>
#include <string>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/costmap/methods.hpp"

namespace trav_costmap::test {

class ConstantMethod : public TraversabilityMethod {
 public:
  explicit ConstantMethod(bool class_rule = false) : class_rule_(class_rule) {}
  std::string name() const override { return "constant"; }
  void predict(const LocalGrid& grid, const Velocity&, TraversabilityGrid& out, StageTimes&) override {
    out = TraversabilityGrid(grid.geometry());
    for (std::size_t i = 0; i < grid.numCells(); ++i) {
      if (!(grid.layer(GridLayer::kCount)[i] > 0)) continue;
      if (class_rule_ && isImpassable(std::uint32_t(grid.layer(GridLayer::kSemantic)[i]))) out.setLethal(i);
      else out.set(i, 0.9f);
    }
  }

 private:
  bool class_rule_;
};

}  // namespace trav_costmap::test
