// trav_eval's move_base navigator (launch_docs/evaluation.md): each (scene, seed, method) gets a ROS
// graph of its own (roslaunch of launch_docs/launch/eval_move_base.launch on a free master port),
// and tools/trav_eval_move_base.py drives the trials through move_base's action interface on it.
// No ROS headers: the graph is reached through processes and files only.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "trav_costmap/eval/experiments.hpp"
#include "trav_costmap/eval/move_base_trials.hpp"

namespace trav_costmap::eval {

/// Throws std::runtime_error naming what `--navigator move_base` lacks (roslaunch, the navigation
/// stack's packages, the layer plugin: tools/check_navigation_stack.py's message) and how to get it.
void requireMoveBaseStack(const std::string& source_dir);

/// roslaunch arguments (name:=value) that make the layer's source run `method` (ours_seg: with
/// segmentation_node in front of it; the oracle: oracle_grid_node instead of a prediction).
std::vector<std::string> moveBaseLaunchArgs(const EvalMethod& method);

struct MoveBaseRun {
  std::string source_dir;            ///< the source tree (launch file, trial client)
  std::filesystem::path work_dir;    ///< per graph: the trial list, the records, the ROS logs
  double real_time_factor = 1.0;     ///< trav_sim_node's target
  int prediction_threads = 1;
  std::string move_base_params;      ///< a YAML over the shipped move_base parameters; empty: none
};

/// One graph: `trials` of `method` in (scene, seed). `on_trial(index, record)` is called as each
/// record arrives, `on_wait(what)` while waiting. Every trial gets a record or it throws
/// (std::runtime_error with the log's tail). Stops the graph on return, on errors and on SIGINT
/// (then throws "interrupted").
std::vector<MoveBaseTrial> runMoveBaseTrials(const std::string& scene, std::uint64_t seed,
                                             const std::vector<Trial>& trials, const EvalMethod& method,
                                             const NavigationConfig& nav, const sim::GroundTruthGrid& gt,
                                             const RiskCalibration& calibration, const MoveBaseRun& run,
                                             const std::function<void(const MoveBaseTrial&)>& on_trial,
                                             const std::function<void(const std::string&)>& on_wait);

}  // namespace trav_costmap::eval
