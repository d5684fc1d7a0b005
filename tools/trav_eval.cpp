// trav_eval: the paper's experiments in the simulator with one command (launch_docs/evaluation.md).
// Parses the options, runs eval::runEvaluation (evaluation.hpp) with the move_base navigator of
// eval/move_base_navigator.hpp, and writes the results folder with eval::writeReport (report.hpp); with
// --pool it pools the trials of earlier runs instead.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "trav_costmap/eval/evaluation.hpp"
#include "trav_costmap/eval/report.hpp"
#include "trav_costmap/nn/safetensors.hpp"
#include "trav_costmap/eval/move_base_navigator.hpp"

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
success rate with its Wilson interval and over the oracle's, normalised trajectory length, time
relative to ours, mean stability, with bootstrap intervals over the trials), trajectories_<scene>.png, table3.md (the
training's ablation), results.json (every number and trial) and README.md (our tables beside the
paper's, and the orderings the intervals support). See launch_docs/evaluation.md.
With --pool, writes no experiment: it pools the trials of earlier runs into one table.

options:
  --out DIR          results folder (default: results)
  --scenes LIST      comma-separated scene presets (default: forest,hill)
  --seeds LIST       evaluation seeds (default: 500,501,502, reserved for reported results; see
                     launch_docs/evaluation.md for which seeds are reserved for what)
  --methods LIST     ours, tns, hdif, ours_seg (ours on Fast-SCNN's semantics from the RGB image),
                     ours_no_safety_net, ours_seg_no_safety_net (default: ours,tns,hdif,ours_seg,
                     oracle);
                     ours_octomap, ours_seg_octomap (and their _no_safety_net): the clouds
                     accumulated in a semantic OctoMap over the drive, as the node's
                     accumulate: octomap. oracle: the navigation upper bound (planner and guard on
                     the ground truth's obstacles and the vehicle's climbing limit; through
                     move_base: oracle_grid_node feeds the layers; not in Table 1; Table 2 gives
                     each method's success rate over the oracle's).
                     Table 1 also scores every method with the safety net as it was before the net.
  --trials N         navigation trials per scene and seed (default: 10; --quick: 2)
  --routes LIST      costmap-evaluation routes (default: every route of the scene; --quick: trail)
  --route-seconds S  simulated seconds per costmap route at most (default: 60; --quick: 15)
  --weights-dir DIR  costnet.safetensors, costnet_hdif.safetensors and fastscnn.safetensors
                     (default: the source tree's weights/)
  --jobs N           drives and trials run in parallel, each in its own simulator (default: 2);
                     the results do not depend on it
  --threads N        inference threads per job (default: 1)
  --config FILE      the node's YAML (launch_docs/config/traversability_node.yaml): every method
                     runs with its grid, feature, safety-net, network and TNS keys, as the node
                     would (through move_base the node loads the file); each row keeps its method,
                     weights, segmenter, accumulation and safety-net switch, and HDIF its class rule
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
  --move-base-params FILE  move_base: a YAML of move_base parameters loaded over the shipped
                     launch_docs/config ones, in move_base's namespace (e.g. "DWAPlannerROS:
                     {sim_time: 3.0}"; for variants of the navigation setup); results.json keeps
                     its text, and --pool refuses runs whose move_base parameters differ
  --planner K=V,...   the internal navigator's planner (launch_docs/evaluation.md): cost_factor
                     (default 5), unknown_traversability (0.8), inflation_cost (0.6),
                     inscribed_radius (0.6), inflation_radius (1.0); the trials are drawn with the
                     defaults, so every variant drives the same ones
  --no-footprint-guard  navigation: send the path follower's commands unchecked (for measuring
                     what the footprint check does; launch_docs/evaluation.md)
  --pool LIST        comma-separated results folders (or results.json files) of earlier runs:
                     their trials in one table per scene, navigator and method (Table 2's columns
                     and intervals, plus seeds, goals, the median closest approach and the median
                     largest tilt), written to <out>/pooled.md and printed; a trial in two runs is
                     refused, as are runs of different trial draws or settings
  --replace          --pool: a trial found again in a later run replaces the earlier one
  --compare A,B      two results folders (or results.json files) of the same trials run twice:
                     per scene, navigator and method, how many trials ended differently
                     (<out>/run_to_run.md, printed): how far apart two rows must be to differ
  --help             this text
)";

// Seeds reserved for reported results (launch_docs/evaluation.md): nothing is chosen on them.
const char* kDefaultSeeds = "500,501,502";
const char* kQuickSeeds = "104";

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string joinList(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ",") + s;
  return out;
}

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

EvalSettings parseSettings(const cli::Options& opt) {
  EvalSettings s;
  s.quick = opt.has("quick");
  s.out = opt.get("out", "results");
  s.scenes = splitList(opt.get("scenes", "forest,hill"));
  // The smoke test runs on a development seed: its numbers are looked at by every CI run.
  s.seeds = parseSeeds(opt.get("seeds", s.quick ? kQuickSeeds : kDefaultSeeds));
  if (opt.has("routes")) s.routes = splitList(opt.get("routes", ""));
  else if (s.quick) s.routes = {"trail"};
  s.trials = int(opt.getInt("trials", s.quick ? 2 : 10));
  s.route_seconds = opt.getDouble("route-seconds", s.quick ? 15.0 : 60.0);
  s.threads = int(opt.getInt("threads", 1));
  s.jobs = int(opt.getInt("jobs", 2));
  s.navigation = !opt.has("no-navigation") && s.trials > 0;
  s.footprint_guard = !opt.has("no-footprint-guard");
  if (opt.has("planner")) s.planner = parsePlannerSettings(opt.get("planner", ""));
  s.costmap = !opt.has("no-costmap");
  s.navigators = parseNavigators(opt.get("navigator", "internal"));
  s.real_time_factor = opt.getDouble("real-time-factor", 1.0);
  if (opt.has("move-base-params")) s.move_base_params = fs::absolute(opt.get("move-base-params", ""));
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

// --pool: the trials of earlier runs in one table.
int pool(const cli::Options& opt) {
  std::vector<ResultsFile> runs;
  for (const std::string& p : splitList(opt.get("pool", ""))) {
    const fs::path path = fs::is_directory(p) ? fs::path(p) / "results.json" : fs::path(p);
    runs.push_back(readResultsFile(path));
  }
  if (runs.empty()) throw std::invalid_argument("--pool needs results folders");
  std::size_t replaced = 0;
  const std::vector<TrialRecord> trials = poolTrials(runs, opt.has("replace"), &replaced);
  if (replaced) std::fprintf(stderr, "trav_eval: %zu trials replaced by later runs\n", replaced);
  const std::string table = pooledTable(pooledRows(trials));
  const fs::path out = opt.get("out", "results");
  fs::create_directories(out);
  std::ofstream(out / "pooled.md") << table;
  std::printf("%s", table.c_str());
  std::fprintf(stderr, "trav_eval: %zu trials of %zu runs pooled into %s\n", trials.size(), runs.size(),
               (out / "pooled.md").c_str());
  return 0;
}

// --compare: the same trials of two runs, side by side.
int compare(const cli::Options& opt) {
  std::vector<ResultsFile> runs;
  for (const std::string& p : splitList(opt.get("compare", ""))) {
    const fs::path path = fs::is_directory(p) ? fs::path(p) / "results.json" : fs::path(p);
    runs.push_back(readResultsFile(path));
  }
  if (runs.size() != 2) throw std::invalid_argument("--compare needs two results folders, A,B");
  const std::string table = runToRunTable(compareRuns(runs[0], runs[1]), runs[0], runs[1]);
  const fs::path out = opt.get("out", "results");
  fs::create_directories(out);
  std::ofstream(out / "run_to_run.md") << table;
  std::printf("%s", table.c_str());
  return 0;
}

// One move_base graph per scene, seed and method, its logs under <out>/move_base/.
MoveBaseNavigator moveBaseNavigator(const EvalSettings& settings) {
  return [settings](const MoveBaseJob& job, const std::function<void(const MoveBaseTrial&)>& on_trial,
                    const std::function<void(const std::string&)>& on_wait) {
    const std::string name = job.scene + "_" + std::to_string(job.seed) + "_" + job.method.name;
    const MoveBaseRun run{TRAV_SOURCE_DIR, settings.out / "move_base" / name, settings.real_time_factor, settings.threads,
                          settings.move_base_params.string()};
    return runMoveBaseTrials(job.scene, job.seed, job.trials, job.method, job.nav, job.gt, job.calibration, run,
                             on_trial, on_wait);
  };
}

int run(const cli::Options& opt) {
  if (opt.has("pool")) return pool(opt);
  if (opt.has("compare")) return compare(opt);
  const EvalSettings settings = parseSettings(opt);
  const std::vector<std::string> names =
      opt.has("methods") ? splitList(opt.get("methods", "")) : defaultEvalMethods();
  checkEvalSettings(settings, names);
  const std::string weights_dir = opt.get("weights-dir", (fs::path(TRAV_SOURCE_DIR) / "weights").string());
  std::vector<EvalMethod> methods;
  for (const auto& m : names) methods.push_back(makeEvalMethod(m, weights_dir, settings.threads));
  if (opt.has("config")) {
    const std::string file = fs::absolute(opt.get("config", "")).string();
    const CostmapConfig defaults;  // a named default: GCC 12 warns about the temporary's strings
    const CostmapConfig node = loadCostmapConfigFile(file, defaults);
    for (EvalMethod& m : methods) applyNodeConfig(m, node, file);
  }
  // Before anything runs: a missing navigation stack is reported now, not after Table 1.
  if (usesNavigator(settings, "move_base")) requireMoveBaseStack(TRAV_SOURCE_DIR);
  const RiskCalibration calibration = calibrationFrom(opt, weights_dir + "/costnet.safetensors");
  fs::create_directories(settings.out);
  std::fprintf(stderr, "trav_eval: scenes %s, seeds %s, methods %s, %d trials per scene and seed%s, navigator %s, %d jobs -> %s\n",
               joinList(settings.scenes).c_str(), opt.get("seeds", settings.quick ? kQuickSeeds : kDefaultSeeds).c_str(),
               joinList(names).c_str(), settings.trials, settings.quick ? " (quick)" : "",
               joinList(settings.navigators).c_str(), settings.jobs, settings.out.c_str());
  const EvalReport report = runEvaluation(settings, methods, calibration, moveBaseNavigator(settings));
  const ReportTexts t = writeReport(report, settings.out, fs::path(weights_dir) / "TABLE3.md",
                                    fs::path(TRAV_SOURCE_DIR) / "launch_docs" / "evaluation_findings.md");
  std::fprintf(stderr, "trav_eval: done in %.1f min; results in %s\n", report.minutes, settings.out.c_str());
  std::printf("%s\n%s\n%s", t.table1.c_str(), t.table2.c_str(), t.orderings.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    cli::Options opt(argc, argv, 1, kUsage,
                     {"out", "scenes", "seeds", "methods", "trials", "routes", "route-seconds", "weights-dir", "threads", "config",
                      "planner",
                      "jobs", "calibration", "navigator", "real-time-factor", "move-base-params", "pool", "compare"},
                     {"quick", "no-navigation", "no-costmap", "no-footprint-guard", "replace"});
    if (opt.helpRequested()) return 0;
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << "\ntrav_eval: " << e.what() << "\n";
    return 2;
  }
}
