#include "trav_costmap/ros/pipeline_params.hpp"

#include <cstdio>
#include <stdexcept>

#include <ros/package.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "trav_costmap/costmap/costmap_config_yaml.hpp"

namespace trav_costmap::ros_adapter {
namespace {

YAML::Node scalar(const std::string& text, const std::string& tag) {
  YAML::Node n(text);
  n.SetTag(tag);
  return n;
}

// The parameter server's value as YAML, its type kept in the tag (readCostmapConfig types a
// tagged scalar by its tag, not by its text).
YAML::Node toYaml(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return scalar(static_cast<bool>(v) ? "true" : "false", config::kBoolTag);
    case XmlRpc::XmlRpcValue::TypeInt: return scalar(std::to_string(static_cast<int>(v)), config::kIntTag);
    case XmlRpc::XmlRpcValue::TypeDouble: {
      char text[40];
      std::snprintf(text, sizeof text, "%.17g", static_cast<double>(v));
      return scalar(text, config::kFloatTag);
    }
    case XmlRpc::XmlRpcValue::TypeString: return scalar(static_cast<std::string>(v), config::kStringTag);
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) list.push_back(toYaml(v[i]));
      return list;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto& item : v) map[item.first] = toYaml(item.second);
      return map;
    }
    default: return scalar("(a value of another type)", "!binary");
  }
}

ConfigOrigin originOf(const ros::NodeHandle& nh) { return ConfigOrigin{"", nh.getNamespace() + "/"}; }

// One of the caller's own parameters, read by the same typed readers as the pipeline's.
YAML::Node oneParameter(const ros::NodeHandle& nh, const std::string& name) {
  XmlRpc::XmlRpcValue raw;
  if (!nh.getParam(name, raw)) return YAML::Node(YAML::NodeType::Map);
  // "a/b" as {a: {b: value}}, the form the readers descend.
  YAML::Node node = toYaml(raw);
  std::string rest = name;
  for (auto slash = rest.rfind('/'); ; slash = rest.rfind('/')) {
    YAML::Node parent(YAML::NodeType::Map);
    parent[slash == std::string::npos ? rest : rest.substr(slash + 1)] = node;
    node.reset(parent);  // rebinds; Node::operator= would make the child refer to its parent
    if (slash == std::string::npos) break;
    rest = rest.substr(0, slash);
  }
  return node;
}

// The parameters under `nh` as a YAML map, each scalar tagged with its parameter server type (a
// string "3" stays a string); an empty namespace gives a null node.
YAML::Node parameterTree(const ros::NodeHandle& nh) {
  XmlRpc::XmlRpcValue all;
  if (!nh.getParam(nh.getNamespace(), all)) return YAML::Node(YAML::NodeType::Null);
  return toYaml(all);
}

}  // namespace

CostmapConfig loadCostmapConfig(const ros::NodeHandle& nh, const std::vector<std::string>& own_keys) {
  CostmapConfig defaults;
  const std::string share = ros::package::getPath("trav_costmap");
  if (!share.empty()) defaults.method.weights_path = share + "/weights/costnet.safetensors";
  return readCostmapConfig(parameterTree(nh), originOf(nh), defaults, own_keys);
}

bool readParam(const ros::NodeHandle& nh, const std::string& name, bool fallback) {
  return config::readBool(oneParameter(nh, name), name, originOf(nh)).value_or(fallback);
}
int readParam(const ros::NodeHandle& nh, const std::string& name, int fallback) {
  return config::readInt(oneParameter(nh, name), name, originOf(nh)).value_or(fallback);
}
double readParam(const ros::NodeHandle& nh, const std::string& name, double fallback) {
  return config::readDouble(oneParameter(nh, name), name, originOf(nh)).value_or(fallback);
}
std::string readParam(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback) {
  return config::readString(oneParameter(nh, name), name, originOf(nh)).value_or(fallback);
}

const std::vector<std::string>& obstacleLayerKeys() {
  static const std::vector<std::string> kKeys = {"observation_persistence", "marking", "clearing", "sensor_frame",
                                                 "obstacle_range", "raytrace_range", "min_obstacle_height",
                                                 "max_obstacle_height", "inf_is_valid"};
  return kKeys;
}

std::vector<std::string> obstacleLayerKeysIn(const ros::NodeHandle& nh, const std::vector<std::string>& sources) {
  std::vector<std::string> found;
  std::vector<std::string> spaces{""};
  for (const auto& s : sources) spaces.push_back(s + "/");
  for (const auto& space : spaces) {
    for (const std::string& key : obstacleLayerKeys()) {
      if (nh.hasParam(space + key)) found.push_back(nh.resolveName(space + key));
    }
  }
  return found;
}

}  // namespace trav_costmap::ros_adapter
