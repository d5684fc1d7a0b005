// Navigation trials driven by move_base on the ROS graph (trav_eval --navigator move_base;
// launch_docs/evaluation.md). The trial client tools/trav_eval_move_base.py gets the trials as JSON
// and writes one JSON record per trial; this turns a record into the same TrialResult the internal
// navigator gives, with the same outcome names. ROS-free: only files cross the boundary.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "trav_costmap/core/labels.hpp"
#include "trav_costmap/eval/experiments.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::eval {

/// The outcome named by one line of the simulator's events (sim::SimEvent::describe(), the text
/// of the sim/events topic: "t=12.3 s collision with rock (object 17)" → "collision"; rollover,
/// stuck, left_map). @throw std::invalid_argument for a line that names no event.
std::string outcomeOfEventText(const std::string& line);

/// The trial list for the client, a JSON array: per trial its index, start [x, y], yaw, goal
/// [x, y], timeout [s, simulated] and goal_tolerance [m] (the internal navigator's values).
std::string moveBaseTrialRequests(const std::vector<Trial>& trials, const NavigationConfig& nav);

/// How a move_base trial ended, as the client saw it.
inline constexpr const char* kMoveBaseEnds[] = {"goal", "event", "timeout", "aborted"};

struct MoveBaseTrial {
  std::size_t index = 0;       ///< into the trial list
  TrialResult result;
  double wall_seconds = 0.0;   ///< wall time of the trial on the ROS graph
  int move_base_state = -1;    ///< actionlib GoalStatus when it ended (-1: none)
  /// move_base's last warnings and errors during the trial, oldest first, each as
  /// "t=12.3 s warn: DWA planner failed to produce path. (x4)" (time from the goal; x n: n times in a row).
  std::vector<std::string> messages;
  /// The latest /cmd_vel [forward speed m/s, yaw rate rad/s] at each trajectory sample (empty: the
  /// record has none).
  std::vector<Eigen::Vector2d> commands;
};

/// Mean commanded forward speed and yaw rate, and mean ground speed, over the last `window_s` [s,
/// simulated] of `trajectory` and `commands` (both sampled every `sample_s`); NaN where there are
/// fewer than two samples (ground) or no commands.
struct EndMotion {
  double commanded_speed, commanded_yaw_rate, ground_speed;
};
EndMotion endMotion(const std::vector<Eigen::Vector2d>& trajectory, const std::vector<Eigen::Vector2d>& commands,
                    double window_s = 5.0, double sample_s = 0.1);

/// "stalled": |commanded speed| ≥ 0.1 m/s and ground speed < 0.05 m/s (the controller drives, the
/// vehicle does not move: slope, grass or a wheel caught); "turning": commanded speed < 0.1 m/s,
/// |yaw rate| ≥ 0.2 rad/s, not moving; "stopped": neither commanded, not moving; "moving": ground
/// speed ≥ 0.05 m/s; "" where any of them is NaN.
std::string motionOf(const EndMotion& m);

/// One record of the client: a JSON object with `index`, `end` (goal: within the goal tolerance;
/// event: the simulator's `event` line ended it; timeout; aborted: move_base gave up), `time` [s,
/// simulated, from the goal], `wall_s`, `move_base_state`, `trajectory` ([x, y] every 0.1 s
/// simulated), `imu` ([a_z, up] per IMU sample, up = R(2, 2) of its orientation) and, optionally,
/// `messages` ([time, level, text, repeats] per warning or error of move_base) and `commands`
/// ([v, ω] of the latest /cmd_vel at each trajectory sample). Computes the
/// outcome, driven length, closest approach to a solid obstacle of `gt` and the mean stability
/// with `calibration`, as runTrial does. @throw std::invalid_argument naming what is wrong.
MoveBaseTrial parseMoveBaseRecord(const std::string& line, const std::vector<Trial>& trials,
                                  const sim::GroundTruthGrid& gt, const RiskCalibration& calibration,
                                  const std::string& method);

}  // namespace trav_costmap::eval
