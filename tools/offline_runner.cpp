#include "offline_runner.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <unistd.h>

#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/nn/safetensors.hpp"

namespace trav_costmap::tools {

std::vector<std::string> offlineConfigOptions() {
  return {"config", "map-size", "resolution", "window", "max-height", "method", "weights", "threads",
          "lethal-threshold", "label-map", "max-step", "column-height", "overhang-height"};
}

CostmapConfig offlineConfig(const cli::Options& opt, const std::string& default_weights) {
  CostmapConfig c;
  c.method.weights_path = default_weights;
  if (opt.has("config")) c = loadCostmapConfigFile(opt.get("config", ""), c);
  const GridGeometry defaults = c.pipeline.geometry;
  const double size = opt.getDouble("map-size", defaults.size_x);
  const double resolution = opt.getDouble("resolution", defaults.resolution);
  if (!(size > 0.0)) throw std::invalid_argument("--map-size must be > 0 [m]");
  if (!(resolution > 0.0)) throw std::invalid_argument("--resolution must be > 0 [m]");
  c.pipeline.geometry = GridGeometry::centered(size, size, resolution);
  c.pipeline.geometry.validate();
  c.pipeline.features.window_size = opt.getDouble("window", c.pipeline.features.window_size);
  c.pipeline.features.max_height = opt.getDouble("max-height", c.pipeline.features.max_height);
  c.pipeline.features.overhang_height = opt.getDouble("overhang-height", c.pipeline.features.overhang_height);
  c.pipeline.features.validate(resolution);
  if (opt.has("no-safety-net")) c.pipeline.safety_net.enabled = false;
  c.pipeline.safety_net.max_step = opt.getDouble("max-step", c.pipeline.safety_net.max_step);
  c.pipeline.safety_net.column_height = opt.getDouble("column-height", c.pipeline.safety_net.column_height);
  c.pipeline.safety_net.validate();
  c.method.weights_path = opt.get("weights", c.method.weights_path);
  c.method.method = opt.get("method", c.method.method);
  c.method.num_threads = static_cast<int>(opt.getInt("threads", c.method.num_threads));
  if (c.method.num_threads < 1) throw std::invalid_argument("--threads must be >= 1");
  PatchLayout(c.pipeline.geometry, c.method.patches);  // validates the patches against the grid
  c.lethal_threshold = static_cast<float>(opt.getDouble("lethal-threshold", c.lethal_threshold));
  if (!(c.lethal_threshold >= 0.0f && c.lethal_threshold <= 1.0f))
    throw std::invalid_argument("--lethal-threshold must be in [0, 1]");
  if (opt.has("label-map"))
    c.label_map = std::make_shared<const LabelMap>(LabelMap::fromYamlFile(opt.get("label-map", "")));
  return c;
}

Velocity parseVelocity(const std::string& text, const std::string& option) {
  const auto comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument("no comma");
    std::size_t used_v = 0, used_w = 0;
    const std::string v = text.substr(0, comma), w = text.substr(comma + 1);
    Velocity out{std::stod(v, &used_v), std::stod(w, &used_w)};
    if (used_v != v.size() || used_w != w.size()) throw std::invalid_argument("trailing text");
    return out;
  } catch (const std::exception&) {
    throw std::invalid_argument(option + ": '" + text + "' is not V,OMEGA");
  }
}

void writeCostmapFile(const TraversabilityGrid& costmap, const std::string& method, const Velocity& velocity,
                      const std::string& path) {
  nn::TensorToWrite t{"traversability", {costmap.rows(), costmap.cols()}, {}, {}, nn::DType::F32};
  nn::TensorToWrite s{"state", {costmap.rows(), costmap.cols()}, {}, {}, nn::DType::I32};
  for (std::size_t i = 0; i < costmap.numCells(); ++i) {
    t.f32.push_back(costmap.value(i));
    s.i32.push_back(static_cast<std::int32_t>(costmap.state(i)));
  }
  const GridGeometry& g = costmap.geometry();
  nn::saveSafetensors(path, {t, s},
                      {{"resolution", std::to_string(g.resolution)}, {"origin_x", std::to_string(g.origin_x)},
                       {"origin_y", std::to_string(g.origin_y)}, {"method", method},
                       {"v", std::to_string(velocity.v)}, {"omega", std::to_string(velocity.omega)}});
}

void GridStack::add(const TraversabilityGrid& grid, const StackedFrame& frame) {
  if (frames_.empty()) {
    rows_ = grid.rows();
    cols_ = grid.cols();
    geometry_ = grid.geometry();
  } else if (!geometry_.sameCells(grid.geometry())) {
    throw std::invalid_argument("GridStack: a grid of another geometry");
  }
  for (std::size_t i = 0; i < grid.numCells(); ++i) {
    values_.push_back(grid.value(i));
    states_.push_back(static_cast<std::int32_t>(grid.state(i)));
  }
  frames_.push_back(frame);
}

void GridStack::save(const std::string& path, std::map<std::string, std::string> metadata) const {
  if (frames_.empty()) return;
  const auto n = static_cast<std::int64_t>(frames_.size());
  nn::TensorToWrite t{"traversability", {n, rows_, cols_}, values_, {}, nn::DType::F32};
  nn::TensorToWrite s{"state", {n, rows_, cols_}, {}, states_, nn::DType::I32};
  nn::TensorToWrite stamp{"stamp", {n, 2}, {}, {}, nn::DType::I32};
  nn::TensorToWrite pose{"pose", {n, 3}, {}, {}, nn::DType::F32};
  nn::TensorToWrite velocity{"velocity", {n, 2}, {}, {}, nn::DType::F32};
  for (const StackedFrame& f : frames_) {
    stamp.i32.insert(stamp.i32.end(), {f.stamp_sec, f.stamp_nsec});
    pose.f32.insert(pose.f32.end(), {f.x, f.y, f.yaw});
    velocity.f32.insert(velocity.f32.end(), {float(f.velocity.v), float(f.velocity.omega)});
  }
  metadata["resolution"] = std::to_string(geometry_.resolution);
  metadata["origin_x"] = std::to_string(geometry_.origin_x);
  metadata["origin_y"] = std::to_string(geometry_.origin_y);
  metadata["rows"] = std::to_string(rows_);
  metadata["cols"] = std::to_string(cols_);
  nn::saveSafetensors(path, {t, s, stamp, pose, velocity}, metadata);
}

std::string stampName(std::int32_t sec, std::int32_t nsec) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%010d.%09d", sec, nsec);
  return buf;
}

Progress::Progress(std::size_t total) : total_(total), tty_(isatty(STDERR_FILENO) != 0) {}

void Progress::update(std::size_t done, const std::string& what) {
  // On a terminal every item; in a log about twenty lines in all.
  const std::size_t every = tty_ ? 1 : std::max<std::size_t>(1, total_ / 20);
  if (done != total_ && done - last_printed_ < every && done != 1) return;
  last_printed_ = done;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = s > 0 ? done / s : 0.0;
  const double left = rate > 0 && total_ >= done ? (total_ - done) / rate : 0.0;
  std::fprintf(stderr, "%s  [%zu/%zu] %s; %.1f per s, about %.0f s left%s", tty_ ? "\r" : "", done, total_,
               what.c_str(), rate, left, tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (tty_ && last_printed_ > 0) std::fprintf(stderr, "\n");
}

}  // namespace trav_costmap::tools
