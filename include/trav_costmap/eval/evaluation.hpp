// trav_eval's experiments from its settings (launch_docs/evaluation.md): every scene's costmap
// drives (Table 1, ROC curves, side-by-side costmaps) and navigation trials (Table 2, trajectory
// plots), on `jobs` threads with a progress line, into an EvalReport (report.hpp) and the pictures
// of the results folder. The move_base navigator runs outside this ROS-free part: the caller hands
// it in as a MoveBaseNavigator.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "trav_costmap/core/labels.hpp"
#include "trav_costmap/eval/experiments.hpp"
#include "trav_costmap/eval/move_base_trials.hpp"
#include "trav_costmap/eval/report.hpp"

namespace trav_costmap::eval {

/// What one trav_eval run does.
struct EvalSettings {
  std::filesystem::path out;              ///< the results folder (pictures; move_base's logs)
  std::vector<std::string> scenes;
  std::vector<std::string> routes;        ///< costmap routes; empty: every route of the scene
  std::vector<std::uint64_t> seeds;
  int trials = 10;                        ///< navigation trials per scene and seed
  int jobs = 2;                           ///< drives and trials in parallel, each in its own simulator
  int threads = 1;                        ///< inference threads per job
  double route_seconds = 60.0;            ///< simulated seconds per costmap route at most
  bool quick = false;                     ///< the smoke test's shorter trials
  bool costmap = true, navigation = true; ///< Table 1's drives; Table 2's trials
  bool footprint_guard = true;
  std::vector<std::string> navigators{"internal"};  ///< "internal", "move_base" or both
  double real_time_factor = 1.0;          ///< move_base: trav_sim_node's simulated seconds per wall second
  /// The internal navigator's planner (--planner KEY=VALUE,...; parsePlannerSettings); the trial
  /// draw keeps the default planner, so every variant drives the same trials.
  PlannerConfig planner;
  /// move_base: a YAML of move_base parameters loaded over the shipped launch_docs/config ones
  /// (--move-base-params; navigation.launch's move_base_params); empty: the shipped ones.
  std::filesystem::path move_base_params;
};

/// "cost_factor=30,unknown_traversability=0.8" over `base`. Keys: inscribed_radius,
/// inflation_radius, inflation_cost, cost_factor, unknown_traversability.
/// @throw std::invalid_argument naming an unknown key, a value that is not a number, or one out of
///        range (radii and inflation_cost ≥ 0, inflation_radius ≥ inscribed_radius, cost_factor ≥ 0,
///        unknown_traversability in [0, 1]).
PlannerConfig parsePlannerSettings(const std::string& text, PlannerConfig base = {});

/// The default --methods: ours, tns, hdif, ours_seg and the oracle, the upper bound every
/// navigation table shows (both navigators).
std::vector<std::string> defaultEvalMethods();

/// "internal", "move_base" or both from a comma-separated list, each once in the order given.
/// @throw std::invalid_argument for another name or an empty list.
std::vector<std::string> parseNavigators(const std::string& text);

/// @throw std::invalid_argument for settings no run can have (no scene or seed, trials < 0,
/// route_seconds ≤ 0, threads or jobs < 1, a real-time factor outside (0, 20]), for methods the
/// move_base navigator does not run (the OctoMap-accumulating ones), and for move_base parameters
/// without the move_base navigator or whose file cannot be read.
void checkEvalSettings(const EvalSettings& settings, const std::vector<std::string>& methods);

/// Whether the run's navigation trials use `navigator`.
bool usesNavigator(const EvalSettings& settings, const std::string& navigator);

/// A progress line with an estimate of the time left, on stderr: on a terminal one line rewritten
/// in place; into a file or pipe (a log) whole lines, every finished unit and a running one at most
/// once a minute. Thread-safe.
class ProgressReport {
 public:
  explicit ProgressReport(double total_units);
  /// The running unit `what`, `fraction` of it done.
  void line(const std::string& what, double fraction = 0.0);
  /// One more unit done.
  void finish(const std::string& what);

 private:
  using Clock = std::chrono::steady_clock;
  void print(const std::string& what, double fraction) const;
  double total_, done_ = 0.0;
  Clock::time_point start_;
  Clock::time_point last_line_{};
  bool tty_;
  std::mutex mutex_;
};

/// fn(0), ..., fn(n − 1) on `jobs` threads; the first exception is rethrown once all have stopped.
void parallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& fn);

/// The progress units of a run: one per costmap drive, one per trial, method and navigator.
double progressUnits(const EvalSettings& settings, std::size_t methods);

/// One graph's trials through move_base (move_base_navigator.hpp's runMoveBaseTrials):
/// `trials` of `method` in (scene, seed); on_trial as each finishes, on_wait while waiting.
struct MoveBaseJob {
  const std::string& scene;
  std::uint64_t seed;
  const std::vector<Trial>& trials;
  const EvalMethod& method;
  const NavigationConfig& nav;
  const sim::GroundTruthGrid& gt;
  const RiskCalibration& calibration;
};
using MoveBaseNavigator = std::function<std::vector<MoveBaseTrial>(
    const MoveBaseJob& job, const std::function<void(const MoveBaseTrial&)>& on_trial,
    const std::function<void(const std::string&)>& on_wait)>;

/// Table 1's rows of one scene: every method (the oracle excluded) over every seed's routes, then
/// each method with the safety net before it; writes roc_<scene>.png and costmaps_<scene>.png.
std::vector<CostmapRow> evaluateCostmaps(const std::string& scene, const EvalSettings& settings,
                                         const std::vector<EvalMethod>& methods, ProgressReport& progress);

/// Table 2's rows of one scene for every navigator of the run; the trials and the draws go into
/// `report`, the first seed's trajectories into trajectories_<scene>[_move_base].png. `move_base`
/// is needed when the run uses that navigator.
std::vector<NavRow> navigateScene(const std::string& scene, const EvalSettings& settings,
                                  const std::vector<EvalMethod>& methods, const RiskCalibration& calibration,
                                  ProgressReport& progress, EvalReport& report, const MoveBaseNavigator& move_base = {});

/// The whole run: every scene's costmaps and trials, with success_vs_oracle set and the run's
/// settings and duration in the report (not yet written: writeReport).
EvalReport runEvaluation(const EvalSettings& settings, const std::vector<EvalMethod>& methods,
                         const RiskCalibration& calibration, const MoveBaseNavigator& move_base = {});

}  // namespace trav_costmap::eval
