#include "trav_costmap/dataset/dataset_builder.hpp"

#include "trav_costmap/core/pose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "trav_costmap/core/checks.hpp"
#include "trav_costmap/core/rollover_risk.hpp"

namespace trav_costmap {
namespace {

// HDIF's band must fit under the drive's Nyquist frequency, or every window's band power is cut.
void requireBandBelowNyquist(const BandpowerConfig& band, double rate, const std::string& drive) {
  if (rate > 0.0 && band.f_max > 0.5 * rate + 1e-9) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "the IMU runs at %.1f Hz, so the HDIF band's f_max of %.1f Hz is above its Nyquist frequency "
                  "(%.1f Hz)",
                  rate, band.f_max, 0.5 * rate);
    throw std::invalid_argument("DatasetBuilder: drive '" + drive + "': " + text +
                                "; lower DatasetConfig::bandpower.f_max (trav_dataset --hdif-band)");
  }
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The odometry sample nearest to t (`hint`: where the search starts, moved on for increasing t).
const OdometrySample& nearestOdometry(const std::vector<OdometrySample>& odom, double t, std::size_t& hint) {
  while (hint + 1 < odom.size() && std::abs(odom[hint + 1].t - t) <= std::abs(odom[hint].t - t)) ++hint;
  return odom[hint];
}

// A drive's motion at one odometry sample: speed, yaw rate, roll and pitch.
MotionSample motionOf(const OdometrySample& o) {
  const Eigen::Matrix3d R = o.pose.linear();
  return {o.t, o.v, o.omega, std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0))};
}

// The grid a sample's patch is cut from: the patch with one normal half-window of margin on each
// side, so that every patch cell has the full window it has inside the 10 m local grid at
// prediction time.
int marginCells(const DatasetConfig& config) { return config.features.halfWindowCells(config.resolution); }

GridGeometry patchGridGeometry(const DatasetConfig& config) {
  const double margin = marginCells(config) * config.resolution;
  return GridGeometry::centered(config.patch_size + 2 * margin, config.patch_size + 2 * margin, config.resolution);
}

// 3 × 3 patches over that grid (or 1 without a margin): the middle one is the sample's.
PatchConfig patchGridPatches(const DatasetConfig& config) {
  const int k = marginCells(config);
  const double margin = k * config.resolution;
  PatchConfig pc;
  pc.patch_size = config.patch_size;
  pc.stride = k > 0 ? margin : config.resolution;
  return pc;
}

// The IMU samples of one drive within 0.1 s of an odometry sample of steady motion: a_z of those
// on level steady motion (`level`, for μ), a_z and `up` of those on steady driving at any tilt
// (`driving`, for σ).
void collectSteadyImu(const std::vector<ImuSample>& imu, const std::vector<MotionSample>& motion,
                      const std::vector<bool>& level, const std::vector<bool>& driving, std::vector<double>& level_az,
                      std::vector<double>& driving_az, std::vector<double>& driving_up) {
  std::size_t m = 0;
  for (const ImuSample& s : imu) {
    while (m + 1 < motion.size() && std::abs(motion[m + 1].t - s.t) <= std::abs(motion[m].t - s.t)) ++m;
    if (std::abs(motion[m].t - s.t) >= 0.1) continue;
    if (level[m]) level_az.push_back(s.a_z);
    if (driving[m]) {
      driving_az.push_back(s.a_z);
      driving_up.push_back(s.up);
    }
  }
}

// One drive's IMU as labels come from it: stamps, risk level α of each sample, rate.
struct DriveRisk {
  std::vector<double> t, alpha;
  double rate = 0.0;  ///< [Hz] 1 / median interval; 0 with fewer than two samples
};

DriveRisk driveRisk(const std::vector<ImuSample>& imu, const RiskCalibration& calibration, const DatasetConfig& config,
                    std::size_t& without_orientation) {
  DriveRisk r;
  std::vector<double> az, up, dt;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    const ImuSample& s = imu[i];
    r.t.push_back(s.t);
    az.push_back(s.a_z);
    up.push_back(s.up);
    if (!s.has_orientation) without_orientation++;
    if (i > 0) dt.push_back(s.t - imu[i - 1].t);
  }
  r.alpha = riskLevels(az, calibration, up);
  if (config.rollover_stability_angle) r.alpha = withRolloverRisk(r.alpha, up, *config.rollover_stability_angle);
  if (!dt.empty()) r.rate = 1.0 / median(dt);
  return r;
}

// Our label at time t: the mean α of the label window around it; NaN without IMU near.
double riskLabel(const DriveRisk& r, double t, const DatasetConfig& config) {
  if (!(r.rate > 0.0)) return NAN;
  return riskLabelAt(r.t, r.alpha, t, labelWindowSamples(config.label_window, r.rate), config.imu_max_gap);
}

// HDIF's band power of a_z over the hdif_window centred on t; NaN without 90 % of the window's
// samples or when the band power cannot be taken.
double hdifBandpower(const DriveRisk& r, const std::vector<ImuSample>& imu, double t, const DatasetConfig& config) {
  const auto lo = std::lower_bound(r.t.begin(), r.t.end(), t - 0.5 * config.hdif_window);
  const auto hi = std::upper_bound(r.t.begin(), r.t.end(), t + 0.5 * config.hdif_window);
  const double expected = config.hdif_window * r.rate;
  if (!(r.rate > 0.0 && (hi - lo) >= 0.9 * expected)) return NAN;
  std::vector<double> window;
  for (auto it = lo; it != hi; ++it) window.push_back(imu[it - r.t.begin()].a_z);
  try {
    return welchBandpower(window, r.rate, config.bandpower);
  } catch (const std::invalid_argument&) {
    return NAN;
  }
}

// Sequences of T consecutive samples of one drive (no dropped sample inside).
void appendSequences(Dataset& out, int T, double sample_period) {
  for (std::size_t i = static_cast<std::size_t>(T) - 1; i < out.size(); ++i) {
    const std::size_t first = i + 1 - T;
    if (out.trajectory[first] != out.trajectory[i]) continue;
    if (std::abs((out.time[i] - out.time[first]) - (T - 1) * sample_period) > 0.5 * sample_period) continue;
    for (std::size_t s = first; s <= i; ++s) out.sequences.push_back(static_cast<std::int32_t>(s));
  }
}

}  // namespace

PatchView parsePatchView(const std::string& name) {
  if (name == "frame") return PatchView::kFrame;
  if (name == "map") return PatchView::kGlobalMap;
  throw std::invalid_argument("patch view '" + name + "' is not one of: frame, map");
}

std::string patchViewName(PatchView view) { return view == PatchView::kFrame ? "frame" : "map"; }

void DatasetConfig::validate() const {
  requirePositive(sample_period, "DatasetConfig: sample_period");
  requirePositive(patch_size, "DatasetConfig: patch_size");
  requirePositive(resolution, "DatasetConfig: resolution");
  requirePositive(voxel_size, "DatasetConfig: voxel_size");
  requirePositive(hdif_window, "DatasetConfig: hdif_window");
  requirePositive(imu_max_gap, "DatasetConfig: imu_max_gap");
  if (sequence_length < 1) throw std::invalid_argument("DatasetConfig: sequence_length must be ≥ 1");
  requirePositive(label_window, "DatasetConfig: label_window [s]");
  if (!(min_patch_valid >= 0.0 && min_patch_valid <= 1.0))
    throw std::invalid_argument("DatasetConfig: min_patch_valid must be in [0, 1]");
  if (!(view_min_distance >= 0.0) || !(view_max_distance > view_min_distance) || !std::isfinite(view_max_distance))
    throw std::invalid_argument("DatasetConfig: view distances must satisfy 0 <= view_min_distance < view_max_distance < inf");
  if (!(sigma_min_speed >= 0.0) || !std::isfinite(sigma_min_speed))
    throw std::invalid_argument("DatasetConfig: sigma_min_speed must be finite and >= 0");
  if (rollover_stability_angle && !(*rollover_stability_angle > 0 && *rollover_stability_angle < M_PI / 2))
    throw std::invalid_argument("DatasetConfig: rollover_stability_angle must lie in (0, pi/2) rad");
  if (view_tries < 1) throw std::invalid_argument("DatasetConfig: view_tries must be ≥ 1");
  slip.validate();
  requirePositive(reference_max_age, "DatasetConfig: reference_max_age [s]");
  features.validate(resolution);
}

DatasetBuilder::DatasetBuilder(const DatasetConfig& config, int first_trajectory)
    : config_(config), first_trajectory_(first_trajectory), map_([&] {
  config.validate();
  if (first_trajectory < 0) throw std::invalid_argument("DatasetBuilder: first_trajectory must be >= 0");
  GlobalMapConfig m;
  m.voxel_size = config.voxel_size;
  return m;
}()) {
  data_.patch_cells = static_cast<int>(std::lround(config_.patch_size / config_.resolution));
}

void DatasetBuilder::beginTrajectory(const std::string& name, Semantics semantics) {
  if (open_) endTrajectory();
  data_.trajectory_names.push_back(name);
  data_.trajectory_semantics.push_back(semantics);
  drives_.emplace_back();
  map_.clear();
  odom_.clear();
  imu_.clear();
  reference_.clear();
  clouds_.clear();
  open_ = true;
}

void DatasetBuilder::addCloud(const SemanticCloud& cloud, const Eigen::Isometry3d& odom_from_cloud, double stamp) {
  if (config_.patch_view == PatchView::kGlobalMap) {
    if (!open_) beginTrajectory("drive" + std::to_string(first_trajectory_ + trajectoryCount()));
    data_.counts.clouds++;
    data_.counts.cloud_points += map_.insert(cloud, odom_from_cloud);
    return;
  }
  if (!std::isfinite(stamp)) {
    throw std::invalid_argument("DatasetBuilder::addCloud: patch view 'frame' needs each cloud's stamp, got " +
                                std::to_string(stamp));
  }
  if (!open_) beginTrajectory("drive" + std::to_string(first_trajectory_ + trajectoryCount()));
  data_.counts.clouds++;
  CloudInOdom f{stamp, {}};
  f.points.reserve(cloud.size());
  const Eigen::Isometry3f T = odom_from_cloud.cast<float>();
  for (auto p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    p.getVector3fMap() = T * p.getVector3fMap();
    f.points.push_back(p);
  }
  data_.counts.cloud_points += f.points.size();
  clouds_.push_back(std::move(f));
}

void DatasetBuilder::addOdometry(const OdometrySample& s) {
  if (!open_) beginTrajectory("drive" + std::to_string(first_trajectory_ + trajectoryCount()));
  if (!odom_.empty() && !(s.t > odom_.back().t)) {
    data_.counts.out_of_order++;
    return;
  }
  data_.counts.odometry++;
  odom_.push_back(s);
}

void DatasetBuilder::addImu(const ImuSample& s) {
  if (!open_) beginTrajectory("drive" + std::to_string(first_trajectory_ + trajectoryCount()));
  if (!imu_.empty() && !(s.t > imu_.back().t)) {
    data_.counts.out_of_order++;
    return;
  }
  data_.counts.imu++;
  imu_.push_back(s);
}

void DatasetBuilder::addReferenceSpeed(double t, double speed) {
  if (!open_) beginTrajectory("drive" + std::to_string(first_trajectory_ + trajectoryCount()));
  if (!reference_.empty() && !(t > reference_.back().first)) {
    data_.counts.out_of_order++;
    return;
  }
  data_.counts.reference_speeds++;
  reference_.emplace_back(t, speed);
}

// Cuts the patches of one drive's samples, from the global map or from one earlier cloud
// (PatchView); the grid, extractor and buffers are reused from sample to sample.
class DatasetBuilder::DriveSampler {
 public:
  DriveSampler(DatasetBuilder& builder, int trajectory)
      : b_(builder), geometry_(patchGridGeometry(builder.config_)), layout_(geometry_, patchGridPatches(builder.config_)),
        centre_(layout_.size() / 2), floats_(layout_.patchFloats()),
        plane_(static_cast<std::size_t>(layout_.patchCells()) * layout_.patchCells()),
        reach_((0.5 * geometry_.size_x) * std::sqrt(2.0) + builder.config_.voxel_size),
        extractor_(geometry_, builder.config_.features), grid_(geometry_),
        rng_(builder.config_.view_seed * 0x9E3779B97F4A7C15ull +
             static_cast<std::uint64_t>(builder.first_trajectory_ + trajectory)) {
    if (b_.config_.patch_view == PatchView::kFrame) levelCloudPoses();
  }

  // The patch of the sample at the robot's odometry `o`, time t; false (and counted) when none is
  // known enough. `view_distance`: kFrame: the robot's distance from the patch in the view.
  bool cutPatch(const OdometrySample& o, double t, double& view_distance) {
    view_distance = 0.0;
    if (b_.config_.patch_view == PatchView::kGlobalMap) return cutFromGlobalMap(o);
    return cutFromEarlierCloud(o.pose.translation(), t, view_distance);
  }
  const float* centrePatch() const { return patches_.data() + centre_ * floats_; }
  std::size_t patchFloats() const { return floats_; }

 private:
  // kFrame: the clouds in time order, each with its levelled robot pose (the frame the costmap
  // would see it in).
  void levelCloudPoses() {
    std::vector<CloudInOdom>& clouds = b_.clouds_;
    std::sort(clouds.begin(), clouds.end(), [](const CloudInOdom& a, const CloudInOdom& b) { return a.t < b.t; });
    std::size_t hint = 0;
    for (const CloudInOdom& c : clouds) cloud_poses_.push_back(levelledPose(nearestOdometry(b_.odom_, c.t, hint).pose));
  }

  // The centre patch of the grid over `points` moved into a frame whose origin is the patch centre
  // (`view_from_odom`, then `shift` without turning; points beyond `reach_` skipped); its known share.
  double cut(const SemanticCloud& points, const Eigen::Isometry3f& view_from_odom, const Eigen::Vector3f& shift) {
    const float r = static_cast<float>(reach_);
    local_.clear();
    for (auto p : points) {
      const Eigen::Vector3f v = view_from_odom * p.getVector3fMap() - shift;
      if (std::abs(v.x()) > r || std::abs(v.y()) > r) continue;
      p.getVector3fMap() = v;
      local_.push_back(p);
    }
    extractor_.compute(local_, grid_);
    extractPatches(grid_, layout_, patches_);
    const float* patch = centrePatch();
    double valid = 0.0;
    for (std::size_t i = 0; i < plane_; ++i) valid += patch[static_cast<int>(PatchChannel::kValid) * plane_ + i];
    return valid / static_cast<double>(plane_);
  }

  bool cutFromGlobalMap(const OdometrySample& o) {
    const Eigen::Vector3d c = o.pose.translation();
    const SemanticCloud box =
        b_.map_.queryBox(c - Eigen::Vector3d(reach_, reach_, 20.0), c + Eigen::Vector3d(reach_, reach_, 20.0));
    const bool found = cut(box, levelledPose(o.pose).inverse().cast<float>(), Eigen::Vector3f::Zero()) >=
                       b_.config_.min_patch_valid;
    if (!found) b_.data_.counts.dropped_sparse_patch++;
    return found;
  }

  // A seeded random choice among the clouds taken before time t from within the distance range of
  // the robot's position c: the first whose patch is known enough wins (up to view_tries).
  bool cutFromEarlierCloud(const Eigen::Vector3d& c, double t, double& view_distance) {
    const DatasetConfig& config = b_.config_;
    candidates_.clear();  // cloud, its distance
    for (std::size_t k = 0; k < b_.clouds_.size() && b_.clouds_[k].t <= t + 1e-9; ++k) {
      const double d = (cloud_poses_[k].translation() - c).head<2>().norm();
      if (d >= config.view_min_distance && d <= config.view_max_distance) candidates_.push_back({k, d});
    }
    if (candidates_.empty()) {
      b_.data_.counts.dropped_no_view++;
      return false;
    }
    std::shuffle(candidates_.begin(), candidates_.end(), rng_);
    const std::size_t tries = std::min<std::size_t>(candidates_.size(), static_cast<std::size_t>(config.view_tries));
    for (std::size_t n = 0; n < tries; ++n) {
      const auto [k, d] = candidates_[n];
      // Into the cloud's levelled robot frame, then shifted (not turned) so the patch centre is the origin.
      const Eigen::Isometry3f view_from_odom = cloud_poses_[k].inverse().cast<float>();
      const Eigen::Vector3f q = view_from_odom * c.cast<float>();
      if (cut(b_.clouds_[k].points, view_from_odom, Eigen::Vector3f(q.x(), q.y(), 0.0f)) >= config.min_patch_valid) {
        view_distance = d;
        return true;
      }
    }
    b_.data_.counts.dropped_sparse_patch++;
    return false;
  }

  DatasetBuilder& b_;
  const GridGeometry geometry_;
  const PatchLayout layout_;
  const std::size_t centre_, floats_, plane_;  // the middle patch; floats of a patch, cells of a plane
  const double reach_;                          // points farther from the patch centre (x or y) are skipped
  GridFeatureExtractor extractor_;
  LocalGrid grid_;
  std::vector<float> patches_;
  SemanticCloud local_;
  std::vector<Eigen::Isometry3d> cloud_poses_;  // kFrame: levelled robot pose of each of b_.clouds_
  std::mt19937_64 rng_;
  std::vector<std::pair<std::size_t, double>> candidates_;
};

void DatasetBuilder::endTrajectory() {
  if (!open_) return;
  open_ = false;
  const int traj = static_cast<int>(drives_.size()) - 1;
  Drive& drive = drives_.back();
  drive.imu = imu_;
  for (const auto& o : odom_) drive.motion.push_back(motionOf(o));
  slipSeries(drive);
  if (odom_.empty()) {
    clouds_.clear();
    return;
  }
  DriveSampler sampler(*this, traj);
  const double t0 = odom_.front().t;
  std::size_t hint = 0;
  for (double t = t0; t <= odom_.back().t + 1e-9; t += config_.sample_period) {
    const OdometrySample& o = nearestOdometry(odom_, t, hint);
    double view_distance = 0.0;
    if (!sampler.cutPatch(o, t, view_distance)) continue;
    OdometrySample driven = o;
    driven.v = drivenSpeed(drive, o);
    appendSample(sampler.centrePatch(), sampler.patchFloats(), driven, t, t0, traj, view_distance);
  }
  clouds_.clear();
  clouds_.shrink_to_fit();
}

// The open drive's ground and reference speeds at its odometry's times: the reference is the
// latest at or before each time, none (NaN) when there is none or it is older than reference_max_age.
void DatasetBuilder::slipSeries(Drive& drive) const {
  if (reference_.empty()) return;
  std::size_t r = 0;
  for (const OdometrySample& o : odom_) {
    while (r + 1 < reference_.size() && reference_[r + 1].first <= o.t) ++r;
    const bool fresh = reference_[r].first <= o.t && o.t - reference_[r].first <= config_.reference_max_age;
    drive.odom_t.push_back(o.t);
    drive.ground_speed.push_back(std::isnan(o.forward_speed) ? o.v : o.forward_speed);
    drive.reference_speed.push_back(fresh ? reference_[r].second : std::numeric_limits<double>::quiet_NaN());
  }
}

// The speed the sample is conditioned on: |reference| where the drive has a fresh one at the odometry
// sample (the speed the robot was driven at), else the odometry's own v (DatasetConfig::velocity_from_reference).
double DatasetBuilder::drivenSpeed(const Drive& drive, const OdometrySample& o) const {
  if (!config_.velocity_from_reference || drive.odom_t.empty()) return o.v;
  const auto it = std::lower_bound(drive.odom_t.begin(), drive.odom_t.end(), o.t);
  if (it == drive.odom_t.end() || *it != o.t) return o.v;
  const double reference = drive.reference_speed[std::size_t(it - drive.odom_t.begin())];
  return std::isfinite(reference) ? std::abs(reference) : o.v;
}

void DatasetBuilder::appendSample(const float* patch, std::size_t floats, const OdometrySample& o, double t, double t0,
                                  int traj, double view_distance) {
  data_.patches.insert(data_.patches.end(), patch, patch + floats);
  data_.velocity.push_back(static_cast<float>(o.v));
  data_.velocity.push_back(static_cast<float>(o.omega));
  data_.trajectory.push_back(traj);
  data_.time.push_back(static_cast<float>(t - t0));
  data_.view_distance.push_back(static_cast<float>(view_distance));
  pending_.push_back({static_cast<float>(t - t0), t, traj});
}

namespace {

void addCounts(DatasetCounts& a, const DatasetCounts& b) {
  a.clouds += b.clouds;
  a.cloud_points += b.cloud_points;
  a.odometry += b.odometry;
  a.imu += b.imu;
  a.samples += b.samples;
  a.dropped_no_label += b.dropped_no_label;
  a.dropped_no_hdif += b.dropped_no_hdif;
  a.dropped_sparse_patch += b.dropped_sparse_patch;
  a.dropped_no_view += b.dropped_no_view;
  a.out_of_order += b.out_of_order;
  a.steady_imu += b.steady_imu;
  a.driving_imu += b.driving_imu;
  a.imu_without_orientation += b.imu_without_orientation;
  a.dropped_balance += b.dropped_balance;
  a.reference_speeds += b.reference_speeds;
  a.labels_with_slip += b.labels_with_slip;
  a.labels_lowered_by_traction += b.labels_lowered_by_traction;
}

template <typename T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

void DatasetBuilder::appendDrives(DatasetBuilder&& other) {
  endTrajectory();
  other.endTrajectory();
  const int offset = trajectoryCount();
  if (other.first_trajectory_ != first_trajectory_ + offset) {
    throw std::invalid_argument("DatasetBuilder::appendDrives: the drives were built to start at trajectory " +
                                std::to_string(other.first_trajectory_) + ", but here they would start at " +
                                std::to_string(first_trajectory_ + offset) +
                                " (their views would differ from those of one builder)");
  }
  if (other.data_.patch_cells != data_.patch_cells)
    throw std::invalid_argument("DatasetBuilder::appendDrives: the builders' patch sizes differ");
  append(data_.patches, other.data_.patches);
  append(data_.velocity, other.data_.velocity);
  append(data_.time, other.data_.time);
  append(data_.view_distance, other.data_.view_distance);
  append(data_.trajectory_names, other.data_.trajectory_names);
  append(data_.trajectory_semantics, other.data_.trajectory_semantics);
  for (std::int32_t t : other.data_.trajectory) data_.trajectory.push_back(t + offset);
  for (Pending p : other.pending_) {
    p.trajectory += offset;
    pending_.push_back(p);
  }
  for (Drive& d : other.drives_) drives_.push_back(std::move(d));
  addCounts(data_.counts, other.data_.counts);
  other.drives_.clear();
  other.pending_.clear();
  other.data_ = Dataset{};
}

Dataset DatasetBuilder::finish() {
  if (open_) endTrajectory();
  calibrateRisk();
  // Labels per sample; samples without them are dropped (and counted).
  std::vector<DriveRisk> risk;
  for (std::size_t d = 0; d < drives_.size(); ++d) {
    risk.push_back(driveRisk(drives_[d].imu, data_.calibration, config_, data_.counts.imu_without_orientation));
    requireBandBelowNyquist(config_.bandpower, risk[d].rate, data_.trajectory_names[d]);
  }
  Dataset out;
  out.patch_cells = data_.patch_cells;
  out.trajectory_names = data_.trajectory_names;
  out.trajectory_semantics = data_.trajectory_semantics;
  for (const DriveRisk& r : risk) out.imu_rate.push_back(r.rate);
  out.calibration = data_.calibration;
  out.counts = data_.counts;
  std::vector<double> bandpowers;
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    const Pending& p = pending_[i];
    const double label = riskLabel(risk[p.trajectory], p.t_abs, config_);
    if (std::isnan(label)) {
      out.counts.dropped_no_label++;
      continue;
    }
    const double bandpower = hdifBandpower(risk[p.trajectory], drives_[p.trajectory].imu, p.t_abs, config_);
    if (std::isnan(bandpower)) {
      out.counts.dropped_no_hdif++;
      continue;
    }
    const Drive& drive = drives_[p.trajectory];
    const double slip = drive.odom_t.empty() ? NAN
                                             : settledSlipAt(drive.odom_t, drive.ground_speed, drive.reference_speed,
                                                             p.t_abs, config_.slip);
    const double with_traction = withTraction(label, slip);
    if (!std::isnan(slip)) out.counts.labels_with_slip++;
    if (with_traction < label) out.counts.labels_lowered_by_traction++;
    appendLabelledSample(i, config_.traction ? with_traction : label, bandpower, slip, out);
    bandpowers.push_back(bandpower);
  }
  out.counts.samples = out.size();
  if (!bandpowers.empty()) {
    out.hdif_normalization = config_.fixed_hdif_normalization ? *config_.fixed_hdif_normalization
                                                              : HdifNormalization::fit(bandpowers);
    for (double b : bandpowers) out.hdif_cost.push_back(static_cast<float>(out.hdif_normalization.cost(b)));
  }
  appendSequences(out, config_.sequence_length, config_.sample_period);
  return out;
}

void DatasetBuilder::calibrateRisk() {
  // μ from the IMU samples on level steady motion, σ from all steady driving at cruise speed (any
  // tilt), every drive.
  std::vector<double> level_az, driving_az, driving_up;
  SteadyMotionCriteria any_tilt = config_.steady;
  any_tilt.max_tilt = std::numeric_limits<double>::infinity();
  any_tilt.min_speed = std::max(any_tilt.min_speed, config_.sigma_min_speed);
  for (const Drive& d : drives_) {
    if (d.motion.empty()) continue;
    collectSteadyImu(d.imu, d.motion, steadyMotionMask(d.motion, config_.steady), steadyMotionMask(d.motion, any_tilt),
                     level_az, driving_az, driving_up);
  }
  data_.counts.steady_imu = level_az.size();
  data_.counts.driving_imu = driving_az.size();
  if (config_.fixed_calibration) {
    data_.calibration = *config_.fixed_calibration;
  } else if (level_az.size() < 2) {
    throw std::invalid_argument(
        "DatasetBuilder: found no steady motion to calibrate the IMU on (straight, constant speed ≥ " +
        std::to_string(config_.steady.min_speed) + " m/s for " + std::to_string(config_.steady.window) +
        " s on level ground); record such a segment in at least one drive");
  } else {
    data_.calibration = calibrateRiskOnDriving(level_az, driving_az, driving_up);
  }
}

void DatasetBuilder::appendLabelledSample(std::size_t i, double label, double bandpower, double slip,
                                          Dataset& out) const {
  const std::size_t floats = data_.patches.size() / std::max<std::size_t>(1, pending_.size());
  out.patches.insert(out.patches.end(), data_.patches.begin() + i * floats, data_.patches.begin() + (i + 1) * floats);
  out.velocity.push_back(data_.velocity[2 * i]);
  out.velocity.push_back(data_.velocity[2 * i + 1]);
  out.label.push_back(static_cast<float>(label));
  out.slip.push_back(static_cast<float>(slip));
  out.hdif_bandpower.push_back(static_cast<float>(bandpower));
  out.trajectory.push_back(pending_[i].trajectory);
  out.time.push_back(pending_[i].t);
  out.view_distance.push_back(data_.view_distance[i]);
}

namespace {

void checkBalanceRules(const std::vector<BalanceRule>& rules) {
  for (const BalanceRule& r : rules) {
    if (r.pattern.empty()) throw std::invalid_argument("balanceDataset: empty drive-name pattern");
    if (!(r.low_per_high > 0.0) || !std::isfinite(r.low_per_high)) {
      throw std::invalid_argument("balanceDataset: ratio for '" + r.pattern + "' must be > 0, got " +
                                  std::to_string(r.low_per_high));
    }
  }
}

// Which rule each drive falls under (-1: none; the first matching rule), counted in `reports`.
std::vector<int> ruleOfEachDrive(const Dataset& data, const std::vector<BalanceRule>& rules,
                                 std::vector<BalanceReport>& reports) {
  std::vector<int> rule_of(data.trajectory_names.size(), -1);
  for (std::size_t d = 0; d < data.trajectory_names.size(); ++d) {
    for (std::size_t k = 0; k < rules.size() && rule_of[d] < 0; ++k) {
      if (data.trajectory_names[d].find(rules[k].pattern) != std::string::npos) {
        rule_of[d] = int(k);
        reports[k].drives++;
      }
    }
  }
  return rule_of;
}

// Every sequence must be T consecutive samples of one drive.
void checkSequences(const Dataset& data, int sequence_length) {
  if (sequence_length < 1 || data.sequences.size() % std::size_t(sequence_length) != 0) {
    throw std::invalid_argument("balanceDataset: sequence length " + std::to_string(sequence_length) +
                                " does not divide the " + std::to_string(data.sequences.size()) + " sequence indices");
  }
  const std::size_t T = std::size_t(sequence_length), M = data.sequences.size() / T;
  for (std::size_t m = 0; m < M; ++m) {
    for (std::size_t t = 1; t < T; ++t) {
      const std::int32_t a = data.sequences[m * T + t - 1], b = data.sequences[m * T + t];
      if (a < 0 || b != a + 1 || std::size_t(b) >= data.size() ||
          data.trajectory[std::size_t(a)] != data.trajectory[std::size_t(b)]) {
        throw std::invalid_argument("balanceDataset: sequence length " + std::to_string(sequence_length) +
                                    " does not match the data set's sequences (sequence " + std::to_string(m) +
                                    " is not consecutive samples of one drive)");
      }
    }
  }
}

// Which of the M sequences of T samples stay: per rule every high-cost one and the first
// low_per_high · high of its low-cost ones in a seeded random order.
std::vector<bool> keptSequences(const Dataset& data, const std::vector<BalanceRule>& rules, const std::vector<int>& rule_of,
                                double high_below, std::size_t T, std::uint64_t seed,
                                std::vector<BalanceReport>& reports) {
  const std::size_t M = data.sequences.size() / T;
  std::vector<std::vector<std::size_t>> low(rules.size());
  std::vector<bool> keep(M, true);
  for (std::size_t m = 0; m < M; ++m) {
    const std::int32_t last = data.sequences[m * T + T - 1];
    const int k = rule_of[std::size_t(data.trajectory[std::size_t(last)])];
    if (k < 0) continue;
    if (data.label[std::size_t(last)] < high_below) {
      reports[std::size_t(k)].high++;
    } else {
      low[std::size_t(k)].push_back(m);
      reports[std::size_t(k)].low_before++;
    }
  }
  std::mt19937_64 rng(seed);
  for (std::size_t k = 0; k < rules.size(); ++k) {
    std::shuffle(low[k].begin(), low[k].end(), rng);
    const auto quota = std::size_t(std::floor(rules[k].low_per_high * double(reports[k].high) + 1e-9));
    reports[k].low_kept = std::min(quota, low[k].size());
    for (std::size_t i = reports[k].low_kept; i < low[k].size(); ++i) keep[low[k][i]] = false;
  }
  return keep;
}

// The samples the kept sequences use, in their order, and the kept sequences renumbered.
Dataset keepSequences(const Dataset& data, const std::vector<bool>& keep, std::size_t T) {
  const std::size_t M = keep.size();
  std::vector<std::int32_t> new_index(data.size(), -1);
  for (std::size_t m = 0; m < M; ++m)
    if (keep[m])
      for (std::size_t t = 0; t < T; ++t) new_index[std::size_t(data.sequences[m * T + t])] = 0;
  Dataset out;
  out.patch_cells = data.patch_cells;
  out.trajectory_names = data.trajectory_names;
  out.trajectory_semantics = data.trajectory_semantics;
  out.segmenter = data.segmenter;
  out.calibration = data.calibration;
  out.hdif_normalization = data.hdif_normalization;
  out.counts = data.counts;
  const std::size_t floats = data.size() ? data.patches.size() / data.size() : 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (new_index[i] < 0) continue;
    new_index[i] = std::int32_t(out.label.size());
    out.patches.insert(out.patches.end(), data.patches.begin() + i * floats, data.patches.begin() + (i + 1) * floats);
    out.velocity.insert(out.velocity.end(), data.velocity.begin() + 2 * i, data.velocity.begin() + 2 * i + 2);
    out.label.push_back(data.label[i]);
    out.hdif_bandpower.push_back(data.hdif_bandpower[i]);
    out.hdif_cost.push_back(data.hdif_cost[i]);
    out.trajectory.push_back(data.trajectory[i]);
    out.time.push_back(data.time[i]);
    out.view_distance.push_back(i < data.view_distance.size() ? data.view_distance[i] : 0.0f);
    out.slip.push_back(i < data.slip.size() ? data.slip[i] : NAN);
  }
  for (std::size_t m = 0; m < M; ++m)
    if (keep[m])
      for (std::size_t t = 0; t < T; ++t) out.sequences.push_back(new_index[std::size_t(data.sequences[m * T + t])]);
  return out;
}

}  // namespace

std::vector<BalanceRule> parseBalanceRules(const std::string& text) {
  std::vector<BalanceRule> rules;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw std::invalid_argument("--balance: '" + item + "' is not PATTERN=RATIO");
    const std::string number = item.substr(eq + 1);
    char* used = nullptr;
    const double ratio = std::strtod(number.c_str(), &used);
    if (*used != '\0') throw std::invalid_argument("--balance: '" + item + "': the ratio '" + number + "' is not a number");
    rules.push_back({item.substr(0, eq), ratio});
    start = end + 1;
  }
  return rules;
}

std::vector<BalanceReport> balanceDataset(Dataset& data, const std::vector<BalanceRule>& rules, double high_below,
                                          int sequence_length, std::uint64_t seed) {
  checkBalanceRules(rules);
  std::vector<BalanceReport> reports(rules.size());
  for (std::size_t k = 0; k < rules.size(); ++k) reports[k].pattern = rules[k].pattern;
  const std::vector<int> rule_of = ruleOfEachDrive(data, rules, reports);
  checkSequences(data, sequence_length);
  const std::size_t T = std::size_t(sequence_length);
  const std::vector<bool> keep = keptSequences(data, rules, rule_of, high_below, T, seed, reports);
  Dataset out = keepSequences(data, keep, T);
  out.counts.dropped_balance = data.counts.dropped_balance + (data.size() - out.size());
  out.counts.samples = out.size();
  data = std::move(out);
  return reports;
}

}  // namespace trav_costmap
