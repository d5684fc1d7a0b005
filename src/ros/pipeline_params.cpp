#include "trav_costmap/ros/pipeline_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <ros/package.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace trav_costmap::ros_adapter {
namespace {

template <typename T>
const char* expectedType();
template <>
const char* expectedType<std::string>() { return "a string"; }
template <>
const char* expectedType<int>() { return "an integer"; }
template <>
const char* expectedType<double>() { return "a number"; }
template <>
const char* expectedType<float>() { return "a number"; }
template <>
const char* expectedType<bool>() { return "true or false"; }
template <>
const char* expectedType<std::vector<std::string>>() { return "a list of strings"; }

const char* typeOf(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return "a boolean";
    case XmlRpc::XmlRpcValue::TypeInt: return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble: return "a floating-point number";
    case XmlRpc::XmlRpcValue::TypeString: return "a string";
    case XmlRpc::XmlRpcValue::TypeArray: return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
    default: return "a value of another type";
  }
}

// Reads `raw` as T, the way a YAML author means it: an integer where a real number belongs is
// that number, a real number where an integer belongs only when it is whole (roscpp would round
// 1.5 to 2 silently); nothing else converts.
template <typename T>
bool convert(const XmlRpc::XmlRpcValue& raw, T& out);
template <>
bool convert(const XmlRpc::XmlRpcValue& raw, std::string& out) {
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeString) return false;
  out = static_cast<std::string>(const_cast<XmlRpc::XmlRpcValue&>(raw));
  return true;
}
template <>
bool convert(const XmlRpc::XmlRpcValue& raw, bool& out) {
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeBoolean) return false;
  out = static_cast<bool>(const_cast<XmlRpc::XmlRpcValue&>(raw));
  return true;
}
template <>
bool convert(const XmlRpc::XmlRpcValue& raw, double& out) {
  auto& v = const_cast<XmlRpc::XmlRpcValue&>(raw);
  if (raw.getType() == XmlRpc::XmlRpcValue::TypeInt) out = static_cast<int>(v);
  else if (raw.getType() == XmlRpc::XmlRpcValue::TypeDouble) out = static_cast<double>(v);
  else return false;
  return true;
}
template <>
bool convert(const XmlRpc::XmlRpcValue& raw, float& out) {
  double d = 0.0;
  if (!convert(raw, d)) return false;
  out = static_cast<float>(d);
  return true;
}
template <>
bool convert(const XmlRpc::XmlRpcValue& raw, int& out) {
  auto& v = const_cast<XmlRpc::XmlRpcValue&>(raw);
  if (raw.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    out = static_cast<int>(v);
    return true;
  }
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeDouble) return false;
  const double d = static_cast<double>(v);
  if (!(std::floor(d) == d && std::abs(d) < 2e9)) return false;
  out = static_cast<int>(d);
  return true;
}
template <>
bool convert(const XmlRpc::XmlRpcValue& raw, std::vector<std::string>& out) {
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeArray) return false;
  auto& v = const_cast<XmlRpc::XmlRpcValue&>(raw);
  out.clear();
  for (int i = 0; i < v.size(); ++i) {
    if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString) return false;
    out.push_back(static_cast<std::string>(v[i]));
  }
  return true;
}

std::string shownValue(const XmlRpc::XmlRpcValue& raw) {
  if (raw.getType() == XmlRpc::XmlRpcValue::TypeArray || raw.getType() == XmlRpc::XmlRpcValue::TypeStruct) return "";
  std::ostringstream s;
  raw.write(s);
  return " (" + s.str().substr(0, 40) + ")";
}

// A parameter that is not set takes `fallback`; one that is set but cannot be read as T is an error
// naming it (a silent fallback would run the robot on a configuration nobody wrote).
template <typename T>
T param(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  XmlRpc::XmlRpcValue raw;
  if (!nh.getParam(name, raw)) return fallback;
  T v;
  if (convert(raw, v)) return v;
  throw std::invalid_argument("parameter " + nh.resolveName(name) + " must be " + expectedType<T>() + ", got " +
                              typeOf(raw) + shownValue(raw));
}

double positive(const ros::NodeHandle& nh, const std::string& name, double fallback) {
  const double v = param(nh, name, fallback);
  if (!(v > 0.0)) {
    throw std::invalid_argument("parameter " + nh.resolveName(name) + " must be > 0, got " + std::to_string(v));
  }
  return v;
}

// The accumulating input (core/semantic_octomap.hpp): `accumulate`, `octomap/resolution`,
// `octomap/max_range`.
void readAccumulation(const ros::NodeHandle& nh, PipelineParams& p) {
  p.accumulate = param(nh, "accumulate", p.accumulate);
  if (p.accumulate != "none" && p.accumulate != "octomap") {
    throw std::invalid_argument("parameter " + nh.resolveName("accumulate") + " must be 'none' or 'octomap', got '" +
                                p.accumulate + "'");
  }
  p.octomap.resolution = positive(nh, "octomap/resolution", p.octomap.resolution);
  p.octomap.max_range = positive(nh, "octomap/max_range", p.octomap.max_range);
  p.octomap.validate();
}

}  // namespace

bool readParam(const ros::NodeHandle& nh, const std::string& name, bool fallback) { return param(nh, name, fallback); }
int readParam(const ros::NodeHandle& nh, const std::string& name, int fallback) { return param(nh, name, fallback); }
double readParam(const ros::NodeHandle& nh, const std::string& name, double fallback) {
  return param(nh, name, fallback);
}
std::string readParam(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback) {
  return param(nh, name, fallback);
}

PipelineParams loadPipelineParams(const ros::NodeHandle& nh) {
  PipelineParams p;
  p.cloud_topic = param(nh, "cloud_topic", p.cloud_topic);
  p.odom_topic = param(nh, "odom_topic", p.odom_topic);
  p.robot_frame = param(nh, "robot_frame", p.robot_frame);
  p.odom_frame = param(nh, "odom_frame", p.odom_frame);
  p.transform_tolerance = positive(nh, "transform_tolerance", p.transform_tolerance);
  const int max_points = param(nh, "max_points", static_cast<int>(p.max_points));
  if (max_points < 1) throw std::invalid_argument("parameter " + nh.resolveName("max_points") + " must be >= 1");
  p.max_points = static_cast<std::size_t>(max_points);
  p.lethal_threshold = static_cast<float>(param(nh, "lethal_threshold", static_cast<double>(p.lethal_threshold)));
  if (!(p.lethal_threshold >= 0.0f && p.lethal_threshold <= 1.0f)) {
    throw std::invalid_argument("parameter " + nh.resolveName("lethal_threshold") + " must be in [0, 1]");
  }
  p.expected_update_rate = param(nh, "expected_update_rate", p.expected_update_rate);
  if (!(p.expected_update_rate >= 0.0)) {
    throw std::invalid_argument("parameter " + nh.resolveName("expected_update_rate") + " must be >= 0 [s]");
  }

  p.cruise_speed = param(nh, "cruise_speed", p.cruise_speed);
  if (!std::isfinite(p.cruise_speed) || p.cruise_speed > 5.0) {
    throw std::invalid_argument("parameter " + nh.resolveName("cruise_speed") +
                                " must be a speed up to 5 m/s (negative: the odometry's), got " +
                                std::to_string(p.cruise_speed));
  }

  const std::string label_map = param(nh, "label_map", std::string());
  if (!label_map.empty()) {
    try {
      p.label_map = std::make_shared<const LabelMap>(LabelMap::fromYamlFile(label_map));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("parameter " + nh.resolveName("label_map") + ": " + e.what());
    }
  }

  const double size = positive(nh, "map_size", 10.0);
  const double resolution = positive(nh, "resolution", 0.1);
  p.pipeline.geometry = GridGeometry::centered(size, size, resolution);
  p.pipeline.geometry.validate();
  p.pipeline.features.max_height = param(nh, "max_height", p.pipeline.features.max_height);
  p.pipeline.features.window_size = positive(nh, "normal_window", p.pipeline.features.window_size);
  // The grid's vertical structure (core/grid_features.hpp): overhangs and the ground beneath a cell.
  p.pipeline.features.overhang_height = param(nh, "overhang_height", p.pipeline.features.overhang_height);
  p.pipeline.features.ground_reach = param(nh, "ground_reach", p.pipeline.features.ground_reach);
  p.pipeline.features.ground_slope_deg = param(nh, "ground_slope_deg", p.pipeline.features.ground_slope_deg);
  p.pipeline.features.stack_max_gap = param(nh, "stack_max_gap", p.pipeline.features.stack_max_gap);
  p.pipeline.features.validate(resolution);

  // The learned network with the shipped weights by default; "tns" for the non-learned baseline.
  p.method.method = param(nh, "method", std::string("network"));
  p.method.patches.patch_size = positive(nh, "patch_size", p.method.patches.patch_size);
  p.method.patches.stride = positive(nh, "patch_stride", p.method.patches.stride);
  PatchLayout(p.pipeline.geometry, p.method.patches);  // validates the patch parameters
  if (nh.hasParam("impassable_classes"))
    p.method.lethal_classes = classMaskFromNames(param(nh, "impassable_classes", std::vector<std::string>()));
  p.method.num_threads = param(nh, "num_threads", p.method.num_threads);
  if (p.method.num_threads < 1) throw std::invalid_argument("parameter " + nh.resolveName("num_threads") + " must be >= 1");
  p.method.use_lstm = param(nh, "use_lstm", p.method.use_lstm);
  // Validated where the network method is built (at start-up), like the other network parameters.
  p.method.sparse_patch_traversability =
      static_cast<float>(param(nh, "sparse_patch_traversability", double(p.method.sparse_patch_traversability)));
  const std::string share = ros::package::getPath("trav_costmap");
  p.method.weights_path = param(nh, "weights_path", share.empty() ? std::string() : share + "/weights/costnet.safetensors");
  p.method.tns.critical_slope_deg = positive(nh, "tns/critical_slope", p.method.tns.critical_slope_deg);
  p.method.tns.critical_step = positive(nh, "tns/critical_step", p.method.tns.critical_step);
  p.method.tns.critical_flatness = positive(nh, "tns/critical_flatness", p.method.tns.critical_flatness);
  p.method.tns.validate();

  // The geometric safety net (costmap/safety_net.hpp), after whichever method.
  SafetyNetConfig& net = p.pipeline.safety_net;
  net.enabled = param(nh, "safety_net/enabled", net.enabled);
  net.max_step = positive(nh, "safety_net/max_step", net.max_step);
  net.min_points = param(nh, "safety_net/min_points", net.min_points);
  net.reach = param(nh, "safety_net/reach", net.reach);
  net.slope_allowance_deg = param(nh, "safety_net/slope_allowance_deg", net.slope_allowance_deg);
  net.cell_height_difference = param(nh, "safety_net/cell_height_difference", net.cell_height_difference);
  net.top_reach = param(nh, "safety_net/top_reach", net.top_reach);
  net.top_slope_deg = param(nh, "safety_net/top_slope_deg", net.top_slope_deg);
  net.top_min_points = param(nh, "safety_net/top_min_points", net.top_min_points);
  net.column_height = param(nh, "safety_net/column_height", net.column_height);
  net.column_base = param(nh, "safety_net/column_base", net.column_base);
  net.column_min_points = param(nh, "safety_net/column_min_points", net.column_min_points);
  try {
    net.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("parameters " + nh.resolveName("safety_net") + ": " + e.what());
  }
  if (net.min_points < 1) throw std::invalid_argument("parameter " + nh.resolveName("safety_net/min_points") + " must be >= 1");
  if (nh.hasParam("safety_net/pushable_classes"))
    net.pushable_classes = classMaskFromNames(param(nh, "safety_net/pushable_classes", std::vector<std::string>()));
  readAccumulation(nh, p);
  return p;
}

std::vector<std::string> obstacleLayerKeysIn(const ros::NodeHandle& nh, const std::vector<std::string>& sources) {
  static const char* const kKeys[] = {"observation_persistence", "marking", "clearing", "sensor_frame",
                                      "obstacle_range", "raytrace_range", "min_obstacle_height",
                                      "max_obstacle_height", "inf_is_valid"};
  std::vector<std::string> found;
  std::vector<std::string> spaces{""};
  for (const auto& s : sources) spaces.push_back(s + "/");
  for (const auto& space : spaces) {
    for (const char* key : kKeys) {
      if (nh.hasParam(space + key)) found.push_back(nh.resolveName(space + key));
    }
  }
  return found;
}

}  // namespace trav_costmap::ros_adapter
