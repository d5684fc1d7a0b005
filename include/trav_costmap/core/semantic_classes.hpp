// The semantic class table shared by every part of trav_costmap: the simulator labels surfaces with
// these ids, the grid votes on them, the network sees their display colours, the costmap marks the
// impassable ones lethal and the metrics derive ground truth from them.
//
// This header is the single source of truth. training/trav_costmap/semantic_classes.py mirrors it and
// test/python/test_semantic_table.py fails when the two drift apart.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace trav_costmap {

/// Whether a class can be driven over.
enum class Passability : std::uint8_t {
  kNotApplicable,  ///< no surface to drive on (unknown, canopy above the vehicle)
  kPassable,       ///< the vehicle can drive over it
  kImpassable,     ///< a solid obstacle: contact means collision
};

struct SemanticClass {
  std::uint8_t id;
  std::string_view name;
  Passability passability;
  std::uint8_t r, g, b;  ///< display colour, also the "semantic colour" channels of the network input
};

/// Number of classes, ids 0 .. kNumSemanticClasses - 1.
inline constexpr std::size_t kNumSemanticClasses = 11;

// clang-format off
// TABLE-BEGIN (parsed by test/python/test_semantic_table.py: one class per line, keep the layout)
inline constexpr std::array<SemanticClass, kNumSemanticClasses> kSemanticClasses{{
    { 0, "unknown",      Passability::kNotApplicable,   0,   0,   0},
    { 1, "ground",       Passability::kPassable,      139,  90,  43},
    { 2, "trail",        Passability::kPassable,      230, 200, 140},
    { 3, "low_grass",    Passability::kPassable,      130, 210,  60},
    { 4, "high_grass",   Passability::kPassable,       30, 120,  30},
    { 5, "stone",        Passability::kPassable,      175, 175, 175},
    { 6, "rock",         Passability::kImpassable,     90,  90, 110},
    { 7, "bush",         Passability::kImpassable,    160,  30, 160},
    { 8, "trunk",        Passability::kImpassable,    200,  30,  30},
    { 9, "fallen_trunk", Passability::kImpassable,    250, 130,  20},
    {10, "canopy",       Passability::kNotApplicable,  20, 220, 200},
}};
// TABLE-END
// clang-format on

/// Named ids, so code never writes a bare number for a class.
namespace semantic {
inline constexpr std::uint8_t kUnknown = 0;
inline constexpr std::uint8_t kGround = 1;
inline constexpr std::uint8_t kTrail = 2;
inline constexpr std::uint8_t kLowGrass = 3;
inline constexpr std::uint8_t kHighGrass = 4;
inline constexpr std::uint8_t kStone = 5;
inline constexpr std::uint8_t kRock = 6;
inline constexpr std::uint8_t kBush = 7;
inline constexpr std::uint8_t kTrunk = 8;
inline constexpr std::uint8_t kFallenTrunk = 9;
inline constexpr std::uint8_t kCanopy = 10;
}  // namespace semantic

namespace detail {
constexpr bool tableIsConsistent() {
  for (std::size_t i = 0; i < kSemanticClasses.size(); ++i) {
    if (kSemanticClasses[i].id != i) return false;
  }
  return kSemanticClasses[semantic::kRock].name == "rock" &&
         kSemanticClasses[semantic::kCanopy].name == "canopy" &&
         kSemanticClasses[semantic::kFallenTrunk].name == "fallen_trunk";
}
static_assert(tableIsConsistent(), "kSemanticClasses must be indexed by id and match the named ids");
}  // namespace detail

/// True for ids inside the table.
constexpr bool isValidClassId(std::uint32_t id) { return id < kNumSemanticClasses; }

/// The table entry of `id`. @throw std::out_of_range for an id outside the table.
const SemanticClass& semanticClass(std::uint32_t id);

/// Class id by name ("high_grass"), or std::nullopt for an unknown name.
std::optional<std::uint8_t> semanticClassByName(std::string_view name);

/// True for classes that are solid obstacles (rock, bush, trunk, fallen_trunk); false for ids outside
/// the table.
constexpr bool isImpassable(std::uint32_t id) {
  return isValidClassId(id) && kSemanticClasses[id].passability == Passability::kImpassable;
}

/// Ground-truth traversability of a class for evaluation (launch_docs/method.md §2): 1 for passable, 0 for
/// impassable, std::nullopt where the class has no surface to drive on.
std::optional<float> groundTruthTraversability(std::uint32_t id);

/// Packs a class's display colour the way PCL stores `rgb` (0x00RRGGBB).
std::uint32_t packedColor(std::uint32_t id);

/// The class whose display colour is exactly `rgb` (0x00RRGGBB; the alpha byte is ignored), or
/// std::nullopt. Recovers the classes of a segmented cloud that lost its label field; black is
/// "unknown".
std::optional<std::uint8_t> classFromDisplayColor(std::uint32_t rgb);

}  // namespace trav_costmap
