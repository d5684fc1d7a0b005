#include "trav_costmap/core/label_map.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace trav_costmap {
namespace {

// "label map 'rellis3d.yaml' line 12: " (lines counted from 1, as editors do).
std::string where(const std::string& source, const YAML::Mark& mark) {
  std::string s = "label map '" + source + "'";
  if (mark.line >= 0) s += " line " + std::to_string(mark.line + 1);
  return s + ": ";
}

std::string classNames() {
  std::string s;
  for (const auto& c : kSemanticClasses) s += (s.empty() ? "" : ", ") + std::string(c.name);
  return s;
}

// An id written as a plain non-negative integer, or std::nullopt.
std::optional<std::uint32_t> parseId(const std::string& text) {
  if (text.empty() || text.size() > 9 || !std::all_of(text.begin(), text.end(), ::isdigit)) return std::nullopt;
  return static_cast<std::uint32_t>(std::stoul(text));
}

std::string scalarOf(const YAML::Node& node, const std::string& source, const char* what) {
  if (!node.IsScalar()) throw std::invalid_argument(where(source, node.Mark()) + what + " must be a plain value");
  return node.Scalar();
}

std::uint32_t checkedId(const YAML::Node& key, const std::string& source) {
  const std::string text = scalarOf(key, source, "an id");
  const auto id = parseId(text);
  if (!id || *id > LabelMap::kMaxExternalId) {
    throw std::invalid_argument(where(source, key.Mark()) + "'" + text + "' is not an id in 0.." +
                                std::to_string(LabelMap::kMaxExternalId));
  }
  return *id;
}

// The optional `labels` section: external name -> id.
std::map<std::string, std::uint32_t> readLabels(const YAML::Node& labels, const std::string& source) {
  std::map<std::string, std::uint32_t> ids;
  if (!labels) return ids;
  if (!labels.IsMap()) throw std::invalid_argument(where(source, labels.Mark()) + "'labels' must map ids to names");
  for (auto it = labels.begin(); it != labels.end(); ++it) {
    const std::uint32_t id = checkedId(it->first, source);
    const std::string name = scalarOf(it->second, source, "a label name");
    if (!ids.emplace(name, id).second) {
      throw std::invalid_argument(where(source, it->second.Mark()) + "label name '" + name + "' is listed twice");
    }
  }
  return ids;
}

YAML::Node parse(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(where(source, e.mark) + e.msg);
  }
}

}  // namespace

LabelMap LabelMap::fromYamlFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  if (!in || !(text << in.rdbuf())) throw std::invalid_argument("label map '" + path + "': cannot read the file");
  return fromYamlText(text.str(), path);
}

LabelMap LabelMap::fromYamlText(const std::string& text, const std::string& source) {
  const YAML::Node root = parse(text, source);
  if (!root.IsMap()) throw std::invalid_argument("label map '" + source + "': expected a mapping with a 'map' section");
  const YAML::Node map = root["map"];
  if (!map || !map.IsMap()) {
    throw std::invalid_argument("label map '" + source + "': no 'map' section (external id or name -> class name)");
  }
  const auto ids = readLabels(root["labels"], source);
  LabelMap out;
  out.name_ = root["name"] && root["name"].IsScalar() ? root["name"].Scalar() : source;
  for (const auto& [name, id] : ids) out.label_names_[id] = name;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = scalarOf(it->first, source, "a key");
    std::uint32_t id;
    if (const auto named = ids.find(key); named != ids.end()) {
      id = named->second;
    } else if (parseId(key)) {
      id = checkedId(it->first, source);
    } else {
      throw std::invalid_argument(where(source, it->first.Mark()) + "key '" + key +
                                  "' is neither an id nor a name listed under 'labels'");
    }
    const std::string target = scalarOf(it->second, source, "a class name");
    const auto cls = semanticClassByName(target);
    if (!cls) {
      throw std::invalid_argument(where(source, it->second.Mark()) + "key '" + key + "' maps to '" + target +
                                  "', which is not a class (" + classNames() + ")");
    }
    if (out.table_.size() <= id) out.table_.resize(id + 1, -1);
    if (out.table_[id] >= 0) {
      throw std::invalid_argument(where(source, it->first.Mark()) + "key '" + key + "': id " + std::to_string(id) +
                                  " is mapped twice");
    }
    out.table_[id] = *cls;
    ++out.mapped_;
  }
  return out;
}

std::optional<std::uint8_t> LabelMap::find(std::uint32_t external_id) const {
  if (external_id >= table_.size() || table_[external_id] < 0) return std::nullopt;
  return static_cast<std::uint8_t>(table_[external_id]);
}

LabelMapStats LabelMap::apply(SemanticCloud& cloud) const {
  LabelMapStats stats;
  stats.points = cloud.size();
  for (auto& p : cloud) {
    const auto cls = find(p.label);
    if (cls) {
      p.label = *cls;
      continue;
    }
    ++stats.unmapped;
    auto& seen = stats.unmapped_ids;
    const auto at = std::lower_bound(seen.begin(), seen.end(), p.label);
    if ((at == seen.end() || *at != p.label) && seen.size() < 16) seen.insert(at, p.label);
    p.label = semantic::kUnknown;
  }
  return stats;
}

}  // namespace trav_costmap
