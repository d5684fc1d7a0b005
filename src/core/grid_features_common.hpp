// Pieces shared by the fast and the reference grid feature implementations, so that both apply the
// same conventions (normal orientation, degenerate windows, class vote). Internal header.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap::detail {

/// Eigenvalues (ascending) of a window covariance below which its normal is undefined: the two
/// smallest cannot be told apart (points on a line, or one point).
inline bool degenerateSpread(const Eigen::Vector3d& ascending_eigenvalues) {
  return ascending_eigenvalues(1) <= 1e-9 * ascending_eigenvalues(2) + 1e-14;
}

/// Orients a unit normal upwards (n_z ≥ 0).
inline Eigen::Vector3d orientUp(const Eigen::Vector3d& n) { return n.z() < 0.0 ? Eigen::Vector3d(-n) : n; }

/// Slope of a unit normal [deg], 0..90.
inline double slopeDegrees(const Eigen::Vector3d& n) {
  const double c = std::min(1.0, std::max(-1.0, n.z()));
  return std::acos(c) * 180.0 / 3.14159265358979323846;
}

/// Majority vote over class counts: most frequent valid id other than 0, ties to the smaller id,
/// 0 when no point has a known class.
inline int majorityClass(const std::uint32_t* counts) {
  int best = 0;
  std::uint32_t best_count = 0;
  for (std::size_t c = 1; c < kNumSemanticClasses; ++c) {
    if (counts[c] > best_count) {
      best_count = counts[c];
      best = static_cast<int>(c);
    }
  }
  return best;
}

/// The colour a point gives its cell's colour layers: the display colour of its class (labels
/// outside the table count as unknown, black), never the cloud's own rgb. Real clouds carry camera
/// colour, which the network never saw; simulated and segmented clouds carry exactly this colour, so
/// for them nothing changes.
inline std::array<double, 3> classColor(std::uint32_t label) {
  const SemanticClass& c = kSemanticClasses[isValidClassId(label) ? label : semantic::kUnknown];
  return {static_cast<double>(c.r), static_cast<double>(c.g), static_cast<double>(c.b)};
}

/// Unpacks PCL's 0x00RRGGBB.
inline std::array<double, 3> unpackRgb(std::uint32_t rgba) {
  return {static_cast<double>((rgba >> 16) & 0xff), static_cast<double>((rgba >> 8) & 0xff),
          static_cast<double>(rgba & 0xff)};
}

}  // namespace trav_costmap::detail
