// Traversability ⇄ costmap values: the one place that defines how a traversability t ∈ [0, 1]
// (1 = easy) becomes a costmap_2d cost or an OccupancyGrid value (launch_docs/method.md §9). ROS-free: the
// costmap_2d constants are restated here and checked against costmap_2d's own in the layer's build.
#pragma once

#include <cmath>
#include <cstdint>

namespace trav_costmap::cost {

inline constexpr std::uint8_t kFreeSpace = 0;          // costmap_2d::FREE_SPACE
inline constexpr std::uint8_t kMaxNonLethal = 252;     // highest cost a traversable cell gets
inline constexpr std::uint8_t kInscribed = 253;        // costmap_2d::INSCRIBED_INFLATED_OBSTACLE
inline constexpr std::uint8_t kLethal = 254;           // costmap_2d::LETHAL_OBSTACLE
inline constexpr std::uint8_t kNoInformation = 255;    // costmap_2d::NO_INFORMATION
inline constexpr std::int8_t kOccupancyUnknown = -1;   // nav_msgs/OccupancyGrid unknown

/// What one cell holds before conversion.
enum class CellState : std::uint8_t { kUnknown, kTraversable, kLethal };

constexpr float clampUnit(float t) { return t >= 1.0f ? 1.0f : (t <= 0.0f ? 0.0f : t); }

/// Traversability → costmap_2d cost: round((1 − t)·252) for a traversable cell, with t clamped to
/// [0, 1] and lethal when the clamped t is below lethal_threshold (0 disables that); 254 for a lethal
/// cell; 255 for an unknown one. A NaN t counts as unknown.
constexpr std::uint8_t toCostmapCost(CellState state, float t, float lethal_threshold = 0.0f) {
  if (state == CellState::kUnknown || !(t == t)) return kNoInformation;
  if (state == CellState::kLethal || clampUnit(t) < lethal_threshold) return kLethal;
  return static_cast<std::uint8_t>((1.0f - clampUnit(t)) * kMaxNonLethal + 0.5f);
}

/// Traversability → nav_msgs/OccupancyGrid value: round((1 − t)·100), lethal 100, unknown −1
/// (same clamping and threshold as toCostmapCost).
constexpr std::int8_t toOccupancy(CellState state, float t, float lethal_threshold = 0.0f) {
  if (state == CellState::kUnknown || !(t == t)) return kOccupancyUnknown;
  if (state == CellState::kLethal || clampUnit(t) < lethal_threshold) return 100;
  return static_cast<std::int8_t>((1.0f - clampUnit(t)) * 100.0f + 0.5f);
}

/// costmap_2d cost → traversability, the inverse of toCostmapCost on 0..252 (NaN for 253..255).
constexpr float fromCostmapCost(std::uint8_t cost) {
  return cost <= kMaxNonLethal ? 1.0f - static_cast<float>(cost) / kMaxNonLethal
                               : (cost == kNoInformation ? __builtin_nanf("") : 0.0f);
}

// The table's corners, checked when this header compiles.
static_assert(toCostmapCost(CellState::kTraversable, 1.0f) == kFreeSpace);
static_assert(toCostmapCost(CellState::kTraversable, 0.0f) == kMaxNonLethal);
static_assert(toCostmapCost(CellState::kTraversable, 0.5f) == 126);
static_assert(toCostmapCost(CellState::kTraversable, 2.0f) == kFreeSpace);
static_assert(toCostmapCost(CellState::kTraversable, -1.0f) == kMaxNonLethal);
static_assert(toCostmapCost(CellState::kLethal, 1.0f) == kLethal);
static_assert(toCostmapCost(CellState::kUnknown, 1.0f) == kNoInformation);
static_assert(toCostmapCost(CellState::kTraversable, 0.1f, 0.2f) == kLethal);
static_assert(toOccupancy(CellState::kTraversable, 0.25f) == 75);
static_assert(toOccupancy(CellState::kUnknown, 0.25f) == kOccupancyUnknown);

}  // namespace trav_costmap::cost
