#include "trav_costmap/costmap/costmap_config_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <regex>
#include <stdexcept>

#include "trav_costmap/costmap/patches.hpp"

namespace trav_costmap {
namespace config {
namespace {

enum class Kind { kNull, kBool, kInt, kFloat, kString, kList, kMap };

bool isBoolText(const std::string& s) {
  static const std::regex kBool("true|True|TRUE|false|False|FALSE|yes|Yes|YES|no|No|NO|on|On|ON|off|Off|OFF");
  return std::regex_match(s, kBool);
}

bool boolValue(const std::string& s) { return s[0] == 't' || s[0] == 'T' || s[0] == 'y' || s[0] == 'Y' || s == "on" || s == "On" || s == "ON"; }

// A scalar's type: the tag the ROS adapter gave it, else (a plain scalar of a file) its text, the
// way rosparam's YAML reads it. A quoted scalar ("3") is a string.
Kind kindOf(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return Kind::kNull;
  if (n.IsSequence()) return Kind::kList;
  if (n.IsMap()) return Kind::kMap;
  const std::string& tag = n.Tag();
  if (tag == kStringTag || tag == "!") return Kind::kString;
  if (tag == kBoolTag) return Kind::kBool;
  if (tag == kIntTag) return Kind::kInt;
  if (tag == kFloatTag) return Kind::kFloat;
  static const std::regex kInt("[-+]?[0-9]+");
  static const std::regex kFloat(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?|[-+]?\.(inf|Inf|INF)|\.(nan|NaN|NAN))");
  const std::string& s = n.Scalar();
  if (isBoolText(s)) return Kind::kBool;
  if (std::regex_match(s, kInt)) return Kind::kInt;
  if (std::regex_match(s, kFloat)) return Kind::kFloat;
  return Kind::kString;
}

const char* kindName(Kind k) {
  switch (k) {
    case Kind::kNull: return "nothing (null)";
    case Kind::kBool: return "a boolean";
    case Kind::kInt: return "an integer";
    case Kind::kFloat: return "a floating-point number";
    case Kind::kString: return "a string";
    case Kind::kList: return "a list";
    case Kind::kMap: return "a dictionary";
  }
  return "a value of another type";
}

double floatValue(const std::string& s) {
  if (s.find("inf") != std::string::npos || s.find("Inf") != std::string::npos || s.find("INF") != std::string::npos)
    return s[0] == '-' ? -INFINITY : INFINITY;
  if (s.find("nan") != std::string::npos || s.find("NaN") != std::string::npos || s.find("NAN") != std::string::npos)
    return NAN;
  return std::stod(s);
}

[[noreturn]] void wrongType(const YAML::Node& n, const std::string& key, const ConfigOrigin& origin,
                            const char* expected) {
  const Kind k = kindOf(n);
  std::string shown;
  if (k != Kind::kList && k != Kind::kMap && k != Kind::kNull) shown = " (" + n.Scalar().substr(0, 40) + ")";
  throw std::invalid_argument(origin.context + "parameter " + origin.name(key) + " must be " + expected + ", got " +
                              kindName(k) + shown);
}

// The node under "a/b/c", or an undefined node; never inserts (yaml-cpp's non-const [] would).
YAML::Node find(const YAML::Node& node, const std::string& key) {
  const auto slash = key.find('/');
  if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& const_node = node;
  const YAML::Node child = const_node[key.substr(0, slash)];
  if (slash == std::string::npos || !child.IsDefined()) return child;
  return find(child, key.substr(slash + 1));
}

}  // namespace

std::optional<bool> readBool(const YAML::Node& root, const std::string& key, const ConfigOrigin& origin) {
  const YAML::Node n = find(root, key);
  if (!n.IsDefined()) return std::nullopt;
  if (kindOf(n) != Kind::kBool) wrongType(n, key, origin, "true or false");
  return boolValue(n.Scalar());
}

namespace {

// The number under `key` (an integer or a real number), or empty; `expected` names the type in
// the refusal.
std::optional<double> number(const YAML::Node& root, const std::string& key, const ConfigOrigin& origin,
                             const char* expected) {
  const YAML::Node n = find(root, key);
  if (!n.IsDefined()) return std::nullopt;
  const Kind k = kindOf(n);
  if (k != Kind::kInt && k != Kind::kFloat) wrongType(n, key, origin, expected);
  return floatValue(n.Scalar());
}

}  // namespace

std::optional<double> readDouble(const YAML::Node& root, const std::string& key, const ConfigOrigin& origin) {
  return number(root, key, origin, "a number");
}

// An integer, or a real number only when it is whole (roscpp would round 1.5 to 2 silently).
std::optional<int> readInt(const YAML::Node& root, const std::string& key, const ConfigOrigin& origin) {
  const std::optional<double> d = number(root, key, origin, "an integer");
  if (!d) return std::nullopt;
  if (!(std::floor(*d) == *d && std::abs(*d) < 2e9)) wrongType(find(root, key), key, origin, "an integer");
  return static_cast<int>(*d);
}

std::optional<std::string> readString(const YAML::Node& root, const std::string& key, const ConfigOrigin& origin) {
  const YAML::Node n = find(root, key);
  if (!n.IsDefined()) return std::nullopt;
  if (kindOf(n) != Kind::kString) wrongType(n, key, origin, "a string");
  return n.Scalar();
}

std::optional<std::vector<std::string>> readStringList(const YAML::Node& root, const std::string& key,
                                                       const ConfigOrigin& origin) {
  const YAML::Node n = find(root, key);
  if (!n.IsDefined()) return std::nullopt;
  if (kindOf(n) != Kind::kList) wrongType(n, key, origin, "a list of strings");
  std::vector<std::string> out;
  for (const YAML::Node& item : n) {
    if (kindOf(item) != Kind::kString) wrongType(n, key, origin, "a list of strings");
    out.push_back(item.Scalar());
  }
  return out;
}

}  // namespace config

namespace {

const std::vector<std::string> kGroups = {"octomap", "tns", "safety_net"};

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

[[noreturn]] void unknownKey(const std::string& key, const ConfigOrigin& origin) {
  std::string nearest;
  std::size_t best = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const std::string& known : costmapConfigKeys()) {
    const std::size_t d = editDistance(key, known);
    if (d < best) best = d, nearest = known;
  }
  throw std::invalid_argument(origin.context + "unknown parameter " + origin.name(key) + ": not a key of the pipeline" +
                              (nearest.empty() ? "" : " (did you mean " + nearest + "?)") +
                              "; launch_docs/ros.md lists them");
}

// Refuses every key that is neither the pipeline's nor the caller's.
void checkKeys(const YAML::Node& root, const ConfigOrigin& origin, const std::vector<std::string>& caller_keys) {
  const std::vector<std::string>& known = costmapConfigKeys();
  auto isKnown = [&known](const std::string& k) { return std::find(known.begin(), known.end(), k) != known.end(); };
  for (const auto& item : root) {
    const std::string key = item.first.Scalar();
    if (std::find(caller_keys.begin(), caller_keys.end(), key) != caller_keys.end()) continue;
    if (std::find(kGroups.begin(), kGroups.end(), key) == kGroups.end()) {
      if (!isKnown(key)) unknownKey(key, origin);
      continue;
    }
    if (item.second.IsNull()) continue;  // a group whose keys are all commented out
    if (!item.second.IsMap()) config::wrongType(item.second, key, origin, "a dictionary");
    for (const auto& sub : item.second) {
      if (!isKnown(key + "/" + sub.first.Scalar())) unknownKey(key + "/" + sub.first.Scalar(), origin);
    }
  }
}

// Reads the keys of one kind into the config; every range check names the key as the user wrote it.
class Reader {
 public:
  Reader(const YAML::Node& root, const ConfigOrigin& origin) : root_(root), origin_(origin) {}

  // One overload per type: a value that is set replaces `value`.
  void get(const std::string& key, double& value) const {
    if (auto v = config::readDouble(root_, key, origin_)) value = *v;
  }
  void get(const std::string& key, float& value) const {
    if (auto v = config::readDouble(root_, key, origin_)) value = static_cast<float>(*v);
  }
  void get(const std::string& key, int& value) const {
    if (auto v = config::readInt(root_, key, origin_)) value = *v;
  }
  void get(const std::string& key, bool& value) const {
    if (auto v = config::readBool(root_, key, origin_)) value = *v;
  }
  void get(const std::string& key, std::string& value) const {
    if (auto v = config::readString(root_, key, origin_)) value = *v;
  }
  /// As get, and value > 0 (finite).
  void positive(const std::string& key, double& value) const {
    get(key, value);
    if (!(value > 0.0) || !std::isfinite(value)) fail(key, "must be > 0, got " + std::to_string(value));
  }
  void classes(const std::string& key, ClassMask& mask) const {
    const auto names = config::readStringList(root_, key, origin_);
    if (!names) return;
    try {
      mask = classMaskFromNames(*names);
    } catch (const std::invalid_argument& e) {
      explain(key, e.what());
    }
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(origin_.context + "parameter " + origin_.name(key) + " " + what);
  }
  /// "parameter NAME: why".
  [[noreturn]] void explain(const std::string& key, const std::string& why) const {
    throw std::invalid_argument(origin_.context + "parameter " + origin_.name(key) + ": " + why);
  }
  /// Runs a group's validate(), its message prefixed with the group's name.
  template <typename F>
  void validate(const std::string& group, F&& check) const {
    try {
      check();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(origin_.context + "parameters " + origin_.name(group) + ": " + e.what());
    }
  }

 private:
  const YAML::Node& root_;
  const ConfigOrigin& origin_;
};

void readInterface(const Reader& r, CostmapConfig& c) {
  r.get("cloud_topic", c.cloud_topic);
  r.get("odom_topic", c.odom_topic);
  r.get("robot_frame", c.robot_frame);
  r.get("odom_frame", c.odom_frame);
  r.positive("transform_tolerance", c.transform_tolerance);
  int max_points = static_cast<int>(std::min<std::size_t>(c.max_points, 2000000000));
  r.get("max_points", max_points);
  if (max_points < 1) r.fail("max_points", "must be >= 1");
  c.max_points = static_cast<std::size_t>(max_points);
  r.get("lethal_threshold", c.lethal_threshold);
  if (!(c.lethal_threshold >= 0.0f && c.lethal_threshold <= 1.0f)) r.fail("lethal_threshold", "must be in [0, 1]");
  r.get("expected_update_rate", c.expected_update_rate);
  if (!(c.expected_update_rate >= 0.0)) r.fail("expected_update_rate", "must be >= 0 [s]");
  r.get("cruise_speed", c.cruise_speed);
  if (!std::isfinite(c.cruise_speed) || c.cruise_speed > 5.0) {
    r.fail("cruise_speed", "must be a speed up to 5 m/s (negative: the odometry's), got " + std::to_string(c.cruise_speed));
  }
}

void readLabelMap(const YAML::Node& root, const ConfigOrigin& origin, const Reader& r, CostmapConfig& c) {
  const auto path = config::readString(root, "label_map", origin);
  if (!path || path->empty()) return;
  try {
    c.label_map = std::make_shared<const LabelMap>(LabelMap::fromYamlFile(*path));
  } catch (const std::invalid_argument& e) {
    r.explain("label_map", e.what());
  }
}

void readGrid(const Reader& r, PipelineConfig& p) {
  double size = p.geometry.size_x, resolution = p.geometry.resolution;
  r.positive("map_size", size);
  r.positive("resolution", resolution);
  p.geometry = GridGeometry::centered(size, size, resolution);
  p.geometry.validate();
  GridFeatureConfig& f = p.features;
  r.get("max_height", f.max_height);
  r.positive("normal_window", f.window_size);
  // The grid's vertical structure (core/grid_features.hpp): overhangs and the ground beneath a cell.
  r.get("overhang_height", f.overhang_height);
  r.get("ground_reach", f.ground_reach);
  r.get("ground_slope_deg", f.ground_slope_deg);
  r.get("stack_max_gap", f.stack_max_gap);
  f.validate(resolution);
}

void readMethod(const Reader& r, const GridGeometry& geometry, MethodConfig& m) {
  r.get("method", m.method);
  r.positive("patch_size", m.patches.patch_size);
  r.positive("patch_stride", m.patches.stride);
  PatchLayout(geometry, m.patches);  // validates the patch parameters
  r.classes("impassable_classes", m.lethal_classes);
  r.get("num_threads", m.num_threads);
  if (m.num_threads < 1) r.fail("num_threads", "must be >= 1");
  r.get("use_lstm", m.use_lstm);
  // Validated where the network method is built (at start-up), like the other network parameters.
  r.get("sparse_patch_traversability", m.sparse_patch_traversability);
  r.get("weights_path", m.weights_path);
  r.positive("tns/critical_slope", m.tns.critical_slope_deg);
  r.positive("tns/critical_step", m.tns.critical_step);
  r.positive("tns/critical_flatness", m.tns.critical_flatness);
  r.validate("tns", [&m] { m.tns.validate(); });
}

// The geometric safety net (costmap/safety_net.hpp), after whichever method.
void readSafetyNet(const Reader& r, SafetyNetConfig& net) {
  r.get("safety_net/enabled", net.enabled);
  r.positive("safety_net/max_step", net.max_step);
  r.get("safety_net/min_points", net.min_points);
  r.get("safety_net/reach", net.reach);
  r.get("safety_net/slope_allowance_deg", net.slope_allowance_deg);
  r.get("safety_net/cell_height_difference", net.cell_height_difference);
  r.get("safety_net/top_reach", net.top_reach);
  r.get("safety_net/top_slope_deg", net.top_slope_deg);
  r.get("safety_net/top_min_points", net.top_min_points);
  r.get("safety_net/column_height", net.column_height);
  r.get("safety_net/column_base", net.column_base);
  r.get("safety_net/column_min_points", net.column_min_points);
  r.classes("safety_net/pushable_classes", net.pushable_classes);
  r.validate("safety_net", [&net] { net.validate(); });
}

// The accumulating input (core/semantic_octomap.hpp).
void readAccumulation(const Reader& r, CostmapConfig& c) {
  r.get("accumulate", c.accumulate);
  if (c.accumulate != "none" && c.accumulate != "octomap") {
    r.fail("accumulate", "must be 'none' or 'octomap', got '" + c.accumulate + "'");
  }
  r.positive("octomap/resolution", c.octomap.resolution);
  r.positive("octomap/max_range", c.octomap.max_range);
  r.validate("octomap", [&c] { c.octomap.validate(); });
}

}  // namespace

const std::vector<std::string>& costmapConfigKeys() {
  static const std::vector<std::string> kKeys = {
      "cloud_topic", "odom_topic", "robot_frame", "odom_frame", "transform_tolerance", "max_points",
      "lethal_threshold", "expected_update_rate", "cruise_speed", "label_map", "map_size", "resolution",
      "max_height", "normal_window", "overhang_height", "ground_reach", "ground_slope_deg", "stack_max_gap",
      "method", "patch_size", "patch_stride", "impassable_classes", "num_threads", "use_lstm",
      "sparse_patch_traversability", "weights_path", "accumulate", "octomap/resolution", "octomap/max_range",
      "tns/critical_slope", "tns/critical_step", "tns/critical_flatness", "safety_net/enabled",
      "safety_net/max_step", "safety_net/min_points", "safety_net/reach", "safety_net/slope_allowance_deg",
      "safety_net/cell_height_difference", "safety_net/top_reach", "safety_net/top_slope_deg",
      "safety_net/top_min_points", "safety_net/column_height", "safety_net/column_base",
      "safety_net/column_min_points", "safety_net/pushable_classes"};
  return kKeys;
}

CostmapConfig readCostmapConfig(const YAML::Node& root, const ConfigOrigin& origin, CostmapConfig c,
                                const std::vector<std::string>& caller_keys) {
  if (!root.IsDefined() || root.IsNull()) return c;
  if (!root.IsMap()) {
    throw std::invalid_argument(origin.context + "the configuration must be a dictionary of parameters, got " +
                                (root.IsSequence() ? "a list" : "a single value"));
  }
  checkKeys(root, origin, caller_keys);
  const Reader r(root, origin);
  readInterface(r, c);
  readLabelMap(root, origin, r, c);
  readGrid(r, c.pipeline);
  readMethod(r, c.pipeline.geometry, c.method);
  readSafetyNet(r, c.pipeline.safety_net);
  if (c.pipeline.safety_net.min_points < 1) r.fail("safety_net/min_points", "must be >= 1");
  readAccumulation(r, c);
  return c;
}

CostmapConfig loadCostmapConfigFile(const std::string& path, const CostmapConfig& defaults) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::invalid_argument(path + ": cannot be read");
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": not YAML: " + e.what());
  }
  return readCostmapConfig(root, ConfigOrigin{path + ": ", ""}, defaults);
}

}  // namespace trav_costmap
