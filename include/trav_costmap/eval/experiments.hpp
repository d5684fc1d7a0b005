// The paper's experiments in the simulator (launch_docs/evaluation.md): costmap quality along
// driven routes, and navigation trials with a planner over each method's real-time costmap.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "trav_costmap/core/labels.hpp"
#include "trav_costmap/costmap/costmap_config.hpp"
#include "trav_costmap/costmap/methods.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/eval/footprint_guard.hpp"
#include "trav_costmap/eval/metrics.hpp"
#include "trav_costmap/eval/obstacle_causes.hpp"
#include "trav_costmap/eval/fused_costmap.hpp"
#include "trav_costmap/sim/sim_config.hpp"
#include "trav_costmap/sim/simulator.hpp"
#include "trav_costmap/sim/world.hpp"

namespace trav_costmap::eval {

/// A method under evaluation: a display name and how to build it.
struct EvalMethod {
  std::string name;
  MethodConfig config;
  /// Non-empty: the method sees the semantic cloud built from the camera's RGB by this Fast-SCNN
  /// (seg::segmentToCloud) instead of the simulator's true semantics.
  std::string segmenter_weights;
  /// The geometric safety net after the method (costmap/safety_net.hpp): on for ours as shipped,
  /// off for the baselines as published and for the "_no_safety_net" variants.
  bool safety_net = true;
  /// The cloud of each frame goes into a SemanticOctoMap and the grid reads the map's occupied
  /// leaves around the robot (the node's `accumulate: octomap`); the net then judges cells from one
  /// point on (kMapCloudMinPoints).
  bool accumulate_octomap = false;
  /// The upper bound (oracle.hpp): the planner and the footprint guard see the ground truth's
  /// solid obstacles and the vehicle's climbing limit over the whole map from the start; no
  /// camera, no prediction. Navigation only.
  bool oracle = false;
  /// The grid, features and safety-net settings (the node's defaults; applyNodeConfig).
  PipelineConfig pipeline;
  /// The node's YAML the method was configured from (applyNodeConfig); through move_base the
  /// traversability node loads it too. Empty: the defaults.
  std::string node_config;
};

/// "ours" (CostNet with <weights_dir>/costnet.safetensors and the impassable-class rule), "tns"
/// (the non-learned baseline), "hdif" (CostNet trained on HDIF's band-power labels,
/// <weights_dir>/costnet_hdif.safetensors, without LSTM and without the semantic rule: HDIF as
/// published learns from the IMU alone), "ours_seg" (ours on the cloud segmented from the RGB
/// image by <weights_dir>/fastscnn.safetensors). "ours_no_safety_net" and "ours_seg_no_safety_net" are
/// ours and ours_seg without the geometric safety net, for measuring what it does. "ours_octomap"
/// and "ours_seg_octomap" (each also with "_no_safety_net") are ours and ours_seg on clouds
/// accumulated in a SemanticOctoMap over the drive (EvalMethod::accumulate_octomap). "oracle" is
/// the navigation trials' upper bound (EvalMethod::oracle; oracle.hpp).
/// @throw std::invalid_argument for another name.
EvalMethod makeEvalMethod(const std::string& name, const std::string& weights_dir, int threads = 2);

/// Configures `method` as the node's YAML `file` (read into `config`) configures the node: the grid,
/// features and safety-net settings, and the network's and TNS's keys (patches, lethal classes,
/// LSTM, sparse patches). What makes the row the method it is stays: its method, weights,
/// segmenter, accumulation, whether its safety net is on, HDIF's lethal classes and sparse patches,
/// and the inference threads (--threads). The oracle is left alone.
void applyNodeConfig(EvalMethod& method, const CostmapConfig& config, const std::string& file);

/// The pipeline configuration the method runs with (its pipeline settings, safety net as the method
/// says, and for accumulated clouds the net's rule for map clouds).
PipelineConfig pipelineConfigOf(const EvalMethod& method);

/// The camera the experiments use (320 × 240 at `rate`, the training data's resolution).
void configureEvalCamera(sim::SimConfig& config, double rate);

/// World-aligned grid of the ground truth's geometry.
WorldGrid worldGridOf(const sim::GroundTruthGrid& gt);

using Progress = std::function<void(double fraction, const std::string& what)>;

// --- Costmap evaluation ------------------------------------------------------------------------------

struct CostmapDriveConfig {
  double duration = 60.0;     ///< simulated seconds per route at most
  double frame_rate = 5.0;    ///< camera frames (one prediction per method each) [Hz]
  double snapshot_time = 15.0;///< when the side-by-side pictures are taken [s]
};

struct CostmapDriveResult {
  std::vector<std::string> methods;
  std::vector<FusedCostmap> fused;   ///< per method, as it runs (safety net included where it has one)
  /// Per method with a safety net: the same predictions before the net (what the net changes);
  /// nullopt for methods without one.
  std::vector<std::optional<FusedCostmap>> fused_without_net;
  /// Per method with a safety net: why its obstacle cells are not lethal (obstacle_causes.hpp);
  /// nullopt for methods without one.
  std::vector<std::optional<ObstacleCauseMap>> obstacle_causes;
  std::vector<std::uint8_t> truth;   ///< the world's ground truth, 0/1 per cell of the fused grids
  std::vector<cv::Mat> snapshots;    ///< per method: the local costmap picture at snapshot_time
  cv::Mat camera;                    ///< the RGB frame at snapshot_time
  std::vector<Eigen::Vector2d> trajectory;
  std::size_t frames = 0;
  std::vector<double> update_ms;     ///< per method, mean per frame
};

/// Drives `route` of the scene by pure pursuit; every frame, each method predicts a local costmap
/// from the same levelled cloud and velocity, and the predictions are fused (mean) in the world.
CostmapDriveResult runCostmapDrive(const sim::SimConfig& config, const std::string& route,
                                   std::vector<EvalMethod>& methods, const CostmapDriveConfig& drive,
                                   const Progress& progress = {});

// --- Navigation ----------------------------------------------------------------------------------------

struct Trial {
  Eigen::Vector2d start, goal;
  double yaw = 0.0;  ///< start heading: towards the goal
};

struct TrialSelection {
  int count = 8;
  double min_distance = 12.0, max_distance = 18.0;  ///< start–goal [m]
  double clearance = 1.5;       ///< no solid obstacle this close to start or goal [m]
  /// No ground steeper than `max_slope_deg` within `slope_radius` of start or goal. The fair draw
  /// (fairTrialSelection) sets it to the steepest ground the vehicle can start on, accelerating
  /// uphill in any heading (VehicleLimits::start_deg), far from the rollover limit; this default
  /// is the simulator's rollover limit itself. The radius is about half the Husky's diagonal.
  double max_slope_deg = 45.0;
  double slope_radius = 0.6;    ///< [m]
  /// > 0: the route must also exist over ground no steeper than this [deg] (the oracle's costmap,
  /// VehicleLimits::climb_deg), not only around the solid obstacles; 0: obstacles only.
  double climb_deg = 0.0;
  double margin = 6.0;          ///< keep start and goal this far off the map's edge [m]
  double blocked_within = 0.6;  ///< the straight line is "blocked" passing this close to a solid [m]
  double rough_share = 0.15;    ///< ... or "rough" with this share of it on stones or high grass
};

/// The draw of the evaluation: start and goal where the vehicle can start and stop
/// (max_slope_deg = its start limit) and routes over ground it climbs (climb_deg = its climbing
/// limit), from the vehicle of `config` (oracle.hpp's vehicleLimits).
TrialSelection fairTrialSelection(const sim::SimConfig& config);

/// What a draw rejected, by the first reason each candidate failed (in this order).
struct TrialDrawCounts {
  std::size_t candidates = 0;
  std::size_t off_map = 0;            ///< goal within `margin` of the map's edge
  std::size_t near_obstacle = 0;      ///< a solid obstacle within `clearance` of start or goal
  std::size_t steep_start_or_goal = 0;///< ground steeper than max_slope_deg near start or goal
  std::size_t near_other_trial = 0;   ///< start and goal both within 3 m of an earlier trial's
  std::size_t straight_line_easy = 0; ///< the straight line neither blocked nor rough
  std::size_t no_path = 0;            ///< no collision-free path on the ground truth
  std::size_t not_climbable = 0;      ///< a path around the obstacles, but none over climbable ground
};

struct TrialDraw {
  std::vector<Trial> trials;
  TrialDrawCounts counts;
};

/// `count` trials fixed by `seed`: start and goal clear of obstacles and not on or beside ground
/// steeper than max_slope_deg, the straight line between them blocked or rough, and a
/// collision-free path on the ground truth (over climbable ground when climb_deg > 0), with what
/// the draw rejected. @throw std::runtime_error when not enough are found (the message says how
/// many, and why the others were rejected).
TrialDraw drawTrials(const sim::World& world, const sim::GroundTruthGrid& gt, std::uint64_t seed,
                     const TrialSelection& selection = {}, const PlannerConfig& planner = {});
/// drawTrials' trials alone.
std::vector<Trial> makeTrials(const sim::World& world, const sim::GroundTruthGrid& gt, std::uint64_t seed,
                              const TrialSelection& selection = {}, const PlannerConfig& planner = {});

struct NavigationConfig {
  double speed = 0.8;           ///< preset speed, the same for every method [m/s]
  double goal_tolerance = 0.5;  ///< success radius [m]
  double frame_rate = 5.0;      ///< costmap updates [Hz]
  double replan_period = 0.5;   ///< [s]
  double lookahead = 1.0;       ///< path follower (pure pursuit) [m]
  double timeout_min = 60.0;    ///< [s]
  double timeout_per_metre = 4.0;  ///< timeout = max(min, per_metre · straight distance / speed) [s]
  PlannerConfig planner;
  /// Checks each follower command's footprint rollout against the method's lethal cells
  /// (footprint_guard.hpp); false: the follower's command as it is.
  bool footprint_guard = true;
  FootprintGuardConfig guard;
};

/// Why a trial failed, in a navigation engineer's terms (launch_docs/evaluation.md).
/// A window of a world-frame costmap: the costmap under a failed trial's path.
struct CostmapWindow {
  WorldGrid grid;                    ///< the window's cells (its corner x0, y0 in the world)
  std::vector<float> t;              ///< per cell: t, NaN where never observed
  std::vector<std::uint8_t> lethal;  ///< per cell: 1 lethal
};

/// The cells of `wg` (with `t` and `lethal` per cell) within `margin` of the bounding box of
/// `points`, clipped to the grid. @throw std::invalid_argument for per-cell vectors of another size
/// or no points.
CostmapWindow costmapWindow(const WorldGrid& wg, const std::vector<float>& t, const std::vector<std::uint8_t>& lethal,
                            const std::vector<Eigen::Vector2d>& points, double margin);

struct FailureCause {
  Eigen::Vector2d where{0.0, 0.0};  ///< where the robot stopped (world) [m]
  double slope_deg = 0.0;           ///< steepest ground within 0.3 m of it [deg]
  std::string ground_class;         ///< the ground truth's class there
  bool truth_traversable = true;    ///< the ground truth's cell there
  /// The method's latest t at that cell (NaN: never observed; the oracle: its own).
  double method_t = 0.0;
  /// The method's mean t over the ground truth's obstacle cells within 1 m of the robot (NaN: none
  /// there, or none observed): about 0 where it saw what it hit or stood against, high where not.
  double obstacle_t = 0.0;
  /// The navigator at the end: "no_path" (its last plan found none), "guard_stopped" (the
  /// footprint guard found no clear command and stopped the robot), "following" (on a path).
  std::string navigator;
  /// move_base's last warnings and errors (MoveBaseTrial::messages); empty for the internal navigator.
  std::vector<std::string> messages;
  /// move_base: over the trial's last 5 s, the mean commanded forward speed [m/s] and yaw rate
  /// [rad/s] (/cmd_vel) and the mean ground speed [m/s] (odometry); NaN for the internal navigator
  /// and for records without commands.
  double commanded_speed = std::numeric_limits<double>::quiet_NaN();
  double commanded_yaw_rate = std::numeric_limits<double>::quiet_NaN();
  double ground_speed = std::numeric_limits<double>::quiet_NaN();
  /// What those speeds say (motionOf): "stalled" (driven but not moving: the vehicle's limit),
  /// "stopped" (the controller commanded nothing), "turning" (in place, not moving), "moving", or
  /// "" without commands.
  std::string motion;
  /// The internal navigator's costmap at the end (the latest t per cell, lethal cells), within 2 m
  /// of the start, the goal and the path; none through move_base (the layer's costmap stays inside it).
  std::optional<CostmapWindow> costmap;
  std::string summary;  ///< one line with all of the above
};

struct TrialResult {
  std::string method;
  bool success = false;
  std::string outcome;        ///< goal, collision, rollover, stuck, left_map, timeout
  double time = 0.0;          ///< [s] simulated
  double length = 0.0;        ///< driven [m]
  double straight = 0.0;      ///< start–goal [m]
  double stability = 0.0;     ///< mean α over the trial's IMU samples (tilt-compensated)
  /// Largest tilt of the body's z axis from the vertical over the IMU samples [deg]: how close the
  /// robot came to the simulator's rollover limit (45°).
  double max_tilt_deg = 0.0;
  std::size_t imu_samples = 0, replans = 0, frames = 0;
  std::size_t guarded_steps = 0;  ///< control steps whose command the footprint guard replaced
  double update_ms = 0.0;     ///< mean costmap update wall time
  /// Closest the robot's centre came to a solid obstacle of the ground truth [m] (cell centres).
  double closest_obstacle = 0.0;
  std::vector<Eigen::Vector2d> trajectory;
  std::optional<FailureCause> cause;  ///< every failed trial has one; a success none
};

/// A trial's IMU metrics from its samples (a_z [m/s²], up = the world z component of the body's z
/// axis): `stability` (mean α over the finite samples), `imu_samples` and `max_tilt_deg`.
void addImuMetrics(const std::vector<Eigen::Vector2d>& samples, const RiskCalibration& calibration, TrialResult& r);

/// A trial's time limit: max(timeout_min, timeout_per_metre · straight distance / speed) [s].
double trialTimeout(const Trial& trial, const NavigationConfig& nav);

/// The outcome a simulator event ends a trial with: collision, rollover, stuck or left_map.
std::string outcomeOfEvent(sim::EventType type);

/// One trial: the simulated Husky drives from start to goal at the preset speed, following an A*
/// path over the method's costmap of the latest frames (each world cell holds the latest
/// prediction that saw it), re-planned every replan_period.
TrialResult runTrial(const sim::SimConfig& config, const Trial& trial, EvalMethod& method,
                     const NavigationConfig& nav, const RiskCalibration& calibration);
/// The cause of a failed trial that ended with `outcome` at `where`: the ground there (slope within
/// 0.3 m, the ground truth's class and cell), the method's latest t there and on the obstacle cells
/// within 1 m (`method_t`, one per cell of `wg`), and what the navigator was doing.
/// @throw std::invalid_argument for a map of another size.
FailureCause failureCause(const std::string& outcome, const Eigen::Vector2d& where, const sim::Terrain& terrain,
                          const sim::GroundTruthGrid& gt, const WorldGrid& wg, const std::vector<float>& method_t,
                          const std::string& navigator);

/// The same in a given world (tests build their own).
TrialResult runTrial(const sim::SimConfig& config, const sim::World& world, const Trial& trial, EvalMethod& method,
                     const NavigationConfig& nav, const RiskCalibration& calibration);

}  // namespace trav_costmap::eval
