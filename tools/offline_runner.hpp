// What trav_costmap's subcommands (and trav_demo --source file) share, without ROS: the pipeline's
// settings from command-line options, the costmap written as a file (one grid, or a stack of grids
// with their stamps), file names from stamps, and the progress line of a long run.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cli.hpp"
#include "trav_costmap/costmap/costmap_config.hpp"

namespace trav_costmap::tools {

/// The option names offlineConfig() reads (for cli::Options' list).
std::vector<std::string> offlineConfigOptions();

/// The pipeline as the node would run it: its defaults (launch_docs/ros.md), then --config FILE
/// (the node's YAML, read by readCostmapConfig), then the options that are given: --map-size,
/// --resolution, --window, --max-height, --method, --weights, --threads, --lethal-threshold,
/// --label-map, --max-step, --column-height, --overhang-height and --no-safety-net. The weights
/// default to `default_weights`. @throw std::invalid_argument naming the option or key.
CostmapConfig offlineConfig(const cli::Options& opt, const std::string& default_weights);

/// "V,OMEGA" → Velocity. @throw std::invalid_argument naming `option`.
Velocity parseVelocity(const std::string& text, const std::string& option);

/// One grid as a file: tensors "traversability" [rows, cols] float32 (NaN unknown, 0 lethal) and
/// "state" [rows, cols] int32 (0 unknown, 1 traversable, 2 lethal); metadata: resolution, origin_x,
/// origin_y, method, v, omega. @throw nn::WeightsError when it cannot be written.
void writeCostmapFile(const TraversabilityGrid& costmap, const std::string& method, const Velocity& velocity,
                      const std::string& path);

/// The grid's pose in the odom frame (yaw only: the grid is level) and when it was computed.
struct StackedFrame {
  std::int32_t stamp_sec = 0, stamp_nsec = 0;
  float x = 0.0f, y = 0.0f, yaw = 0.0f;
  Velocity velocity;
};

/// Many grids of one geometry as one file: "traversability" [N, rows, cols] float32, "state"
/// [N, rows, cols] int32, "stamp" [N, 2] int32 (sec, nsec), "pose" [N, 3] float32 (x, y, yaw of the
/// grid's centre frame in the odom frame), "velocity" [N, 2] float32 (v, omega).
class GridStack {
 public:
  void add(const TraversabilityGrid& grid, const StackedFrame& frame);
  std::size_t size() const { return frames_.size(); }
  /// `metadata` gets resolution, origin_x, origin_y, rows, cols added. Nothing is written when empty.
  void save(const std::string& path, std::map<std::string, std::string> metadata) const;

 private:
  int rows_ = 0, cols_ = 0;
  GridGeometry geometry_{};
  std::vector<float> values_;
  std::vector<std::int32_t> states_;
  std::vector<StackedFrame> frames_;
};

/// "1700000000.100000000": a stamp as a file name part that sorts in time order.
std::string stampName(std::int32_t sec, std::int32_t nsec);

/// One line per processed item on stderr (rewritten in place on a terminal) with the rate and an
/// estimate of the time left.
class Progress {
 public:
  explicit Progress(std::size_t total);
  void update(std::size_t done, const std::string& what);
  void finish();

 private:
  std::size_t total_;
  bool tty_;
  std::size_t last_printed_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace trav_costmap::tools
