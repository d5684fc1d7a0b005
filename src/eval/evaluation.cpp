#include "trav_costmap/eval/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "trav_costmap/core/grid_image.hpp"
#include "trav_costmap/eval/figures.hpp"
#include "trav_costmap/eval/oracle_grid.hpp"

namespace trav_costmap::eval {
namespace {

namespace fs = std::filesystem;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::vector<std::string> routesOf(const EvalSettings& s, const sim::SimConfig& cfg) {
  if (!s.routes.empty()) return s.routes;
  std::vector<std::string> routes;
  for (const auto& [name, r] : cfg.routes) routes.push_back(name);
  return routes;
}

// --- Costmap evaluation --------------------------------------------------------------------------------

/// One scored costmap: a method as it runs, or a method's predictions before its safety net.
struct CostmapSeries {
  std::string method;
  std::vector<float> prediction;        // every drive's fused cells, concatenated
  std::vector<CostmapTally> per_drive;  // the same cells per drive, for the bootstrap
  double update_ms = 0.0;
};

void addDrive(CostmapSeries& series, const std::vector<float>& mean, const std::vector<std::uint8_t>& truth, double ms) {
  series.prediction.insert(series.prediction.end(), mean.begin(), mean.end());
  series.per_drive.emplace_back();
  series.per_drive.back().add(mean, truth);
  series.update_ms += ms;
}

/// Bootstrap over drives: each resample re-weights whole drives (a seed's route), so the interval
/// says how much the scores depend on which ground was driven.
CostmapRow scoreSeries(const std::string& scene, const CostmapSeries& s, const std::vector<std::uint8_t>& truth,
                       std::uint64_t seed) {
  CostmapRow row;
  row.scene = scene;
  row.method = s.method;
  row.scores = scoreCostmap(s.prediction, truth);
  row.drives = int(s.per_drive.size());
  row.update_ms = s.update_ms / double(std::max<std::size_t>(1, s.per_drive.size()));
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

/// One drive's scored maps: per series (methods, then the before-the-net variants) the fused mean.
struct DriveMaps {
  std::vector<std::vector<float>> mean;
  std::vector<double> update_ms;
  std::vector<std::optional<ObstacleCauseShares>> causes;  // per method
  std::vector<std::uint8_t> truth;
  cv::Mat side_by_side;
};

DriveMaps runDrive(const std::string& scene, std::uint64_t seed, const std::string& route, const EvalSettings& settings,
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

/// The methods' series, then those before the net, each with every drive in drive order.
std::vector<CostmapSeries> seriesOf(const std::vector<EvalMethod>& methods, const std::vector<DriveMaps>& maps,
                                    std::vector<std::uint8_t>& truth) {
  std::vector<CostmapSeries> series;
  for (const EvalMethod& m : methods) series.push_back({m.name, {}, {}, 0.0});
  for (const EvalMethod& m : methods)
    if (m.safety_net) series.push_back({m.name + "_no_safety_net", {}, {}, 0.0});
  for (const DriveMaps& d : maps) {  // in drive order, whatever order they finished in
    for (std::size_t k = 0; k < series.size(); ++k) addDrive(series[k], d.mean[k], d.truth, d.update_ms[k]);
    truth.insert(truth.end(), d.truth.begin(), d.truth.end());
  }
  return series;
}

// --- Navigation ------------------------------------------------------------------------------------------

/// actionlib's GoalStatus of move_base's goal when the trial ended.
std::string moveBaseStateName(int state) {
  static const char* kNames[] = {"pending", "active", "preempted", "succeeded", "aborted", "rejected",
                                 "preempting", "recalling", "recalled", "lost"};
  return "move_base " + (state >= 0 && state < 10 ? std::string(kNames[state]) : std::string("without a goal status"));
}

/// The fair draw (start and goal where the vehicle can start, routes it can climb) of the scene.
TrialSelection trialSelectionOf(const EvalSettings& settings, const sim::SimConfig& config) {
  TrialSelection sel = fairTrialSelection(config);
  sel.count = settings.trials;
  if (settings.quick) sel.min_distance = 8.0, sel.max_distance = 11.0;
  return sel;
}

NavigationConfig navigationConfigOf(const EvalSettings& settings) {
  NavigationConfig nav;
  nav.planner = settings.planner;
  if (settings.quick) nav.timeout_min = 40.0;
  nav.footprint_guard = settings.footprint_guard;
  return nav;
}

/// One seed's world and trials; what the draw rejected goes into the report once per scene and seed.
struct SeedWorld {
  sim::SimConfig config;
  sim::World world;
  sim::GroundTruthGrid gt;
  NavigationConfig nav;
  std::vector<Trial> trials;
};

SeedWorld drawSeed(const std::string& scene, std::uint64_t seed, const EvalSettings& settings, EvalReport& report) {
  sim::SimConfig cfg = sim::loadSimConfig(scene, seed);
  sim::World world = sim::World::generate(cfg);
  sim::GroundTruthGrid gt = sim::groundTruthGrid(world);
  const NavigationConfig nav = navigationConfigOf(settings);
  // The default planner draws the trials, whatever --planner says: every variant drives the same ones.
  TrialDraw draw = drawTrials(world, gt, seed, trialSelectionOf(settings, cfg), PlannerConfig{});
  const bool known = std::any_of(report.draws.begin(), report.draws.end(),
                                 [&](const DrawRecord& d) { return d.scene == scene && d.seed == seed; });
  if (!known) report.draws.push_back({scene, seed, draw.trials.size(), draw.counts});
  return {std::move(cfg), std::move(world), std::move(gt), nav, std::move(draw.trials)};
}

/// One seed's trials of every method: result k · trials + i is method k on trial i.
struct SeedResults {
  std::string navigator;
  std::uint64_t seed = 0;
  std::vector<TrialResult> results;
  std::vector<std::optional<MoveBaseTrial>> move_base;  // empty, or per result its move_base record
};

using ByMethod = std::map<std::string, std::vector<TrialResult>>;

/// Two lines for a failed trial's picture: who, where and how; the ground and the navigator.
std::string failureCaption(const std::string& scene, std::uint64_t seed, std::size_t trial, const std::string& method,
                           const TrialResult& r, bool oracle_costmap) {
  const FailureCause& c = *r.cause;
  char line[200];
  std::snprintf(line, sizeof line, "%s, %s seed %llu trial %zu: %s after %.0f s; %s %.0f deg, t %s, %s%s", method.c_str(),
                scene.c_str(), static_cast<unsigned long long>(seed), trial, r.outcome.c_str(), r.time,
                c.ground_class.c_str(), c.slope_deg, std::isnan(c.method_t) ? "-" : fmt("%.2f", c.method_t).c_str(),
                c.navigator.c_str(), oracle_costmap ? " (oracle's costmap)" : "");
  return line;
}

/// The oracle's costmap of a seed's world, computed once per seed for the causes and the pictures.
const WorldOracle& truthOf(const SeedWorld& w, std::optional<WorldOracle>& truth) {
  if (!truth) truth = worldOracle(w.config, w.world, sim::loadVehicleModel(w.config.vehicle.urdf));
  return *truth;
}

/// The oracle's costmap as one t per cell (lethal cells: 0).
std::vector<float> oracleTraversability(const WorldOracle& o) {
  std::vector<float> t = o.costmap.traversability;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (o.costmap.lethal[i]) t[i] = 0.0f;
  return t;
}

/// What only move_base's record tells: its last messages, and how the robot moved at the end.
void addMoveBaseCause(const MoveBaseTrial& t, FailureCause& c) {
  c.messages = t.messages;
  const EndMotion m = endMotion(t.result.trajectory, t.commands);
  c.commanded_speed = m.commanded_speed;
  c.commanded_yaw_rate = m.commanded_yaw_rate;
  c.ground_speed = m.ground_speed;
  c.motion = motionOf(m);
  if (!c.motion.empty()) {
    char text[160];
    std::snprintf(text, sizeof text, "; last 5 s: %s (commanded %.2f m/s and %.2f rad/s, moved %.2f m/s)",
                  c.motion.c_str(), m.commanded_speed, m.commanded_yaw_rate, m.ground_speed);
    c.summary += text;
  }
  if (!t.messages.empty()) c.summary += "; move_base last said: " + t.messages.back();
}

/// A picture of the failed trials of one seed that the report may show (worstFailures).
void addFailureShots(const std::string& scene, const std::vector<EvalMethod>& methods, const SeedWorld& w,
                     const SeedResults& sr, std::vector<FailureShot>& shots, std::optional<WorldOracle>& truth) {
  const std::size_t n = w.trials.size();
  std::optional<std::size_t> oracle;
  for (std::size_t k = 0; k < methods.size(); ++k)
    if (methods[k].oracle) oracle = k;
  for (std::size_t k = 0; k < methods.size(); ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const TrialResult& r = sr.results[k * n + i];
      if (r.success || !r.cause || r.trajectory.empty()) continue;
      FailureShot s;
      s.method = methods[k].name;
      s.seed = sr.seed;
      s.trial = i + 1;
      s.pose = w.trials[i];
      s.path = r.trajectory;
      s.oracle_succeeded = oracle && *oracle != k && sr.results[*oracle * n + i].success;
      s.remaining = (r.trajectory.back() - s.pose.goal).norm() / std::max(r.straight, 1e-6);
      if (r.cause->costmap) {
        s.costmap = *r.cause->costmap;
      } else {
        // move_base keeps the layer's costmap: the oracle's is shown instead
        const WorldOracle& o = truthOf(w, truth);
        std::vector<Eigen::Vector2d> around = r.trajectory;
        around.push_back(s.pose.start);
        around.push_back(s.pose.goal);
        s.costmap = costmapWindow(o.grid, o.costmap.traversability, o.costmap.lethal, around, 2.0);
      }
      s.caption = failureCaption(scene, sr.seed, s.trial, s.method, r, !r.cause->costmap.has_value());
      shots.push_back(std::move(s));
    }
  }
}

/// failures_<scene>[_<navigator>].png: the worst failed trials (worstFailures: two per method, nine
/// in all) with the costmap under their paths; nothing when every trial reached its goal.
void writeFailurePictures(const std::string& scene, const std::string& navigator, const EvalSettings& settings,
                          const std::vector<FailureShot>& shots, const std::map<std::uint64_t, sim::GroundTruthGrid>& gts) {
  const std::vector<std::size_t> worst = worstFailures(shots, 2, 9);
  if (worst.empty()) return;
  std::vector<cv::Mat> panels;
  for (std::size_t i : worst) {
    const FailureShot& s = shots[i];
    panels.push_back(plotFailure(s.costmap, gts.at(s.seed), s.path, s.pose, s.caption));
  }
  const std::string file = "failures_" + scene + (navigator == "internal" ? "" : "_" + navigator) + ".png";
  writePng(tilePictures(panels, "the worst failed trials, " + scene + " (" + navigator +
                                    "): the costmap under the path at the end\n"
                                    "t from red 0 to purple 1, black lethal, grey unseen, magenta obstacles not lethal; "
                                    "ring start, disc goal, x where it stopped"),
           (settings.out / file).string(), "trav_eval");
}

/// Files one seed's results by method (in trial order), into the report's trials and the trajectory plot.
void collectSeed(const std::string& scene, const EvalSettings& settings, const std::vector<EvalMethod>& methods,
                 const SeedWorld& w, SeedResults& sr, ByMethod& by_method, EvalReport& report) {
  std::vector<TrajectorySet> sets;
  const std::size_t n = w.trials.size();
  for (std::size_t k = 0; k < methods.size(); ++k) {
    TrajectorySet set{methods[k].name, {}, {}};
    for (std::size_t i = 0; i < n; ++i) {
      TrialResult& r = sr.results[k * n + i];
      set.paths.push_back(r.trajectory);
      set.success.push_back(r.success);
      TrialRecord rec{scene, sr.navigator, sr.seed, i + 1, w.trials[i], r, std::nullopt, std::nullopt};
      if (!sr.move_base.empty() && sr.move_base[k * n + i]) {
        rec.wall_s = sr.move_base[k * n + i]->wall_seconds;
        rec.move_base_state = sr.move_base[k * n + i]->move_base_state;
      }
      rec.result.trajectory.clear();  // results.json keeps no trajectories
      report.trials.push_back(std::move(rec));
      by_method[methods[k].name].push_back(std::move(r));
    }
    sets.push_back(std::move(set));
  }
  if (sr.seed != settings.seeds.front()) return;
  const bool internal = sr.navigator == "internal";
  const std::string file = "trajectories_" + scene + (internal ? "" : "_" + sr.navigator) + ".png";
  writePng(plotTrajectories(w.gt, w.trials, sets,
                            "navigation (" + sr.navigator + "), " + scene + " seed " + std::to_string(sr.seed)),
           (settings.out / file).string(), "trav_eval");
}

/// Every method's trials on every seed of the scene with the internal navigator, in the same order
/// for every method.
ByMethod runInternalNavigation(const std::string& scene, const EvalSettings& settings,
                               const std::vector<EvalMethod>& methods, const RiskCalibration& calibration,
                               ProgressReport& progress, EvalReport& report) {
  ByMethod by_method;
  std::vector<FailureShot> shots;
  std::map<std::uint64_t, sim::GroundTruthGrid> gts;
  for (std::uint64_t seed : settings.seeds) {
    const SeedWorld w = drawSeed(scene, seed, settings, report);
    const std::size_t n = w.trials.size();
    SeedResults sr{"internal", seed, std::vector<TrialResult>(methods.size() * n), {}};
    // Task k · trials + i: method k on trial i, each in its own simulator.
    parallelFor(sr.results.size(), settings.jobs, [&](std::size_t task) {
      const std::size_t k = task / n, i = task % n;
      EvalMethod method = methods[k];
      const std::string tag = "[navigation] " + scene + " seed " + std::to_string(seed) + " trial " +
                              std::to_string(i + 1) + "/" + std::to_string(n) + " " + method.name;
      progress.line(tag + " ...");
      sr.results[task] = runTrial(w.config, w.world, w.trials[i], method, w.nav, calibration);
      const TrialResult& r = sr.results[task];
      progress.finish(tag + ": " + r.outcome + fmt(" after %.1f s", r.time) + fmt(", %.1f m", r.length) +
                      fmt(" (straight %.1f m)", r.straight));
    });
    std::optional<WorldOracle> truth;  // only a trial without its own costmap needs it
    addFailureShots(scene, methods, w, sr, shots, truth);
    gts[seed] = w.gt;
    collectSeed(scene, settings, methods, w, sr, by_method, report);
  }
  writeFailurePictures(scene, "internal", settings, shots, gts);
  return by_method;
}

/// The same trials as runInternalNavigation, each method on a ROS graph of its own per seed,
/// through `move_base`; a failed trial's cause from where it stopped (move_base keeps the layer's
/// costmap, so the method's t is unknown there) with move_base's last warnings and errors.
ByMethod runMoveBaseNavigation(const std::string& scene, const EvalSettings& settings,
                               const std::vector<EvalMethod>& methods, const RiskCalibration& calibration,
                               ProgressReport& progress, EvalReport& report, const MoveBaseNavigator& move_base) {
  if (!move_base) throw std::invalid_argument("navigateScene: the move_base navigator is not given");
  ByMethod by_method;
  std::vector<FailureShot> shots;
  std::map<std::uint64_t, sim::GroundTruthGrid> gts;
  for (std::uint64_t seed : settings.seeds) {
    const SeedWorld w = drawSeed(scene, seed, settings, report);
    const WorldGrid wg = worldGridOf(w.gt);
    const std::vector<float> unobserved(wg.size(), std::nanf(""));
    std::optional<WorldOracle> truth;  // the oracle's costmap of this seed, once
    std::vector<float> oracle_t;       // its t (lethal: 0), for the oracle's failures' causes
    const std::size_t n = w.trials.size();
    SeedResults sr{"move_base", seed, std::vector<TrialResult>(methods.size() * n),
                   std::vector<std::optional<MoveBaseTrial>>(methods.size() * n)};
    for (std::size_t k = 0; k < methods.size(); ++k) {
      const std::string tag = "[move_base] " + scene + " seed " + std::to_string(seed) + " " + methods[k].name;
      auto on_trial = [&](const MoveBaseTrial& t) {
        const TrialResult& r = t.result;
        progress.finish(tag + " trial " + std::to_string(t.index + 1) + "/" + std::to_string(n) + ": " + r.outcome +
                        fmt(" after %.1f s", r.time) + fmt(", %.1f m", r.length) + fmt(" (straight %.1f m)", r.straight) +
                        fmt(", %.0f s wall", t.wall_seconds));
      };
      auto on_wait = [&](const std::string& what) { progress.line(tag + ": " + what); };
      const MoveBaseJob job{scene, seed, w.trials, methods[k], w.nav, w.gt, calibration};
      for (MoveBaseTrial& t : move_base(job, on_trial, on_wait)) {
        if (!t.result.success && !t.result.cause && !t.result.trajectory.empty()) {
          if (methods[k].oracle && oracle_t.empty()) oracle_t = oracleTraversability(truthOf(w, truth));
          t.result.cause = failureCause(t.result.outcome, t.result.trajectory.back(), w.world.terrain(), w.gt, wg,
                                        methods[k].oracle ? oracle_t : unobserved, moveBaseStateName(t.move_base_state));
          addMoveBaseCause(t, *t.result.cause);
        }
        sr.results[k * n + t.index] = std::move(t.result);
        sr.move_base[k * n + t.index] = std::move(t);
      }
    }
    addFailureShots(scene, methods, w, sr, shots, truth);
    gts[seed] = w.gt;
    collectSeed(scene, settings, methods, w, sr, by_method, report);
  }
  writeFailurePictures(scene, "move_base", settings, shots, gts);
  return by_method;
}

}  // namespace

// --- Settings ------------------------------------------------------------------------------------------------

std::vector<std::string> defaultEvalMethods() { return {"ours", "tns", "hdif", "ours_seg", "oracle"}; }

std::vector<std::string> parseNavigators(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string n;
  while (std::getline(ss, n, ',')) {
    if (n.empty()) continue;
    if (n != "internal" && n != "move_base")
      throw std::invalid_argument("unknown --navigator '" + n + "' (expected internal, move_base or internal,move_base)");
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  if (out.empty()) throw std::invalid_argument("empty --navigator");
  return out;
}

bool usesNavigator(const EvalSettings& s, const std::string& navigator) {
  return s.navigation && std::find(s.navigators.begin(), s.navigators.end(), navigator) != s.navigators.end();
}

void checkEvalSettings(const EvalSettings& s, const std::vector<std::string>& methods) {
  if (!(s.real_time_factor > 0 && s.real_time_factor <= 20))
    throw std::invalid_argument("--real-time-factor must be in (0, 20]");
  if (!s.move_base_params.empty()) {
    if (!usesNavigator(s, "move_base"))
      throw std::invalid_argument("--move-base-params is for the move_base navigator (--navigator move_base)");
    if (!std::filesystem::is_regular_file(s.move_base_params) || !std::ifstream(s.move_base_params))
      throw std::invalid_argument("--move-base-params: cannot read " + s.move_base_params.string());
  }
  if (s.scenes.empty() || methods.empty() || s.seeds.empty())
    throw std::invalid_argument("empty --scenes, --methods or --seeds");
  // The move_base graph runs the node with its per-cloud default; an accumulating method would
  // silently run as the plain one there.
  if (usesNavigator(s, "move_base"))
    for (const std::string& m : methods)
      if (m.find("_octomap") != std::string::npos)
        throw std::invalid_argument("--navigator move_base does not run '" + m +
                                    "' (use --navigator internal or --no-navigation)");
  if (s.trials < 0 || !(s.route_seconds > 0) || s.threads < 1 || s.jobs < 1)
    throw std::invalid_argument("bad --trials, --route-seconds, --threads or --jobs");
}

// --- Progress and jobs ----------------------------------------------------------------------------------------

ProgressReport::ProgressReport(double total_units)
    : total_(std::max(1.0, total_units)), start_(Clock::now()), tty_(isatty(STDERR_FILENO) != 0) {}

void ProgressReport::line(const std::string& what, double fraction) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point now = Clock::now();
  if (!tty_ && now - last_line_ < std::chrono::seconds(60)) return;
  last_line_ = now;
  print(what, fraction);
}

void ProgressReport::finish(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += 1.0;
  last_line_ = Clock::now();
  print(what, 0.0);
  if (tty_) std::fprintf(stderr, "\n");
}

void ProgressReport::print(const std::string& what, double fraction) const {
  const double done = done_ + std::clamp(fraction, 0.0, 1.0);
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  std::string eta;
  if (done > 0.05) eta = fmt(" | %.0f min left", elapsed / done * (total_ - done) / 60.0);
  const std::string s = fmt("[%3.0f%%] ", 100.0 * done / total_) + what + eta;
  if (tty_) std::fprintf(stderr, "\r%-120s", s.substr(0, 120).c_str());
  else std::fprintf(stderr, "%s\n", s.c_str());
  std::fflush(stderr);
}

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

double progressUnits(const EvalSettings& settings, std::size_t methods) {
  double units = 0;
  for (const auto& scene : settings.scenes) {
    if (!settings.costmap) break;
    for (std::uint64_t seed : settings.seeds) units += double(routesOf(settings, sim::loadSimConfig(scene, seed)).size());
  }
  const double per_method = double(settings.scenes.size() * settings.seeds.size()) * settings.trials;
  if (settings.navigation) units += per_method * double(methods) * double(settings.navigators.size());
  return units;
}

// --- The experiments ----------------------------------------------------------------------------------------------

std::vector<CostmapRow> evaluateCostmaps(const std::string& scene, const EvalSettings& settings,
                                         const std::vector<EvalMethod>& all_methods, ProgressReport& progress) {
  std::vector<EvalMethod> methods;  // the oracle has no costmap to score: navigation only
  for (const EvalMethod& m : all_methods)
    if (!m.oracle) methods.push_back(m);
  std::vector<std::pair<std::uint64_t, std::string>> drives;
  for (std::uint64_t seed : settings.seeds)
    for (const std::string& route : routesOf(settings, sim::loadSimConfig(scene, seed))) drives.emplace_back(seed, route);
  std::vector<DriveMaps> maps(drives.size());
  parallelFor(drives.size(), settings.jobs, [&](std::size_t i) {
    maps[i] = runDrive(scene, drives[i].first, drives[i].second, settings, methods, progress);
  });
  std::vector<std::uint8_t> truth;
  const std::vector<CostmapSeries> series = seriesOf(methods, maps, truth);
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

std::vector<NavRow> navigateScene(const std::string& scene, const EvalSettings& settings,
                                  const std::vector<EvalMethod>& methods, const RiskCalibration& calibration,
                                  ProgressReport& progress, EvalReport& report, const MoveBaseNavigator& move_base) {
  std::vector<NavRow> rows;
  for (const std::string& navigator : settings.navigators) {
    const ByMethod by_method =
        navigator == "internal" ? runInternalNavigation(scene, settings, methods, calibration, progress, report)
                                : runMoveBaseNavigation(scene, settings, methods, calibration, progress, report, move_base);
    const std::vector<TrialResult>* ours = by_method.count("ours") ? &by_method.at("ours") : nullptr;
    for (const EvalMethod& m : methods) {
      const std::uint64_t seed = 101 + report.navigation.size() + rows.size();
      rows.push_back(summariseTrials(scene, navigator, m.name, by_method.at(m.name), ours, seed));
    }
  }
  return rows;
}

namespace {
// The text of --move-base-params' file, as results.json records it ("" for none).
std::string readMoveBaseParams(const std::filesystem::path& path) {
  if (path.empty()) return "";
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("--move-base-params: cannot read " + path.string());
  std::ostringstream text;
  text << f.rdbuf();
  return text.str();
}
}  // namespace

EvalReport runEvaluation(const EvalSettings& settings, const std::vector<EvalMethod>& methods,
                         const RiskCalibration& calibration, const MoveBaseNavigator& move_base) {
  const auto t_start = std::chrono::steady_clock::now();
  EvalReport report;
  report.quick = settings.quick;
  report.footprint_guard = settings.footprint_guard;
  report.planner = settings.planner;
  report.jobs = settings.jobs;
  report.threads_per_job = settings.threads;
  report.trials_per_seed = settings.trials;
  report.scenes = settings.scenes;
  report.seeds = settings.seeds;
  for (const EvalMethod& m : methods) report.methods.push_back(m.name);
  if (settings.navigation) report.navigators = settings.navigators;
  report.calibration = calibration;
  if (usesNavigator(settings, "move_base")) {
    report.move_base_real_time_factor = settings.real_time_factor;
    report.move_base_params = readMoveBaseParams(settings.move_base_params);
  }
  ProgressReport progress(progressUnits(settings, methods.size()));
  for (const std::string& scene : settings.scenes) {
    if (settings.costmap) {
      const auto rows = evaluateCostmaps(scene, settings, methods, progress);
      report.costmap.insert(report.costmap.end(), rows.begin(), rows.end());
    }
    if (settings.navigation) {
      const auto rows = navigateScene(scene, settings, methods, calibration, progress, report, move_base);
      report.navigation.insert(report.navigation.end(), rows.begin(), rows.end());
    }
  }
  setSuccessVsOracle(report.navigation);
  report.minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() / 60.0;
  return report;
}

PlannerConfig parsePlannerSettings(const std::string& text, PlannerConfig p) {
  std::stringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq), number = eq == std::string::npos ? "" : item.substr(eq + 1);
    char* end = nullptr;
    const double value = std::strtod(number.c_str(), &end);
    if (number.empty() || *end != '\0' || !std::isfinite(value))
      throw std::invalid_argument("--planner: '" + item + "' is not KEY=NUMBER");
    if (key == "inscribed_radius") p.inscribed_radius = value;
    else if (key == "inflation_radius") p.inflation_radius = value;
    else if (key == "inflation_cost") p.inflation_cost = value;
    else if (key == "cost_factor") p.cost_factor = value;
    else if (key == "unknown_traversability") p.unknown_traversability = value;
    else
      throw std::invalid_argument("--planner: unknown key '" + key + "' (inscribed_radius, inflation_radius, "
                                  "inflation_cost, cost_factor, unknown_traversability)");
  }
  if (!(p.inscribed_radius >= 0.0 && p.inflation_radius >= p.inscribed_radius && p.inflation_cost >= 0.0 &&
        p.cost_factor >= 0.0 && p.unknown_traversability >= 0.0 && p.unknown_traversability <= 1.0)) {
    throw std::invalid_argument("--planner: needs radii >= 0 with inflation_radius >= inscribed_radius, "
                                "inflation_cost >= 0, cost_factor >= 0 and unknown_traversability in [0, 1]");
  }
  return p;
}

}  // namespace trav_costmap::eval
