// Helpers of the nn tests: fixture paths and element-wise comparison with a tolerance.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace trav_costmap::nn::test {

/// Parity tolerance of the fp32 engine against PyTorch's float64 reference [absolute].
// Image layers: <= 33 float32 products summed in a fixed order, |y| <= 21: worst 3.8e-6 (dense0, SSE2
// without FMA; up1 3.6e-6: float32 coordinates); CostNet stages (Eigen) <= 6.6e-7; a wrong tap: O(1).
constexpr float kParityTol = 1e-5f;

inline std::string dataPath(const std::string& name) { return std::string(TRAV_TEST_DATA_DIR) + "/" + name; }

/// Largest |a - b|; fails the test when sizes differ.
inline double maxAbsDiff(const std::vector<float>& a, const std::vector<float>& b, const std::string& what) {
  EXPECT_EQ(a.size(), b.size()) << what;
  if (a.size() != b.size()) return INFINITY;
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = std::fabs(static_cast<double>(a[i]) - b[i]);
    if (!(d <= m)) m = d;  // also catches NaN
  }
  return m;
}

}  // namespace trav_costmap::nn::test
