// trav_eval's results folder (eval/report.hpp) on small hand-made rows and trials: Table 2's
// numbers and its success beside the oracle's, the failure table, the trial-draw table, the
// orderings, results.json read back, and the pooling of several runs; and the default methods
// and the move_base refusals (eval/evaluation.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "trav_costmap/eval/evaluation.hpp"
#include "trav_costmap/eval/report.hpp"

using namespace trav_costmap;
using namespace trav_costmap::eval;

namespace {

TrialResult result(const std::string& method, const std::string& outcome, double length = 11.0,
                   double straight = 10.0, double time = 20.0, double stability = 0.5, std::size_t imu_samples = 100) {
  TrialResult r;
  r.method = method;
  r.outcome = outcome;
  r.success = outcome == "goal";
  r.length = length;
  r.straight = straight;
  r.time = time;
  r.stability = stability;
  r.imu_samples = imu_samples;
  r.closest_obstacle = 0.8;
  r.max_tilt_deg = 10.0;
  return r;
}

TrialRecord record(std::uint64_t seed, std::size_t n, const TrialResult& r, const std::string& navigator = "move_base",
                   const std::string& scene = "hill") {
  TrialRecord t;
  t.scene = scene;
  t.navigator = navigator;
  t.seed = seed;
  t.trial = n;
  t.pose.start = {0.0, 0.0};
  t.pose.goal = {10.0, 0.0};
  t.result = r;
  return t;
}

FailureCause cause(const std::string& navigator, const std::string& summary) {
  FailureCause c;
  c.navigator = navigator;
  c.summary = summary;
  return c;
}

NavRow navRow(const std::string& scene, const std::string& navigator, const std::string& method, int successes,
              int trials) {
  NavRow r;
  r.scene = scene;
  r.navigator = navigator;
  r.method = method;
  r.successes = successes;
  r.trials = trials;
  r.success_rate = wilsonInterval(successes, trials);
  return r;
}

// The table's line of one row: its cells between "| " and " |".
std::string lineOf(const std::string& table, const std::string& prefix) {
  const std::size_t at = table.find(prefix);
  if (at == std::string::npos) return "";
  return table.substr(at, table.find('\n', at) - at);
}

ResultsFile run(std::vector<TrialRecord> trials, bool guard = true) {
  ResultsFile f;
  f.footprint_guard = guard;
  f.trials = std::move(trials);
  return f;
}

}  // namespace

TEST(Report, NavigationRowFromTrials) {
  // Ours: goals in 10, 20 and 40 s (lengths 12, 11 and 10 m of 10 m), a collision. TNS: goals on
  // trials 1 and 2 in 15 and 20 s, a collision on 3 and 4.
  const std::vector<TrialResult> ours = {result("ours", "goal", 12.0, 10.0, 10.0, 0.4, 100),
                                         result("ours", "goal", 11.0, 10.0, 20.0, 0.8, 300),
                                         result("ours", "goal", 10.0, 10.0, 40.0, 0.6, 100),
                                         result("ours", "collision", 3.0, 10.0, 5.0, 0.2, 0)};
  const std::vector<TrialResult> tns = {result("tns", "goal", 15.0, 10.0, 15.0), result("tns", "goal", 15.0, 10.0, 20.0),
                                        result("tns", "collision"), result("tns", "collision")};
  const NavRow o = summariseTrials("hill", "internal", "ours", ours, &ours, 101);
  EXPECT_EQ(o.trials, 4);
  EXPECT_EQ(o.successes, 3);
  EXPECT_NEAR(o.norm_length, (1.2 + 1.1 + 1.0) / 3, 1e-12);
  EXPECT_NEAR(o.stability, (0.4 * 100 + 0.8 * 300 + 0.6 * 100) / 500.0, 1e-12);  // weighted by samples
  EXPECT_NEAR(o.rel_time, 1.0, 1e-12);
  EXPECT_EQ(o.outcomes, (std::map<std::string, int>{{"goal", 3}, {"collision", 1}}));
  const NavRow t = summariseTrials("hill", "internal", "tns", tns, &ours, 102);
  EXPECT_NEAR(t.rel_time, 35.0 / 30.0, 1e-12);  // the trials both reached
  EXPECT_TRUE(t.rel_time_ci.lo >= 1.0 && t.rel_time_ci.lo < 35.0 / 30.0 && t.rel_time_ci.hi > 35.0 / 30.0 &&
              t.rel_time_ci.hi <= 1.5)
      << t.rel_time_ci.lo << " " << t.rel_time_ci.hi;
  const std::string table = navigationTable({o, t});
  // 3/4: Wilson 30.1–95.4 %; no oracle row: "–"; L̄ 1.1, t_rel 1 (ours itself), S̄ 0.68.
  const std::string line = lineOf(table, "| hill | internal | ours |");
  EXPECT_EQ(line.rfind("| hill | internal | ours | 4 | 75.0 [30.1, 95.4] | – | 1.100 [", 0), 0u) << line;
  EXPECT_NE(line.find(" | 1.000 [1.000, 1.000] | 0.680 ["), std::string::npos) << line;
  EXPECT_NE(line.find(" | collision 1, goal 3 |"), std::string::npos) << line;
  EXPECT_NE(lineOf(table, "| hill | internal | tns | 4 | 50.0 [15.0, 85.0] | – | 1.500 [1.500, 1.500] | 1.167 ["), "");
  EXPECT_NE(lineOf(table, "| collision 2, goal 2 |"), "");
}

TEST(Report, SuccessBesideTheOracleOfTheSameSceneAndNavigator) {
  std::vector<NavRow> rows = {navRow("hill", "internal", "ours", 3, 4),   navRow("hill", "internal", "oracle", 2, 4),
                              navRow("hill", "move_base", "ours", 1, 4),  navRow("forest", "internal", "ours", 2, 4),
                              navRow("forest", "internal", "oracle", 0, 4)};
  setSuccessVsOracle(rows);
  EXPECT_NEAR(rows[0].success_vs_oracle, 1.5, 1e-12);
  EXPECT_NEAR(rows[1].success_vs_oracle, 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(rows[2].success_vs_oracle));  // no oracle row with move_base
  EXPECT_TRUE(std::isnan(rows[3].success_vs_oracle));  // the oracle reached no goal
  const std::string table = navigationTable(rows);
  EXPECT_NE(lineOf(table, "| hill | internal | ours | 4 | 75.0 [30.1, 95.4] | 1.50 |"), "") << table;
  EXPECT_NE(lineOf(table, "| hill | internal | oracle | 4 | 50.0 [15.0, 85.0] | 1.00 |"), "") << table;
  EXPECT_NE(lineOf(table, "| hill | move_base | ours | 4 | 25.0 [4.6, 69.9] | – |"), "") << table;
  EXPECT_NE(lineOf(table, "| forest | internal | ours | 4 | 50.0 [15.0, 85.0] | – |"), "") << table;
  EvalReport report;
  report.navigation = rows;
  const nlohmann::json j = nlohmann::json::parse(resultsJson(report));
  EXPECT_NEAR(j["navigation"][0]["success_vs_oracle"].get<double>(), 1.5, 1e-12);
  EXPECT_TRUE(j["navigation"][2]["success_vs_oracle"].is_null());
  EXPECT_TRUE(j["navigation"][3]["success_vs_oracle"].is_null());
}

TEST(Report, WorstFailuresTheCostmapsFirstThenTheFurthestFromTheGoal) {
  auto shot = [](const std::string& method, bool oracle_succeeded, double remaining) {
    FailureShot s;
    s.method = method;
    s.oracle_succeeded = oracle_succeeded;
    s.remaining = remaining;
    return s;
  };
  const std::vector<FailureShot> shots{shot("ours", false, 0.9), shot("ours", true, 0.2), shot("tns", true, 0.5),
                                       shot("ours", true, 0.7),  shot("tns", false, 1.0), shot("oracle", false, 0.8)};
  // Where the oracle got through first (its failure is the costmap's), then the most left to go.
  EXPECT_EQ(worstFailures(shots, 5, 10), (std::vector<std::size_t>{3, 2, 1, 4, 0, 5}));
  // At most per_method of each method, total in all.
  EXPECT_EQ(worstFailures(shots, 1, 10), (std::vector<std::size_t>{3, 2, 5}));
  EXPECT_EQ(worstFailures(shots, 2, 3), (std::vector<std::size_t>{3, 2, 1}));
  EXPECT_TRUE(worstFailures({}, 2, 9).empty());
}

TEST(Report, FailureTableListsEveryFailedTrialWithItsCause) {
  TrialResult stuck = result("ours", "stuck");
  stuck.cause = cause("no_path", "stuck at (1.0, 2.0) on grass, 30 deg");
  TrialResult hit = result("ours", "collision");
  hit.cause = cause("following", "collision at (3.0, 4.0) beside rock, t 0.9");
  TrialResult hit2 = result("ours", "collision");
  hit2.cause = cause("following", "collision at (5.0, 6.0) beside trunk, t 0.7");
  const std::vector<TrialRecord> trials = {record(500, 1, result("ours", "goal"), "internal"),
                                           record(500, 2, stuck, "internal"), record(501, 3, hit, "internal"),
                                           record(501, 4, hit2, "internal"), record(500, 1, result("tns", "timeout"), "internal")};
  const std::string table = failureTable(trials);
  EXPECT_NE(lineOf(table, "| hill | internal | ours | 3 | collision / following 2, stuck / no_path 1 |"), "") << table;
  EXPECT_NE(lineOf(table, "| hill | internal | tns | 1 | timeout / no cause 1 |"), "") << table;
  EXPECT_NE(lineOf(table, "- hill | internal | ours, seed 500 trial 2: stuck at (1.0, 2.0) on grass, 30 deg"), "");
  EXPECT_NE(lineOf(table, "- hill | internal | ours, seed 501 trial 3: collision at (3.0, 4.0) beside rock, t 0.9"), "");
  EXPECT_NE(lineOf(table, "- hill | internal | ours, seed 501 trial 4: collision at (5.0, 6.0) beside trunk, t 0.7"), "");
  EXPECT_NE(lineOf(table, "- hill | internal | tns, seed 500 trial 1: timeout"), "");
  std::size_t lines = 0;
  for (std::size_t at = table.find("\n- "); at != std::string::npos; at = table.find("\n- ", at + 1)) ++lines;
  EXPECT_EQ(lines, 4u);  // one per failed trial, none for the goal
  EXPECT_EQ(failureTable({record(500, 1, result("ours", "goal"))}), "");
}

TEST(Report, TrialDrawTableSumsEachScenesSeeds) {
  auto draw = [](const std::string& scene, std::uint64_t seed, std::size_t base) {
    DrawRecord d{scene, seed, 10, {}};
    TrialDrawCounts& c = d.counts;
    c.candidates = 100 + base;
    c.off_map = 1 + base, c.near_obstacle = 2 + base, c.steep_start_or_goal = 3 + base, c.near_other_trial = 4 + base;
    c.straight_line_easy = 5 + base, c.no_path = 6 + base, c.not_climbable = 7 + base;
    return d;
  };
  const std::string table = trialDrawTable({draw("hill", 500, 0), draw("forest", 500, 10), draw("hill", 501, 20)});
  EXPECT_NE(lineOf(table, "| scene | trials | candidates | off_map | near_obstacle | steep_start_or_goal | "
                          "near_other_trial | straight_line_easy | no_path | not_climbable |"), "") << table;
  EXPECT_EQ(lineOf(table, "| hill |"), "| hill | 20 | 220 | 22 | 24 | 26 | 28 | 30 | 32 | 34 |");
  EXPECT_EQ(lineOf(table, "| forest |"), "| forest | 10 | 110 | 11 | 12 | 13 | 14 | 15 | 16 | 17 |");
  EXPECT_EQ(trialDrawTable({}), "");
}

TEST(Report, OrderingsOnlyWhereTheIntervalsDoNotOverlap) {
  std::vector<NavRow> nav = {navRow("hill", "internal", "ours", 10, 10), navRow("hill", "internal", "tns", 1, 10),
                             navRow("hill", "internal", "hdif", 7, 10), navRow("hill", "move_base", "tns", 0, 10)};
  CostmapRow a, b;
  a.scene = b.scene = "forest";
  a.method = "ours", b.method = "tns";
  a.scores.auc = 0.9, b.scores.auc = 0.7;
  a.auc = {0.85, 0.95}, b.auc = {0.6, 0.8};
  const std::vector<std::string> lines = supportedOrderings({a, b}, nav);
  // ours 10/10 [72.2, 100] vs tns 1/10 [1.8, 40.4]: ordered; hdif 7/10 [39.7, 89.2] overlaps both;
  // the move_base row is compared with no internal one.
  EXPECT_EQ(lines, (std::vector<std::string>{"forest, AUC: ours (0.900) better than tns (0.700)",
                                             "hill (internal), success rate: ours (1.000) better than tns (0.100)"}));
  b.auc = {0.6, 0.86};
  EXPECT_EQ(supportedOrderings({a, b}, {}), std::vector<std::string>{});
  EXPECT_NE(orderingsSection({a, b}, {}).find("- none\n"), std::string::npos);
  EXPECT_NE(orderingsSection({}, nav).find("- hill (internal), success rate: ours (1.000) better than tns (0.100)\n"),
            std::string::npos);
}

TEST(Report, ResultsJsonTrialsReadBack) {
  EvalReport report;
  report.footprint_guard = false;
  TrialResult hit = result("ours", "collision", 4.0, 10.0, 7.5, 0.3, 40);
  hit.cause = cause("guard_stopped", "collision at (3.0, 4.0)");
  hit.cause->messages = {"t=3.0 s warn: DWA planner failed to produce path. (x4)"};
  hit.max_tilt_deg = 31.5;
  report.trials = {record(500, 2, hit, "move_base")};
  report.trials[0].wall_s = 9.0;
  report.trials[0].move_base_state = 4;
  report.move_base_real_time_factor = 1.0;
  report.move_base_params = "DWAPlannerROS:\n  sim_time: 3.0\n";
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "report_read_back";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "results.json") << resultsJson(report);
  const ResultsFile f = readResultsFile(dir / "results.json");
  EXPECT_FALSE(f.footprint_guard);
  EXPECT_EQ(f.move_base_params, report.move_base_params);
  ASSERT_EQ(f.trials.size(), 1u);
  const TrialRecord& t = f.trials[0];
  EXPECT_EQ(std::make_tuple(t.scene, t.navigator, t.seed, t.trial, t.result.method, t.result.outcome, t.result.success),
            std::make_tuple(std::string("hill"), std::string("move_base"), std::uint64_t(500), std::size_t(2),
                            std::string("ours"), std::string("collision"), false));
  EXPECT_EQ(std::make_tuple(t.result.length, t.result.straight, t.result.time, t.result.stability, t.result.imu_samples,
                            t.result.max_tilt_deg, t.result.closest_obstacle),
            std::make_tuple(4.0, 10.0, 7.5, 0.3, std::size_t(40), 31.5, 0.8));
  ASSERT_TRUE(t.result.cause.has_value());
  EXPECT_EQ(t.result.cause->summary, "collision at (3.0, 4.0)");
  EXPECT_EQ(t.result.cause->messages, hit.cause->messages);
  EXPECT_EQ(t.pose.goal, Eigen::Vector2d(10.0, 0.0));
  const nlohmann::json j = nlohmann::json::parse(resultsJson(report));
  EXPECT_EQ(j["trials"][0]["wall_s"].get<double>(), 9.0);
  EXPECT_EQ(j["trials"][0]["move_base_state"].get<int>(), 4);
  EXPECT_THROW(readResultsFile(dir / "missing.json"), std::runtime_error);
}

TEST(Report, PoolsRunsPerSceneNavigatorAndMethod) {
  const ResultsFile a = run({record(500, 1, result("ours", "goal", 12.0)), record(500, 2, result("ours", "collision")),
                             record(500, 1, result("tns", "timeout"))});
  TrialResult close = result("ours", "goal", 10.0);
  close.closest_obstacle = 0.4;
  const ResultsFile b = run({record(501, 1, close), record(501, 1, result("tns", "goal")),
                             record(501, 1, result("ours", "goal"), "internal")});
  const std::vector<PooledRow> rows = pooledRows(poolTrials({a, b}, false));
  ASSERT_EQ(rows.size(), 3u);  // sorted by scene, navigator, method
  EXPECT_EQ(rows[0].row.navigator, "internal");
  const PooledRow& ours = rows[1];
  EXPECT_EQ(std::make_tuple(ours.row.navigator, ours.row.method, ours.row.trials, ours.row.successes),
            std::make_tuple(std::string("move_base"), std::string("ours"), 3, 2));
  EXPECT_EQ(ours.seeds, (std::vector<std::uint64_t>{500, 501}));
  EXPECT_NEAR(ours.row.norm_length, (1.2 + 1.0) / 2, 1e-12);
  EXPECT_NEAR(ours.closest_median, (0.8 + 0.4) / 2, 1e-12);
  EXPECT_NEAR(ours.tilt_median, 10.0, 1e-12);
  EXPECT_EQ(rows[2].row.successes, 1);
  EXPECT_EQ(lineOf(pooledTable(rows), "| hill | move_base | ours |"),
            "| hill | move_base | ours | 500,501 | 3 | 2 | 66.7 [20.8, 93.9] | – | 1.100 [1.000, 1.200] | "
            "1.000 [1.000, 1.000] | 0.500 [0.500, 0.500] | 0.60 | 10.0 (0) | collision 1, goal 2 |");
}

TEST(Report, PoolingPairsTimesWithOursAndMarksMissingTilts) {
  std::vector<TrialRecord> ts = {record(500, 1, result("ours", "goal", 11.0, 10.0, 10.0)),
                                 record(500, 2, result("ours", "goal", 11.0, 10.0, 20.0)),
                                 record(500, 3, result("ours", "goal", 11.0, 10.0, 40.0)),
                                 record(500, 2, result("tns", "goal", 11.0, 10.0, 20.0)),  // out of order on purpose
                                 record(500, 1, result("tns", "goal", 11.0, 10.0, 15.0)),
                                 record(500, 3, result("tns", "collision", 3.0, 10.0, 5.0))};
  ts[3].result.max_tilt_deg = NAN;  // an older run without max_tilt_deg
  ts[1].result.max_tilt_deg = 50.0, ts[2].result.max_tilt_deg = 31.0;
  const std::vector<PooledRow> rows = pooledRows(poolTrials({run(ts)}, false));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(rows[1].row.rel_time, 35.0 / 30.0, 1e-12);
  EXPECT_NEAR(rows[0].row.rel_time, 1.0, 1e-12);
  EXPECT_NEAR(rows[0].tilt_median, 31.0, 1e-12);
  EXPECT_EQ(rows[0].tilt_past_30, 2);
  EXPECT_TRUE(std::isnan(rows[1].tilt_median));
  EXPECT_NE(pooledTable(rows).find("| 31.0 (2) |"), std::string::npos);
}

TEST(Report, PoolingRefusesRepeatsOtherDrawsAndOtherSettings) {
  const ResultsFile a = run({record(500, 1, result("ours", "goal"))});
  const ResultsFile b = run({record(500, 1, result("ours", "collision"))});
  EXPECT_THROW(poolTrials({a, b}, false), std::runtime_error);
  std::size_t replaced = 0;
  const std::vector<TrialRecord> pooled = poolTrials({a, b}, true, &replaced);
  ASSERT_EQ(pooled.size(), 1u);
  EXPECT_EQ(replaced, 1u);
  EXPECT_EQ(pooled[0].result.outcome, "collision");
  ResultsFile moved = run({record(500, 1, result("tns", "goal"))});
  moved.trials[0].pose.goal = {10.0, 3.0};
  EXPECT_THROW(poolTrials({a, moved}, false), std::runtime_error);
  EXPECT_THROW(poolTrials({a, run({record(501, 1, result("ours", "goal"))}, false)}, false), std::runtime_error);
  // The internal navigator's planner must agree; a move_base run never used it.
  const ResultsFile internal = run({record(500, 1, result("ours", "goal"), "internal")});
  ResultsFile other_planner = run({record(501, 1, result("ours", "goal"), "internal")});
  other_planner.planner = "{\"cost_factor\":5.0}";
  EXPECT_THROW(poolTrials({internal, other_planner}, false), std::runtime_error);
  other_planner.planner = internal.planner;
  EXPECT_NO_THROW(poolTrials({internal, other_planner}, false));
  ResultsFile move_base = run({record(502, 1, result("ours", "goal"))});
  move_base.planner = "{\"cost_factor\":5.0}";
  EXPECT_NO_THROW(poolTrials({internal, move_base}, false));
  // move_base's parameters must agree; an internal run never used them.
  ResultsFile other_params = run({record(501, 1, result("ours", "goal"))});
  other_params.move_base_params = "DWAPlannerROS: {sim_time: 3.0}\n";
  EXPECT_THROW(poolTrials({move_base, other_params}, false), std::runtime_error);
  EXPECT_NO_THROW(poolTrials({internal, other_params}, false));
  other_params.move_base_params = move_base.move_base_params;
  EXPECT_NO_THROW(poolTrials({move_base, other_params}, false));
}

TEST(Evaluation, OracleInTheDefaultMethodsForBothNavigators) {
  const std::vector<std::string> with_oracle{"ours", "tns", "hdif", "ours_seg", "oracle"};
  EXPECT_EQ(defaultEvalMethods(), with_oracle);
  EvalSettings s;
  s.scenes = {"forest"};
  s.seeds = {104};
  s.navigators = {"move_base"};
  EXPECT_NO_THROW(checkEvalSettings(s, defaultEvalMethods()));  // the oracle runs through move_base
  EXPECT_THROW(checkEvalSettings(s, {"ours", "ours_octomap"}), std::invalid_argument);
  s.navigators = {"internal"};
  EXPECT_NO_THROW(checkEvalSettings(s, defaultEvalMethods()));
  EXPECT_NO_THROW(checkEvalSettings(s, {"ours", "ours_octomap"}));
  s.navigation = false;  // without trials move_base runs nothing
  s.navigators = {"move_base"};
  EXPECT_NO_THROW(checkEvalSettings(s, {"ours", "ours_octomap"}));
}

TEST(Evaluation, MoveBaseParamsNeedMoveBaseAndAReadableFile) {
  EvalSettings s;
  s.scenes = {"hill"};
  s.seeds = {120};
  s.navigators = {"internal"};
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / "move_base_params.yaml";
  std::ofstream(file) << "DWAPlannerROS:\n  sim_time: 3.0\n";
  s.move_base_params = file;
  EXPECT_THROW(checkEvalSettings(s, {"ours"}), std::invalid_argument);  // the internal navigator has no move_base
  s.navigators = {"internal", "move_base"};
  EXPECT_NO_THROW(checkEvalSettings(s, {"ours"}));
  s.move_base_params = file.string() + ".missing";
  EXPECT_THROW(checkEvalSettings(s, {"ours"}), std::invalid_argument);
  s.move_base_params = std::filesystem::path(::testing::TempDir());  // a folder
  EXPECT_THROW(checkEvalSettings(s, {"ours"}), std::invalid_argument);
}

TEST(Report, RunToRunCountsTheSameTrialsThatEndedDifferently) {
  const ResultsFile a = run({record(500, 1, result("ours", "goal")), record(500, 2, result("ours", "stuck")),
                             record(500, 3, result("ours", "collision")), record(500, 4, result("ours", "goal")),
                             record(500, 1, result("tns", "goal")), record(501, 9, result("ours", "goal"))});
  const ResultsFile b = run({record(500, 1, result("ours", "goal")), record(500, 2, result("ours", "goal")),
                             record(500, 3, result("ours", "stuck")), record(500, 4, result("ours", "goal")),
                             record(500, 1, result("tns", "goal"))});
  const std::vector<RunToRunRow> rows = compareRuns(a, b);
  ASSERT_EQ(rows.size(), 2u);  // hill/move_base/ours and hill/move_base/tns; seed 501 only in a
  const RunToRunRow& ours = rows[0].method == "ours" ? rows[0] : rows[1];
  EXPECT_EQ(ours.trials, 4);
  EXPECT_EQ(ours.outcome_changed, 2);  // stuck → goal, collision → stuck
  EXPECT_EQ(ours.success_changed, 1);  // only the first changed success
  const Interval w = wilsonInterval(1, 4);
  EXPECT_DOUBLE_EQ(ours.success_changed_ci.lo, w.lo);
  EXPECT_DOUBLE_EQ(ours.success_changed_ci.hi, w.hi);
  const std::string table = runToRunTable(rows, a, b);
  EXPECT_NE(table.find("| hill | move_base | ours | 4 | 2 | 1 (25 %"), std::string::npos) << table;
  EXPECT_NE(table.find("seed 500 trial 3 move_base ours: collision → stuck"), std::string::npos) << table;
  // Another draw, or nothing in common, is refused.
  TrialRecord moved = record(500, 1, result("ours", "goal"));
  moved.pose.goal = {5.0, 5.0};
  EXPECT_THROW(compareRuns(a, run({moved})), std::runtime_error);
  EXPECT_THROW(compareRuns(a, run({record(502, 1, result("ours", "goal"))})), std::runtime_error);
}

// trav_eval --planner: the internal navigator's planner for a study on development seeds.
TEST(Report, PlannerSettingsAreReadByNameAndChecked) {
  const PlannerConfig p = parsePlannerSettings("cost_factor=30,unknown_traversability=0.8");
  EXPECT_DOUBLE_EQ(p.cost_factor, 30.0);
  EXPECT_DOUBLE_EQ(p.unknown_traversability, 0.8);
  EXPECT_DOUBLE_EQ(p.inflation_cost, PlannerConfig{}.inflation_cost);  // the rest: the defaults
  auto refusal = [](const std::string& text) {
    try {
      parsePlannerSettings(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("cost_factr=3").find("unknown key 'cost_factr'"), std::string::npos);
  EXPECT_NE(refusal("cost_factor=3x").find("'cost_factor=3x' is not KEY=NUMBER"), std::string::npos);
  EXPECT_NE(refusal("cost_factor").find("is not KEY=NUMBER"), std::string::npos);
  EXPECT_NE(refusal("unknown_traversability=1.5").find("in [0, 1]"), std::string::npos);
  EXPECT_NE(refusal("inflation_radius=0.3").find("inflation_radius >= inscribed_radius"), std::string::npos);
}
