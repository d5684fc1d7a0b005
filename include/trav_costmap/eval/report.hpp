// trav_eval's results folder (launch_docs/evaluation.md): the rows of Table 1 (costmap quality)
// and Table 2 (navigation) with their 95 % intervals, every trial and what the trial draw rejected,
// and the writers of the tables (Markdown), results.json and the README. Everything here works on
// finished rows and trial records; running the experiments is evaluation.hpp's.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "trav_costmap/core/labels.hpp"
#include "trav_costmap/eval/experiments.hpp"
#include "trav_costmap/eval/metrics.hpp"
#include "trav_costmap/eval/obstacle_causes.hpp"

namespace trav_costmap::eval {

// --- Rows ------------------------------------------------------------------------------------------

/// One row of Table 1: a method's costmap scores on a scene, with bootstrap intervals over drives.
struct CostmapRow {
  std::string scene, method;
  CostmapScores scores;
  Interval trav_accuracy, all_accuracy, auc, mse, mean_traversable, mean_obstacle;
  double update_ms = 0.0;  ///< mean per drive of the method's mean update time per frame
  int drives = 0;
  std::optional<ObstacleCauseShares> causes;  ///< methods with the safety net
};

/// One row of Table 2: a method's trials on a scene with one navigator.
struct NavRow {
  std::string scene, navigator, method;
  int trials = 0, successes = 0;
  double norm_length = NAN, rel_time = NAN, stability = NAN;
  Interval success_rate, norm_length_ci, rel_time_ci, stability_ci;
  std::map<std::string, int> outcomes;
  /// success rate / the oracle's success rate on the same scene and navigator; NaN without an
  /// oracle row there or when the oracle reached no goal (setSuccessVsOracle).
  double success_vs_oracle = NAN;
  double successRate() const { return trials ? double(successes) / trials : NAN; }
};

/// One trial of one method as results.json keeps it.
struct TrialRecord {
  std::string scene, navigator;
  std::uint64_t seed = 0;
  std::size_t trial = 0;  ///< 1-based number within the scene and seed's draw
  Trial pose;             ///< start and goal
  TrialResult result;
  std::optional<double> wall_s;          ///< move_base: the trial's wall time [s]
  std::optional<int> move_base_state;    ///< move_base: actionlib GoalStatus at the end
};

/// A failed trial with what its picture needs (figures.hpp plotFailure).
struct FailureShot {
  std::string method;
  std::uint64_t seed = 0;
  std::size_t trial = 0;                 ///< 1-based, as in TrialRecord
  Trial pose;
  std::vector<Eigen::Vector2d> path;
  CostmapWindow costmap;                 ///< the method's (internal navigator) or the oracle's (move_base)
  std::string caption;
  bool oracle_succeeded = false;         ///< the oracle reached this trial's goal: the costmap's failure
  double remaining = 0.0;                ///< distance left to the goal / straight distance
};

/// The worst of `shots`, at most `per_method` per method and `total` in all: trials the oracle
/// reached first (their failure is the costmap's), then the most distance left to the goal; ties in
/// the order given. Returns indices into `shots`.
std::vector<std::size_t> worstFailures(const std::vector<FailureShot>& shots, std::size_t per_method, std::size_t total);

/// What the trial draw of one scene and seed rejected.
struct DrawRecord {
  std::string scene;
  std::uint64_t seed = 0;
  std::size_t trials = 0;
  TrialDrawCounts counts;
};

/// Table 2's row of `method` from its trials `rs`: success rate with its Wilson interval; mean
/// normalised length of the successes, time relative to `ours` (nullptr: none; `ours[i]` is the
/// same trial as `rs[i]`, timed where both reached the goal) and stability weighted by IMU
/// samples, each with a percentile bootstrap interval over the trials seeded from `seed`.
NavRow summariseTrials(const std::string& scene, const std::string& navigator, const std::string& method,
                       const std::vector<TrialResult>& rs, const std::vector<TrialResult>* ours, std::uint64_t seed);

/// Sets every row's success_vs_oracle from the "oracle" row of its scene and navigator.
void setSuccessVsOracle(std::vector<NavRow>& rows);

// --- Tables (Markdown) -----------------------------------------------------------------------------

/// Table 1: every costmap metric with its interval, the observed cells and the update time.
std::string costmapTable(const std::vector<CostmapRow>& rows);

/// Table 1's mean t on obstacle cells of the methods with the safety net, split by cause
/// (obstacle_causes.hpp): each cause's part of the mean and its share of the observations. Empty
/// when no row has causes.
std::string obstacleCausesTable(const std::vector<CostmapRow>& rows);

/// Table 2: trials, success rate (Wilson interval), success beside the oracle's, L̄, t_rel and S̄
/// (bootstrap intervals) and the outcome counts. "–" for a number that is not defined.
std::string navigationTable(const std::vector<NavRow>& rows);

/// Every failed trial's cause: counts by outcome and navigator state per scene, navigator and
/// method, then one line per failed trial. Empty when every trial reached its goal.
std::string failureTable(const std::vector<TrialRecord>& trials);

/// What the draws rejected, summed per scene over its seeds. Empty without draws.
std::string trialDrawTable(const std::vector<DrawRecord>& draws);

/// "a better than b" for every pair of rows of one group (a scene's costmaps: AUC; a scene's trials
/// with one navigator: success rate) whose 95 % intervals do not overlap.
std::vector<std::string> supportedOrderings(const std::vector<CostmapRow>& costmap, const std::vector<NavRow>& nav);

/// The README's section on the orderings the intervals support ("- none" without any).
std::string orderingsSection(const std::vector<CostmapRow>& costmap, const std::vector<NavRow>& nav);

// --- results.json and the README -------------------------------------------------------------------

/// Everything one trav_eval run writes.
struct EvalReport {
  bool quick = false, footprint_guard = true;
  PlannerConfig planner;  ///< the internal navigator's planner (--planner)
  int jobs = 1, threads_per_job = 1, trials_per_seed = 0;
  std::vector<std::string> scenes, methods;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> navigators;  ///< empty without navigation
  RiskCalibration calibration;
  std::optional<double> move_base_real_time_factor;
  /// With the move_base navigator: the text of the parameters given over the shipped ones
  /// (--move-base-params), "" for none.
  std::string move_base_params;
  double minutes = 0.0;
  std::vector<CostmapRow> costmap;
  std::vector<NavRow> navigation;
  std::vector<TrialRecord> trials;
  std::vector<DrawRecord> draws;
};

/// results.json's text: the run's settings, every costmap and navigation row (with its intervals),
/// every trial (a failed one with its cause) and every draw.
std::string resultsJson(const EvalReport& report);

/// The trials of a results.json file and its settings that make runs comparable.
struct ResultsFile {
  bool quick = false, footprint_guard = true;
  /// The internal navigator's planner settings as results.json records them (JSON text); a file
  /// written before they were recorded reads as the planner it ran (cost factor 15, unseen cells
  /// t = 0.5).
  std::string planner;
  /// The move_base parameters given over the shipped ones (their text; "" for none, and in a file
  /// from before they were recorded).
  std::string move_base_params;
  std::vector<TrialRecord> trials;
};
/// Reads `path` (results.json of a run). @throw std::runtime_error naming the file and what is wrong.
ResultsFile readResultsFile(const std::filesystem::path& path);

/// The tables a report's README is made of.
struct ReportTexts {
  std::string table1, obstacle_causes, table2, trial_draw, failures, orderings;
};
ReportTexts reportTexts(const EvalReport& report);

/// Writes table1.md, obstacle_causes.md, table2.md, trial_draw.md, failures.md (the non-empty
/// ones), results.json and README.md into `out`; `table3` (the training's ablation, TABLE3.md) is
/// copied as table3.md where it exists, and the README ends with a pointer to `findings`
/// (evaluation_findings.md, which says what the committed results show) where it exists.
ReportTexts writeReport(const EvalReport& report, const std::filesystem::path& out, const std::filesystem::path& table3,
                        const std::filesystem::path& findings);

// --- Pooling runs ----------------------------------------------------------------------------------

/// The trials of several runs in one list (trav_eval --pool): a trial (scene, seed, trial,
/// navigator, method) found again in a later file replaces the earlier one when `replace`
/// (counted in `replaced`), else it is refused. @throw std::runtime_error for a repeated trial
/// without `replace`, for one trial number with another start or goal (another trial draw) and for
/// runs whose footprint_guard or quick differ, or whose internal-navigator trials ran other planner
/// settings (a run without internal trials never used the planner).
std::vector<TrialRecord> poolTrials(const std::vector<ResultsFile>& runs, bool replace, std::size_t* replaced = nullptr);

/// A pooled row: Table 2's row over every seed of the pool, plus the seeds, the median closest
/// approach to an obstacle of the successful trials and the median largest tilt with the trials
/// past 30° (NaN unless every trial recorded it: max_tilt_deg absent).
struct PooledRow {
  NavRow row;
  std::vector<std::uint64_t> seeds;
  double closest_median = NAN;
  double tilt_median = NAN;
  int tilt_past_30 = 0;
};

/// One row per scene, navigator and method of `trials` (sorted by them), each row's trials in seed
/// and trial order; t_rel pairs a trial with ours' of the same scene, navigator, seed and number.
std::vector<PooledRow> pooledRows(const std::vector<TrialRecord>& trials);

/// The pooled rows as a Markdown table.
std::string pooledTable(const std::vector<PooledRow>& rows);

// --- The same trials run twice ---------------------------------------------------------------------

/// How often the same trial (scene, seed, trial, navigator, method) ended differently in two runs:
/// per scene, navigator and method, the trials both runs hold, those whose outcome differs, those
/// whose success differs, and the Wilson interval of the share that differs in success (trav_eval
/// --compare: how far apart two success rates must be before they differ).
struct RunToRunRow {
  std::string scene, navigator, method;
  int trials = 0, outcome_changed = 0, success_changed = 0;
  Interval success_changed_ci;
};
/// @throw std::runtime_error when the runs share no trial or a shared trial has another start or goal.
std::vector<RunToRunRow> compareRuns(const ResultsFile& a, const ResultsFile& b);

/// The rows as a Markdown table, with the trials whose outcome changed listed below.
std::string runToRunTable(const std::vector<RunToRunRow>& rows, const ResultsFile& a, const ResultsFile& b);

}  // namespace trav_costmap::eval
