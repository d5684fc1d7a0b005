// The simulator's configuration for tests: the Husky-like vehicle, no camera (fast, and the tests
// that need images enable it themselves).
#pragma once

#include "trav_costmap/sim/sim_config.hpp"

namespace trav_costmap::test {

inline sim::SimConfig simTestConfig() {
  sim::SimConfig c;
  c.vehicle.urdf = sim::defaultDataDir() + "/urdf/husky_like.urdf";
  c.camera.enabled = false;
  return c;
}

}  // namespace trav_costmap::test
