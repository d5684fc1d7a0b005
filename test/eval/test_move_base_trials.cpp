// The move_base navigator's records (eval/move_base_trials.hpp): event lines → outcomes, a client
// record → TrialResult (length, closest approach, stability, outcome), and bad records refused.
#include <gtest/gtest.h>

#include "trav_costmap/costmap/patches.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/eval/move_base_navigator.hpp"
#include "trav_costmap/eval/move_base_trials.hpp"

using namespace trav_costmap;
using namespace trav_costmap::eval;

namespace {

// 4 m × 4 m at 0.1 m from (−2, −2); one solid cell block at x ∈ [1.0, 1.2), y ∈ [0, 0.2).
sim::GroundTruthGrid smallTruth() {
  sim::GroundTruthGrid gt;
  gt.cols = gt.rows = 40;
  gt.x0 = gt.y0 = -2.0;
  gt.label.assign(40 * 40, semantic::kGround);
  gt.traversable.assign(40 * 40, 1);
  for (int r = 20; r < 22; ++r)
    for (int c = 30; c < 32; ++c) {
      gt.traversable[std::size_t(r) * 40 + c] = 0;
      gt.label[std::size_t(r) * 40 + c] = semantic::kRock;
    }
  return gt;
}

std::vector<Trial> oneTrial() { return {Trial{{-1.0, 0.05}, {0.5, 0.05}, 0.0}}; }

std::string record(const std::string& end, const std::string& extra = "") {
  return R"({"index": 0, "end": ")" + end + R"(", "time": 12.5, "wall_s": 14.0, "move_base_state": 3,)" + extra +
         R"( "trajectory": [[-1.0, 0.05], [0.0, 0.05], [0.5, 0.15]],)"
         R"( "imu": [[9.81, 1.0], [4.905, 0.5], [9.91, 1.0]]})";
}

MoveBaseTrial parse(const std::string& line) {
  return parseMoveBaseRecord(line, oneTrial(), smallTruth(), RiskCalibration(9.81, 0.05), "ours");
}

}  // namespace

TEST(MoveBaseTrials, EventLinesGiveTheInternalNavigatorsOutcomes) {
  std::set<std::string> names;
  for (sim::EventType type : {sim::EventType::kCollision, sim::EventType::kRollover, sim::EventType::kStuck,
                              sim::EventType::kLeftMap}) {
    sim::SimEvent e;
    e.stamp_ns = 12345000000;
    e.type = type;
    e.label = semantic::kRock;
    e.object = 17;
    EXPECT_EQ(outcomeOfEventText(e.describe()), outcomeOfEvent(type)) << e.describe();
    names.insert(outcomeOfEvent(type));
  }
  EXPECT_EQ(names, (std::set<std::string>{"collision", "rollover", "stuck", "left_map"}));
  EXPECT_EQ(outcomeOfEventText("t=3.2 s collision with fallen_trunk (object 4)"), "collision");
  for (const char* bad : {"", "rollover", "t=1 s", "t=1 s exploded", "x=1 s stuck"})
    EXPECT_THROW(outcomeOfEventText(bad), std::invalid_argument) << bad;
}

TEST(MoveBaseTrials, RecordBecomesTheTrialResult) {
  const MoveBaseTrial t = parse(record("goal"));
  EXPECT_EQ(t.index, 0u);
  EXPECT_EQ(t.result.method, "ours");
  EXPECT_EQ(t.result.outcome, "goal");
  EXPECT_TRUE(t.result.success);
  EXPECT_DOUBLE_EQ(t.result.time, 12.5);
  EXPECT_DOUBLE_EQ(t.wall_seconds, 14.0);
  EXPECT_EQ(t.move_base_state, 3);
  EXPECT_NEAR(t.result.straight, 1.5, 1e-12);
  EXPECT_NEAR(t.result.length, 1.0 + std::hypot(0.5, 0.1), 1e-9);
  ASSERT_EQ(t.result.trajectory.size(), 3u);
  // The last point (0.5, 0.15) is in cell (25, 21); the rock starts 5 cells to its right.
  EXPECT_NEAR(t.result.closest_obstacle, 0.5, 0.02);
  // α = 1 (level), 1 (tilted: up = 0.5 expects 0.5 g) and erfc(0.1 / (0.05 √2)) = erfc(√2).
  EXPECT_EQ(t.result.imu_samples, 3u);
  EXPECT_NEAR(t.result.stability, (2.0 + std::erfc(std::sqrt(2.0))) / 3.0, 1e-9);
  EXPECT_NEAR(t.result.max_tilt_deg, 60.0, 1e-9);  // the tilted sample: up = cos 60°
}

TEST(MoveBaseTrials, MoveBasesLastMessagesComeWithTheRecord) {
  EXPECT_TRUE(parse(record("goal")).messages.empty());  // records without them are fine
  const MoveBaseTrial t = parse(record("aborted", R"( "messages": [[2.04, "warn", "DWA planner failed to produce path.", 4],)"
                                                  R"( [7.5, "error", "Aborting because a valid control could not be found.", 1]],)"));
  ASSERT_EQ(t.messages.size(), 2u);
  EXPECT_EQ(t.messages[0], "t=2.0 s warn: DWA planner failed to produce path. (x4)");
  EXPECT_EQ(t.messages[1], "t=7.5 s error: Aborting because a valid control could not be found.");
  EXPECT_THROW(parse(record("goal", R"( "messages": [[1, "warn", "text"]],)")), std::invalid_argument);
  EXPECT_THROW(parse(record("goal", R"( "messages": "none",)")), std::invalid_argument);
}

TEST(MoveBaseTrials, TheLastSecondsTellAStallFromAStop) {
  const MoveBaseTrial t = parse(record("event", R"( "event": "t=20.0 s stuck", "commands": [[0.8, 0.0], [0.6, 0.1], [0.6, -0.1]],)"));
  ASSERT_EQ(t.commands.size(), 3u);
  EXPECT_EQ(t.commands[1], Eigen::Vector2d(0.6, 0.1));
  // The record's trajectory moved 1.0 m then 0.51 m in 0.2 s; over the last 0.1 s only the last step counts.
  const EndMotion all = endMotion(t.result.trajectory, t.commands);
  EXPECT_NEAR(all.ground_speed, (1.0 + std::hypot(0.5, 0.1)) / 0.2, 1e-9);
  EXPECT_NEAR(all.commanded_speed, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(all.commanded_yaw_rate, 0.0, 1e-12);
  const EndMotion last = endMotion(t.result.trajectory, t.commands, 0.1);
  EXPECT_NEAR(last.ground_speed, std::hypot(0.5, 0.1) / 0.1, 1e-9);
  EXPECT_NEAR(last.commanded_speed, 0.6, 1e-12);
  // 6 s at 0.1 s: the first second (driving at 1 m/s) falls outside the 5 s window.
  std::vector<Eigen::Vector2d> path, driven, idle, spun;
  for (int i = 0; i <= 60; ++i) {
    path.emplace_back(i <= 10 ? 0.1 * i : 1.0 + 0.001 * (i - 10), 0.0);
    driven.emplace_back(0.7, 0.0);
    idle.emplace_back(0.0, 0.0);
    spun.emplace_back(0.02, 0.8);
  }
  const EndMotion stalled = endMotion(path, driven);
  EXPECT_NEAR(stalled.ground_speed, 0.01, 1e-9);
  EXPECT_EQ(motionOf(stalled), "stalled");
  EXPECT_EQ(motionOf(endMotion(path, idle)), "stopped");
  EXPECT_EQ(motionOf(endMotion(path, spun)), "turning");
  EXPECT_EQ(motionOf(endMotion(path, driven, 6.0)), "moving");  // the whole drive: 1.05 m in 6 s
  EXPECT_EQ(motionOf(endMotion(path, {})), "");                 // no commands: unknown
  EXPECT_TRUE(std::isnan(endMotion(path, {}).commanded_speed));
  EXPECT_TRUE(std::isnan(endMotion({{0.0, 0.0}}, idle).ground_speed));
  EXPECT_THROW(endMotion(path, idle, 0.0), std::invalid_argument);
  EXPECT_THROW(parse(record("goal", R"( "commands": [[0.8]],)")), std::invalid_argument);
}

TEST(MoveBaseTrials, EndsMapToOutcomes) {
  const MoveBaseTrial c = parse(record("event", R"x( "event": "t=3.2 s collision with rock (object 4)",)x"));
  EXPECT_EQ(c.result.outcome, "collision");
  EXPECT_FALSE(c.result.success);
  EXPECT_EQ(parse(record("event", R"( "event": "t=8 s stuck",)")).result.outcome, "stuck");
  EXPECT_EQ(parse(record("timeout")).result.outcome, "timeout");
  EXPECT_EQ(parse(record("aborted")).result.outcome, "aborted");
  EXPECT_FALSE(parse(record("aborted")).result.success);
}

TEST(MoveBaseTrials, BadRecordsAreRefusedNamingWhatIsWrong) {
  auto message = [](const std::string& line) {
    try {
      parse(line);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("{not json").find("not JSON"), std::string::npos);
  EXPECT_NE(message("[1, 2]").find("not a JSON object"), std::string::npos);
  EXPECT_NE(message(R"({"end": "goal"})").find("'index'"), std::string::npos);
  EXPECT_NE(message(R"({"index": 1, "end": "goal"})").find("is not one of the 1 trials"), std::string::npos);
  EXPECT_NE(message(R"({"index": 0.5, "end": "goal"})").find("'index'"), std::string::npos);
  EXPECT_NE(message(record("crashed")).find("unknown end 'crashed'"), std::string::npos);
  EXPECT_NE(message(record("event")).find("no 'event'"), std::string::npos);
  EXPECT_NE(message(record("event", R"( "event": "t=1 s exploded",)")).find("unknown simulator event"), std::string::npos);
  EXPECT_NE(message(R"({"index": 0, "end": "goal", "time": 1, "trajectory": [], "imu": []})").find("'trajectory' is empty"),
            std::string::npos);
  EXPECT_NE(message(R"({"index": 0, "end": "goal", "time": 1, "trajectory": [[1, 2, 3]], "imu": []})").find("not a pair"),
            std::string::npos);
  EXPECT_NE(message(R"({"index": 0, "end": "goal", "time": -1, "trajectory": [[1, 2]], "imu": []})").find("negative"),
            std::string::npos);
  EXPECT_NE(message(R"({"index": 0, "end": "goal", "time": 1, "trajectory": [[1, 2]], "imu": [[null, 1]]})").find("finite"),
            std::string::npos);
}

TEST(MoveBaseTrials, RequestsCarryTheInternalNavigatorsLimits) {
  NavigationConfig nav;
  const std::vector<Trial> trials = {Trial{{0, 0}, {16, 0}, 0.3}, Trial{{1, 1}, {4, 5}, -1.0}};
  const nlohmann::json j = nlohmann::json::parse(moveBaseTrialRequests(trials, nav));
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[1]["index"], 1);
  EXPECT_DOUBLE_EQ(j[0]["timeout"].get<double>(), 4.0 * 16 / 0.8);  // longer than the 60 s minimum
  EXPECT_DOUBLE_EQ(j[1]["timeout"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(j[0]["yaw"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j[1]["goal"][1].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j[0]["goal_tolerance"].get<double>(), nav.goal_tolerance);
  EXPECT_DOUBLE_EQ(trialTimeout(trials[0], nav), 80.0);
}

TEST(MoveBaseTrials, LaunchArgumentsRunTheMethodsSource) {
  auto has = [](const std::vector<std::string>& args, const std::string& a) {
    return std::find(args.begin(), args.end(), a) != args.end();
  };
  const std::string weights = TRAV_SOURCE_DIR "/weights";
  const std::vector<std::string> oracle = moveBaseLaunchArgs(makeEvalMethod("oracle", weights));
  EXPECT_EQ(oracle, std::vector<std::string>{"method:=oracle"});  // oracle_grid_node, nothing predicted
  const std::vector<std::string> ours = moveBaseLaunchArgs(makeEvalMethod("ours", weights));
  EXPECT_TRUE(has(ours, "method:=network"));
  EXPECT_TRUE(has(ours, "weights_path:=" + weights + "/costnet.safetensors"));
  EXPECT_TRUE(has(ours, "safety_net:=true"));
  const std::vector<std::string> hdif = moveBaseLaunchArgs(makeEvalMethod("hdif", weights));
  EXPECT_TRUE(has(hdif, "impassable_classes:=[]"));
  EXPECT_TRUE(has(hdif, "safety_net:=false"));
  const std::vector<std::string> seg = moveBaseLaunchArgs(makeEvalMethod("ours_seg", weights));
  EXPECT_TRUE(std::any_of(seg.begin(), seg.end(), [](const std::string& a) { return a.rfind("segmenter_weights:=", 0) == 0; }));
  EXPECT_FALSE(std::any_of(ours.begin(), ours.end(), [](const std::string& a) { return a.rfind("segmenter_weights:=", 0) == 0; }));
}

// trav_eval --config: every row runs with the node's YAML, and keeps what makes it its method.
TEST(MoveBaseTrials, TheNodesConfigurationReachesEveryRow) {
  const std::string weights = TRAV_SOURCE_DIR "/weights";
  CostmapConfig node;
  node.pipeline.safety_net.max_step = 0.2;
  node.pipeline.features.overhang_height = 0.8;
  node.method.patches.stride = 0.3;
  node.method.lethal_classes = classMaskFromNames({"rock"});
  node.method.method = "tns";
  node.method.weights_path = "/elsewhere.safetensors";
  EvalMethod ours = makeEvalMethod("ours", weights, 1);
  EvalMethod hdif = makeEvalMethod("hdif", weights, 1);
  EvalMethod bare = makeEvalMethod("ours_no_safety_net", weights, 1);
  const EvalMethod hdif_before = hdif;
  for (EvalMethod* m : {&ours, &hdif, &bare}) applyNodeConfig(*m, node, "/robot.yaml");
  EXPECT_DOUBLE_EQ(pipelineConfigOf(ours).safety_net.max_step, 0.2);
  EXPECT_TRUE(pipelineConfigOf(ours).safety_net.enabled);
  EXPECT_FALSE(pipelineConfigOf(bare).safety_net.enabled);  // the row's switch
  EXPECT_DOUBLE_EQ(pipelineConfigOf(ours).features.overhang_height, 0.8);
  EXPECT_DOUBLE_EQ(ours.config.patches.stride, 0.3);
  EXPECT_EQ(ours.config.lethal_classes, classMaskFromNames({"rock"}));
  EXPECT_EQ(ours.config.method, "network");
  EXPECT_EQ(ours.config.weights_path, weights + "/costnet.safetensors");
  EXPECT_EQ(ours.config.num_threads, 1);
  EXPECT_EQ(hdif.config.lethal_classes, hdif_before.config.lethal_classes);  // HDIF: no class rule
  EXPECT_FLOAT_EQ(hdif.config.sparse_patch_traversability, hdif_before.config.sparse_patch_traversability);
  const std::vector<std::string> args = moveBaseLaunchArgs(ours);
  EXPECT_NE(std::find(args.begin(), args.end(), "node_params:=/robot.yaml"), args.end());
  EvalMethod oracle = makeEvalMethod("oracle", weights);
  applyNodeConfig(oracle, node, "/robot.yaml");
  EXPECT_EQ(moveBaseLaunchArgs(oracle), std::vector<std::string>{"method:=oracle"});
}
