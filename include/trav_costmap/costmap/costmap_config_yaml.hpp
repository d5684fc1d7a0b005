// The one reader of CostmapConfig on a yaml-cpp tree, and its typed readers of single values: what
// the ROS adapter calls with its parameter namespace turned into YAML (costmap_config.hpp names no
// yaml-cpp type, so a consumer of the library need not find yaml-cpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "trav_costmap/costmap/costmap_config.hpp"

namespace trav_costmap {

/// Reads every pipeline key of `root` (a YAML map, or null for none) over `defaults`.
/// `caller_keys` are top-level keys the caller reads itself (the layer's `enabled`, its sources):
/// they are left alone; any other key that is not a pipeline key is refused.
/// @throw std::invalid_argument naming the key: an unknown key (with the nearest known one), a
///        value of the wrong type (a string where a list of class names belongs, a number written
///        as a string, 1.5 where an integer belongs, ...), an invalid value (negative sizes, a patch
///        that is not a whole number of cells, an unknown class or method, ...), a label map that
///        cannot be read.
CostmapConfig readCostmapConfig(const YAML::Node& root, const ConfigOrigin& origin, CostmapConfig defaults,
                                const std::vector<std::string>& caller_keys = {});

namespace config {

/// YAML tags the ROS adapter gives the scalars it converts from the parameter server, so that a
/// string "3" stays a string and 3 stays an integer (a plain YAML scalar is typed by its text).
inline const std::string kStringTag = "tag:yaml.org,2002:str";
inline const std::string kIntTag = "tag:yaml.org,2002:int";
inline const std::string kFloatTag = "tag:yaml.org,2002:float";
inline const std::string kBoolTag = "tag:yaml.org,2002:bool";

/// One value under `key` ("a/b" descends into maps): empty when it is not set.
/// @throw std::invalid_argument naming origin.name(key), the type expected and the type found.
std::optional<bool> readBool(const YAML::Node& root, const std::string& key, const ConfigOrigin& origin);
std::optional<int> readInt(const YAML::Node& root, const std::string& key, const ConfigOrigin& origin);
std::optional<double> readDouble(const YAML::Node& root, const std::string& key, const ConfigOrigin& origin);
std::optional<std::string> readString(const YAML::Node& root, const std::string& key, const ConfigOrigin& origin);
std::optional<std::vector<std::string>> readStringList(const YAML::Node& root, const std::string& key,
                                                       const ConfigOrigin& origin);

}  // namespace config
}  // namespace trav_costmap
