#include "trav_costmap/ros/pipeline_params.hpp"

#include <stdexcept>
#include <vector>

#include <ros/package.h>

namespace trav_costmap::ros_adapter {
namespace {

template <typename T>
T param(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T v;
  return nh.getParam(name, v) ? v : fallback;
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
  p.pipeline.features.validate(resolution);

  // The learned network with the shipped weights by default; "tns" for the non-learned baseline.
  p.method.method = param(nh, "method", std::string("network"));
  p.method.patches.patch_size = positive(nh, "patch_size", p.method.patches.patch_size);
  p.method.patches.stride = positive(nh, "patch_stride", p.method.patches.stride);
  PatchLayout(p.pipeline.geometry, p.method.patches);  // validates the patch parameters
  std::vector<std::string> names;
  if (nh.getParam("impassable_classes", names)) p.method.lethal_classes = classMaskFromNames(names);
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
  try {
    net.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("parameters " + nh.resolveName("safety_net") + ": " + e.what());
  }
  if (net.min_points < 1) throw std::invalid_argument("parameter " + nh.resolveName("safety_net/min_points") + " must be >= 1");
  names.clear();
  if (nh.getParam("safety_net/pushable_classes", names)) net.pushable_classes = classMaskFromNames(names);
  readAccumulation(nh, p);
  return p;
}

}  // namespace trav_costmap::ros_adapter
