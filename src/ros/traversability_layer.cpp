#include "trav_costmap/ros/traversability_layer.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include <costmap_2d/cost_values.h>
#include <costmap_2d/footprint.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_msgs/String.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>

#include "trav_costmap/costmap/cost_conversion.hpp"
#include "trav_costmap/ros/diagnostics.hpp"
#include "trav_costmap/ros/grid_message.hpp"
#include "trav_costmap/ros/log_text.hpp"
#include "trav_costmap/ros/pipeline_params.hpp"

namespace trav_costmap {

// The ROS-free conversion restates costmap_2d's constants; hold it to them.
static_assert(cost::kLethal == costmap_2d::LETHAL_OBSTACLE);
static_assert(cost::kNoInformation == costmap_2d::NO_INFORMATION);
static_assert(cost::kInscribed == costmap_2d::INSCRIBED_INFLATED_OBSTACLE);
static_assert(cost::kFreeSpace == costmap_2d::FREE_SPACE);

using Lock = std::lock_guard<std::mutex>;

namespace {

// The layer's own keys beside the pipeline's: its switches (dynamic_reconfigure's among them), its
// sources, and the obstacle layer's, which it ignores with a warning (warnIgnoredKeys).
std::vector<std::string> ownKeys(const std::vector<std::string>& sources) {
  std::vector<std::string> keys = {"enabled",    "track_unknown_space", "broken_is_current", "footprint_clearing_enabled",
                                   "decay_time", "combination_method",  "observation_sources"};
  keys.insert(keys.end(), sources.begin(), sources.end());
  const std::vector<std::string>& ignored = ros_adapter::obstacleLayerKeys();
  keys.insert(keys.end(), ignored.begin(), ignored.end());
  return keys;
}

}  // namespace
using CostmapLock = std::lock_guard<costmap_2d::Costmap2D::mutex_t>;

TraversabilityLayer::~TraversabilityLayer() {
  // Callbacks first (shutdown waits for one in flight), then the worker, then the rest.
  unsubscribe();
  odom_sub_.shutdown();
  stopWorker();
  reconfigure_.reset();
}

// --- Set-up ----------------------------------------------------------------------------------------

void TraversabilityLayer::onInitialize() {
  try {
    setUp();
  } catch (const std::exception& e) {  // never into costmap_2d: that would take move_base down
    usable_ = false;
    current_ = broken_is_current_;
    ROS_ERROR("%s: disabled, set-up failed: %s", name_.c_str(), ros_adapter::asciiLog(e.what()).c_str());
  }
}

void TraversabilityLayer::setUp() {
  ros::NodeHandle nh("~/" + name_);
  current_ = false;
  enabled_ = true;
  global_frame_ = layered_costmap_->getGlobalFrameID();
  diagnostics_prefix_ = nh.getNamespace() + ": ";
  default_value_ = costmap_2d::NO_INFORMATION;  // the layer's own grid: unknown until observed
  matchSize();
  try {
    enabled_ = ros_adapter::readParam(nh, "enabled", true);
    readParameters(nh);
    const std::vector<std::string> names = sourceNames(nh);
    params_ = ros_adapter::loadCostmapConfig(nh, ownKeys(names));
    lethal_threshold_ = params_.lethal_threshold;
    readSources(nh, names, params_);
    warnIgnoredKeys(nh);
    const bool any_cloud = std::any_of(sources_.begin(), sources_.end(),
                                       [](const auto& s) { return s->type == SourceType::kCloud; });
    if (any_cloud) predictor_ = std::make_unique<ros_adapter::CloudPredictor>(params_);
    usable_ = true;
  } catch (const std::exception& e) {
    usable_ = false;
    ROS_ERROR("%s: disabled, it writes nothing and reports itself %s: %s", nh.getNamespace().c_str(),
              broken_is_current_ ? "current (broken_is_current)" : "not current", ros_adapter::asciiLog(e.what()).c_str());
  }
  diagnostics_pub_ = ros::NodeHandle().advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 2);
  timing_pub_ = nh.advertise<std_msgs::String>("timing", 5);
  // dynamic_reconfigure reads its start values from these parameters and expects the integer form.
  nh.setParam("combination_method", combination_.load());
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<TraversabilityLayerConfig>>(nh);
  reconfigure_->setCallback([this](TraversabilityLayerConfig& c, std::uint32_t level) { onReconfigure(c, level); });
  if (!usable_) return;
  std::ostringstream list;
  for (const auto& s : sources_) {
    list << " " << s->name << " (" << (s->type == SourceType::kCloud ? "PointCloud2" : "TraversabilityMap") << " on "
         << s->topic << ")";
  }
  ROS_INFO("%s: method '%s', sources:%s; combination %s, footprint clearing %s", nh.getNamespace().c_str(),
           params_.method.method.c_str(), list.str().c_str(), combinationName(Combination(combination_.load())),
           footprint_clearing_ ? "on" : "off");
  subscribe();
  startWorker();
}

void TraversabilityLayer::readParameters(const ros::NodeHandle& nh) {
  track_unknown_ = ros_adapter::readParam(nh, "track_unknown_space", layered_costmap_->isTrackingUnknown());
  default_value_ = track_unknown_ ? costmap_2d::NO_INFORMATION : costmap_2d::FREE_SPACE;
  resetMaps();  // the layer's own grid, in the form renderCosts gives unobserved cells
  broken_is_current_ = ros_adapter::readParam(nh, "broken_is_current", false);
  footprint_clearing_ = ros_adapter::readParam(nh, "footprint_clearing_enabled", true);
  decay_time_ = std::max(0.0, ros_adapter::readParam(nh, "decay_time", 0.0));
  int as_int = 0;
  std::string as_name;
  if (nh.getParam("combination_method", as_int)) {
    combination_ = static_cast<int>(combinationFromInt(as_int));
  } else if (nh.getParam("combination_method", as_name)) {
    combination_ = static_cast<int>(combinationFromName(as_name));
  } else if (nh.hasParam("combination_method")) {
    throw std::invalid_argument("parameter " + nh.resolveName("combination_method") +
                                " must be an integer (0, 1, 99) or a name (overwrite, max, nothing)");
  }
}

std::vector<std::string> TraversabilityLayer::sourceNames(const ros::NodeHandle& nh) {
  std::istringstream in(ros_adapter::readParam(nh, "observation_sources", std::string()));
  std::vector<std::string> names;
  for (std::string name; in >> name;) names.push_back(name);
  if (names.empty() && nh.hasParam("observation_sources")) {
    throw std::invalid_argument("parameter " + nh.resolveName("observation_sources") + " names no source");
  }
  return names;
}

void TraversabilityLayer::readSources(const ros::NodeHandle& nh, const std::vector<std::string>& names,
                                      const CostmapConfig& params) {
  for (const std::string& name : names) {
    ros::NodeHandle s(nh, name);
    auto src = std::make_unique<Source>();
    src->name = name;
    src->topic = ros_adapter::readParam(s, "topic", name);  // costmap_2d's default: the source's name
    const std::string type = ros_adapter::readParam(s, "data_type", std::string("PointCloud2"));
    if (type == "PointCloud2") {
      src->type = SourceType::kCloud;
    } else if (type == "TraversabilityMap") {
      src->type = SourceType::kGrid;
    } else {
      throw std::invalid_argument("parameter " + s.resolveName("data_type") +
                                  " must be PointCloud2 or TraversabilityMap, got '" + type + "'");
    }
    const double rate = ros_adapter::readParam(s, "expected_update_rate", params.expected_update_rate);
    if (!(rate >= 0.0)) {
      throw std::invalid_argument("parameter " + s.resolveName("expected_update_rate") + " must be >= 0 [s]");
    }
    src->health = InputHealth(rate);
    sources_.push_back(std::move(src));
  }
  if (sources_.empty()) {  // no list: one cloud source from cloud_topic
    auto src = std::make_unique<Source>();
    src->name = "cloud";
    src->topic = params.cloud_topic;
    src->health = InputHealth(params.expected_update_rate);
    sources_.push_back(std::move(src));
  }
}

void TraversabilityLayer::warnIgnoredKeys(const ros::NodeHandle& nh) const {
  std::vector<std::string> names;
  for (const auto& s : sources_) names.push_back(s->name);
  const std::vector<std::string> ignored = ros_adapter::obstacleLayerKeysIn(nh, names);
  if (ignored.empty()) return;
  std::string list;
  for (const auto& key : ignored) list += (list.empty() ? "" : ", ") + key;
  ROS_WARN("%s: ignoring obstacle_layer parameters this layer does not read: %s (see launch_docs/ros.md)",
           nh.getNamespace().c_str(), list.c_str());
}

void TraversabilityLayer::subscribe() {
  ros::NodeHandle g;
  bool any_cloud = false;
  for (auto& s : sources_) {
    Source* src = s.get();
    if (src->type == SourceType::kCloud) {
      any_cloud = true;
      src->subscriber = g.subscribe<sensor_msgs::PointCloud2>(
          src->topic, 1, [this, src](const sensor_msgs::PointCloud2::ConstPtr& m) { onCloud(src, m); });
    } else {
      src->subscriber = g.subscribe<trav_costmap::TraversabilityMap>(
          src->topic, 2, [this, src](const trav_costmap::TraversabilityMap::ConstPtr& m) { onGrid(src, m); });
    }
  }
  if (any_cloud) odom_sub_ = g.subscribe(params_.odom_topic, 10, &TraversabilityLayer::onOdom, this);
  CostmapLock lock(*getMutex());
  started_ = ros::Time::now();
}

void TraversabilityLayer::unsubscribe() {
  for (auto& s : sources_) s->subscriber.shutdown();
  odom_sub_.shutdown();
}

// --- Input -----------------------------------------------------------------------------------------

bool TraversabilityLayer::admit(Source* source) {
  // Called with mutex_ held. A disabled layer takes no input, so it costs no CPU.
  if (!enabled_) {
    ++source->health.counts().disabled;
    return false;
  }
  source->health.received(source->cloud || source->grid);  // only the newest message matters
  source->waiting_received = ros::Time::now();
  return true;
}

void TraversabilityLayer::onCloud(Source* source, const sensor_msgs::PointCloud2::ConstPtr& msg) {
  {
    Lock lock(mutex_);
    if (!admit(source)) return;
    source->cloud = msg;
  }
  wake_.notify_one();
}

void TraversabilityLayer::onGrid(Source* source, const trav_costmap::TraversabilityMap::ConstPtr& msg) {
  {
    Lock lock(mutex_);
    if (!admit(source)) return;
    source->grid = msg;
  }
  wake_.notify_one();
}

void TraversabilityLayer::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  Lock lock(mutex_);
  velocity_.v = std::hypot(msg->twist.twist.linear.x, msg->twist.twist.linear.y);
  velocity_.omega = msg->twist.twist.angular.z;
  have_odom_ = true;
}

void TraversabilityLayer::dropWaiting() {
  // Called with mutex_ held.
  for (auto& s : sources_) {
    s->cloud.reset();
    s->grid.reset();
  }
  pending_.clear();
}

void TraversabilityLayer::onReconfigure(TraversabilityLayerConfig& config, std::uint32_t) {
  const int combination_before = combination_.load();
  try {
    combination_ = static_cast<int>(combinationFromInt(config.combination_method));
  } catch (const std::invalid_argument& e) {
    ROS_ERROR("%s: %s; keeping %s", name_.c_str(), ros_adapter::asciiLog(e.what()).c_str(), combinationName(Combination(combination_.load())));
    config.combination_method = combination_;
  }
  {
    Lock lock(mutex_);
    if (enabled_ && !config.enabled) dropWaiting();
    enabled_ = config.enabled;
  }
  const bool threshold_changed = lethal_threshold_ != static_cast<float>(config.lethal_threshold);
  const bool combination_changed = combination_before != combination_.load();
  lethal_threshold_ = static_cast<float>(config.lethal_threshold);
  decay_time_ = config.decay_time;
  footprint_clearing_ = config.footprint_clearing_enabled;
  // Every stored cell reads, or combines with the layers below, differently now.
  if (threshold_changed || combination_changed) requestFullUpdate();
}

void TraversabilityLayer::requestFullUpdate() {
  CostmapLock lock(*getMutex());
  addExtraBounds(origin_x_, origin_y_, origin_x_ + getSizeInMetersX(), origin_y_ + getSizeInMetersY());
}

// --- Worker ----------------------------------------------------------------------------------------

void TraversabilityLayer::startWorker() {
  if (worker_.joinable()) return;
  stop_ = false;
  worker_ = std::thread(&TraversabilityLayer::workerLoop, this);
}

void TraversabilityLayer::stopWorker() {
  {
    Lock lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

bool TraversabilityLayer::takeWaiting(Source*& source, sensor_msgs::PointCloud2::ConstPtr& cloud,
                                      trav_costmap::TraversabilityMap::ConstPtr& grid, ros::Time& received,
                                      Velocity& velocity, std::uint64_t& generation) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto waiting = [this] {
    return std::any_of(sources_.begin(), sources_.end(), [](const auto& s) { return s->cloud || s->grid; });
  };
  wake_.wait(lock, [&] { return stop_ || waiting(); });
  if (stop_) return false;
  // The source whose message has waited longest, so no source starves another.
  source = nullptr;
  for (auto& s : sources_) {
    if ((s->cloud || s->grid) && (!source || s->waiting_received < source->waiting_received)) source = s.get();
  }
  cloud.swap(source->cloud);
  grid.swap(source->grid);
  received = source->waiting_received;
  velocity = conditioningVelocity(velocity_, params_.cruise_speed);
  generation = generation_;
  if (cloud && !have_odom_ && params_.cruise_speed < 0.0 && odom_log_.ready(10.0)) {
    ROS_WARN("%s: no odometry on %s yet, predicting with v = 0, w = 0", name_.c_str(), params_.odom_topic.c_str());
  }
  return true;
}

void TraversabilityLayer::workerLoop() {
  Source* source = nullptr;
  sensor_msgs::PointCloud2::ConstPtr cloud;
  trav_costmap::TraversabilityMap::ConstPtr grid;
  ros::Time received;
  Velocity velocity;
  std::uint64_t generation = 0;
  while (takeWaiting(source, cloud, grid, received, velocity, generation)) {
    GridToPlace to_place;
    std::string error;
    CloudOutcome outcome = CloudOutcome::kFailed;
    try {
      outcome = cloud ? predictCloud(*source, *cloud, velocity, to_place, error) : readGrid(*grid, to_place, error);
    } catch (const tf2::TransformException& e) {
      outcome = CloudOutcome::kNoTransform;
      error = "no transform to " + global_frame_ + ": " + e.what();
    } catch (const std::exception& e) {
      outcome = CloudOutcome::kFailed;
      error = e.what();
    }
    cloud.reset();
    grid.reset();
    Lock lock(mutex_);
    if (outcome != CloudOutcome::kPredicted) {
      source->health.record(outcome, received.toSec(), error);
      if (frame_log_.ready(2.0)) ROS_WARN("%s: %s: %s", name_.c_str(), source->topic.c_str(), ros_adapter::asciiLog(error).c_str());
      continue;
    }
    if (generation != generation_ || !enabled_) {  // reset or disabled while predicting: not fresh input
      source->health.counts().add(outcome);
      continue;
    }
    source->health.record(outcome, received.toSec());
    to_place.stamp = received.toSec();  // decay counts from receipt, like the staleness check
    pending_.push_back(std::move(to_place));
  }
}

CloudOutcome TraversabilityLayer::predictCloud(const Source& source, const sensor_msgs::PointCloud2& msg,
                                                         const Velocity& velocity, GridToPlace& out,
                                                         std::string& error) {
  const CloudOutcome outcome = predictor_->predict(msg, *tf_, velocity, error, source.topic);
  const std::string warning = predictor_->takeOneTimeWarning();
  if (!warning.empty()) ROS_WARN("%s: %s", name_.c_str(), ros_adapter::asciiLog(warning).c_str());
  if (outcome != CloudOutcome::kPredicted) return outcome;
  out.grid = predictor_->result();
  out.world_from_grid = globalFrom(params_.odom_frame, msg.header.stamp) * predictor_->odomFromLevelled();
  out.stamp = msg.header.stamp.toSec();
  if (timing_pub_.getNumSubscribers() > 0) {
    std_msgs::String timing;
    timing.data = predictor_->times().toJson();
    timing_pub_.publish(timing);
  }
  return outcome;
}

CloudOutcome TraversabilityLayer::readGrid(const trav_costmap::TraversabilityMap& msg,
                                                     GridToPlace& out, std::string& error) {
  ros_adapter::ReceivedGrid received;
  try {
    received = ros_adapter::fromGridMessage(msg);
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return CloudOutcome::kMalformed;
  }
  if (received.grid.numKnown() == 0) {
    error = "a TraversabilityMap without any observed cell: ignored";
    return CloudOutcome::kNothingObserved;
  }
  out.world_from_grid = globalFrom(msg.header.frame_id, msg.header.stamp) * received.frame_from_grid;
  out.grid = std::move(received.grid);
  out.stamp = msg.header.stamp.toSec();
  return CloudOutcome::kPredicted;
}

Eigen::Isometry3d TraversabilityLayer::globalFrom(const std::string& frame, const ros::Time& stamp) const {
  if (frame == global_frame_) return Eigen::Isometry3d::Identity();
  return tf2::transformToEigen(
      tf_->lookupTransform(global_frame_, frame, stamp, ros::Duration(params_.transform_tolerance)));
}

// --- costmap_2d's cycle ----------------------------------------------------------------------------

void TraversabilityLayer::touchCells(const CellBounds& cells, double* min_x, double* min_y, double* max_x,
                                     double* max_y) {
  if (cells.empty()) return;
  touch(origin_x_ + cells.min_i * resolution_, origin_y_ + cells.min_j * resolution_, min_x, min_y, max_x, max_y);
  touch(origin_x_ + cells.max_i * resolution_, origin_y_ + cells.max_j * resolution_, min_x, min_y, max_x, max_y);
}

void TraversabilityLayer::placePendingGrids(double* min_x, double* min_y, double* max_x, double* max_y) {
  std::deque<GridToPlace> grids;
  {
    Lock lock(mutex_);
    grids.swap(pending_);
  }
  for (const GridToPlace& g : grids) touchCells(world_.place(g.grid, g.world_from_grid, g.stamp), min_x, min_y, max_x, max_y);
}

void TraversabilityLayer::clearFootprint(double robot_x, double robot_y, double robot_yaw, double* min_x,
                                         double* min_y, double* max_x, double* max_y) {
  if (!footprint_clearing_) return;
  std::vector<geometry_msgs::Point> footprint;
  costmap_2d::transformFootprint(robot_x, robot_y, robot_yaw, getFootprint(), footprint);
  std::vector<Eigen::Vector2d> polygon;
  for (const auto& p : footprint) polygon.emplace_back(p.x, p.y);
  touchCells(world_.clearPolygon(polygon, ros::Time::now().toSec(), lethal_threshold_), min_x, min_y, max_x, max_y);
}

bool TraversabilityLayer::sourcesCurrent(const ros::Time& now) {
  bool current = true;
  Lock lock(mutex_);
  for (const auto& s : sources_) {
    const InputHealth& h = s->health;
    if (!h.stale(now.toSec())) continue;
    current = false;
    // Quiet during the start-up grace period: no message could have arrived yet.
    const double since = std::max(h.lastUsable(), started_.toSec());
    if (now.toSec() - since > h.expectedUpdateRate() && stale_log_.ready(5.0)) {
      ROS_WARN("%s: no usable frame from %s for more than expected_update_rate = %.2f s (%s)", name_.c_str(),
               s->topic.c_str(), h.expectedUpdateRate(), h.counts().summary().c_str());
    }
  }
  return current;
}

void TraversabilityLayer::updateBounds(double robot_x, double robot_y, double robot_yaw, double* min_x,
                                       double* min_y, double* max_x, double* max_y) {
  try {
    CostmapLock lock(*getMutex());
    // costmap_2d moves only the master grid of a rolling window; each layer follows it itself.
    if (layered_costmap_->isRolling()) {
      updateOrigin(robot_x - getSizeInMetersX() / 2, robot_y - getSizeInMetersY() / 2);
    }
    useExtraBounds(min_x, min_y, max_x, max_y);  // clear-costmap recovery, threshold changes
    if (!usable_) {
      current_ = broken_is_current_;
      if (broken_log_.ready(30.0)) ROS_ERROR("%s: disabled (see the error at start-up)", name_.c_str());
      return;
    }
    const ros::Time now = ros::Time::now();
    placePendingGrids(min_x, min_y, max_x, max_y);
    touchCells(world_.decay(now.toSec(), decay_time_), min_x, min_y, max_x, max_y);
    clearFootprint(robot_x, robot_y, robot_yaw, min_x, min_y, max_x, max_y);
    current_ = sourcesCurrent(now);
    reportInput(now);
  } catch (const std::exception& e) {
    current_ = false;
    if (cycle_log_.ready(2.0)) ROS_ERROR("%s: updateBounds failed: %s", name_.c_str(), ros_adapter::asciiLog(e.what()).c_str());
  }
}

void TraversabilityLayer::updateCosts(costmap_2d::Costmap2D& master, int min_i, int min_j, int max_i, int max_j) {
  {
    Lock lock(mutex_);  // enabled_ changes from the dynamic_reconfigure thread
    if (!enabled_ || !usable_) return;
  }
  try {
    CostmapLock lock(*getMutex());
    const CellBounds bounds{min_i, min_j, max_i, max_j};
    const float threshold = lethal_threshold_;
    world_.renderCosts(costmap_, bounds, threshold, track_unknown_);  // the layer's own view
    world_.combineInto(master.getCharMap(), bounds, Combination(combination_.load()), threshold);
  } catch (const std::exception& e) {
    if (cycle_log_.ready(2.0)) ROS_ERROR("%s: updateCosts failed: %s", name_.c_str(), ros_adapter::asciiLog(e.what()).c_str());
  }
}

void TraversabilityLayer::reportInput(const ros::Time& now) {
  const CloudCounts total = inputCounts();
  if (total.rejected() > reported_rejections_ && input_log_.ready(10.0)) {
    ROS_WARN("%s: %llu clouds gave no frame so far: %s", name_.c_str(),
             static_cast<unsigned long long>(total.rejected()), total.summary().c_str());
    reported_rejections_ = total.rejected();
  }
  if (!last_diagnostics_.isZero() && (now - last_diagnostics_).toSec() < 1.0) return;
  last_diagnostics_ = now;
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = now;
  Lock lock(mutex_);
  for (const auto& s : sources_) {
    array.status.push_back(ros_adapter::inputStatus(s->health, now.toSec(), diagnostics_prefix_ + s->name, s->topic));
  }
  diagnostics_pub_.publish(array);
}

CloudCounts TraversabilityLayer::inputCounts() const {
  CloudCounts total;
  Lock lock(mutex_);
  for (const auto& s : sources_) {
    const CloudCounts& c = s->health.counts();
    for (int i = 0; i < kNumCloudOutcomes; ++i) total.by_outcome[i] += c.by_outcome[i];
    total.received += c.received;
    total.superseded += c.superseded;
    total.disabled += c.disabled;
  }
  return total;
}

WorldCostmap TraversabilityLayer::worldCostmap() {
  CostmapLock lock(*getMutex());
  return world_;
}

void TraversabilityLayer::matchSize() {
  CostmapLock lock(*getMutex());
  CostmapLayer::matchSize();
  // costmap_2d initialises plugins before it sizes the master (0 x 0 cells): an empty world then.
  if (size_x_ == 0 || size_y_ == 0 || !(resolution_ > 0.0)) {
    world_ = WorldCostmap();
    return;
  }
  world_ = WorldCostmap(size_x_, size_y_, resolution_, origin_x_, origin_y_);
}

void TraversabilityLayer::updateOrigin(double new_origin_x, double new_origin_y) {
  // In place (Costmap2D::updateOrigin would copy the overlap each cycle); the same cell arithmetic,
  // so the layer stays aligned with the master grid.
  CostmapLock lock(*getMutex());
  world_.moveOrigin(new_origin_x, new_origin_y);
  origin_x_ = world_.originX();
  origin_y_ = world_.originY();
  world_.renderCosts(costmap_, world_.all(), lethal_threshold_, track_unknown_);
}

void TraversabilityLayer::clearArea(int start_x, int start_y, int end_x, int end_y, bool invert_area) {
  CostmapLock lock(*getMutex());
  world_.clearArea(start_x, start_y, end_x, end_y, invert_area);
  CostmapLayer::clearArea(start_x, start_y, end_x, end_y, invert_area);
}

void TraversabilityLayer::reset() {
  {
    Lock lock(mutex_);
    ++generation_;  // a frame being predicted now is dropped when it arrives
    dropWaiting();
  }
  CostmapLock lock(*getMutex());
  world_.clear();
  resetMaps();
}

void TraversabilityLayer::activate() {
  if (!usable_ || worker_.joinable()) return;
  subscribe();
  startWorker();
}

void TraversabilityLayer::deactivate() {
  unsubscribe();
  stopWorker();
  Lock lock(mutex_);
  dropWaiting();
}

}  // namespace trav_costmap
