#include "trav_costmap/eval/report.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

namespace trav_costmap::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// "0.931 [0.902, 0.955]" with the same format for all three numbers.
std::string withInterval(const char* f, double v, const Interval& i, double scale = 1.0) {
  if (!std::isfinite(v)) return "–";
  return fmt(f, scale * v) + " [" + fmt(f, scale * i.lo) + ", " + fmt(f, scale * i.hi) + "]";
}

template <typename T>
std::string joined(const std::vector<T>& items) {
  std::ostringstream s;
  for (std::size_t i = 0; i < items.size(); ++i) s << (i ? "," : "") << items[i];
  return s.str();
}

std::string outcomeCounts(const std::map<std::string, int>& outcomes) {
  std::string text;
  for (const auto& [k, v] : outcomes) text += (text.empty() ? "" : ", ") + k + " " + std::to_string(v);
  return text;
}

json jsonNumber(double v) { return std::isfinite(v) ? json(v) : json(); }
json jsonInterval(const Interval& i) { return {jsonNumber(i.lo), jsonNumber(i.hi)}; }
double numberOf(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

/// Ratio of weighted sums over the resampled units; NaN when the denominator is empty.
double ratioOfSums(const std::vector<double>& num, const std::vector<double>& den, const std::vector<int>& counts) {
  double n = 0, d = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    n += counts[i] * num[i];
    d += counts[i] * den[i];
  }
  return d > 0 ? n / d : std::nan("");
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// --- Orderings ---------------------------------------------------------------------------------------

/// Rows compared with each other: a scene's costmaps; a scene's trials with one navigator.
std::string groupOf(const CostmapRow& r) { return r.scene; }
std::string groupOf(const NavRow& r) { return r.scene + " (" + r.navigator + ")"; }

template <typename Row>
void addOrderings(const std::vector<Row>& rows, const std::string& metric, double (*value)(const Row&),
                  Interval (*interval)(const Row&), std::vector<std::string>& out) {
  for (const Row& a : rows) {
    for (const Row& b : rows) {
      if (groupOf(a) != groupOf(b) || &a == &b) continue;
      const Interval ia = interval(a), ib = interval(b);
      if (!(std::isfinite(ia.lo) && std::isfinite(ib.lo))) continue;
      if (ia.lo > ib.hi) {
        out.push_back(groupOf(a) + ", " + metric + ": " + a.method + fmt(" (%.3f)", value(a)) + " better than " +
                      b.method + fmt(" (%.3f)", value(b)));
      }
    }
  }
}

// --- JSON --------------------------------------------------------------------------------------------

/// Per cause: its part of the mean t on obstacle cells and its observations; null without the net.
json obstacleCausesJson(const CostmapRow& r) {
  if (!r.causes) return nullptr;
  json j = {{"cells", r.causes->cells}};
  for (std::size_t c = 0; c < kNumObstacleCauses; ++c) {
    const auto cause = ObstacleCause(c);
    j[std::string(obstacleCauseName(cause))] = {{"part", r.causes->part(cause)},
                                                {"observations", r.causes->observations[c]}};
  }
  return j;
}

json costmapJson(const CostmapRow& r) {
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

json navigationJson(const NavRow& r) {
  return {{"scene", r.scene},
          {"navigator", r.navigator},
          {"method", r.method},
          {"trials", r.trials},
          {"successes", r.successes},
          {"success_rate", r.trials ? double(r.successes) / r.trials : 0.0},
          {"success_rate_ci", jsonInterval(r.success_rate)},
          {"success_vs_oracle", jsonNumber(r.success_vs_oracle)},
          {"norm_length", jsonNumber(r.norm_length)},
          {"norm_length_ci", jsonInterval(r.norm_length_ci)},
          {"rel_time", jsonNumber(r.rel_time)},
          {"rel_time_ci", jsonInterval(r.rel_time_ci)},
          {"stability", jsonNumber(r.stability)},
          {"stability_ci", jsonInterval(r.stability_ci)},
          {"outcomes", r.outcomes}};
}

json causeJson(const TrialResult& r) {
  if (!r.cause) return nullptr;
  const FailureCause& c = *r.cause;
  return {{"where", {c.where.x(), c.where.y()}}, {"slope_deg", c.slope_deg}, {"ground_class", c.ground_class},
          {"truth_traversable", c.truth_traversable}, {"method_t", jsonNumber(c.method_t)},
          {"obstacle_t", jsonNumber(c.obstacle_t)}, {"navigator", c.navigator}, {"messages", c.messages},
          {"commanded_speed", jsonNumber(c.commanded_speed)}, {"commanded_yaw_rate", jsonNumber(c.commanded_yaw_rate)},
          {"ground_speed", jsonNumber(c.ground_speed)}, {"motion", c.motion}, {"summary", c.summary}};
}

json trialJson(const TrialRecord& t) {
  const TrialResult& r = t.result;
  json j = {{"scene", t.scene},          {"seed", t.seed},
            {"trial", t.trial},          {"method", r.method},
            {"navigator", t.navigator},
            {"start", {t.pose.start.x(), t.pose.start.y()}},
            {"goal", {t.pose.goal.x(), t.pose.goal.y()}},
            {"outcome", r.outcome},      {"success", r.success},
            {"time", r.time},            {"length", r.length},
            {"straight", r.straight},    {"stability", r.stability}, {"max_tilt_deg", r.max_tilt_deg},
            {"imu_samples", r.imu_samples}, {"replans", r.replans},
            {"update_ms", r.update_ms},  {"closest_obstacle", jsonNumber(r.closest_obstacle)},
            {"guarded_steps", r.guarded_steps}, {"cause", causeJson(r)}};
  if (t.wall_s) j["wall_s"] = *t.wall_s;
  if (t.move_base_state) j["move_base_state"] = *t.move_base_state;
  return j;
}

/// The draw's rejections by reason, in the order the draw tries its rules.
std::vector<std::pair<const char*, std::size_t>> rejections(const TrialDrawCounts& n) {
  return {{"off_map", n.off_map}, {"near_obstacle", n.near_obstacle}, {"steep_start_or_goal", n.steep_start_or_goal},
          {"near_other_trial", n.near_other_trial}, {"straight_line_easy", n.straight_line_easy},
          {"no_path", n.no_path}, {"not_climbable", n.not_climbable}};
}

json drawJson(const DrawRecord& d) {
  json j = {{"scene", d.scene}, {"seed", d.seed}, {"trials", d.trials}, {"candidates", d.counts.candidates}};
  for (const auto& [reason, n] : rejections(d.counts)) j[reason] = n;
  return j;
}

Eigen::Vector2d pointOf(const json& t, const char* key) {
  if (!t.contains(key) || !t[key].is_array() || t[key].size() != 2) return {NAN, NAN};
  return {numberOf(t[key][0]), numberOf(t[key][1])};
}

/// A trial of results.json with what pooling needs (tables and statistics, no trajectory).
TrialRecord trialFromJson(const json& t) {
  TrialRecord rec;
  rec.scene = t.at("scene").get<std::string>();
  rec.navigator = t.at("navigator").get<std::string>();
  rec.seed = t.at("seed").get<std::uint64_t>();
  rec.trial = t.at("trial").get<std::size_t>();
  rec.pose.start = pointOf(t, "start");
  rec.pose.goal = pointOf(t, "goal");
  TrialResult& r = rec.result;
  r.method = t.at("method").get<std::string>();
  r.outcome = t.at("outcome").get<std::string>();
  r.success = t.at("success").get<bool>();
  r.time = t.at("time").get<double>();
  r.length = t.at("length").get<double>();
  r.straight = t.at("straight").get<double>();
  r.stability = t.value("stability", 0.0);
  r.imu_samples = t.value("imu_samples", std::size_t(0));
  r.max_tilt_deg = t.contains("max_tilt_deg") ? numberOf(t["max_tilt_deg"]) : NAN;
  r.closest_obstacle = t.contains("closest_obstacle") ? numberOf(t["closest_obstacle"]) : NAN;
  if (t.contains("cause") && t["cause"].is_object()) {
    FailureCause c;
    c.navigator = t["cause"].value("navigator", std::string());
    c.summary = t["cause"].value("summary", std::string());
    c.messages = t["cause"].value("messages", std::vector<std::string>());
    c.motion = t["cause"].value("motion", std::string());
    r.cause = c;
  }
  return rec;
}

// --- README ------------------------------------------------------------------------------------------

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

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

std::string readmeHeader(const EvalReport& r) {
  std::ostringstream o;
  o << "# Evaluation results\n\n"
    << "Written by `trav_eval" << (r.quick ? " --quick" : "") << "` in " << fmt("%.1f", r.minutes)
    << " minutes (scenes " << joined(r.scenes) << ", seeds " << joined(r.seeds) << ", " << r.trials_per_seed
    << " trials per scene and seed). How every number is computed: launch_docs/evaluation.md. "
    << "Every number and trial: results.json. Brackets are 95 % intervals: Wilson for success "
    << "rates, percentile bootstrap over the trials for the other navigation metrics and over the "
    << "drives (a seed's route) for the costmap metrics.\n\n";
  return o.str();
}

void writeReadme(const EvalReport& report, const ReportTexts& t, const fs::path& out, const fs::path& findings) {
  std::ostringstream readme;
  readme << readmeHeader(report) << "## Table 1: costmap quality (this run)\n\n" << t.table1
         << "\nRows named `_no_safety_net` are the same predictions before the geometric safety net. "
         << "ROC curves: roc_<scene>.png; the methods at one place: costmaps_<scene>.png.\n\n";
  if (!t.obstacle_causes.empty()) {
    readme << "### Why obstacle cells are not lethal\n\n"
           << "The mean t on obstacle cells of each method with the safety net, split by what each observation "
              "of a cell was (launch_docs/evaluation.md): each cause's part of the mean (the parts add up to it) "
              "and, in brackets, its share of the observations. Lethal observations add nothing; sparse: fewer "
              "points than the net's min_points, so the net did not judge the cell; pushable class: high grass, "
              "which the net leaves; below the step: judged, no step above max_step.\n\n"
           << t.obstacle_causes << "\n";
  }
  if (!t.trial_draw.empty()) {
    readme << "## The trial draw\n\nCandidates the draw rejected, each by the first rule it failed (start and "
              "goal on ground the vehicle can start on, a blocked or rough straight line, a route around the "
              "obstacles and over ground it climbs: launch_docs/evaluation.md):\n\n"
           << t.trial_draw << "\n";
  }
  if (!t.table2.empty()) {
    readme << "## Table 2: navigation (this run)\n\n" << t.table2
           << "\nNavigator: `internal` is the evaluation's A* planner and pure-pursuit follower with the footprint "
              "guard, in-process; `move_base` is move_base with the traversability layer on the ROS graph "
              "(launch_docs/evaluation.md). `vs oracle`: the success rate over the oracle's on the same scene "
              "and navigator. Trajectories (first seed): trajectories_<scene>.png "
              "(internal), trajectories_<scene>_move_base.png.\n\n";
  }
  if (!t.failures.empty())
    readme << "## Why trials failed (this run)\n\n" << t.failures
           << "\nThe worst failed trials with the costmap under their paths: failures_<scene>.png (internal: the "
              "method's own costmap), failures_<scene>_move_base.png (move_base keeps the layer's costmap: the "
              "oracle's is drawn instead).\n\n";
  readme << t.orderings;
  if (fs::exists(out / "table3.md")) readme << "## Table 3: ablation (from training)\n\n" << readText(out / "table3.md") << "\n";
  readme << "## The paper's Tables 1 and 2\n\n" << kPaperTables << "\n";
  // One copy of the findings, in the source tree: the README links to it.
  if (!findings.empty() && fs::exists(findings))
    readme << "## What the results say\n\n" << findings.filename().string() << " in the source tree's launch_docs/ "
           << "(launch_docs/" << findings.filename().string() << ") says what the committed results in results/ show.\n";
  writeText(out / "README.md", readme.str());
}

using TrialKey = std::tuple<std::string, std::uint64_t, std::size_t, std::string, std::string>;
TrialKey keyOf(const TrialRecord& t) { return {t.scene, t.seed, t.trial, t.navigator, t.result.method}; }

/// Every record of one trial number (scene, seed, trial) has the same start and goal.
void checkSameDraw(const std::vector<TrialRecord>& trials) {
  std::map<std::tuple<std::string, std::uint64_t, std::size_t>, const Trial*> drawn;
  for (const TrialRecord& t : trials) {
    if (!t.pose.start.allFinite() || !t.pose.goal.allFinite()) continue;
    const auto [it, first] = drawn.emplace(std::make_tuple(t.scene, t.seed, t.trial), &t.pose);
    if (first) continue;
    const Trial& a = *it->second;
    if ((a.start - t.pose.start).cwiseAbs().maxCoeff() > 1e-6 || (a.goal - t.pose.goal).cwiseAbs().maxCoeff() > 1e-6)
      throw std::runtime_error(t.scene + " seed " + std::to_string(t.seed) + " trial " + std::to_string(t.trial) +
                               " has another start or goal in another record: runs of different trial draws are "
                               "not the same trial");
  }
}

}  // namespace

// --- Rows ----------------------------------------------------------------------------------------------

NavRow summariseTrials(const std::string& scene, const std::string& navigator, const std::string& method,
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

void setSuccessVsOracle(std::vector<NavRow>& rows) {
  for (NavRow& r : rows) {
    r.success_vs_oracle = NAN;
    for (const NavRow& o : rows) {
      if (o.method != "oracle" || o.scene != r.scene || o.navigator != r.navigator) continue;
      const double oracle_rate = o.successRate();
      if (oracle_rate > 0) r.success_vs_oracle = r.successRate() / oracle_rate;
    }
  }
}

// --- Tables ----------------------------------------------------------------------------------------------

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
  t << "| Scene | Navigator | Method | trials | R_success (%) ↑ | vs oracle | L̄ (→1) | t_rel ↓ | S̄ ↑ | outcomes |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const NavRow& r : rows) {
    t << "| " << r.scene << " | " << r.navigator << " | " << r.method << " | " << r.trials << " | "
      << withInterval("%.1f", r.successRate(), r.success_rate, 100) << " | " << fmt("%.2f", r.success_vs_oracle)
      << " | " << withInterval("%.3f", r.norm_length, r.norm_length_ci) << " | "
      << withInterval("%.3f", r.rel_time, r.rel_time_ci) << " | " << withInterval("%.3f", r.stability, r.stability_ci)
      << " | " << outcomeCounts(r.outcomes) << " |\n";
  }
  return t.str();
}

std::string failureTable(const std::vector<TrialRecord>& trials) {
  std::map<std::string, std::map<std::string, int>> counts;
  std::ostringstream lines;
  for (const TrialRecord& t : trials) {
    const TrialResult& r = t.result;
    if (r.success) continue;
    const std::string row = t.scene + " | " + t.navigator + " | " + r.method;
    std::string kind = r.outcome + " / " + (r.cause ? r.cause->navigator : std::string("no cause"));
    if (r.cause && !r.cause->motion.empty()) kind += ", " + r.cause->motion;
    ++counts[row][kind];
    lines << "- " << row << ", seed " << t.seed << " trial " << t.trial << ": "
          << (r.cause ? r.cause->summary : r.outcome) << "\n";
  }
  if (counts.empty()) return "";
  std::ostringstream out;
  out << "| scene | navigator | method | failures | outcome / navigator (move_base: and the motion of the last 5 s) |\n"
         "|---|---|---|---|---|\n";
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

std::string trialDrawTable(const std::vector<DrawRecord>& draws) {
  struct Sum {
    std::size_t trials = 0, candidates = 0;
    std::vector<std::size_t> rejected = std::vector<std::size_t>(rejections({}).size(), 0);
  };
  std::map<std::string, Sum> by_scene;
  for (const DrawRecord& d : draws) {
    Sum& sum = by_scene[d.scene];
    sum.trials += d.trials;
    sum.candidates += d.counts.candidates;
    const auto r = rejections(d.counts);
    for (std::size_t k = 0; k < r.size(); ++k) sum.rejected[k] += r[k].second;
  }
  if (by_scene.empty()) return "";
  std::ostringstream t;
  t << "| scene | trials | candidates |";
  for (const auto& [reason, n] : rejections({})) t << " " << reason << " |";
  t << "\n|---|---|---|";
  for (std::size_t i = 0; i < rejections({}).size(); ++i) t << "---|";
  t << "\n";
  for (const auto& [scene, sum] : by_scene) {
    t << "| " << scene << " | " << sum.trials << " | " << sum.candidates << " |";
    for (std::size_t n : sum.rejected) t << " " << n << " |";
    t << "\n";
  }
  return t.str();
}

std::vector<std::string> supportedOrderings(const std::vector<CostmapRow>& costmap, const std::vector<NavRow>& nav) {
  std::vector<std::string> lines;
  addOrderings<CostmapRow>(
      costmap, "AUC", [](const CostmapRow& r) { return r.scores.auc; }, [](const CostmapRow& r) { return r.auc; }, lines);
  addOrderings<NavRow>(
      nav, "success rate", [](const NavRow& r) { return r.successRate(); },
      [](const NavRow& r) { return r.success_rate; }, lines);
  return lines;
}

std::string orderingsSection(const std::vector<CostmapRow>& costmap, const std::vector<NavRow>& nav) {
  const std::vector<std::string> lines = supportedOrderings(costmap, nav);
  std::ostringstream o;
  o << "## Orderings the intervals support (this run)\n\nPairs of methods whose 95 % intervals do not overlap "
       "(a conservative test); any other pair of this run cannot be ordered.\n\n";
  if (lines.empty()) o << "- none\n";
  for (const auto& l : lines) o << "- " << l << "\n";
  return o.str() + "\n";
}

std::vector<std::size_t> worstFailures(const std::vector<FailureShot>& shots, std::size_t per_method, std::size_t total) {
  std::vector<std::size_t> order(shots.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (shots[a].oracle_succeeded != shots[b].oracle_succeeded) return shots[a].oracle_succeeded;
    return shots[a].remaining > shots[b].remaining;
  });
  std::map<std::string, std::size_t> taken;
  std::vector<std::size_t> out;
  for (std::size_t i : order) {
    if (out.size() >= total) break;
    if (taken[shots[i].method] >= per_method) continue;
    ++taken[shots[i].method];
    out.push_back(i);
  }
  return out;
}

// --- results.json and the README -----------------------------------------------------------------------------

namespace {
// The internal planner's settings as results.json records them.
json plannerJson(const PlannerConfig& p) {
  return {{"inscribed_radius", p.inscribed_radius},
          {"inflation_radius", p.inflation_radius},
          {"inflation_cost", p.inflation_cost},
          {"cost_factor", p.cost_factor},
          {"unknown_traversability", p.unknown_traversability}};
}
}  // namespace

std::string resultsJson(const EvalReport& r) {
  json j = {{"quick", r.quick},
            {"footprint_guard", r.footprint_guard},
            {"planner", plannerJson(r.planner)},
            {"jobs", r.jobs},
            {"threads_per_job", r.threads_per_job},
            {"seeds", r.seeds},
            {"methods", r.methods},
            {"navigators", r.navigators},
            {"calibration", {{"mu", r.calibration.mu}, {"sigma", r.calibration.sigma}}},
            {"trials", json::array()},
            {"trial_draw", json::array()},
            {"minutes", r.minutes}};
  if (r.move_base_real_time_factor) {
    j["move_base_real_time_factor"] = *r.move_base_real_time_factor;
    j["move_base_params"] = r.move_base_params;
  }
  for (const CostmapRow& row : r.costmap) j["costmap"].push_back(costmapJson(row));
  for (const NavRow& row : r.navigation) j["navigation"].push_back(navigationJson(row));
  for (const TrialRecord& t : r.trials) j["trials"].push_back(trialJson(t));
  for (const DrawRecord& d : r.draws) j["trial_draw"].push_back(drawJson(d));
  return j.dump(2) + "\n";
}

ResultsFile readResultsFile(const fs::path& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path.string());
  try {
    const json j = json::parse(f);
    ResultsFile out;
    out.quick = j.value("quick", false);
    out.footprint_guard = j.value("footprint_guard", true);
    // A file from before the planner was recorded ran the planner of that time.
    PlannerConfig before;
    before.cost_factor = 15.0;
    before.unknown_traversability = 0.5;
    out.planner = j.value("planner", plannerJson(before)).dump();
    out.move_base_params = j.value("move_base_params", std::string());
    for (const json& t : j.value("trials", json::array())) out.trials.push_back(trialFromJson(t));
    return out;
  } catch (const json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

ReportTexts reportTexts(const EvalReport& report) {
  ReportTexts t;
  t.table1 = costmapTable(report.costmap);
  t.obstacle_causes = obstacleCausesTable(report.costmap);
  t.table2 = report.navigation.empty() ? "" : navigationTable(report.navigation);
  t.trial_draw = trialDrawTable(report.draws);
  t.failures = failureTable(report.trials);
  t.orderings = orderingsSection(report.costmap, report.navigation);
  return t;
}

ReportTexts writeReport(const EvalReport& report, const fs::path& out, const fs::path& table3, const fs::path& findings) {
  const ReportTexts t = reportTexts(report);
  writeText(out / "table1.md", t.table1);
  if (!t.obstacle_causes.empty()) writeText(out / "obstacle_causes.md", t.obstacle_causes);
  if (!t.table2.empty()) writeText(out / "table2.md", t.table2);
  if (!table3.empty() && fs::exists(table3)) fs::copy_file(table3, out / "table3.md", fs::copy_options::overwrite_existing);
  writeText(out / "results.json", resultsJson(report));
  if (!t.trial_draw.empty()) writeText(out / "trial_draw.md", t.trial_draw);
  if (!t.failures.empty()) writeText(out / "failures.md", t.failures);
  writeReadme(report, t, out, findings);
  return t;
}

// --- Pooling runs ----------------------------------------------------------------------------------------------

namespace {
bool usesNavigator(const ResultsFile& run, const std::string& navigator) {
  return std::any_of(run.trials.begin(), run.trials.end(), [&](const TrialRecord& t) { return t.navigator == navigator; });
}
}  // namespace

std::vector<TrialRecord> poolTrials(const std::vector<ResultsFile>& runs, bool replace, std::size_t* replaced) {
  std::vector<TrialRecord> trials;
  const std::string* planner = nullptr;           // the first internal run's
  const std::string* move_base_params = nullptr;  // the first move_base run's
  std::map<TrialKey, std::size_t> index;
  std::size_t n_replaced = 0;
  for (std::size_t f = 0; f < runs.size(); ++f) {
    const ResultsFile& run = runs[f];
    if (run.quick != runs.front().quick || run.footprint_guard != runs.front().footprint_guard)
      throw std::runtime_error("run " + std::to_string(f + 1) + " has another footprint_guard or quick than run 1: "
                               "not the same experiment");
    if (usesNavigator(run, "internal")) {
      if (!planner) planner = &run.planner;
      else if (run.planner != *planner)
        throw std::runtime_error("run " + std::to_string(f + 1) + "'s internal navigator ran other planner settings "
                                 "than an earlier run's: not the same experiment");
    }
    if (usesNavigator(run, "move_base")) {
      if (!move_base_params) move_base_params = &run.move_base_params;
      else if (run.move_base_params != *move_base_params)
        throw std::runtime_error("run " + std::to_string(f + 1) + "'s move_base ran other parameters (--move-base-params) "
                                 "than an earlier run's: not the same experiment");
    }
    for (const TrialRecord& t : run.trials) {
      const auto [it, first] = index.emplace(keyOf(t), trials.size());
      if (first) {
        trials.push_back(t);
        continue;
      }
      if (!replace)
        throw std::runtime_error("run " + std::to_string(f + 1) + ": " + t.scene + " seed " + std::to_string(t.seed) +
                                 " trial " + std::to_string(t.trial) + " " + t.navigator + " " + t.result.method +
                                 " is also in an earlier run (--replace lets the later one win)");
      trials[it->second] = t;
      ++n_replaced;
    }
  }
  checkSameDraw(trials);
  if (replaced) *replaced = n_replaced;
  return trials;
}

std::vector<PooledRow> pooledRows(const std::vector<TrialRecord>& trials) {
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<const TrialRecord*>> groups;
  std::map<std::tuple<std::string, std::string, std::uint64_t, std::size_t>, const TrialResult*> ours;
  std::set<std::pair<std::string, std::string>> with_ours;
  for (const TrialRecord& t : trials) {
    groups[{t.scene, t.navigator, t.result.method}].push_back(&t);
    if (t.result.method != "ours") continue;
    ours[{t.scene, t.navigator, t.seed, t.trial}] = &t.result;
    with_ours.emplace(t.scene, t.navigator);
  }
  std::vector<PooledRow> rows;
  for (auto& [key, ts] : groups) {
    const auto& [scene, navigator, method] = key;
    std::sort(ts.begin(), ts.end(), [](const TrialRecord* a, const TrialRecord* b) {
      return std::tie(a->seed, a->trial) < std::tie(b->seed, b->trial);
    });
    PooledRow p;
    std::vector<TrialResult> rs, paired;  // paired[i]: ours on trial i, a failure where ours did not run it
    std::vector<double> closest, tilts;
    for (const TrialRecord* t : ts) {
      rs.push_back(t->result);
      const auto o = ours.find({scene, navigator, t->seed, t->trial});
      paired.push_back(o != ours.end() ? *o->second : TrialResult{});
      if (p.seeds.empty() || p.seeds.back() != t->seed) p.seeds.push_back(t->seed);
      if (t->result.success && std::isfinite(t->result.closest_obstacle)) closest.push_back(t->result.closest_obstacle);
      tilts.push_back(t->result.max_tilt_deg);
      p.tilt_past_30 += t->result.max_tilt_deg > 30.0;
    }
    const bool has_ours = with_ours.count({scene, navigator}) > 0;
    p.row = summariseTrials(scene, navigator, method, rs, has_ours ? &paired : nullptr, 101 + rows.size());
    p.closest_median = median(closest);
    if (std::all_of(tilts.begin(), tilts.end(), [](double v) { return std::isfinite(v); })) p.tilt_median = median(tilts);
    else p.tilt_past_30 = 0;
    rows.push_back(std::move(p));
  }
  std::vector<NavRow> nav;
  for (const PooledRow& p : rows) nav.push_back(p.row);
  setSuccessVsOracle(nav);
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].row.success_vs_oracle = nav[i].success_vs_oracle;
  return rows;
}

std::string pooledTable(const std::vector<PooledRow>& rows) {
  auto value = [](double v, const Interval& i) {
    if (!std::isfinite(v)) return std::string("–");
    return std::isfinite(i.lo) ? withInterval("%.3f", v, i) : fmt("%.3f", v);
  };
  std::ostringstream t;
  t << "| Scene | Navigator | Method | seeds | trials | goal | R_success (%) [95 % Wilson] | vs oracle | L̄ (→1) | "
       "t_rel ↓ | S̄ ↑ | closest approach, median (m) | max tilt, median (°) (trials > 30°) | outcomes |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const PooledRow& p : rows) {
    const NavRow& r = p.row;
    t << "| " << r.scene << " | " << r.navigator << " | " << r.method << " | " << joined(p.seeds) << " | " << r.trials
      << " | " << r.successes << " | " << withInterval("%.1f", r.successRate(), r.success_rate, 100) << " | "
      << fmt("%.2f", r.success_vs_oracle) << " | " << value(r.norm_length, r.norm_length_ci) << " | "
      << value(r.rel_time, r.rel_time_ci) << " | " << value(r.stability, r.stability_ci) << " | "
      << fmt("%.2f", p.closest_median) << " | "
      << (std::isfinite(p.tilt_median) ? fmt("%.1f", p.tilt_median) + " (" + std::to_string(p.tilt_past_30) + ")" : "–")
      << " | " << outcomeCounts(r.outcomes) << " |\n";
  }
  return t.str();
}

// --- The same trials run twice -------------------------------------------------------------------------------

namespace {

std::map<TrialKey, const TrialRecord*> byKey(const ResultsFile& run) {
  std::map<TrialKey, const TrialRecord*> out;
  for (const TrialRecord& t : run.trials) out[keyOf(t)] = &t;
  return out;
}

}  // namespace

std::vector<RunToRunRow> compareRuns(const ResultsFile& a, const ResultsFile& b) {
  const auto in_b = byKey(b);
  std::map<std::tuple<std::string, std::string, std::string>, RunToRunRow> rows;
  for (const TrialRecord& t : a.trials) {
    const auto it = in_b.find(keyOf(t));
    if (it == in_b.end()) continue;
    const TrialRecord& u = *it->second;
    if ((t.pose.start - u.pose.start).norm() > 1e-6 || (t.pose.goal - u.pose.goal).norm() > 1e-6)
      throw std::runtime_error(t.scene + " seed " + std::to_string(t.seed) + " trial " + std::to_string(t.trial) +
                               ": another start or goal in the second run (another trial draw)");
    RunToRunRow& r = rows[{t.scene, t.navigator, t.result.method}];
    r.scene = t.scene;
    r.navigator = t.navigator;
    r.method = t.result.method;
    ++r.trials;
    r.outcome_changed += t.result.outcome != u.result.outcome;
    r.success_changed += t.result.success != u.result.success;
  }
  if (rows.empty()) throw std::runtime_error("the two runs share no trial");
  std::vector<RunToRunRow> out;
  for (auto& [key, r] : rows) {
    r.success_changed_ci = wilsonInterval(r.success_changed, r.trials);
    out.push_back(r);
  }
  return out;
}

std::string runToRunTable(const std::vector<RunToRunRow>& rows, const ResultsFile& a, const ResultsFile& b) {
  std::ostringstream t;
  t << "| scene | navigator | method | trials in both | outcome changed | success changed [95 % CI] |\n"
       "|---|---|---|---|---|---|\n";
  for (const RunToRunRow& r : rows) {
    char ci[64];
    std::snprintf(ci, sizeof ci, "%d (%.0f %% [%.0f, %.0f])", r.success_changed, 100.0 * r.success_changed / r.trials,
                  100.0 * r.success_changed_ci.lo, 100.0 * r.success_changed_ci.hi);
    t << "| " << r.scene << " | " << r.navigator << " | " << r.method << " | " << r.trials << " | "
      << r.outcome_changed << " | " << ci << " |\n";
  }
  const auto in_b = byKey(b);
  std::ostringstream changed;
  for (const TrialRecord& x : a.trials) {
    const auto it = in_b.find(keyOf(x));
    if (it == in_b.end() || x.result.outcome == it->second->result.outcome) continue;
    changed << "- " << x.scene << " seed " << x.seed << " trial " << x.trial << " " << x.navigator << " "
            << x.result.method << ": " << x.result.outcome << " → " << it->second->result.outcome << "\n";
  }
  if (!changed.str().empty()) t << "\nTrials whose outcome changed (first run → second):\n\n" << changed.str();
  return t.str();
}

}  // namespace trav_costmap::eval
