// LabelMap: a remapping from an external label set (RELLIS-3D's, RUGD's, your segmentation
// network's) onto this project's class table (semantic_classes.hpp), read from YAML. ROS-free.
//
// File format (config/label_maps/*.yaml are complete examples):
//
//   name: rellis3d                 # optional, shown in messages
//   labels:                        # optional: the external ids and their names
//     0: void
//     1: dirt
//   map:                           # required: external id or name -> class name of the table
//     void: unknown
//     1: ground
//
// A `map` key is an integer id (0 .. 65535) or a name listed under `labels`. Every target must be a
// class name of the table ("ground", "rock", ...). An external id that no key maps is "unmapped": it
// becomes class 0 (unknown) and apply() counts it, so a forgotten class never passes silently as a
// known one. Errors name the file, the line and the key.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "trav_costmap/core/point_types.hpp"

namespace trav_costmap {

/// What LabelMap::apply did to one cloud.
struct LabelMapStats {
  std::size_t points = 0;                    ///< points visited
  std::size_t unmapped = 0;                  ///< points whose external id no key maps (now unknown)
  std::vector<std::uint32_t> unmapped_ids;   ///< the distinct unmapped ids, ascending, at most 16
};

class LabelMap {
 public:
  /// Largest external id a key may name.
  static constexpr std::uint32_t kMaxExternalId = 65535;

  /// Reads a mapping file. @throw std::invalid_argument naming the file, and the line and key where
  ///        one is at fault: unreadable file, YAML syntax, no `map`, a key that is neither an id nor
  ///        a name under `labels`, a target that is not a class name, an id mapped twice.
  static LabelMap fromYamlFile(const std::string& path);
  /// The same from YAML text; `source` names it in messages.
  static LabelMap fromYamlText(const std::string& text, const std::string& source = "<label map>");

  /// The class of an external id, or std::nullopt when no key maps it.
  std::optional<std::uint8_t> find(std::uint32_t external_id) const;
  /// The class of an external id; class 0 (unknown) when unmapped.
  std::uint8_t classOf(std::uint32_t external_id) const { return find(external_id).value_or(semantic::kUnknown); }

  /// Replaces every point's label (an external id) by its class; unmapped ids become unknown.
  LabelMapStats apply(SemanticCloud& cloud) const;

  /// Number of mapped external ids.
  std::size_t size() const { return mapped_; }
  /// The `name` of the file (or its path when it has none).
  const std::string& name() const { return name_; }
  /// The name the `labels` section gives an external id ("" when it lists none).
  std::string labelName(std::uint32_t external_id) const {
    const auto it = label_names_.find(external_id);
    return it == label_names_.end() ? std::string() : it->second;
  }

 private:
  std::string name_;
  std::map<std::uint32_t, std::string> label_names_;  // the `labels` section, id -> name
  std::vector<std::int16_t> table_;  // class id per external id, -1 unmapped
  std::size_t mapped_ = 0;
};

}  // namespace trav_costmap
