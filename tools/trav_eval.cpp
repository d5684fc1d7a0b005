// trav_eval: the paper's experiments in the simulator with one command (launch_docs/evaluation.md).
// Costmap quality of every method along the scenes' routes against the ground truth (Table 1, ROC
// curves, side-by-side costmaps) and navigation trials with a planner over each method's real-time
// costmap (Table 2, trajectory plots), each with 95 % intervals, plus the training's ablation table,
// into one results folder.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "trav_costmap/core/grid_image.hpp"
#include "trav_costmap/eval/experiments.hpp"
#include "trav_costmap/eval/figures.hpp"
#include "trav_costmap/nn/safetensors.hpp"
#include "trav_costmap/sim/simulator.hpp"
#include "move_base_navigator.hpp"

using namespace trav_costmap;
using namespace trav_costmap::eval;
namespace fs = std::filesystem;

namespace {

const char* kUsage = R"(usage: trav_eval [options]

Runs the paper's experiments in the simulator for every scene and method and writes the results
folder: table1.md (costmap quality: Trav. accuracy, all-cell accuracy, AUC, MSE on the cells each
method observed, with 95 % bootstrap intervals over the drives), obstacle_causes.md (the mean t
on obstacle cells of the methods with the safety net, split by why a cell was not lethal),
roc_<scene>.png, costmaps_<scene>.png (camera and the methods' costmaps at one place), table2.md (navigation:
success rate with its Wilson interval, normalised trajectory length, time relative to ours, mean
stability, with bootstrap intervals over the trials), trajectories_<scene>.png, table3.md (the
training's ablation), results.json (every number and trial) and README.md (our tables beside the
paper's, and the orderings the intervals support). See launch_docs/evaluation.md.

options:
  --out DIR          results folder (default: results)
  --scenes LIST      comma-separated scene presets (default: forest,hill)
  --seeds LIST       evaluation seeds (default: 500,501,502, reserved for reported results; see
                     launch_docs/evaluation.md for which seeds are reserved for what)
  --methods LIST     ours, tns, hdif, ours_seg (ours on Fast-SCNN's semantics from the RGB image),
                     ours_no_safety_net, ours_seg_no_safety_net (default: ours,tns,hdif,ours_seg);
                     ours_octomap, ours_seg_octomap (and their _no_safety_net): the clouds
                     accumulated in a semantic OctoMap over the drive, as the node's
                     accumulate: octomap. oracle: the navigation upper bound (planner and guard on
                     the ground truth's obstacles and the vehicle's climbing limit; through
                     move_base: oracle_grid_node feeds the layers; not in Table 1).
                     Table 1 also scores every method with the safety net as it was before the net.
  --trials N         navigation trials per scene and seed (default: 10; --quick: 2)
  --routes LIST      costmap-evaluation routes (default: every route of the scene; --quick: trail)
  --route-seconds S  simulated seconds per costmap route at most (default: 60; --quick: 15)
  --weights-dir DIR  costnet.safetensors, costnet_hdif.safetensors and fastscnn.safetensors
                     (default: the source tree's weights/)
  --jobs N           drives and trials run in parallel, each in its own simulator (default: 2);
                     the results do not depend on it
  --threads N        inference threads per job (default: 1)
  --calibration MU,SIGMA  IMU calibration for the stability metric (default: the one stored in
                     the ours weights by training)
  --quick            one development seed (104), 2 trials per scene, shorter routes and trials: a
                     smoke test in minutes
  --no-navigation    costmap evaluation only
  --no-costmap       navigation only (no Table 1)
  --navigator LIST   who drives the navigation trials (default: internal): internal (the
                     evaluation's A* planner and pure-pursuit follower, in-process), move_base
                     (each trial on the ROS graph: trav_sim_node, move_base with the traversability
                     layer, goals through its action; needs the ROS navigation stack and the layer
                     plugin, runs near real time), or internal,move_base (both, side by side in
                     Table 2). The trials, seeds and outcome definitions are the same for both.
  --real-time-factor F  move_base: trav_sim_node's simulated seconds per wall second (default: 1.0,
                     what a 2-core machine keeps up with beside move_base and the network)
  --no-footprint-guard  navigation: send the path follower's commands unchecked (for measuring
                     what the footprint check does; launch_docs/evaluation.md)
  --help             this text
)";

// Seeds reserved for reported results (launch_docs/evaluation.md): nothing is chosen on them.
const char* kDefaultSeeds = "500,501,502";
const char* kDefaultMethods = "ours,tns,hdif,ours_seg";
const char* kQuickSeeds = "104";

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

nlohmann::json jsonNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
nlohmann::json jsonInterval(const Interval& i) { return {jsonNumber(i.lo), jsonNumber(i.hi)}; }

// "0.931 [0.902, 0.955]" with the same format for all three numbers.
std::string withInterval(const char* f, double v, const Interval& i, double scale = 1.0) {
  if (!std::isfinite(v)) return "–";
  return fmt(f, scale * v) + " [" + fmt(f, scale * i.lo) + ", " + fmt(f, scale * i.hi) + "]";
}

// --- Settings --------------------------------------------------------------------------------------

struct Settings {
  fs::path out;
  std::string weights_dir;
  std::vector<std::string> scenes, method_names, routes;  // routes empty: every route of the scene
  std::vector<std::uint64_t> seeds;
  int trials = 10, threads = 1, jobs = 2;
  double route_seconds = 60.0;
  bool quick = false, navigation = true, costmap = true, footprint_guard = true;
  std::vector<std::string> navigators;  // internal, move_base
  double real_time_factor = 1.0;
  std::string seeds_text, scenes_text;
};

std::vector<std::uint64_t> parseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  for (const auto& s : splitList(text)) {
    const long v = std::stol(s);
    if (v < 0) throw std::invalid_argument("--seeds: " + s + " is negative");
    if (v < 100) std::fprintf(stderr, "trav_eval: warning: seed %ld < 100 is a training, validation or test seed\n", v);
    else if (v < 500) std::fprintf(stderr, "trav_eval: note: seed %ld is a development seed, not held out\n", v);
    seeds.push_back(std::uint64_t(v));
  }
  return seeds;
}

// "internal", "move_base" or both, each once, in the order given.
std::vector<std::string> parseNavigators(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& n : splitList(text)) {
    if (n != "internal" && n != "move_base")
      throw std::invalid_argument("unknown --navigator '" + n + "' (expected internal, move_base or internal,move_base)");
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  if (out.empty()) throw std::invalid_argument("empty --navigator");
  return out;
}

bool uses(const Settings& s, const std::string& navigator) {
  return s.navigation && std::find(s.navigators.begin(), s.navigators.end(), navigator) != s.navigators.end();
}

Settings parseSettings(const cli::Options& opt) {
  Settings s;
  s.quick = opt.has("quick");
  s.out = opt.get("out", "results");
  s.weights_dir = opt.get("weights-dir", (fs::path(TRAV_SOURCE_DIR) / "weights").string());
  s.scenes_text = opt.get("scenes", "forest,hill");
  s.scenes = splitList(s.scenes_text);
  s.method_names = splitList(opt.get("methods", kDefaultMethods));
  // The smoke test runs on a development seed: its numbers are looked at by every CI run.
  s.seeds_text = opt.get("seeds", s.quick ? kQuickSeeds : kDefaultSeeds);
  s.seeds = parseSeeds(s.seeds_text);
  if (opt.has("routes")) s.routes = splitList(opt.get("routes", ""));
  else if (s.quick) s.routes = {"trail"};
  s.trials = int(opt.getInt("trials", s.quick ? 2 : 10));
  s.route_seconds = opt.getDouble("route-seconds", s.quick ? 15.0 : 60.0);
  s.threads = int(opt.getInt("threads", 1));
  s.jobs = int(opt.getInt("jobs", 2));
  s.navigation = !opt.has("no-navigation") && s.trials > 0;
  s.footprint_guard = !opt.has("no-footprint-guard");
  s.costmap = !opt.has("no-costmap");
  s.navigators = parseNavigators(opt.get("navigator", "internal"));
  s.real_time_factor = opt.getDouble("real-time-factor", 1.0);
  if (!(s.real_time_factor > 0 && s.real_time_factor <= 20))
    throw std::invalid_argument("--real-time-factor must be in (0, 20]");
  if (s.scenes.empty() || s.method_names.empty() || s.seeds.empty())
    throw std::invalid_argument("empty --scenes, --methods or --seeds");
  // The move_base graph runs the node with its per-cloud default; an accumulating method would
  // silently run as the plain one there.
  if (s.navigation && std::find(s.navigators.begin(), s.navigators.end(), "move_base") != s.navigators.end())
    for (const std::string& m : s.method_names)
      if (m.find("_octomap") != std::string::npos)
        throw std::invalid_argument("--navigator move_base does not run '" + m +
                                    "' (use --navigator internal or --no-navigation)");
  if (s.trials < 0 || !(s.route_seconds > 0) || s.threads < 1 || s.jobs < 1)
    throw std::invalid_argument("bad --trials, --route-seconds, --threads or --jobs");
  return s;
}

RiskCalibration calibrationFrom(const cli::Options& opt, const std::string& ours_weights) {
  if (opt.has("calibration")) {
    const auto parts = splitList(opt.get("calibration", ""));
    if (parts.size() != 2) throw std::invalid_argument("--calibration needs MU,SIGMA");
    RiskCalibration c{std::stod(parts[0]), std::stod(parts[1]), 0};
    if (!(c.sigma > 0)) throw std::invalid_argument("--calibration: SIGMA must be > 0");
    return c;
  }
  const nn::SafetensorsFile f = nn::SafetensorsFile::load(ours_weights);
  const auto& m = f.metadata();
  if (!m.count("calibration_mu") || !m.count("calibration_sigma")) {
    throw std::invalid_argument(ours_weights + " holds no IMU calibration (calibration_mu/sigma); pass --calibration MU,SIGMA");
  }
  return {std::stod(m.at("calibration_mu")), std::stod(m.at("calibration_sigma")), 0};
}

// --- Progress with an estimate of the time left -------------------------------------------------

class ProgressReport {
 public:
  explicit ProgressReport(double total_units)
      : total_(std::max(1.0, total_units)), start_(Clock::now()), tty_(isatty(STDERR_FILENO) != 0) {}
  // On a terminal, one line on stderr rewritten in place; into a file or pipe (a log), whole lines:
  // every finished unit, and a running one at most once a minute. `fraction` of the current unit
  // is done. Thread-safe.
  void line(const std::string& what, double fraction = 0.0) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Clock::time_point now = Clock::now();
    if (!tty_ && now - last_line_ < std::chrono::seconds(60)) return;
    last_line_ = now;
    print(what, fraction);
  }
  void finish(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ += 1.0;
    last_line_ = Clock::now();
    print(what, 0.0);
    if (tty_) std::fprintf(stderr, "\n");
  }

 private:
  using Clock = std::chrono::steady_clock;
  void print(const std::string& what, double fraction) const {
    const double done = done_ + std::clamp(fraction, 0.0, 1.0);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::string eta;
    if (done > 0.05) eta = fmt(" | %.0f min left", elapsed / done * (total_ - done) / 60.0);
    const std::string s = fmt("[%3.0f%%] ", 100.0 * done / total_) + what + eta;
    if (tty_) std::fprintf(stderr, "\r%-120s", s.substr(0, 120).c_str());
    else std::fprintf(stderr, "%s\n", s.c_str());
    std::fflush(stderr);
  }
  double total_, done_ = 0.0;
  Clock::time_point start_;
  Clock::time_point last_line_{};
  bool tty_;
  std::mutex mutex_;
};

// fn(0), ..., fn(n − 1) on `jobs` threads; the first exception is rethrown once all have stopped.
void parallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& fn) {
  std::mutex mutex;
  std::size_t next = 0;
  std::exception_ptr error;
  auto worker = [&] {
    while (true) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next >= n || error) return;
        i = next++;
      }
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::min<int>(jobs, int(n)); ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

std::vector<std::string> routesOf(const Settings& s, const sim::SimConfig& cfg) {
  if (!s.routes.empty()) return s.routes;
  std::vector<std::string> routes;
  for (const auto& [name, r] : cfg.routes) routes.push_back(name);
  return routes;
}

// --- Costmap evaluation ---------------------------------------------------------------------------

// One scored costmap: a method as it runs, or a method's predictions before its safety net.
struct CostmapSeries {
  std::string method;
  std::vector<float> prediction;       // every drive's fused cells, concatenated
  std::vector<CostmapTally> per_drive;  // the same cells per drive, for the bootstrap
  double update_ms = 0.0;
};

struct CostmapRow {
  std::string scene, method;
  CostmapScores scores;
  Interval trav_accuracy, all_accuracy, auc, mse, mean_traversable, mean_obstacle;
  double update_ms = 0.0;
  int drives = 0;
  std::optional<ObstacleCauseShares> causes;  // methods with the safety net
};

void addDrive(CostmapSeries& series, const std::vector<float>& mean, const std::vector<std::uint8_t>& truth, double ms) {
  series.prediction.insert(series.prediction.end(), mean.begin(), mean.end());
  series.per_drive.emplace_back();
  series.per_drive.back().add(mean, truth);
  series.update_ms += ms;
}

// Bootstrap over drives: each resample re-weights whole drives (a seed's route), so the interval
// says how much the scores depend on which ground was driven.
CostmapRow scoreSeries(const std::string& scene, const CostmapSeries& s, const std::vector<std::uint8_t>& truth,
                       std::uint64_t seed) {
  CostmapRow row{scene, s.method, scoreCostmap(s.prediction, truth), {}, {}, {}, {}, {}, {}, 0.0, int(s.per_drive.size()), std::nullopt};
  row.update_ms = s.update_ms / std::max<std::size_t>(1, s.per_drive.size());
  auto interval = [&](double CostmapScores::*field, std::uint64_t salt) {
    return bootstrapInterval(s.per_drive.size(), [&](const std::vector<int>& counts) {
      CostmapTally sum;
      for (std::size_t d = 0; d < counts.size(); ++d)
        if (counts[d]) sum.addScaled(s.per_drive[d], counts[d]);
      return sum.scores().*field;
    }, seed + salt, 1000);
  };
  row.trav_accuracy = interval(&CostmapScores::trav_accuracy, 1);
  row.all_accuracy = interval(&CostmapScores::all_accuracy, 2);
  row.auc = interval(&CostmapScores::auc, 3);
  row.mse = interval(&CostmapScores::mse, 4);
  row.mean_traversable = interval(&CostmapScores::mean_traversable, 5);
  row.mean_obstacle = interval(&CostmapScores::mean_obstacle, 6);
  return row;
}

// One drive's scored maps: per series (methods, then the before-the-net variants) the fused mean.
struct DriveMaps {
  std::vector<std::vector<float>> mean;
  std::vector<double> update_ms;
  std::vector<std::optional<ObstacleCauseShares>> causes;  // per method
  std::vector<std::uint8_t> truth;
  cv::Mat side_by_side;
};

DriveMaps runDrive(const std::string& scene, std::uint64_t seed, const std::string& route, const Settings& settings,
                   std::vector<EvalMethod> methods, ProgressReport& progress) {
  const sim::SimConfig cfg = sim::loadSimConfig(scene, seed);
  CostmapDriveConfig dc;
  dc.duration = settings.route_seconds;
  dc.snapshot_time = std::min(15.0, 0.6 * settings.route_seconds);
  const std::string tag = "[costmap] " + scene + " seed " + std::to_string(seed) + " route " + route;
  const CostmapDriveResult r =
      runCostmapDrive(cfg, route, methods, dc, [&](double f, const std::string&) { progress.line(tag, f); });
  DriveMaps d;
  for (std::size_t k = 0; k < methods.size(); ++k) {
    d.mean.push_back(r.fused[k].mean());
    d.update_ms.push_back(r.update_ms[k]);
    d.causes.push_back(r.obstacle_causes[k] ? std::optional(r.obstacle_causes[k]->summarise(r.truth)) : std::nullopt);
  }
  for (std::size_t k = 0; k < methods.size(); ++k) {
    if (!r.fused_without_net[k]) continue;
    d.mean.push_back(r.fused_without_net[k]->mean());
    d.update_ms.push_back(r.update_ms[k]);
  }
  d.truth = r.truth;
  if (!r.snapshots.empty()) {
    d.side_by_side = sideBySide(r.camera, r.snapshots,
                                scene + " (seed " + std::to_string(seed) + ", route " + route +
                                    "): camera, then each method's costmap; rainbow: red = 0 (impassable) .. purple = 1");
  }
  progress.finish(tag + ": done, " + std::to_string(r.frames) + " frames");
  return d;
}

std::vector<CostmapRow> evaluateCostmaps(const std::string& scene, const Settings& settings,
                                         const std::vector<EvalMethod>& methods, ProgressReport& progress) {
  std::vector<std::pair<std::uint64_t, std::string>> drives;
  for (std::uint64_t seed : settings.seeds)
    for (const std::string& route : routesOf(settings, sim::loadSimConfig(scene, seed))) drives.emplace_back(seed, route);
  std::vector<DriveMaps> maps(drives.size());
  parallelFor(drives.size(), settings.jobs, [&](std::size_t i) {
    maps[i] = runDrive(scene, drives[i].first, drives[i].second, settings, methods, progress);
  });
  std::vector<CostmapSeries> series;
  for (const EvalMethod& m : methods) series.push_back({m.name, {}, {}, 0.0});
  for (const EvalMethod& m : methods)
    if (m.safety_net) series.push_back({m.name + "_no_safety_net", {}, {}, 0.0});
  std::vector<std::uint8_t> truth;
  for (const DriveMaps& d : maps) {  // in drive order, whatever order they finished in
    for (std::size_t k = 0; k < series.size(); ++k) addDrive(series[k], d.mean[k], d.truth, d.update_ms[k]);
    truth.insert(truth.end(), d.truth.begin(), d.truth.end());
  }
  std::vector<CostmapRow> rows;
  std::vector<std::pair<std::string, CostmapScores>> curves;
  for (const CostmapSeries& s : series) {
    rows.push_back(scoreSeries(scene, s, truth, 7 * rows.size() + 11));
    if (rows.size() <= methods.size()) curves.emplace_back(s.method, rows.back().scores);
  }
  for (std::size_t k = 0; k < methods.size(); ++k) {
    for (const DriveMaps& d : maps) {
      if (!d.causes[k]) continue;
      if (!rows[k].causes) rows[k].causes.emplace();
      *rows[k].causes += *d.causes[k];
    }
  }
  writePng(plotRoc(curves, "ROC, " + scene + " (traversable = positive)"), (settings.out / ("roc_" + scene + ".png")).string(), "trav_eval");
  if (!maps.empty() && !maps.front().side_by_side.empty())
    writePng(maps.front().side_by_side, (settings.out / ("costmaps_" + scene + ".png")).string(), "trav_eval");
  return rows;
}

// --- Navigation -----------------------------------------------------------------------------------

struct NavRow {
  std::string scene, navigator, method;
  int trials = 0, successes = 0;
  double norm_length = NAN, rel_time = NAN, stability = NAN;
  Interval success_rate, norm_length_ci, rel_time_ci, stability_ci;
  std::map<std::string, int> outcomes;
};

// actionlib's GoalStatus of move_base's goal when the trial ended.
std::string moveBaseStateName(int state) {
  static const char* kNames[] = {"pending", "active", "preempted", "succeeded", "aborted", "rejected",
                                 "preempting", "recalling", "recalled", "lost"};
  return "move_base " + (state >= 0 && state < 10 ? std::string(kNames[state]) : std::string("without a goal status"));
}

nlohmann::json causeJson(const TrialResult& r) {
  if (!r.cause) return nullptr;
  const FailureCause& c = *r.cause;
  return {{"where", {c.where.x(), c.where.y()}}, {"slope_deg", c.slope_deg}, {"ground_class", c.ground_class},
          {"truth_traversable", c.truth_traversable}, {"method_t", jsonNumber(c.method_t)},
          {"obstacle_t", jsonNumber(c.obstacle_t)}, {"navigator", c.navigator}, {"messages", c.messages},
          {"summary", c.summary}};
}

nlohmann::json trialJson(const std::string& scene, std::uint64_t seed, std::size_t index, const Trial& trial,
                         const TrialResult& r) {
  return {{"scene", scene},          {"seed", seed},
          {"trial", index + 1},      {"method", r.method},
          {"start", {trial.start.x(), trial.start.y()}},
          {"goal", {trial.goal.x(), trial.goal.y()}},
          {"outcome", r.outcome},    {"success", r.success},
          {"time", r.time},          {"length", r.length},
          {"straight", r.straight},  {"stability", r.stability}, {"max_tilt_deg", r.max_tilt_deg},
          {"imu_samples", r.imu_samples}, {"replans", r.replans},
          {"update_ms", r.update_ms}, {"closest_obstacle", jsonNumber(r.closest_obstacle)},
          {"guarded_steps", r.guarded_steps}, {"cause", causeJson(r)}};
}

// The fair draw (start and goal where the vehicle can start, routes it can climb) of the scene.
TrialSelection trialSelectionOf(const Settings& settings, const sim::SimConfig& config) {
  TrialSelection sel = fairTrialSelection(config);
  sel.count = settings.trials;
  if (settings.quick) sel.min_distance = 8.0, sel.max_distance = 11.0;
  return sel;
}

// The seed's trials; what the draw rejected goes into results.json once per scene and seed.
std::vector<Trial> drawSeed(const std::string& scene, std::uint64_t seed, const Settings& settings,
                            const sim::SimConfig& config, const sim::World& world, const sim::GroundTruthGrid& gt,
                            const PlannerConfig& planner, nlohmann::json& results) {
  TrialDraw draw = drawTrials(world, gt, seed, trialSelectionOf(settings, config), planner);
  for (const auto& d : results["trial_draw"])
    if (d["scene"] == scene && d["seed"] == seed) return std::move(draw.trials);
  const TrialDrawCounts& n = draw.counts;
  results["trial_draw"].push_back({{"scene", scene}, {"seed", seed}, {"trials", draw.trials.size()},
                                   {"candidates", n.candidates}, {"off_map", n.off_map},
                                   {"near_obstacle", n.near_obstacle}, {"steep_start_or_goal", n.steep_start_or_goal},
                                   {"near_other_trial", n.near_other_trial},
                                   {"straight_line_easy", n.straight_line_easy}, {"no_path", n.no_path},
                                   {"not_climbable", n.not_climbable}});
  return std::move(draw.trials);
}

NavigationConfig navigationConfigOf(const Settings& settings) {
  NavigationConfig nav;
  if (settings.quick) nav.timeout_min = 40.0;
  nav.footprint_guard = settings.footprint_guard;
  return nav;
}

// One seed's trials of every method: result k · trials + i is method k on trial i; `extra` (empty
// or one per result) is merged into the trial's JSON.
struct SeedResults {
  std::string navigator;
  std::uint64_t seed = 0;
  std::vector<Trial> trials;
  std::vector<TrialResult> results;
  std::vector<nlohmann::json> extra;
};

// Files one seed's results by method (in trial order), into the trial list and the trajectory plot.
void collectSeed(const std::string& scene, const Settings& settings, const std::vector<EvalMethod>& methods,
                 SeedResults& sr, const sim::GroundTruthGrid& gt,
                 std::map<std::string, std::vector<TrialResult>>& by_method, nlohmann::json& trials_json) {
  std::vector<TrajectorySet> sets;
  const std::size_t n = sr.trials.size();
  for (std::size_t k = 0; k < methods.size(); ++k) {
    TrajectorySet set{methods[k].name, {}, {}};
    for (std::size_t i = 0; i < n; ++i) {
      TrialResult& r = sr.results[k * n + i];
      set.paths.push_back(r.trajectory);
      set.success.push_back(r.success);
      nlohmann::json j = trialJson(scene, sr.seed, i, sr.trials[i], r);
      j["navigator"] = sr.navigator;
      if (!sr.extra.empty()) j.update(sr.extra[k * n + i]);
      trials_json.push_back(std::move(j));
      by_method[methods[k].name].push_back(std::move(r));
    }
    sets.push_back(std::move(set));
  }
  if (sr.seed != settings.seeds.front()) return;
  const bool internal = sr.navigator == "internal";
  const std::string file = "trajectories_" + scene + (internal ? "" : "_" + sr.navigator) + ".png";
  writePng(plotTrajectories(gt, sr.trials, sets,
                            "navigation (" + sr.navigator + "), " + scene + " seed " + std::to_string(sr.seed)),
           (settings.out / file).string(), "trav_eval");
}

// Every method's trials on every seed of the scene, in the same order for every method.
std::map<std::string, std::vector<TrialResult>> runNavigation(const std::string& scene, const Settings& settings,
                                                              const std::vector<EvalMethod>& methods,
                                                              const RiskCalibration& calibration,
                                                              ProgressReport& progress, nlohmann::json& results) {
  nlohmann::json& trials_json = results["trials"];
  std::map<std::string, std::vector<TrialResult>> by_method;
  for (std::uint64_t seed : settings.seeds) {
    const sim::SimConfig cfg = sim::loadSimConfig(scene, seed);
    const sim::World world = sim::World::generate(cfg);
    const auto gt = sim::groundTruthGrid(world);
    const NavigationConfig nav = navigationConfigOf(settings);
    SeedResults sr{"internal", seed, drawSeed(scene, seed, settings, cfg, world, gt, nav.planner, results), {}, {}};
    const auto& trials = sr.trials;
    // Task k · trials + i: method k on trial i, each in its own simulator.
    sr.results.resize(methods.size() * trials.size());
    parallelFor(sr.results.size(), settings.jobs, [&](std::size_t task) {
      const std::size_t k = task / trials.size(), i = task % trials.size();
      EvalMethod method = methods[k];
      const std::string tag = "[navigation] " + scene + " seed " + std::to_string(seed) + " trial " +
                              std::to_string(i + 1) + "/" + std::to_string(trials.size()) + " " + method.name;
      progress.line(tag + " ...");
      sr.results[task] = runTrial(cfg, world, trials[i], method, nav, calibration);
      const TrialResult& r = sr.results[task];
      progress.finish(tag + ": " + r.outcome + fmt(" after %.1f s", r.time) + fmt(", %.1f m", r.length) +
                      fmt(" (straight %.1f m)", r.straight));
    });
    collectSeed(scene, settings, methods, sr, gt, by_method, trials_json);
  }
  return by_method;
}

// The same trials as runNavigation, each method on a ROS graph of its own per seed, through move_base.
std::map<std::string, std::vector<TrialResult>> runMoveBaseNavigation(const std::string& scene, const Settings& settings,
                                                                      const std::vector<EvalMethod>& methods,
                                                                      const RiskCalibration& calibration,
                                                                      ProgressReport& progress, nlohmann::json& results) {
  nlohmann::json& trials_json = results["trials"];
  std::map<std::string, std::vector<TrialResult>> by_method;
  for (std::uint64_t seed : settings.seeds) {
    const sim::SimConfig cfg = sim::loadSimConfig(scene, seed);
    const sim::World world = sim::World::generate(cfg);
    const auto gt = sim::groundTruthGrid(world);
    const NavigationConfig nav = navigationConfigOf(settings);
    SeedResults sr{"move_base", seed, drawSeed(scene, seed, settings, cfg, world, gt, nav.planner, results), {}, {}};
    const WorldGrid wg = worldGridOf(gt);
    const std::vector<float> unobserved(wg.size(), std::nanf(""));  // the layer's costmap stays in move_base
    const std::size_t n = sr.trials.size();
    sr.results.resize(methods.size() * n);
    sr.extra.resize(methods.size() * n);
    for (std::size_t k = 0; k < methods.size(); ++k) {
      const std::string name = scene + "_" + std::to_string(seed) + "_" + methods[k].name;
      const MoveBaseRun run{TRAV_SOURCE_DIR, settings.out / "move_base" / name, settings.real_time_factor, settings.threads};
      const std::string tag = "[move_base] " + scene + " seed " + std::to_string(seed) + " " + methods[k].name;
      auto on_trial = [&](const MoveBaseTrial& t) {
        const TrialResult& r = t.result;
        progress.finish(tag + " trial " + std::to_string(t.index + 1) + "/" + std::to_string(n) + ": " + r.outcome +
                        fmt(" after %.1f s", r.time) + fmt(", %.1f m", r.length) + fmt(" (straight %.1f m)", r.straight) +
                        fmt(", %.0f s wall", t.wall_seconds));
      };
      auto on_wait = [&](const std::string& what) { progress.line(tag + ": " + what); };
      for (MoveBaseTrial& t : runMoveBaseTrials(scene, seed, sr.trials, methods[k], nav, gt, calibration, run, on_trial, on_wait)) {
        if (!t.result.success && !t.result.cause && !t.result.trajectory.empty()) {
          t.result.cause = failureCause(t.result.outcome, t.result.trajectory.back(), world.terrain(), gt, wg, unobserved,
                                        moveBaseStateName(t.move_base_state));
          t.result.cause->messages = t.messages;
          if (!t.messages.empty()) t.result.cause->summary += "; move_base last said: " + t.messages.back();
        }
        sr.results[k * n + t.index] = std::move(t.result);
        sr.extra[k * n + t.index] = {{"wall_s", t.wall_seconds}, {"move_base_state", t.move_base_state}};
      }
    }
    collectSeed(scene, settings, methods, sr, gt, by_method, trials_json);
  }
  return by_method;
}

// Ratio of weighted sums over the resampled units; NaN when the denominator is empty.
double ratioOfSums(const std::vector<double>& num, const std::vector<double>& den, const std::vector<int>& counts) {
  double n = 0, d = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    n += counts[i] * num[i];
    d += counts[i] * den[i];
  }
  return d > 0 ? n / d : std::nan("");
}

NavRow summariseMethod(const std::string& scene, const std::string& navigator, const std::string& method,
                       const std::vector<TrialResult>& rs, const std::vector<TrialResult>* ours, std::uint64_t seed) {
  NavRow row;
  row.scene = scene;
  row.navigator = navigator;
  row.method = method;
  row.trials = int(rs.size());
  std::vector<double> length_ratio, stab_sum, stab_n, time_m, time_o;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const TrialResult& r = rs[i];
    row.outcomes[r.outcome]++;
    row.successes += r.success;
    length_ratio.push_back(r.success ? r.length / r.straight : NAN);
    stab_sum.push_back(r.stability * double(r.imu_samples));
    stab_n.push_back(double(r.imu_samples));
    const bool both = ours && i < ours->size() && r.success && (*ours)[i].success;
    time_m.push_back(both ? r.time : 0.0);
    time_o.push_back(both ? (*ours)[i].time : 0.0);
  }
  const std::vector<int> all(rs.size(), 1);
  row.success_rate = wilsonInterval(row.successes, row.trials);
  double sum = 0;
  int n = 0;
  for (double v : length_ratio)
    if (std::isfinite(v)) sum += v, ++n;
  row.norm_length = n ? sum / n : NAN;
  row.norm_length_ci = bootstrapMean(length_ratio, seed + 1);
  row.stability = ratioOfSums(stab_sum, stab_n, all);
  row.stability_ci = bootstrapInterval(rs.size(), [&](const std::vector<int>& c) { return ratioOfSums(stab_sum, stab_n, c); }, seed + 2);
  if (ours) {
    row.rel_time = ratioOfSums(time_m, time_o, all);
    row.rel_time_ci = bootstrapInterval(rs.size(), [&](const std::vector<int>& c) { return ratioOfSums(time_m, time_o, c); }, seed + 3);
  }
  return row;
}

// --- Tables, orderings and the README -----------------------------------------------------------

std::string costmapTable(const std::vector<CostmapRow>& rows) {
  std::ostringstream t;
  t << "| Scene | Method | Trav. Acc (%) ↑ | aAcc (%) ↑ | AUC ↑ | MSE ↓ | mean t, traversable | mean t, obstacle | cells (obstacle) | update (ms) |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CostmapRow& r : rows) {
    t << "| " << r.scene << " | " << r.method << " | " << withInterval("%.1f", r.scores.trav_accuracy, r.trav_accuracy, 100)
      << " | " << withInterval("%.1f", r.scores.all_accuracy, r.all_accuracy, 100) << " | "
      << withInterval("%.3f", r.scores.auc, r.auc) << " | " << withInterval("%.3f", r.scores.mse, r.mse) << " | "
      << withInterval("%.3f", r.scores.mean_traversable, r.mean_traversable) << " | "
      << withInterval("%.3f", r.scores.mean_obstacle, r.mean_obstacle) << " | " << r.scores.cells << " ("
      << (r.scores.cells - r.scores.traversable) << ") | " << fmt("%.1f", r.update_ms) << " |\n";
  }
  return t.str();
}

// Table 1's mean t on obstacle cells of the methods with the safety net, split by cause
// (obstacle_causes.hpp): each cause's part of the mean and its share of the observations.
std::string obstacleCausesTable(const std::vector<CostmapRow>& rows) {
  std::ostringstream t;
  t << "| Scene | Method | mean t, obstacle";
  for (std::size_t c = 0; c < kNumObstacleCauses; ++c) t << " | " << obstacleCauseName(ObstacleCause(c));
  t << " |\n|---|---|---";
  for (std::size_t c = 0; c < kNumObstacleCauses; ++c) t << "|---";
  t << "|\n";
  bool any = false;
  for (const CostmapRow& r : rows) {
    if (!r.causes) continue;
    any = true;
    t << "| " << r.scene << " | " << r.method << " | " << fmt("%.3f", r.scores.mean_obstacle);
    for (std::size_t c = 0; c < kNumObstacleCauses; ++c) {
      const auto cause = ObstacleCause(c);
      t << " | " << fmt("%.3f", r.causes->part(cause)) << fmt(" (%.0f %%)", 100.0 * r.causes->observationShare(cause));
    }
    t << " |\n";
  }
  return any ? t.str() : "";
}

std::string navigationTable(const std::vector<NavRow>& rows) {
  std::ostringstream t;
  t << "| Scene | Navigator | Method | trials | R_success (%) ↑ | L̄ (→1) | t_rel ↓ | S̄ ↑ | outcomes |\n"
    << "|---|---|---|---|---|---|---|---|---|\n";
  for (const NavRow& r : rows) {
    std::string outcomes;
    for (const auto& [k, v] : r.outcomes) outcomes += (outcomes.empty() ? "" : ", ") + k + " " + std::to_string(v);
    const double rate = r.trials ? double(r.successes) / r.trials : NAN;
    t << "| " << r.scene << " | " << r.navigator << " | " << r.method << " | " << r.trials << " | "
      << withInterval("%.1f", rate, r.success_rate, 100)
      << " | " << withInterval("%.3f", r.norm_length, r.norm_length_ci) << " | "
      << withInterval("%.3f", r.rel_time, r.rel_time_ci) << " | " << withInterval("%.3f", r.stability, r.stability_ci)
      << " | " << outcomes << " |\n";
  }
  return t.str();
}

// Rows compared with each other: a scene's costmaps; a scene's trials with one navigator.
std::string groupOf(const CostmapRow& r) { return r.scene; }
std::string groupOf(const NavRow& r) { return r.scene + " (" + r.navigator + ")"; }

// "a > b" for every pair of rows of one group whose intervals do not overlap.
template <typename Row>
std::vector<std::string> supportedOrderings(const std::vector<Row>& rows, const std::string& metric,
                                            double (*value)(const Row&), Interval (*interval)(const Row&),
                                            bool higher_is_better) {
  std::vector<std::string> out;
  for (const Row& a : rows) {
    for (const Row& b : rows) {
      if (groupOf(a) != groupOf(b) || &a == &b) continue;
      const Interval ia = interval(a), ib = interval(b);
      if (!(std::isfinite(ia.lo) && std::isfinite(ib.lo))) continue;
      const bool better = higher_is_better ? ia.lo > ib.hi : ia.hi < ib.lo;
      if (better) {
        out.push_back(groupOf(a) + ", " + metric + ": " + a.method + fmt(" (%.3f)", value(a)) + " better than " + b.method +
                      fmt(" (%.3f)", value(b)));
      }
    }
  }
  return out;
}

std::string orderingsSection(const std::vector<CostmapRow>& costmap, const std::vector<NavRow>& nav) {
  std::vector<std::string> lines = supportedOrderings<CostmapRow>(
      costmap, "AUC", [](const CostmapRow& r) { return r.scores.auc; }, [](const CostmapRow& r) { return r.auc; }, true);
  const auto success = supportedOrderings<NavRow>(
      nav, "success rate", [](const NavRow& r) { return r.trials ? double(r.successes) / r.trials : NAN; },
      [](const NavRow& r) { return r.success_rate; }, true);
  lines.insert(lines.end(), success.begin(), success.end());
  std::ostringstream o;
  o << "## Orderings the intervals support (this run)\n\nPairs of methods whose 95 % intervals do not overlap "
       "(a conservative test); any other pair of this run cannot be ordered.\n\n";
  if (lines.empty()) o << "- none\n";
  for (const auto& l : lines) o << "- " << l << "\n";
  return o.str() + "\n";
}

// The paper's Tables 1 and 2, for the README's side-by-side comparison.
const char* kPaperTables = R"(| Scene | Method | Trav. Acc ↑ | aAcc ↑ | AUC ↑ | MSE ↓ |
|---|---|---|---|---|---|
| hill | TNS | 86.34 | 86.12 | 0.894 | **0.117** |
| hill | HDIF | 14.80 | 55.95 | 0.695 | 0.662 |
| hill | ours | **92.39** | **91.52** | **0.897** | 0.149 |
| forest | TNS | 40.73 | 42.07 | **0.920** | 0.405 |
| forest | HDIF | 2.56 | 5.00 | 0.795 | 0.463 |
| forest | ours | **99.07** | **97.48** | 0.914 | **0.0581** |

| Scene | Method | R_success (%) ↑ | L̄ (→1) | t_rel ↓ | S̄ ↑ |
|---|---|---|---|---|---|
| hill | TNS | 47.46 | 1.505 | 1.648 | 0.727 |
| hill | HDIF | 29.28 | 2.647 | 3.658 | 0.712 |
| hill | ours | **100** | **1.103** | **1.000** | **0.799** |
| forest | TNS | 40.48 | 1.407 | 1.890 | 0.758 |
| forest | HDIF | 69.67 | **1.090** | 1.047 | 0.799 |
| forest | ours | **96.82** | 1.098 | **1.000** | **0.882** |
)";

std::string readText(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Per cause: its part of the mean t on obstacle cells and its observations; null without the net.
nlohmann::json obstacleCausesJson(const CostmapRow& r) {
  if (!r.causes) return nullptr;
  nlohmann::json j = {{"cells", r.causes->cells}};
  for (std::size_t c = 0; c < kNumObstacleCauses; ++c) {
    const auto cause = ObstacleCause(c);
    j[std::string(obstacleCauseName(cause))] = {{"part", r.causes->part(cause)}, {"observations", r.causes->observations[c]}};
  }
  return j;
}

nlohmann::json costmapJson(const CostmapRow& r) {
  return {{"scene", r.scene},
          {"method", r.method},
          {"drives", r.drives},
          {"trav_accuracy", r.scores.trav_accuracy},
          {"trav_accuracy_ci", jsonInterval(r.trav_accuracy)},
          {"all_accuracy", r.scores.all_accuracy},
          {"all_accuracy_ci", jsonInterval(r.all_accuracy)},
          {"auc", r.scores.auc},
          {"auc_ci", jsonInterval(r.auc)},
          {"mse", r.scores.mse},
          {"mse_ci", jsonInterval(r.mse)},
          {"mean_traversable", r.scores.mean_traversable},
          {"mean_traversable_ci", jsonInterval(r.mean_traversable)},
          {"mean_obstacle", r.scores.mean_obstacle},
          {"mean_obstacle_ci", jsonInterval(r.mean_obstacle)},
          {"cells", r.scores.cells},
          {"traversable_cells", r.scores.traversable},
          {"update_ms", r.update_ms},
          {"obstacle_causes", obstacleCausesJson(r)}};
}

nlohmann::json navigationJson(const NavRow& r) {
  return {{"scene", r.scene},
          {"navigator", r.navigator},
          {"method", r.method},
          {"trials", r.trials},
          {"successes", r.successes},
          {"success_rate", r.trials ? double(r.successes) / r.trials : 0.0},
          {"success_rate_ci", jsonInterval(r.success_rate)},
          {"norm_length", jsonNumber(r.norm_length)},
          {"norm_length_ci", jsonInterval(r.norm_length_ci)},
          {"rel_time", jsonNumber(r.rel_time)},
          {"rel_time_ci", jsonInterval(r.rel_time_ci)},
          {"stability", jsonNumber(r.stability)},
          {"stability_ci", jsonInterval(r.stability_ci)},
          {"outcomes", r.outcomes}};
}

// Every failed trial's cause: counts by outcome and navigator state per scene, navigator and
// method, then one line per trial (launch_docs/evaluation.md).
std::string failureTable(const nlohmann::json& trials) {
  std::map<std::string, std::map<std::string, int>> counts;
  std::ostringstream lines;
  for (const auto& t : trials) {
    if (t["success"].get<bool>()) continue;
    const std::string row = t["scene"].get<std::string>() + " | " + t["navigator"].get<std::string>() + " | " +
                            t["method"].get<std::string>();
    const bool has = !t["cause"].is_null();
    const std::string kind = t["outcome"].get<std::string>() + " / " +
                             (has ? t["cause"]["navigator"].get<std::string>() : std::string("no cause"));
    ++counts[row][kind];
    lines << "- " << row << ", seed " << t["seed"] << " trial " << t["trial"] << ": "
          << (has ? t["cause"]["summary"].get<std::string>() : t["outcome"].get<std::string>()) << "\n";
  }
  if (counts.empty()) return "";
  std::ostringstream out;
  out << "| scene | navigator | method | failures | outcome / navigator |\n|---|---|---|---|---|\n";
  for (const auto& [row, kinds] : counts) {
    int n = 0;
    std::string text;
    for (const auto& [kind, c] : kinds) {
      n += c;
      text += (text.empty() ? "" : ", ") + kind + " " + std::to_string(c);
    }
    out << "| " << row << " | " << n << " | " << text << " |\n";
  }
  out << "\nEach failed trial (where the robot stopped, the ground there, the method's t there and on the "
         "obstacles within 1 m):\n\n" << lines.str();
  return out.str();
}

// What the fair trial draw rejected, per scene over its seeds (launch_docs/evaluation.md).
std::string trialDrawTable(const nlohmann::json& draws) {
  static const char* kReasons[] = {"off_map", "near_obstacle", "steep_start_or_goal", "near_other_trial",
                                   "straight_line_easy", "no_path", "not_climbable"};
  std::map<std::string, std::map<std::string, std::size_t>> by_scene;
  for (const auto& d : draws) {
    auto& sum = by_scene[d["scene"].get<std::string>()];
    for (const char* k : {"trials", "candidates"}) sum[k] += d[k].get<std::size_t>();
    for (const char* k : kReasons) sum[k] += d[k].get<std::size_t>();
  }
  if (by_scene.empty()) return "";
  std::ostringstream t;
  t << "| scene | trials | candidates |";
  for (const char* k : kReasons) t << " " << k << " |";
  t << "\n|---|---|---|";
  for (std::size_t i = 0; i < std::size(kReasons); ++i) t << "---|";
  t << "\n";
  for (auto& [scene, sum] : by_scene) {
    t << "| " << scene << " | " << sum["trials"] << " | " << sum["candidates"] << " |";
    for (const char* k : kReasons) t << " " << sum[k] << " |";
    t << "\n";
  }
  return t.str();
}

void writeReadme(const Settings& s, double minutes, const std::string& t1, const std::string& causes,
                 const std::string& t2, const std::string& draw, const std::string& failures,
                 const std::string& orderings) {
  std::ofstream readme(s.out / "README.md");
  readme << "# Evaluation results\n\n"
         << "Written by `trav_eval" << (s.quick ? " --quick" : "") << "` in " << fmt("%.1f", minutes)
         << " minutes (scenes " << s.scenes_text << ", seeds " << s.seeds_text << ", " << s.trials
         << " trials per scene and seed). How every number is computed: launch_docs/evaluation.md. "
         << "Every number and trial: results.json. Brackets are 95 % intervals: Wilson for success "
         << "rates, percentile bootstrap over the trials for the other navigation metrics and over the "
         << "drives (a seed's route) for the costmap metrics.\n\n"
         << "## Table 1: costmap quality (this run)\n\n" << t1
         << "\nRows named `_no_safety_net` are the same predictions before the geometric safety net. "
         << "ROC curves: roc_<scene>.png; the methods at one place: costmaps_<scene>.png.\n\n";
  if (!causes.empty()) {
    readme << "### Why obstacle cells are not lethal\n\n"
           << "The mean t on obstacle cells of each method with the safety net, split by what each observation "
              "of a cell was (launch_docs/evaluation.md): each cause's part of the mean (the parts add up to it) "
              "and, in brackets, its share of the observations. Lethal observations add nothing; sparse: fewer "
              "points than the net's min_points, so the net did not judge the cell; pushable class: high grass, "
              "which the net leaves; below the step: judged, no step above max_step.\n\n"
           << causes << "\n";
  }
  if (!draw.empty()) {
    readme << "## The trial draw\n\nCandidates the draw rejected, each by the first rule it failed (start and "
              "goal on ground the vehicle can start on, a blocked or rough straight line, a route around the "
              "obstacles and over ground it climbs: launch_docs/evaluation.md):\n\n"
           << draw << "\n";
  }
  if (!t2.empty()) {
    readme << "## Table 2: navigation (this run)\n\n" << t2
           << "\nNavigator: `internal` is the evaluation's A* planner and pure-pursuit follower with the footprint "
              "guard, in-process; `move_base` is move_base with the traversability layer on the ROS graph "
              "(launch_docs/evaluation.md). Trajectories (first seed): trajectories_<scene>.png "
              "(internal), trajectories_<scene>_move_base.png.\n\n";
  }
  if (!failures.empty()) readme << "## Why trials failed (this run)\n\n" << failures << "\n";
  readme << orderings;
  if (fs::exists(s.out / "table3.md")) readme << "## Table 3: ablation (from training)\n\n" << readText(s.out / "table3.md") << "\n";
  readme << "## The paper's Tables 1 and 2\n\n" << kPaperTables << "\n";
  const fs::path findings = fs::path(TRAV_SOURCE_DIR) / "launch_docs" / "evaluation_findings.md";
  if (fs::exists(findings)) readme << readText(findings);
}

// Tables, results.json and the README.
void writeResults(const Settings& settings, std::chrono::steady_clock::time_point t_start,
                  const std::vector<CostmapRow>& costmap_rows, const std::vector<NavRow>& nav_rows, nlohmann::json& results) {
  for (const CostmapRow& r : costmap_rows) results["costmap"].push_back(costmapJson(r));
  for (const NavRow& r : nav_rows) results["navigation"].push_back(navigationJson(r));
  const std::string t1 = costmapTable(costmap_rows), t2 = nav_rows.empty() ? "" : navigationTable(nav_rows);
  const std::string causes = obstacleCausesTable(costmap_rows);
  const std::string orderings = orderingsSection(costmap_rows, nav_rows);
  std::ofstream(settings.out / "table1.md") << t1;
  if (!causes.empty()) std::ofstream(settings.out / "obstacle_causes.md") << causes;
  if (!t2.empty()) std::ofstream(settings.out / "table2.md") << t2;
  const fs::path table3 = fs::path(settings.weights_dir) / "TABLE3.md";
  if (fs::exists(table3)) fs::copy_file(table3, settings.out / "table3.md", fs::copy_options::overwrite_existing);
  const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() / 60.0;
  results["minutes"] = minutes;
  std::ofstream(settings.out / "results.json") << results.dump(2) << "\n";
  const std::string draw = trialDrawTable(results["trial_draw"]);
  if (!draw.empty()) std::ofstream(settings.out / "trial_draw.md") << draw;
  const std::string failures = failureTable(results["trials"]);
  if (!failures.empty()) std::ofstream(settings.out / "failures.md") << failures;
  writeReadme(settings, minutes, t1, causes, t2, draw, failures, orderings);
  std::fprintf(stderr, "trav_eval: done in %.1f min; results in %s\n", minutes, settings.out.c_str());
  std::printf("%s\n%s\n%s", t1.c_str(), t2.c_str(), orderings.c_str());
}

// Progress units: one per costmap drive, one per trial and navigator.
double progressUnits(const Settings& settings, std::size_t methods) {
  double units = 0;
  for (const auto& scene : settings.scenes) {
    if (!settings.costmap) break;
    for (std::uint64_t seed : settings.seeds) units += double(routesOf(settings, sim::loadSimConfig(scene, seed)).size());
  }
  const double per_method = double(settings.scenes.size() * settings.seeds.size()) * settings.trials;
  if (settings.navigation) units += per_method * double(methods) * double(settings.navigators.size());
  return units;
}

// Table 2's rows of one scene for every navigator of the run.
void navigateScene(const std::string& scene, const Settings& settings, const std::vector<EvalMethod>& methods,
                   const RiskCalibration& calibration, ProgressReport& progress, nlohmann::json& results,
                   std::vector<NavRow>& nav_rows) {
  for (const std::string& navigator : settings.navigators) {
    const auto by_method = navigator == "internal"
                               ? runNavigation(scene, settings, methods, calibration, progress, results)
                               : runMoveBaseNavigation(scene, settings, methods, calibration, progress, results);
    const std::vector<TrialResult>* ours = by_method.count("ours") ? &by_method.at("ours") : nullptr;
    for (const EvalMethod& m : methods)
      nav_rows.push_back(summariseMethod(scene, navigator, m.name, by_method.at(m.name), ours, 101 + nav_rows.size()));
  }
}

int run(const cli::Options& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  const Settings settings = parseSettings(opt);
  std::vector<EvalMethod> methods;
  for (const auto& m : settings.method_names) methods.push_back(makeEvalMethod(m, settings.weights_dir, settings.threads));
  // Before anything runs: a missing navigation stack is reported now, not after Table 1.
  if (uses(settings, "move_base")) requireMoveBaseStack(TRAV_SOURCE_DIR);
  const RiskCalibration calibration = calibrationFrom(opt, settings.weights_dir + "/costnet.safetensors");
  fs::create_directories(settings.out);
  std::fprintf(stderr, "trav_eval: scenes %s, seeds %s, methods %s, %d trials per scene and seed%s, navigator %s, %d jobs -> %s\n",
               settings.scenes_text.c_str(), settings.seeds_text.c_str(), opt.get("methods", kDefaultMethods).c_str(),
               settings.trials, settings.quick ? " (quick)" : "", opt.get("navigator", "internal").c_str(), settings.jobs,
               settings.out.c_str());
  ProgressReport progress(progressUnits(settings, methods.size()));

  nlohmann::json results = {{"quick", settings.quick},
                            {"footprint_guard", settings.footprint_guard},
                            {"jobs", settings.jobs},
                            {"threads_per_job", settings.threads},
                            {"seeds", settings.seeds},
                            {"methods", settings.method_names},
                            {"navigators", settings.navigation ? settings.navigators : std::vector<std::string>{}},
                            {"calibration", {{"mu", calibration.mu}, {"sigma", calibration.sigma}}},
                            {"trials", nlohmann::json::array()},
                            {"trial_draw", nlohmann::json::array()}};
  if (uses(settings, "move_base")) results["move_base_real_time_factor"] = settings.real_time_factor;
  std::vector<CostmapRow> costmap_rows;
  std::vector<NavRow> nav_rows;
  for (const std::string& scene : settings.scenes) {
    if (settings.costmap) {
      std::vector<EvalMethod> scored;  // the oracle has no costmap to score: navigation only
      for (const EvalMethod& m : methods)
        if (!m.oracle) scored.push_back(m);
      const auto rows = evaluateCostmaps(scene, settings, scored, progress);
      costmap_rows.insert(costmap_rows.end(), rows.begin(), rows.end());
    }
    if (settings.navigation) navigateScene(scene, settings, methods, calibration, progress, results, nav_rows);
  }
  writeResults(settings, t_start, costmap_rows, nav_rows, results);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    cli::Options opt(argc, argv, 1, kUsage,
                     {"out", "scenes", "seeds", "methods", "trials", "routes", "route-seconds", "weights-dir", "threads",
                      "jobs", "calibration", "navigator", "real-time-factor"},
                     {"quick", "no-navigation", "no-costmap", "no-footprint-guard"});
    if (opt.helpRequested()) return 0;
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << "\ntrav_eval: " << e.what() << "\n";
    return 2;
  }
}
