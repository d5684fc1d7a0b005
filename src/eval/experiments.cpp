#include "trav_costmap/eval/experiments.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "trav_costmap/core/pose.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/costmap/cloud_front_end.hpp"
#include "trav_costmap/eval/oracle.hpp"
#include "trav_costmap/eval/oracle_grid.hpp"
#include "trav_costmap/seg/segmenter.hpp"
#include "trav_costmap/seg/semantic_cloud.hpp"
#include "trav_costmap/sim/route.hpp"
#include "trav_costmap/sim/simulator.hpp"
#include "clearance.hpp"

namespace trav_costmap::eval {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Collects what the experiments need from the simulator's streams.
class Recorder : public sim::SensorSink {
 public:
  void onImu(const sim::ImuSample& s) override {
    imu.emplace_back(s.linear_acceleration.z(), s.orientation.toRotationMatrix()(2, 2));
  }
  void onCamera(const sim::CameraFrame& f) override {
    frame = f;
    fresh = true;
  }
  std::vector<Eigen::Vector2d> imu;  ///< (a_z, up) per sample, for addImuMetrics
  sim::CameraFrame frame;
  bool fresh = false;
};

// The cloud of a frame in the robot's levelled frame (the grid's frame), and the robot's velocity.
SemanticCloud levelledCloud(const sim::CameraFrame& f) {
  const Eigen::Matrix3f level = (levelledPose(f.world_from_base).inverse() * f.world_from_base).linear().cast<float>();
  SemanticCloud cloud = f.cloud;
  for (auto& p : cloud) p.getVector3fMap() = level * p.getVector3fMap();
  return cloud;
}

// The levelled cloud of a frame with the semantics Fast-SCNN reads off its RGB image: depth and
// intrinsics as the simulator rendered them (its principal point is cx − 0.5 in the ROS
// convention, launch_docs/segmentation.md), the optical-frame cloud moved into base_link.
SemanticCloud segmentedCloud(seg::Segmenter& segmenter, const sim::CameraFrame& f) {
  cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
  cv::Mat depth(f.height, f.width, CV_32FC1, const_cast<float*>(f.depth.data()));
  const seg::PinholeIntrinsics k{f.fx, f.fy, f.cx - 0.5, f.cy - 0.5};
  SemanticCloud cloud = seg::segmentToCloud(segmenter, rgb, depth, k);
  const Eigen::Matrix3d level = (levelledPose(f.world_from_base).inverse() * f.world_from_base).linear();
  Eigen::Isometry3d base_from_optical = f.base_from_camera;
  base_from_optical.linear() = f.base_from_camera.linear() * sim::opticalToLink();
  const Eigen::Isometry3f T = (Eigen::Isometry3d(level) * base_from_optical).cast<float>();
  for (auto& p : cloud) p.getVector3fMap() = T * p.getVector3fMap();
  return cloud;
}

// One method's view of a frame: the true semantics or its segmenter's, through the node's front end
// (with `accumulate: octomap` for the _octomap methods: the frame's cloud integrated into the map
// and the grid's cloud drawn from it).
struct MethodInput {
  std::unique_ptr<seg::Segmenter> segmenter;
  std::unique_ptr<CloudFrontEnd> front_end;

  /// The frame's prediction; false when the front end rejects the cloud (the node would keep its
  /// previous output).
  bool predict(const sim::CameraFrame& f, const SemanticCloud& truth, const Velocity& velocity) {
    CloudPoses poses;
    poses.odom_from_levelled = levelledPose(f.world_from_base);
    poses.sensor_origin = (poses.odom_from_levelled.inverse() * f.world_from_base * f.base_from_camera).translation();
    std::string error;
    return front_end->process(segmenter ? segmentedCloud(*segmenter, f) : truth, CloudFields{}, poses, velocity,
                              "the camera", error) == CloudOutcome::kPredicted;
  }
  CostmapPipeline& pipeline() { return front_end->pipeline(); }
};

MethodInput makeInput(const EvalMethod& m, const PipelineConfig& p) {
  MethodInput in;
  if (!m.segmenter_weights.empty())
    in.segmenter = std::make_unique<seg::Segmenter>(m.segmenter_weights, m.config.num_threads);
  CostmapConfig c;
  c.pipeline = p;
  c.method = m.config;
  c.accumulate = m.accumulate_octomap ? "octomap" : "none";
  in.front_end = std::make_unique<CloudFrontEnd>(c);
  return in;
}

Velocity velocityOf(const sim::VehicleState& s) {
  return {std::hypot(s.linear_velocity_body.x(), s.linear_velocity_body.y()), s.angular_velocity_body.z()};
}

cv::Mat cameraImage(const sim::CameraFrame& f) {
  cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

/// True when the straight line s → g (`d` long) passes within `blocked_within` of a solid obstacle
/// or runs over stones or high grass for at least `rough_share` of its length.
bool blockedOrRough(const WorldGrid& wg, const cv::Mat& dist, const sim::GroundTruthGrid& gt, const Eigen::Vector2d& s,
                    const Eigen::Vector2d& g, double d, const TrialSelection& sel) {
  double min_clear = 1e9;
  int rough = 0, n = 0;
  for (double u = 0; u <= d; u += 0.05, ++n) {
    const Eigen::Vector2d p = s + (u / d) * (g - s);
    min_clear = std::min(min_clear, clearanceAt(wg, dist, p));
    int c, r;
    const std::uint8_t l = wg.cellOf(p.x(), p.y(), c, r) ? gt.label[std::size_t(r) * gt.cols + c] : std::uint8_t(0);
    rough += (l == semantic::kStone || l == semantic::kHighGrass);
  }
  return min_clear < sel.blocked_within || (n > 0 && double(rough) / n >= sel.rough_share);
}

// One method of a costmap drive. Its pipeline runs without the net, which is applied to a copy, so
// that one prediction gives both the shipped costmap and the one before the net (the same
// applySafetyNet the pipeline calls).
struct DriveMethod {
  std::string name;
  MethodInput input;  ///< its front end runs the pipeline without the net
  SafetyNetConfig net;          ///< the method's own net (pipelineConfigOf), applied to the copy
  TraversabilityGrid with_net;  ///< the copy the net marks, kept between frames to reuse its memory
};

std::vector<DriveMethod> driveMethods(const std::vector<EvalMethod>& methods, const WorldGrid& wg,
                                      CostmapDriveResult& out) {
  std::vector<DriveMethod> drive;
  for (const EvalMethod& m : methods) {
    if (m.oracle) throw std::invalid_argument("the oracle is an upper bound for navigation only: it has no costmap to score");
    PipelineConfig without_net = pipelineConfigOf(m);
    const SafetyNetConfig net = without_net.safety_net;
    without_net.safety_net.enabled = false;
    drive.push_back({m.name, makeInput(m, without_net), net, {}});
    out.methods.push_back(m.name);
    out.fused.emplace_back(wg);
    out.fused_without_net.emplace_back(m.safety_net ? std::optional<FusedCostmap>(FusedCostmap(wg)) : std::nullopt);
    out.obstacle_causes.emplace_back(m.safety_net ? std::optional<ObstacleCauseMap>(ObstacleCauseMap(wg)) : std::nullopt);
  }
  out.update_ms.assign(methods.size(), 0.0);
  return drive;
}

// Every method's prediction on one frame, fused into `out`; with `snap`, each one's costmap image.
void predictFrame(const sim::CameraFrame& frame, const Velocity& vel, std::vector<DriveMethod>& methods, bool snap,
                  CostmapDriveResult& out) {
  const SemanticCloud cloud = levelledCloud(frame);
  const Eigen::Isometry3d level = levelledPose(frame.world_from_base);
  for (std::size_t k = 0; k < methods.size(); ++k) {
    DriveMethod& m = methods[k];
    const auto t0 = Clock::now();
    if (!m.input.predict(frame, cloud, vel)) continue;
    const TraversabilityGrid* g = &m.input.pipeline().result();
    if (out.fused_without_net[k]) {  // a method with the net
      out.fused_without_net[k]->add(*g, level);
      m.with_net = *g;
      applySafetyNet(m.input.pipeline().grid(), m.net, m.with_net);
      g = &m.with_net;
    }
    out.update_ms[k] += msSince(t0);
    if (out.obstacle_causes[k]) out.obstacle_causes[k]->add(m.input.pipeline().grid(), m.input.pipeline().result(), *g, m.net, level);
    out.fused[k].add(*g, level);
    if (snap) {
      CostmapImageConfig ic;
      ic.pixels_per_cell = 3;
      ic.title = m.name;
      out.snapshots.push_back(renderTraversability(*g, ic));
    }
  }
  if (snap) out.camera = cameraImage(frame);
}

// How a trial ends at this step: "goal", an event's outcome, "timeout", or "" (it goes on).
std::string trialOutcome(const sim::Simulator& simulator, const Eigen::Vector2d& pos, const Trial& trial,
                         const NavigationConfig& nav, double timeout) {
  if ((pos - trial.goal).norm() < nav.goal_tolerance) return "goal";
  if (!simulator.events().empty()) return outcomeOfEvent(simulator.events().front().type);
  if (simulator.time() > timeout) return "timeout";
  return "";
}

}  // namespace

std::string outcomeOfEvent(sim::EventType type) {
  switch (type) {
    case sim::EventType::kCollision: return "collision";
    case sim::EventType::kRollover: return "rollover";
    case sim::EventType::kStuck: return "stuck";
    case sim::EventType::kLeftMap: return "left_map";
  }
  return "event";
}

double trialTimeout(const Trial& trial, const NavigationConfig& nav) {
  return std::max(nav.timeout_min, nav.timeout_per_metre * (trial.goal - trial.start).norm() / nav.speed);
}

namespace {
// Removes `suffix` from the end of `s` (not when it is all of s); true when it did.
bool stripSuffix(std::string& s, const std::string& suffix) {
  if (s.size() <= suffix.size() || s.compare(s.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
  s.resize(s.size() - suffix.size());
  return true;
}
}  // namespace

EvalMethod makeEvalMethod(const std::string& name, const std::string& weights_dir, int threads) {
  std::string base = name;
  const bool no_net = stripSuffix(base, "_no_safety_net");
  const bool octomap = stripSuffix(base, "_octomap");
  if (octomap && base != "ours" && base != "ours_seg")
    throw std::invalid_argument("evaluation method '" + name + "': only ours and ours_seg have an _octomap variant");
  EvalMethod m;
  m.accumulate_octomap = octomap;
  m.name = name;
  m.config.num_threads = threads;
  if (name == "oracle") {
    m.oracle = true;
    m.config.method = "tns";  // never run: the oracle's costmap is the ground truth's
    m.safety_net = false;
    return m;
  }
  if (base == "tns" && !no_net) {
    m.config.method = "tns";
    m.safety_net = false;  // TNS as published has its own step rule
  } else if (base == "ours") {
    m.config.method = "network";
    m.config.weights_path = weights_dir + "/costnet.safetensors";
  } else if (base == "hdif" && !no_net) {
    m.config.method = "network";
    m.config.weights_path = weights_dir + "/costnet_hdif.safetensors";
    m.config.lethal_classes = ClassMask{};
    m.config.sparse_patch_traversability = -1.0f;  // every cell the network's own prediction
    m.safety_net = false;  // HDIF as published: the IMU-trained network alone
  } else if (base == "ours_seg") {
    m.config.method = "network";
    m.config.weights_path = weights_dir + "/costnet.safetensors";
    m.segmenter_weights = weights_dir + "/fastscnn.safetensors";
  } else {
    throw std::invalid_argument("unknown evaluation method '" + name +
                                "' (expected ours, tns, hdif, ours_seg, each of ours and ours_seg with _octomap and/or "
                                "_no_safety_net, or oracle)");
  }
  if (no_net) m.safety_net = false;
  return m;
}

void applyNodeConfig(EvalMethod& method, const CostmapConfig& config, const std::string& file) {
  if (method.oracle) return;
  method.node_config = file;
  method.pipeline = config.pipeline;
  MethodConfig row = config.method;
  row.method = method.config.method;
  row.weights_path = method.config.weights_path;
  row.num_threads = method.config.num_threads;
  if (method.name == "hdif") {  // HDIF as published: no class rule, every cell the network's own
    row.lethal_classes = method.config.lethal_classes;
    row.sparse_patch_traversability = method.config.sparse_patch_traversability;
  }
  method.config = row;
}

PipelineConfig pipelineConfigOf(const EvalMethod& method) {
  PipelineConfig p = method.pipeline;
  p.safety_net.enabled = method.safety_net;
  // A cloud drawn from the map has one point per leaf, standing for all of its hits (as in the node).
  if (method.accumulate_octomap) useMapCloud(p.safety_net);
  return p;
}

void configureEvalCamera(sim::SimConfig& config, double rate) {
  if (!(rate > 0)) throw std::invalid_argument("camera rate must be > 0");
  config.camera.enabled = true;
  config.camera.width = 320;
  config.camera.height = 240;
  config.camera.rate = rate;
}

WorldGrid worldGridOf(const sim::GroundTruthGrid& gt) { return {gt.cols, gt.rows, gt.resolution, gt.x0, gt.y0}; }

CostmapDriveResult runCostmapDrive(const sim::SimConfig& config, const std::string& route_name,
                                   std::vector<EvalMethod>& methods, const CostmapDriveConfig& drive,
                                   const Progress& progress) {
  sim::SimConfig c = config;
  configureEvalCamera(c, drive.frame_rate);
  sim::Simulator simulator(c);
  const auto it = c.routes.find(route_name);
  if (it == c.routes.end()) throw std::invalid_argument("scene '" + c.preset + "' has no route '" + route_name + "'");
  const auto wps = sim::routeWaypoints(it->second, simulator.world(), {c.start_x, c.start_y});
  if (wps.size() >= 2)
    simulator.resetPose(wps[0].x(), wps[0].y(), std::atan2(wps[1].y() - wps[0].y(), wps[1].x() - wps[0].x()));
  sim::PurePursuit pp(wps, it->second.speed, it->second.lookahead);
  Recorder rec;
  simulator.setSink(&rec);

  sim::GroundTruthGrid gt = sim::groundTruthGrid(simulator.world());
  CostmapDriveResult out;
  std::vector<DriveMethod> drive_methods = driveMethods(methods, worldGridOf(gt), out);
  out.truth = std::move(gt.traversable);
  double next_report = 0.0, next_sample = 0.0;
  while (simulator.time() < drive.duration && !pp.done()) {
    const sim::VehicleState s = simulator.state();
    const auto [v, w] = pp.command(s.pose.translation().head<2>(), s.yaw);
    simulator.setCommand(v, w);
    simulator.step();
    if (simulator.time() >= next_sample) {
      out.trajectory.push_back(simulator.state().pose.translation().head<2>());
      next_sample += 0.1;
    }
    if (!rec.fresh) continue;
    rec.fresh = false;
    const bool snap = out.snapshots.empty() && simulator.time() >= drive.snapshot_time;
    predictFrame(rec.frame, velocityOf(simulator.state()), drive_methods, snap, out);
    ++out.frames;
    if (progress && simulator.time() >= next_report) {
      progress(simulator.time() / drive.duration, "route " + route_name);
      next_report += 1.0;
    }
  }
  for (double& ms : out.update_ms) ms /= double(std::max<std::size_t>(1, out.frames));
  return out;
}

TrialSelection fairTrialSelection(const sim::SimConfig& config) {
  const std::string urdf = config.vehicle.urdf.empty() ? sim::defaultDataDir() + "/urdf/husky_like.urdf" : config.vehicle.urdf;
  const VehicleLimits limits = vehicleLimits(config.vehicle, sim::loadVehicleModel(urdf), config.events);
  TrialSelection sel;
  sel.max_slope_deg = limits.start_deg;
  sel.climb_deg = limits.climb_deg;
  return sel;
}

namespace {

std::string countsText(const TrialDrawCounts& n) {
  return std::to_string(n.candidates) + " candidates: " + std::to_string(n.off_map) + " off the map, " +
         std::to_string(n.near_obstacle) + " near an obstacle, " + std::to_string(n.steep_start_or_goal) +
         " on steep ground, " + std::to_string(n.near_other_trial) + " near another trial, " +
         std::to_string(n.straight_line_easy) + " with an easy straight line, " + std::to_string(n.no_path) +
         " without a path, " + std::to_string(n.not_climbable) + " without a climbable route";
}

}  // namespace

TrialDraw drawTrials(const sim::World& world, const sim::GroundTruthGrid& gt, std::uint64_t seed,
                     const TrialSelection& sel, const PlannerConfig& planner_config) {
  if (sel.count < 0 || !(sel.min_distance > 0) || !(sel.max_distance >= sel.min_distance))
    throw std::invalid_argument("makeTrials: need count ≥ 0 and 0 < min_distance ≤ max_distance");
  if (!(sel.max_slope_deg > 0 && sel.max_slope_deg <= 90) || !(sel.slope_radius >= 0) || !(sel.climb_deg >= 0))
    throw std::invalid_argument("makeTrials: need 0 < max_slope_deg ≤ 90, slope_radius ≥ 0 and climb_deg ≥ 0");
  const WorldGrid wg = worldGridOf(gt);
  const cv::Mat dist = obstacleDistance(gt);
  auto clearance = [&](const Eigen::Vector2d& p) { return clearanceAt(wg, dist, p); };
  GridPlanner planner(wg, planner_config);
  std::vector<float> t(gt.traversable.begin(), gt.traversable.end());
  std::vector<std::uint8_t> lethal(gt.traversable.size());
  for (std::size_t k = 0; k < lethal.size(); ++k) lethal[k] = !gt.traversable[k];
  planner.setMap(t, lethal);
  std::optional<GridPlanner> climbing;  // over the oracle's costmap: obstacles and unclimbable ground
  if (sel.climb_deg > 0) {
    const OracleCostmap o = oracleCostmap(gt, groundSlopeDeg(world.terrain(), wg, kOracleSlopeRadius),
                                          VehicleLimits{sel.climb_deg, sel.max_slope_deg, 90.0});
    climbing.emplace(wg, planner_config);
    climbing->setMap(o.traversability, o.lethal);
  }

  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> ux(gt.x0 + sel.margin, gt.x0 + gt.cols * gt.resolution - sel.margin);
  std::uniform_real_distribution<double> uy(gt.y0 + sel.margin, gt.y0 + gt.rows * gt.resolution - sel.margin);
  std::uniform_real_distribution<double> ua(-M_PI, M_PI), ud(sel.min_distance, sel.max_distance);
  TrialDraw draw;
  TrialDrawCounts& n = draw.counts;
  std::vector<Trial>& trials = draw.trials;
  for (int attempt = 0; attempt < 20000 && int(trials.size()) < sel.count; ++attempt) {
    const Eigen::Vector2d s(ux(rng), uy(rng));
    const double a = ua(rng), d = ud(rng);
    const Eigen::Vector2d g = s + d * Eigen::Vector2d(std::cos(a), std::sin(a));
    ++n.candidates;
    if (g.x() < gt.x0 + sel.margin || g.y() < gt.y0 + sel.margin ||
        g.x() > gt.x0 + gt.cols * gt.resolution - sel.margin || g.y() > gt.y0 + gt.rows * gt.resolution - sel.margin) {
      ++n.off_map;
      continue;
    }
    if (clearance(s) < sel.clearance || clearance(g) < sel.clearance) {
      ++n.near_obstacle;
      continue;
    }
    if (steepestSlopeNear(world.terrain(), s, sel.slope_radius) > sel.max_slope_deg ||
        steepestSlopeNear(world.terrain(), g, sel.slope_radius) > sel.max_slope_deg) {
      ++n.steep_start_or_goal;
      continue;
    }
    bool far_from_others = true;
    for (const Trial& o : trials)
      if ((o.start - s).norm() < 3.0 && (o.goal - g).norm() < 3.0) far_from_others = false;
    if (!far_from_others) {
      ++n.near_other_trial;
      continue;
    }
    if (!blockedOrRough(wg, dist, gt, s, g, d, sel)) {
      ++n.straight_line_easy;
      continue;
    }
    if (planner.plan(s, g).empty()) {
      ++n.no_path;
      continue;
    }
    if (climbing && climbing->plan(s, g).empty()) {
      ++n.not_climbable;
      continue;
    }
    trials.push_back({s, g, a});
  }
  if (int(trials.size()) < sel.count) {
    throw std::runtime_error("makeTrials: found only " + std::to_string(trials.size()) + " of " +
                             std::to_string(sel.count) + " trials (seed " + std::to_string(seed) + "; " +
                             countsText(n) + ")");
  }
  return draw;
}

std::vector<Trial> makeTrials(const sim::World& world, const sim::GroundTruthGrid& gt, std::uint64_t seed,
                              const TrialSelection& sel, const PlannerConfig& planner_config) {
  return drawTrials(world, gt, seed, sel, planner_config).trials;
}

void addImuMetrics(const std::vector<Eigen::Vector2d>& samples, const RiskCalibration& calibration, TrialResult& r) {
  double sum = 0.0, min_up = 1.0;
  r.imu_samples = 0;
  for (const Eigen::Vector2d& s : samples) {
    const double a = riskLevel(s.x(), calibration, s.y());
    if (std::isfinite(a)) {
      sum += a;
      ++r.imu_samples;
    }
    if (std::isfinite(s.y())) min_up = std::min(min_up, s.y());
  }
  r.stability = r.imu_samples ? sum / double(r.imu_samples) : 0.0;
  r.max_tilt_deg = std::acos(std::clamp(min_up, -1.0, 1.0)) * 180.0 / M_PI;
}

TrialResult runTrial(const sim::SimConfig& config, const Trial& trial, EvalMethod& method,
                     const NavigationConfig& nav, const RiskCalibration& calibration) {
  return runTrial(config, sim::World::generate(config), trial, method, nav, calibration);
}

TrialResult runTrial(const sim::SimConfig& config, const sim::World& world, const Trial& trial, EvalMethod& method,
                     const NavigationConfig& nav, const RiskCalibration& calibration) {
  sim::SimConfig c = config;
  configureEvalCamera(c, nav.frame_rate);
  // Shadows only change the RGB image (test SimCamera.RgbIsNotAColourLookupAndShadowsChangeOnlyColour),
  // which only a method with a segmenter reads; without one the trial is the same without their rays.
  if (method.segmenter_weights.empty()) c.camera.shadows = false;
  if (method.oracle) c.camera.enabled = false;  // it sees the ground truth, not the camera
  sim::Simulator simulator(c, world);
  simulator.resetPose(trial.start.x(), trial.start.y(), trial.yaw);
  Recorder rec;
  simulator.setSink(&rec);
  const sim::GroundTruthGrid gt = sim::groundTruthGrid(simulator.world());
  const WorldGrid wg = worldGridOf(gt);
  const cv::Mat obstacle_distance = obstacleDistance(gt);
  MethodInput input = makeInput(method, pipelineConfigOf(method));
  FusedCostmap fused(wg);
  GridPlanner planner(wg, nav.planner);
  FootprintGuard guard(wg, nav.guard);
  std::vector<std::uint8_t> lethal(wg.size(), 0);
  std::optional<OracleCostmap> oracle;
  if (method.oracle) {
    oracle = worldOracle(c, simulator.world(), simulator.vehicle()).costmap;
    lethal = oracle->lethal;
    if (nav.footprint_guard) guard.setLethal(lethal);
  }

  TrialResult r;
  r.method = method.name;
  r.straight = (trial.goal - trial.start).norm();
  r.closest_obstacle = clearanceAt(wg, obstacle_distance, trial.start);
  const double timeout = trialTimeout(trial, nav);
  std::optional<sim::PurePursuit> follower;
  bool last_plan_empty = false, guard_stopped = false;
  double next_replan = 0.0, next_sample = 0.0, update_ms = 0.0;
  Eigen::Vector2d last = simulator.state().pose.translation().head<2>();
  r.trajectory.push_back(last);
  while (true) {
    const sim::VehicleState s = simulator.state();
    const Eigen::Vector2d pos = s.pose.translation().head<2>();
    r.outcome = trialOutcome(simulator, pos, trial, nav, timeout);
    if (!r.outcome.empty()) break;
    if (rec.fresh) {
      rec.fresh = false;
      const auto t0 = Clock::now();
      const bool predicted = input.predict(rec.frame, levelledCloud(rec.frame), velocityOf(s));
      update_ms += msSince(t0);
      if (predicted) fused.add(input.pipeline().result(), levelledPose(rec.frame.world_from_base), simulator.time());
      lethal = fused.latestLethal();  // once per frame, for the guard and the next re-plan
      if (nav.footprint_guard) guard.setLethal(lethal);
      ++r.frames;
    }
    if (simulator.time() >= next_replan) {
      if (oracle) planner.setMap(oracle->traversability, lethal);
      else planner.setMap(fused.latest(), lethal);
      auto path = planner.plan(pos, trial.goal);
      last_plan_empty = path.empty();
      if (!path.empty()) follower.emplace(std::move(path), nav.speed, nav.lookahead);
      ++r.replans;
      next_replan += nav.replan_period;
    }
    double v = 0.0, w = 0.5;  // no path yet: turn in place and look for one
    if (follower) std::tie(v, w) = follower->command(pos, s.yaw);
    if (nav.footprint_guard) {
      const bool wanted_motion = v != 0.0 || w != 0.0;
      std::tie(v, w) = guard.command(pos, s.yaw, {v, w});
      r.guarded_steps += guard.replaced();
      guard_stopped = wanted_motion && v == 0.0 && w == 0.0;
    }
    simulator.setCommand(v, w);
    simulator.step();
    if (simulator.time() >= next_sample) {
      const Eigen::Vector2d p = simulator.state().pose.translation().head<2>();
      r.length += (p - last).norm();
      last = p;
      r.trajectory.push_back(p);
      r.closest_obstacle = std::min(r.closest_obstacle, clearanceAt(wg, obstacle_distance, p));
      next_sample += 0.1;
    }
  }
  r.success = r.outcome == "goal";
  const Eigen::Vector2d p = simulator.state().pose.translation().head<2>();
  r.length += (p - last).norm();
  r.trajectory.push_back(p);
  r.time = simulator.time();
  addImuMetrics(rec.imu, calibration, r);
  r.update_ms = r.frames ? update_ms / double(r.frames) : 0.0;
  if (!r.success) {
    const std::vector<float> t = oracle ? oracle->traversability : fused.latest();
    const std::string navigator = last_plan_empty ? "no_path" : guard_stopped ? "guard_stopped" : "following";
    r.cause = failureCause(r.outcome, p, simulator.world().terrain(), gt, wg, t, navigator);
    std::vector<Eigen::Vector2d> around = r.trajectory;
    around.push_back(trial.start);
    around.push_back(trial.goal);
    r.cause->costmap = costmapWindow(wg, t, oracle ? oracle->lethal : fused.latestLethal(), around, 2.0);
  }
  return r;
}

CostmapWindow costmapWindow(const WorldGrid& wg, const std::vector<float>& t, const std::vector<std::uint8_t>& lethal,
                            const std::vector<Eigen::Vector2d>& points, double margin) {
  if (t.size() != wg.size() || lethal.size() != wg.size())
    throw std::invalid_argument("costmapWindow: t and lethal need one value per cell of the grid");
  if (points.empty()) throw std::invalid_argument("costmapWindow: no points");
  Eigen::Vector2d lo = points.front(), hi = points.front();
  for (const Eigen::Vector2d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  auto cell = [&](double v, double v0, int n) { return std::clamp(int(std::floor((v - v0) / wg.resolution)), 0, n - 1); };
  const int c0 = cell(lo.x() - margin, wg.x0, wg.cols), c1 = cell(hi.x() + margin, wg.x0, wg.cols);
  const int r0 = cell(lo.y() - margin, wg.y0, wg.rows), r1 = cell(hi.y() + margin, wg.y0, wg.rows);
  CostmapWindow w;
  w.grid.cols = c1 - c0 + 1;
  w.grid.rows = r1 - r0 + 1;
  w.grid.resolution = wg.resolution;
  w.grid.x0 = wg.x0 + c0 * wg.resolution;
  w.grid.y0 = wg.y0 + r0 * wg.resolution;
  w.t.reserve(w.grid.size());
  w.lethal.reserve(w.grid.size());
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const std::size_t k = std::size_t(r) * wg.cols + c;
      w.t.push_back(t[k]);
      w.lethal.push_back(lethal[k]);
    }
  return w;
}

FailureCause failureCause(const std::string& outcome, const Eigen::Vector2d& where, const sim::Terrain& terrain,
                          const sim::GroundTruthGrid& gt, const WorldGrid& wg, const std::vector<float>& method_t,
                          const std::string& navigator) {
  if (method_t.size() != wg.size()) throw std::invalid_argument("failureCause: the method's map and the grid differ in size");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FailureCause c;
  c.where = where;
  c.navigator = navigator;
  c.slope_deg = steepestSlopeNear(terrain, where, kOracleSlopeRadius);
  c.method_t = nan;
  int col = -1, row = -1;
  const bool inside = wg.cellOf(where.x(), where.y(), col, row);
  if (inside) {
    const std::size_t k = std::size_t(row) * wg.cols + col;
    const std::uint8_t label = gt.label[k];
    c.ground_class = label < kNumSemanticClasses ? std::string(kSemanticClasses[label].name) : "unknown";
    c.truth_traversable = gt.traversable[k] != 0;
    c.method_t = method_t[k];
  }
  double sum = 0.0;
  int n = 0;
  const int reach = inside ? int(std::ceil(1.0 / wg.resolution)) : -1;  // off the map: no cell to look at
  for (int dr = -reach; dr <= reach; ++dr)
    for (int dc = -reach; dc <= reach; ++dc) {
      if (!wg.contains(col + dc, row + dr) || (dc * dc + dr * dr) * wg.resolution * wg.resolution > 1.0) continue;
      const std::size_t k = std::size_t(row + dr) * wg.cols + (col + dc);
      if (gt.traversable[k] == 0 && std::isfinite(method_t[k])) {
        sum += method_t[k];
        ++n;
      }
    }
  c.obstacle_t = n ? sum / n : nan;
  char text[256];
  std::snprintf(text, sizeof text, "%s, navigator %s, at (%.1f, %.1f) on %s (%.0f deg, truth %s), costmap t %s, obstacles within 1 m t %s",
                outcome.c_str(), navigator.c_str(), where.x(), where.y(), c.ground_class.c_str(), c.slope_deg,
                c.truth_traversable ? "traversable" : "obstacle",
                std::isfinite(c.method_t) ? (std::to_string(c.method_t).substr(0, 4)).c_str() : "unknown",
                std::isfinite(c.obstacle_t) ? (std::to_string(c.obstacle_t).substr(0, 4)).c_str() : "none seen");
  c.summary = text;
  return c;
}

}  // namespace trav_costmap::eval
