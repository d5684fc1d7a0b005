#include "trav_costmap/core/semantic_classes.hpp"

#include <stdexcept>
#include <string>

namespace trav_costmap {

const SemanticClass& semanticClass(std::uint32_t id) {
  if (!isValidClassId(id)) {
    throw std::out_of_range("semanticClass: class id " + std::to_string(id) +
                            " is outside the table (0.." +
                            std::to_string(kNumSemanticClasses - 1) + ")");
  }
  return kSemanticClasses[id];
}

std::optional<std::uint8_t> semanticClassByName(std::string_view name) {
  for (const auto& c : kSemanticClasses) {
    if (c.name == name) return c.id;
  }
  return std::nullopt;
}

std::optional<float> groundTruthTraversability(std::uint32_t id) {
  if (!isValidClassId(id)) return std::nullopt;
  switch (kSemanticClasses[id].passability) {
    case Passability::kPassable:
      return 1.0f;
    case Passability::kImpassable:
      return 0.0f;
    case Passability::kNotApplicable:
      return std::nullopt;
  }
  return std::nullopt;
}

std::uint32_t packedColor(std::uint32_t id) {
  const auto& c = semanticClass(id);
  return (static_cast<std::uint32_t>(c.r) << 16) | (static_cast<std::uint32_t>(c.g) << 8) | c.b;
}

std::optional<std::uint8_t> classFromDisplayColor(std::uint32_t rgb) {
  for (const auto& c : kSemanticClasses) {
    if (packedColor(c.id) == (rgb & 0x00ffffffu)) return c.id;
  }
  return std::nullopt;
}

}  // namespace trav_costmap
