#include "trav_costmap/eval/move_base_trials.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "clearance.hpp"

namespace trav_costmap::eval {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("move_base trial record: " + what); }

const json& field(const json& j, const char* name) {
  if (!j.contains(name)) bad(std::string("no '") + name + "'");
  return j.at(name);
}

double finiteNumber(const json& j, const std::string& what) {
  if (!j.is_number() || !std::isfinite(j.get<double>())) bad(what + " is not a finite number");
  return j.get<double>();
}

// [[a, b], ...] with finite numbers.
std::vector<Eigen::Vector2d> pairsOf(const json& j, const char* name) {
  if (!j.is_array()) bad(std::string("'") + name + "' is not an array");
  std::vector<Eigen::Vector2d> out;
  out.reserve(j.size());
  for (const json& p : j) {
    const std::string what = std::string("an entry of '") + name + "'";
    if (!p.is_array() || p.size() != 2) bad(what + " is not a pair");
    out.emplace_back(finiteNumber(p[0], what), finiteNumber(p[1], what));
  }
  return out;
}

std::string outcomeOfRecord(const json& rec) {
  const json& end = field(rec, "end");
  if (!end.is_string()) bad("'end' is not a string");
  const std::string e = end.get<std::string>();
  if (std::find(std::begin(kMoveBaseEnds), std::end(kMoveBaseEnds), e) == std::end(kMoveBaseEnds))
    bad("unknown end '" + e + "' (expected goal, event, timeout or aborted)");
  if (e != "event") return e;
  const json& event = field(rec, "event");
  if (!event.is_string()) bad("'event' is not a string");
  return outcomeOfEventText(event.get<std::string>());
}

// Length, closest approach and trajectory, from the start as runTrial counts them.
void addTrajectory(const std::vector<Eigen::Vector2d>& path, const Trial& trial, const sim::GroundTruthGrid& gt,
                   TrialResult& r) {
  if (path.empty()) bad("'trajectory' is empty");
  const WorldGrid wg = worldGridOf(gt);
  const cv::Mat dist = obstacleDistance(gt);
  r.closest_obstacle = clearanceAt(wg, dist, trial.start);
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) r.length += (path[i] - path[i - 1]).norm();
    r.closest_obstacle = std::min(r.closest_obstacle, clearanceAt(wg, dist, path[i]));
  }
  r.trajectory = path;
}

std::vector<std::string> messagesOf(const json& j) {
  if (!j.is_array()) bad("'messages' is not an array");
  std::vector<std::string> out;
  for (const json& m : j) {
    if (!m.is_array() || m.size() != 4 || !m[1].is_string() || !m[2].is_string())
      bad("a 'messages' entry is not [time, level, text, repeats]: " + m.dump());
    const double t = finiteNumber(m[0], "a message's time"), n = finiteNumber(m[3], "a message's repeats");
    char head[32];
    std::snprintf(head, sizeof head, "t=%.1f s ", t);
    std::string text = head + m[1].get<std::string>() + ": " + m[2].get<std::string>();
    if (n > 1) text += " (x" + std::to_string(static_cast<long long>(n)) + ")";
    out.push_back(std::move(text));
  }
  return out;
}

}  // namespace

EndMotion endMotion(const std::vector<Eigen::Vector2d>& trajectory, const std::vector<Eigen::Vector2d>& commands,
                    double window_s, double sample_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EndMotion m{nan, nan, nan};
  if (!(window_s > 0) || !(sample_s > 0)) throw std::invalid_argument("endMotion: window_s and sample_s must be > 0");
  const std::size_t n = std::size_t(std::llround(window_s / sample_s)) + 1;  // samples spanning the window
  if (trajectory.size() >= 2) {
    const std::size_t first = trajectory.size() > n ? trajectory.size() - n : 0;
    double length = 0.0;
    for (std::size_t i = first + 1; i < trajectory.size(); ++i) length += (trajectory[i] - trajectory[i - 1]).norm();
    m.ground_speed = length / (double(trajectory.size() - 1 - first) * sample_s);
  }
  if (!commands.empty()) {
    const std::size_t first = commands.size() > n ? commands.size() - n : 0;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (std::size_t i = first; i < commands.size(); ++i) sum += commands[i];
    sum /= double(commands.size() - first);
    m.commanded_speed = sum.x();
    m.commanded_yaw_rate = sum.y();
  }
  return m;
}

std::string motionOf(const EndMotion& m) {
  if (!std::isfinite(m.commanded_speed) || !std::isfinite(m.commanded_yaw_rate) || !std::isfinite(m.ground_speed))
    return "";
  if (m.ground_speed >= 0.05) return "moving";
  if (std::abs(m.commanded_speed) >= 0.1) return "stalled";
  if (std::abs(m.commanded_yaw_rate) >= 0.2) return "turning";
  return "stopped";
}

std::string outcomeOfEventText(const std::string& line) {
  // "t=<seconds> s <what>"
  const std::size_t at = line.find(" s ");
  if (line.rfind("t=", 0) != 0 || at == std::string::npos)
    throw std::invalid_argument("not a simulator event line (expected 't=<seconds> s <event>'): '" + line + "'");
  const std::string what = line.substr(at + 3);
  if (what.rfind("collision with ", 0) == 0) return outcomeOfEvent(sim::EventType::kCollision);
  if (what == "rollover") return outcomeOfEvent(sim::EventType::kRollover);
  if (what == "stuck") return outcomeOfEvent(sim::EventType::kStuck);
  if (what == "left the map") return outcomeOfEvent(sim::EventType::kLeftMap);
  throw std::invalid_argument("unknown simulator event '" + what + "' in '" + line + "'");
}

std::string moveBaseTrialRequests(const std::vector<Trial>& trials, const NavigationConfig& nav) {
  json out = json::array();
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const Trial& t = trials[i];
    out.push_back({{"index", i},
                   {"start", {t.start.x(), t.start.y()}},
                   {"yaw", t.yaw},
                   {"goal", {t.goal.x(), t.goal.y()}},
                   {"timeout", trialTimeout(t, nav)},
                   {"goal_tolerance", nav.goal_tolerance}});
  }
  return out.dump(1);
}

MoveBaseTrial parseMoveBaseRecord(const std::string& line, const std::vector<Trial>& trials,
                                  const sim::GroundTruthGrid& gt, const RiskCalibration& calibration,
                                  const std::string& method) {
  json rec;
  try {
    rec = json::parse(line);
  } catch (const json::parse_error& e) {
    bad(std::string("not JSON (") + e.what() + ")");
  }
  if (!rec.is_object()) bad("not a JSON object");
  MoveBaseTrial out;
  const double index = finiteNumber(field(rec, "index"), "'index'");
  if (index < 0 || index != std::floor(index) || index >= double(trials.size()))
    bad("'index' " + field(rec, "index").dump() + " is not one of the " + std::to_string(trials.size()) + " trials");
  out.index = std::size_t(index);
  const Trial& trial = trials[out.index];
  TrialResult& r = out.result;
  r.method = method;
  r.outcome = outcomeOfRecord(rec);
  r.success = r.outcome == "goal";
  r.time = finiteNumber(field(rec, "time"), "'time'");
  if (r.time < 0) bad("'time' is negative");
  r.straight = (trial.goal - trial.start).norm();
  addTrajectory(pairsOf(field(rec, "trajectory"), "trajectory"), trial, gt, r);
  addImuMetrics(pairsOf(field(rec, "imu"), "imu"), calibration, r);
  out.wall_seconds = rec.contains("wall_s") ? finiteNumber(rec["wall_s"], "'wall_s'") : 0.0;
  out.move_base_state = rec.contains("move_base_state") ? int(finiteNumber(rec["move_base_state"], "'move_base_state'")) : -1;
  if (rec.contains("messages")) out.messages = messagesOf(rec["messages"]);
  if (rec.contains("commands")) out.commands = pairsOf(rec["commands"], "commands");
  return out;
}

}  // namespace trav_costmap::eval
