#include "trav_costmap/ros/traversability_layer.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include <costmap_2d/cost_values.h>
#include <std_msgs/String.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>

#include "trav_costmap/costmap/cost_conversion.hpp"

namespace trav_costmap {

// The ROS-free conversion restates costmap_2d's constants; hold it to them.
static_assert(cost::kLethal == costmap_2d::LETHAL_OBSTACLE);
static_assert(cost::kNoInformation == costmap_2d::NO_INFORMATION);
static_assert(cost::kInscribed == costmap_2d::INSCRIBED_INFLATED_OBSTACLE);
static_assert(cost::kFreeSpace == costmap_2d::FREE_SPACE);

TraversabilityLayer::~TraversabilityLayer() { stopWorker(); }

void TraversabilityLayer::onInitialize() {
  ros::NodeHandle nh("~/" + name_);
  current_ = true;
  enabled_ = nh.param("enabled", true);
  const bool track_unknown = nh.param("track_unknown_space", layered_costmap_->isTrackingUnknown());
  default_value_ = track_unknown ? costmap_2d::NO_INFORMATION : costmap_2d::FREE_SPACE;
  std::string combination = "overwrite";
  int combination_int = -1;
  if (nh.getParam("combination_method", combination_int)) {
    combination_method_ = combination_int == 1 ? 1 : 0;  // costmap_2d convention: 0 overwrite, 1 max
  } else {
    nh.param<std::string>("combination_method", combination, "overwrite");
    if (combination != "overwrite" && combination != "max") {
      ROS_ERROR("%s: combination_method must be 'overwrite' or 'max', got '%s'; using overwrite", name_.c_str(),
                combination.c_str());
    }
    combination_method_ = combination == "max" ? 1 : 0;
  }
  decay_time_ = std::max(0.0, nh.param("decay_time", 0.0));
  matchSize();

  try {
    const ros_glue::PipelineParams params = ros_glue::loadPipelineParams(nh);
    lethal_threshold_ = params.lethal_threshold;
    expected_update_rate_ = params.expected_update_rate;
    cloud_topic_ = params.cloud_topic;
    predictor_ = std::make_unique<ros_glue::CloudPredictor>(params);
    timing_pub_ = nh.advertise<std_msgs::String>("timing", 5);
    subscribe();
    ROS_INFO("%s: method '%s' on %s, %.1f m window at %.2f m, %s", name_.c_str(), params.method.method.c_str(),
             cloud_sub_.getTopic().c_str(), params.pipeline.geometry.size_x, params.pipeline.geometry.resolution,
             combination_method_ == 1 ? "max" : "overwrite");
  } catch (const std::exception& e) {
    predictor_.reset();
    ROS_ERROR("%s: disabled, the traversability pipeline could not be set up: %s", name_.c_str(), e.what());
  }
  // dynamic_reconfigure reads its start values from these parameters and expects the integer form.
  nh.setParam("combination_method", combination_method_.load());
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<TraversabilityLayerConfig>>(nh);
  reconfigure_->setCallback([this](TraversabilityLayerConfig& c, std::uint32_t level) { onReconfigure(c, level); });
  if (predictor_) worker_ = std::thread(&TraversabilityLayer::workerLoop, this);
}

void TraversabilityLayer::subscribe() {
  ros::NodeHandle g;
  cloud_sub_ = g.subscribe(predictor_->params().cloud_topic, 1, &TraversabilityLayer::onCloud, this);
  odom_sub_ = g.subscribe(predictor_->params().odom_topic, 10, &TraversabilityLayer::onOdom, this);
}

void TraversabilityLayer::onReconfigure(TraversabilityLayerConfig& config, std::uint32_t) {
  enabled_ = config.enabled;
  lethal_threshold_ = static_cast<float>(config.lethal_threshold);
  decay_time_ = config.decay_time;
  combination_method_ = config.combination_method;
}

void TraversabilityLayer::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  velocity_.v = std::hypot(msg->twist.twist.linear.x, msg->twist.twist.linear.y);
  velocity_.omega = msg->twist.twist.angular.z;
  have_odom_ = true;
}

void TraversabilityLayer::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    waiting_cloud_ = msg;  // only the newest cloud matters
  }
  wake_.notify_one();
}

void TraversabilityLayer::workerLoop() {
  const std::string global_frame = layered_costmap_->getGlobalFrameID();
  while (!stop_) {
    sensor_msgs::PointCloud2::ConstPtr msg;
    Velocity velocity;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || waiting_cloud_; });
      if (stop_) return;
      msg.swap(waiting_cloud_);
      velocity = velocity_;
      if (!have_odom_) ROS_WARN_THROTTLE(10.0, "%s: no odometry yet, predicting with v = ω = 0", name_.c_str());
    }
    try {
      std::string error;
      const bool ok = predictor_->predict(*msg, *tf_, velocity, error);
      const std::string notice = predictor_->takeNotice();
      if (!notice.empty()) ROS_WARN("%s: %s", name_.c_str(), notice.c_str());
      if (!ok) {
        ROS_WARN_THROTTLE(2.0, "%s: %s", name_.c_str(), error.c_str());
        continue;
      }
      const auto& params = predictor_->params();
      Eigen::Isometry3d global_from_odom = Eigen::Isometry3d::Identity();
      if (global_frame != params.odom_frame) {
        global_from_odom = tf2::transformToEigen(tf_->lookupTransform(
            global_frame, params.odom_frame, msg->header.stamp, ros::Duration(params.transform_tolerance)));
      }
      Frame frame;
      frame.grid = predictor_->result();
      frame.global_from_g = global_from_odom * predictor_->odomFromG();
      frame.stamp = msg->header.stamp;
      if (timing_pub_.getNumSubscribers() > 0) {
        std_msgs::String timing;
        timing.data = predictor_->times().toJson();
        timing_pub_.publish(timing);
      }
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = std::move(frame);
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(2.0, "%s: no transform %s → %s for the cloud at t = %.3f: %s", name_.c_str(),
                        predictor_->params().odom_frame.c_str(), global_frame.c_str(), msg->header.stamp.toSec(),
                        e.what());
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(2.0, "%s: prediction failed: %s", name_.c_str(), e.what());
    }
  }
}

void TraversabilityLayer::stopWorker() {
  stop_ = true;
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void TraversabilityLayer::applyFrame(const Frame& frame, double* min_x, double* min_y, double* max_x,
                                     double* max_y) {
  const GridGeometry& g = frame.grid.geometry();
  // The rotated grid's footprint in the global frame.
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (double cx : {g.origin_x, g.origin_x + g.cols() * g.resolution}) {
    for (double cy : {g.origin_y, g.origin_y + g.rows() * g.resolution}) {
      const Eigen::Vector3d w = frame.global_from_g * Eigen::Vector3d(cx, cy, 0.0);
      lo_x = std::min(lo_x, w.x());
      lo_y = std::min(lo_y, w.y());
      hi_x = std::max(hi_x, w.x());
      hi_y = std::max(hi_y, w.y());
    }
  }
  int i0, j0, i1, j1;
  worldToMapEnforceBounds(lo_x, lo_y, i0, j0);
  worldToMapEnforceBounds(hi_x, hi_y, i1, j1);
  // Only the heading matters for the 2-D placement: G is level.
  const Eigen::Isometry3d g_from_global = frame.global_from_g.inverse();
  const Eigen::Matrix2d R = g_from_global.linear().topLeftCorner<2, 2>();
  const Eigen::Vector2d t = g_from_global.translation().head<2>();
  const float threshold = lethal_threshold_;
  const double stamp = frame.stamp.toSec();
  bool touched = false;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      double wx, wy;
      mapToWorld(static_cast<unsigned>(i), static_cast<unsigned>(j), wx, wy);
      const Eigen::Vector2d p = R * Eigen::Vector2d(wx, wy) + t;
      const double fx = (p.x() - g.origin_x) / g.resolution, fy = (p.y() - g.origin_y) / g.resolution;
      if (!(fx >= 0.0 && fy >= 0.0 && fx < g.cols() && fy < g.rows())) continue;
      const std::size_t k = frame.grid.index(static_cast<int>(fx), static_cast<int>(fy));
      if (frame.grid.state(k) == cost::CellState::kUnknown) continue;  // not observed: keep the old value
      const unsigned idx = getIndex(static_cast<unsigned>(i), static_cast<unsigned>(j));
      costmap_[idx] = cost::toCostmapCost(frame.grid.state(k), frame.grid.value(k), threshold);
      observed_at_[idx] = stamp;
      touched = true;
    }
  }
  if (touched) {
    touch(lo_x, lo_y, min_x, min_y, max_x, max_y);
    touch(hi_x, hi_y, min_x, min_y, max_x, max_y);
  }
}

void TraversabilityLayer::decay(const ros::Time& now, double* min_x, double* min_y, double* max_x, double* max_y) {
  const double limit = decay_time_;
  if (limit <= 0.0) return;
  const double cutoff = now.toSec() - limit;
  for (unsigned j = 0; j < size_y_; ++j) {
    for (unsigned i = 0; i < size_x_; ++i) {
      const unsigned idx = getIndex(i, j);
      if (costmap_[idx] == default_value_ || observed_at_[idx] >= cutoff) continue;
      costmap_[idx] = default_value_;
      double wx, wy;
      mapToWorld(i, j, wx, wy);
      touch(wx, wy, min_x, min_y, max_x, max_y);
    }
  }
}

void TraversabilityLayer::updateBounds(double robot_x, double robot_y, double, double* min_x, double* min_y,
                                       double* max_x, double* max_y) {
  try {
    // costmap_2d moves only the master grid of a rolling window; each layer follows it itself.
    if (layered_costmap_->isRolling()) {
      updateOrigin(robot_x - getSizeInMetersX() / 2, robot_y - getSizeInMetersY() / 2);
    }
    if (!predictor_) {
      ROS_ERROR_THROTTLE(30.0, "%s: disabled (see the error at start-up); the rest of the costmap is unaffected",
                         name_.c_str());
      return;
    }
    std::optional<Frame> frame;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      frame.swap(pending_);
    }
    if (frame) {
      last_frame_stamp_ = frame->stamp;
      applyFrame(*frame, min_x, min_y, max_x, max_y);
    }
    const ros::Time now = ros::Time::now();
    decay(now, min_x, min_y, max_x, max_y);
    if (expected_update_rate_ > 0.0) {
      const bool fresh = !last_frame_stamp_.isZero() && (now - last_frame_stamp_).toSec() <= expected_update_rate_;
      if (!fresh && current_) {
        ROS_WARN_THROTTLE(5.0, "%s: no frame from %s for more than expected_update_rate = %.2f s", name_.c_str(),
                          cloud_topic_.c_str(), expected_update_rate_);
      }
      current_ = fresh;
    }
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(2.0, "%s: updateBounds failed: %s", name_.c_str(), e.what());
  }
}

void TraversabilityLayer::updateCosts(costmap_2d::Costmap2D& master, int min_i, int min_j, int max_i, int max_j) {
  if (!enabled_) return;
  try {
    if (combination_method_ == 1) {
      updateWithMax(master, min_i, min_j, max_i, max_j);
    } else {
      updateWithOverwrite(master, min_i, min_j, max_i, max_j);
    }
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(2.0, "%s: updateCosts failed: %s", name_.c_str(), e.what());
  }
}

void TraversabilityLayer::matchSize() {
  CostmapLayer::matchSize();
  observed_at_.assign(static_cast<std::size_t>(size_x_) * size_y_, 0.0);
}

void TraversabilityLayer::updateOrigin(double new_origin_x, double new_origin_y) {
  // Shift the observation times exactly as Costmap2D::updateOrigin shifts the costs.
  const int cell_ox = static_cast<int>((new_origin_x - origin_x_) / resolution_);
  const int cell_oy = static_cast<int>((new_origin_y - origin_y_) / resolution_);
  const int sx = static_cast<int>(size_x_), sy = static_cast<int>(size_y_);
  const int lx = std::min(std::max(cell_ox, 0), sx), ly = std::min(std::max(cell_oy, 0), sy);
  const int ux = std::min(std::max(cell_ox + sx, 0), sx), uy = std::min(std::max(cell_oy + sy, 0), sy);
  std::vector<double> shifted(observed_at_.size(), 0.0);
  for (int y = ly; y < uy; ++y) {
    for (int x = lx; x < ux; ++x) {
      shifted[static_cast<std::size_t>(y - cell_oy) * sx + (x - cell_ox)] = observed_at_[static_cast<std::size_t>(y) * sx + x];
    }
  }
  observed_at_.swap(shifted);
  CostmapLayer::updateOrigin(new_origin_x, new_origin_y);
}

void TraversabilityLayer::reset() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.reset();
  }
  resetMaps();
  std::fill(observed_at_.begin(), observed_at_.end(), 0.0);
  last_frame_stamp_ = ros::Time();
}

void TraversabilityLayer::activate() {
  if (!predictor_ || worker_.joinable()) return;
  stop_ = false;
  subscribe();
  worker_ = std::thread(&TraversabilityLayer::workerLoop, this);
}

void TraversabilityLayer::deactivate() {
  cloud_sub_.shutdown();
  odom_sub_.shutdown();
  stopWorker();
}

}  // namespace trav_costmap
