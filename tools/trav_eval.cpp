// trav_eval: the paper's experiments in the simulator with one command (launch_docs/evaluation.md).
// Costmap quality of every method along the scenes' routes against the ground truth (Table 1, ROC
// curves, side-by-side costmaps) and navigation trials with a planner over each method's real-time
// costmap (Table 2, trajectory plots), plus the training's ablation table, into one results folder.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "trav_costmap/core/grid_image.hpp"
#include "trav_costmap/eval/experiments.hpp"
#include "trav_costmap/eval/figures.hpp"
#include "trav_costmap/nn/safetensors.hpp"
#include "trav_costmap/sim/simulator.hpp"

using namespace trav_costmap;
using namespace trav_costmap::eval;
namespace fs = std::filesystem;

namespace {

const char* kUsage = R"(usage: trav_eval [options]

Runs the paper's experiments in the simulator for every scene and method and writes the results
folder: table1.md (costmap quality: Trav. accuracy, all-cell accuracy, AUC, MSE on the cells each
method observed), roc_<scene>.png, costmaps_<scene>.png (camera and the methods' costmaps at one
place), table2.md (navigation: success rate, normalised trajectory length, time relative to ours,
mean stability), trajectories_<scene>.png, table3.md (the training's ablation), results.json (every
number and trial) and README.md (our tables beside the paper's). See launch_docs/evaluation.md.

options:
  --out DIR          results folder (default: results)
  --scenes LIST      comma-separated scene presets (default: forest,hill)
  --seeds LIST       evaluation seeds, never used in training (default: 100)
  --methods LIST     ours, tns, hdif, ours_seg (ours on Fast-SCNN's semantics from the RGB image)
                     (default: ours,tns,hdif)
  --trials N         navigation trials per scene and seed (default: 8; --quick: 2)
  --routes LIST      costmap-evaluation routes (default: every route of the scene; --quick: trail)
  --route-seconds S  simulated seconds per costmap route at most (default: 60; --quick: 15)
  --weights-dir DIR  costnet.safetensors and costnet_hdif.safetensors (default: the source tree's weights/)
  --threads N        inference threads (default: 2)
  --calibration MU,SIGMA  IMU calibration for the stability metric (default: the one stored in
                     the ours weights by training)
  --quick            2 trials per scene, shorter routes and trials: a smoke test in minutes
  --no-navigation    costmap evaluation only
  --help             this text
)";

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// One line of progress on stderr, rewritten in place.
void progressLine(const std::string& s) {
  std::fprintf(stderr, "\r%-110s", s.substr(0, 110).c_str());
  std::fflush(stderr);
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

struct CostmapRow {
  std::string scene, method;
  CostmapScores scores;
  double update_ms = 0;
};

struct NavRow {
  std::string scene, method;
  int trials = 0, successes = 0;
  double norm_length = NAN, rel_time = NAN, stability = NAN;
  std::map<std::string, int> outcomes;
};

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

}  // namespace

int main(int argc, char** argv) {
  try {
    cli::Options opt(argc, argv, 1, kUsage,
                     {"out", "scenes", "seeds", "methods", "trials", "routes", "route-seconds", "weights-dir", "threads",
                      "calibration"},
                     {"quick", "no-navigation"});
    if (opt.helpRequested()) return 0;
    const auto t_start = std::chrono::steady_clock::now();
    const bool quick = opt.has("quick");
    const fs::path out = opt.get("out", "results");
    const fs::path source = TRAV_SOURCE_DIR;
    const std::string weights_dir = opt.get("weights-dir", (source / "weights").string());
    const auto scenes = splitList(opt.get("scenes", "forest,hill"));
    const auto method_names = splitList(opt.get("methods", "ours,tns,hdif"));
    std::vector<std::uint64_t> seeds;
    for (const auto& s : splitList(opt.get("seeds", "100"))) {
      const long v = std::stol(s);
      if (v < 0) throw std::invalid_argument("--seeds: " + s + " is negative");
      if (v < 100) std::fprintf(stderr, "trav_eval: warning: seed %ld < 100 may have been used in training\n", v);
      seeds.push_back(std::uint64_t(v));
    }
    const int trials_per = int(opt.getInt("trials", quick ? 2 : 8));
    const double route_seconds = opt.getDouble("route-seconds", quick ? 15.0 : 60.0);
    const int threads = int(opt.getInt("threads", 2));
    if (scenes.empty() || method_names.empty() || seeds.empty()) throw std::invalid_argument("empty --scenes, --methods or --seeds");
    if (trials_per < 0 || !(route_seconds > 0) || threads < 1) throw std::invalid_argument("bad --trials, --route-seconds or --threads");
    std::vector<EvalMethod> methods;
    for (const auto& m : method_names) methods.push_back(makeEvalMethod(m, weights_dir, threads));
    const bool has_ours = std::find(method_names.begin(), method_names.end(), "ours") != method_names.end();
    const RiskCalibration calibration = calibrationFrom(opt, weights_dir + "/costnet.safetensors");
    fs::create_directories(out);
    std::fprintf(stderr, "trav_eval: scenes %s, seeds %s, methods %s, %d trials per scene and seed%s -> %s\n",
                 opt.get("scenes", "forest,hill").c_str(), opt.get("seeds", "100").c_str(),
                 opt.get("methods", "ours,tns,hdif").c_str(), trials_per, quick ? " (quick)" : "", out.c_str());

    nlohmann::json results = {{"quick", quick},
                              {"seeds", seeds},
                              {"methods", method_names},
                              {"calibration", {{"mu", calibration.mu}, {"sigma", calibration.sigma}}}};
    std::vector<CostmapRow> costmap_rows;
    std::vector<NavRow> nav_rows;

    for (const std::string& scene : scenes) {
      // --- Costmap evaluation: every route of every seed, predictions fused per method. -----------
      std::vector<std::vector<float>> pred(methods.size());
      std::vector<std::uint8_t> truth;
      std::vector<double> update_ms(methods.size(), 0.0);
      int drives = 0;
      cv::Mat side_by_side;
      for (std::uint64_t seed : seeds) {
        const sim::SimConfig cfg = sim::loadSimConfig(scene, seed);
        std::vector<std::string> routes;
        if (opt.has("routes")) routes = splitList(opt.get("routes", ""));
        else if (quick) routes = {"trail"};
        else for (const auto& [name, r] : cfg.routes) routes.push_back(name);
        for (const std::string& route : routes) {
          CostmapDriveConfig dc;
          dc.duration = route_seconds;
          dc.snapshot_time = std::min(15.0, 0.6 * route_seconds);
          const std::string tag = scene + " seed " + std::to_string(seed) + " route " + route;
          const CostmapDriveResult r = runCostmapDrive(cfg, route, methods, dc, [&](double f, const std::string&) {
            progressLine("[costmap] " + tag + fmt(" %3.0f%%", 100 * std::min(1.0, f)));
          });
          for (std::size_t k = 0; k < methods.size(); ++k) {
            const auto m = r.fused[k].mean();
            pred[k].insert(pred[k].end(), m.begin(), m.end());
            update_ms[k] += r.update_ms[k];
          }
          truth.insert(truth.end(), r.truth.begin(), r.truth.end());
          if (side_by_side.empty() && !r.snapshots.empty()) {
            side_by_side = sideBySide(r.camera, r.snapshots,
                                      scene + " (seed " + std::to_string(seed) + ", route " + route +
                                          "): camera, then each method's costmap; rainbow: red = 0 (impassable) .. purple = 1");
          }
          ++drives;
          progressLine("[costmap] " + tag + ": done, " + std::to_string(r.frames) + " frames");
          std::fprintf(stderr, "\n");
        }
      }
      std::vector<std::pair<std::string, CostmapScores>> curves;
      for (std::size_t k = 0; k < methods.size(); ++k) {
        CostmapRow row{scene, methods[k].name, scoreCostmap(pred[k], truth), update_ms[k] / std::max(1, drives)};
        curves.emplace_back(row.method, row.scores);
        costmap_rows.push_back(row);
      }
      writePng(plotRoc(curves, "ROC, " + scene + " (traversable = positive)"), (out / ("roc_" + scene + ".png")).string(), "trav_eval");
      if (!side_by_side.empty()) writePng(side_by_side, (out / ("costmaps_" + scene + ".png")).string(), "trav_eval");

      // --- Navigation trials. -------------------------------------------------------------------
      if (opt.has("no-navigation") || trials_per == 0) continue;
      std::map<std::string, std::vector<TrialResult>> by_method;
      for (std::uint64_t seed : seeds) {
        const sim::SimConfig cfg = sim::loadSimConfig(scene, seed);
        const sim::World world = sim::World::generate(cfg);
        const auto gt = sim::groundTruthGrid(world);
        TrialSelection sel;
        sel.count = trials_per;
        if (quick) sel.min_distance = 8.0, sel.max_distance = 11.0;
        NavigationConfig nav;
        if (quick) nav.timeout_min = 40.0;
        const auto trials = makeTrials(world, gt, seed, sel, nav.planner);
        std::vector<TrajectorySet> sets;
        for (EvalMethod& m : methods) {
          TrajectorySet set{m.name, {}, {}};
          for (std::size_t i = 0; i < trials.size(); ++i) {
            progressLine("[navigation] " + scene + " seed " + std::to_string(seed) + " trial " + std::to_string(i + 1) +
                         "/" + std::to_string(trials.size()) + " " + m.name + " ...");
            TrialResult r = runTrial(cfg, world, trials[i], m, nav, calibration);
            progressLine("[navigation] " + scene + " seed " + std::to_string(seed) + " trial " + std::to_string(i + 1) +
                         "/" + std::to_string(trials.size()) + " " + m.name + ": " + r.outcome + fmt(" after %.1f s", r.time) +
                         fmt(", %.1f m", r.length) + fmt(" (straight %.1f m)", r.straight));
            std::fprintf(stderr, "\n");
            set.paths.push_back(r.trajectory);
            set.success.push_back(r.success);
            results["trials"].push_back({{"scene", scene},
                                         {"seed", seed},
                                         {"trial", i + 1},
                                         {"method", m.name},
                                         {"start", {trials[i].start.x(), trials[i].start.y()}},
                                         {"goal", {trials[i].goal.x(), trials[i].goal.y()}},
                                         {"outcome", r.outcome},
                                         {"success", r.success},
                                         {"time", r.time},
                                         {"length", r.length},
                                         {"straight", r.straight},
                                         {"stability", r.stability},
                                         {"imu_samples", r.imu_samples},
                                         {"replans", r.replans},
                                         {"update_ms", r.update_ms}});
            by_method[m.name].push_back(std::move(r));
          }
          sets.push_back(std::move(set));
        }
        if (seed == seeds.front()) {
          writePng(plotTrajectories(gt, trials, sets, "navigation, " + scene + " seed " + std::to_string(seed)),
                   (out / ("trajectories_" + scene + ".png")).string(), "trav_eval");
        }
      }
      // Metrics per method; trials are in the same order for every method.
      for (const EvalMethod& m : methods) {
        const auto& rs = by_method[m.name];
        NavRow row;
        row.scene = scene;
        row.method = m.name;
        row.trials = int(rs.size());
        double len = 0, stab = 0;
        std::size_t imu = 0;
        for (const TrialResult& r : rs) {
          row.outcomes[r.outcome]++;
          stab += r.stability * double(r.imu_samples);
          imu += r.imu_samples;
          if (!r.success) continue;
          row.successes++;
          len += r.length / r.straight;
        }
        if (row.successes) row.norm_length = len / row.successes;
        if (imu) row.stability = stab / double(imu);
        if (has_ours) {
          const auto& ours = by_method["ours"];
          double tm = 0, to = 0;
          for (std::size_t i = 0; i < rs.size() && i < ours.size(); ++i) {
            if (rs[i].success && ours[i].success) {
              tm += rs[i].time;
              to += ours[i].time;
            }
          }
          if (to > 0) row.rel_time = tm / to;
        }
        nav_rows.push_back(row);
      }
    }

    // --- Tables. -------------------------------------------------------------------------------------
    std::ostringstream t1, t2;
    t1 << "| Scene | Method | Trav. Acc (%) ↑ | aAcc (%) ↑ | AUC ↑ | MSE ↓ | mean t: traversable / obstacle | cells (obstacle) | costmap update (ms) |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    for (const CostmapRow& r : costmap_rows) {
      t1 << "| " << r.scene << " | " << r.method << " | " << fmt("%.2f", 100 * r.scores.trav_accuracy) << " | "
         << fmt("%.2f", 100 * r.scores.all_accuracy) << " | " << fmt("%.3f", r.scores.auc) << " | "
         << fmt("%.4f", r.scores.mse) << " | " << fmt("%.3f", r.scores.mean_traversable) << " / "
         << fmt("%.3f", r.scores.mean_obstacle) << " | " << r.scores.cells << " ("
         << (r.scores.cells - r.scores.traversable) << ") | " << fmt("%.1f", r.update_ms) << " |\n";
      results["costmap"].push_back({{"scene", r.scene},
                                    {"method", r.method},
                                    {"trav_accuracy", r.scores.trav_accuracy},
                                    {"all_accuracy", r.scores.all_accuracy},
                                    {"auc", r.scores.auc},
                                    {"mse", r.scores.mse},
                                    {"mean_traversable", r.scores.mean_traversable},
                                    {"mean_obstacle", r.scores.mean_obstacle},
                                    {"cells", r.scores.cells},
                                    {"traversable_cells", r.scores.traversable},
                                    {"update_ms", r.update_ms}});
    }
    t2 << "| Scene | Method | R_success (%) ↑ | L̄ (→1) | t_rel ↓ | S̄ ↑ | outcomes |\n|---|---|---|---|---|---|---|\n";
    auto num = [](double v, const char* f) { return std::isfinite(v) ? fmt(f, v) : std::string("–"); };
    for (const NavRow& r : nav_rows) {
      std::string outcomes;
      for (const auto& [k, v] : r.outcomes) outcomes += (outcomes.empty() ? "" : ", ") + k + " " + std::to_string(v);
      t2 << "| " << r.scene << " | " << r.method << " | "
         << fmt("%.1f", r.trials ? 100.0 * r.successes / r.trials : 0.0) << " | " << num(r.norm_length, "%.3f") << " | "
         << num(r.rel_time, "%.3f") << " | " << num(r.stability, "%.3f") << " | " << outcomes << " |\n";
      results["navigation"].push_back({{"scene", r.scene},
                                       {"method", r.method},
                                       {"trials", r.trials},
                                       {"successes", r.successes},
                                       {"success_rate", r.trials ? double(r.successes) / r.trials : 0.0},
                                       {"norm_length", std::isfinite(r.norm_length) ? nlohmann::json(r.norm_length) : nlohmann::json()},
                                       {"rel_time", std::isfinite(r.rel_time) ? nlohmann::json(r.rel_time) : nlohmann::json()},
                                       {"stability", std::isfinite(r.stability) ? nlohmann::json(r.stability) : nlohmann::json()},
                                       {"outcomes", r.outcomes}});
    }
    std::ofstream(out / "table1.md") << t1.str();
    if (!nav_rows.empty()) std::ofstream(out / "table2.md") << t2.str();
    const fs::path table3 = fs::path(weights_dir) / "TABLE3.md";
    if (fs::exists(table3)) fs::copy_file(table3, out / "table3.md", fs::copy_options::overwrite_existing);
    const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() / 60.0;
    results["minutes"] = minutes;
    std::ofstream(out / "results.json") << results.dump(2) << "\n";

    // --- README: our tables beside the paper's, and what we found. -------------------------------
    std::ofstream readme(out / "README.md");
    readme << "# Evaluation results\n\n"
           << "Written by `trav_eval" << (quick ? " --quick" : "") << "` in " << fmt("%.1f", minutes)
           << " minutes (scenes " << opt.get("scenes", "forest,hill") << ", seeds " << opt.get("seeds", "100")
           << ", " << trials_per << " trials per scene and seed). How every number is computed: "
           << "launch_docs/evaluation.md. Every number and trial: results.json.\n\n"
           << "## Table 1: costmap quality (this run)\n\n" << t1.str() << "\nROC curves: "
           << "roc_<scene>.png; the methods at one place: costmaps_<scene>.png.\n\n";
    if (!nav_rows.empty()) readme << "## Table 2: navigation (this run)\n\n" << t2.str() << "\nTrajectories: trajectories_<scene>.png.\n\n";
    if (fs::exists(out / "table3.md")) readme << "## Table 3: ablation (from training)\n\n" << readText(out / "table3.md") << "\n";
    readme << "## The paper's Tables 1 and 2\n\n" << kPaperTables << "\n";
    const fs::path findings = source / "launch_docs" / "evaluation_findings.md";
    if (fs::exists(findings)) readme << readText(findings);
    std::fprintf(stderr, "trav_eval: done in %.1f min; results in %s\n", minutes, out.c_str());
    std::printf("%s\n%s", t1.str().c_str(), nav_rows.empty() ? "" : t2.str().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "\ntrav_eval: " << e.what() << "\n";
    return 2;
  }
}
