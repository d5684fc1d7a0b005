// Training data from drives (paper "Costmap Prediction" and "Training Data"; launch_docs/method.md §3–§7).
//
// Per drive (one trajectory): odometry is sampled every sample_period; at each sample the 1 m × 1 m
// patch of ground under the robot is cut from the drive's clouds and turned into the network's
// channels exactly as the costmap predictor does (grid features over a window with a margin, so
// border cells have full normal windows, then the centre patch). Where the patch comes from is
// `patch_view`:
//  - kFrame (default): from ONE earlier frame, taken while the robot was `view_min_distance` to
//    `view_max_distance` away, in that frame's levelled robot frame (patch axes along the heading of
//    then). That is how the costmap sees a cell at prediction time: in a single frame, from a
//    distance, sparse and partly occluded. A seeded random choice among the frames in range; the
//    first whose patch is at least min_patch_valid known wins (up to view_tries), else the sample is
//    dropped and counted. Needs each cloud's stamp. Keeps the open drive's clouds in memory until
//    endTrajectory: 400 clouds of about 56,000 points at 32 bytes, 0.7 GB, for one of our 40 s drives.
//  - kGlobalMap: from the voxel map of every frame of the drive (dense, aligned with the heading at
//    the sample); what the weights up to commit 866a0ef were trained on (launch_docs/labels.md says why
//    kFrame is the default).
// The sample carries (v, ω) and both labels:
//  - ours: the mean risk level α of the IMU samples in the label_window (25 ms: five at the
//    simulator's 200 Hz) around the sample's time (labelWindowSamples), tilt-compensated
//    with the IMU's orientation; μ is the median a_z on level steady motion (SteadyMotionCriteria:
//    straight, constant speed, level, judged from odometry) and σ the RMS of the tilt-compensated
//    residual over all steady driving (the same criteria without the level one), every drive
//    together (calibrateRiskOnDriving; launch_docs/labels.md says why);
//    and capped by the traction margin clip(1 − slip, 0, 1) where the drive has a reference speed
//    (commanded or wheel speed; slip = 1 − ground speed / reference over 0.5 s, the reference
//    settled; launch_docs/labels.md, "Traction");
//  - HDIF: the 1–30 Hz band power of a_z over the 1 s window centred on the sample, min–max
//    normalised over the data set.
// Sequences: for every sample with T − 1 predecessors in the same drive, the indices of those T
// consecutive samples, so a trainer runs the CNN once per sample and shares it across sequences.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "trav_costmap/core/global_map.hpp"
#include "trav_costmap/core/grid_features.hpp"
#include "trav_costmap/core/labels.hpp"
#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/dataset/semantics.hpp"

namespace trav_costmap {

/// Where a sample's patch is cut from (see the file comment).
enum class PatchView { kFrame, kGlobalMap };

/// "frame" / "map"; @throw std::invalid_argument naming the accepted values.
PatchView parsePatchView(const std::string& name);
std::string patchViewName(PatchView view);

struct DatasetConfig {
  double sample_period = 0.1;      ///< odometry sampling [s]
  int sequence_length = 5;         ///< T
  double patch_size = 1.0;         ///< [m]
  double resolution = 0.1;         ///< [m]
  GridFeatureConfig features;      ///< normal window, max height (robot frame)
  double voxel_size = 0.05;        ///< global map voxel [m]
  /// [s] span of the IMU samples averaged into one risk label: 25 ms is five samples at the
  /// simulator's 200 Hz, what the shipped weights were trained on (the paper's five at 100 Hz are
  /// 50 ms); at another rate the span, not the count, stays (labelWindowSamples).
  double label_window = 0.025;
  double imu_max_gap = 0.05;       ///< [s] a sample farther than this from any IMU sample has no label
  double hdif_window = 1.0;        ///< [s]
  BandpowerConfig bandpower;
  SteadyMotionCriteria steady;
  /// σ comes from steady driving at this speed or faster [m/s]: the ride at cruise speed is the scale
  /// (launch_docs/labels.md), so that slower driving over the same ground reads smoother and faster rougher.
  double sigma_min_speed = 0.8;
  double min_patch_valid = 0.5;    ///< samples whose patch has fewer known cells (fraction) are dropped
  PatchView patch_view = PatchView::kFrame;
  double view_min_distance = 0.5;  ///< [m] kFrame: nearest robot position (horizontal) a view is taken from
  double view_max_distance = 7.0;  ///< [m] kFrame: farthest (a 10 m local grid reaches 7.1 m at its corners)
  int view_tries = 8;              ///< kFrame: frames tried per sample before it is dropped
  std::uint64_t view_seed = 1;     ///< kFrame: the random choice of frames (deterministic per seed)
  /// Validation and test splits must be labelled like the training split: when set, these replace
  /// the calibration and the HDIF normalisation fitted on this data.
  std::optional<RiskCalibration> fixed_calibration;
  std::optional<HdifNormalization> fixed_hdif_normalization;
  /// Side-slope / rollover risk (core/rollover_risk.hpp): when set, the vehicle's static stability
  /// angle [rad], and every IMU sample's α becomes min(α, rollover margin of its tilt).
  std::optional<double> rollover_stability_angle;
  /// Traction (launch_docs/labels.md, "Traction"): a drive given reference speeds (addReferenceSpeed)
  /// has each label lowered to its traction margin, min(label, clip(1 − slip, 0, 1)), the slip taken
  /// as `slip` says. false: the label without it (the slip is still recorded per sample).
  bool traction = true;
  SlipConfig slip;
  /// [s] a reference speed older than this at an odometry sample is none (a gap, or a command
  /// topic that stopped): no slip there.
  double reference_max_age = 0.5;
  /// The velocity a sample is conditioned on: true: |reference speed| where the drive has one (the
  /// speed the robot was driven at), the odometry's v elsewhere; false: always the odometry's.
  /// With the traction term the measured speed would give the label away: a stalled robot's ground
  /// speed is about 0, so a network conditioned on it learns "slow means costly", while at run time
  /// the question is what a drive at the planned speed would meet (launch_docs/labels.md, "Traction").
  bool velocity_from_reference = true;

  /// @throw std::invalid_argument naming the parameter.
  void validate() const;
};

struct OdometrySample {
  double t;                   ///< [s]
  Eigen::Isometry3d pose;     ///< odom ← base_link
  double v;                   ///< ‖(v_x, v_y)‖ [m/s]
  double omega;               ///< yaw rate [rad/s]
  /// Signed speed along the heading (the base frame's x) [m/s], for the slip; NaN: taken as v.
  double forward_speed = std::numeric_limits<double>::quiet_NaN();
};

struct ImuSample {
  double t;         ///< [s]
  double a_z;       ///< specific force along body z [m/s²]
  double up = 1.0;  ///< up component of the body z axis (cos of the tilt) from the IMU's orientation; 1 if unknown
  bool has_orientation = true;  ///< false: the IMU gave no orientation, `up` is the level default
};

/// Why samples were not used, for the summary (nothing is dropped without a count).
struct DatasetCounts {
  std::size_t clouds = 0, cloud_points = 0, odometry = 0, imu = 0;
  std::size_t samples = 0;                   ///< kept
  std::size_t dropped_no_label = 0;          ///< no IMU sample near (a gap)
  std::size_t dropped_no_hdif = 0;           ///< not a full 1 s of IMU around it
  std::size_t dropped_sparse_patch = 0;      ///< too few known cells under the robot
  std::size_t dropped_no_view = 0;           ///< kFrame: no earlier frame in the distance range
  std::size_t out_of_order = 0;              ///< odometry or IMU samples older than their predecessor (skipped)
  std::size_t steady_imu = 0;                ///< IMU samples on level steady motion (μ)
  std::size_t driving_imu = 0;               ///< IMU samples of steady driving, any tilt (σ)
  std::size_t imu_without_orientation = 0;   ///< labelled as if level (no tilt compensation)
  std::size_t dropped_balance = 0;           ///< samples no kept sequence uses after balancing
  std::size_t reference_speeds = 0;          ///< reference speed samples (addReferenceSpeed)
  std::size_t labels_with_slip = 0;          ///< labelled samples (before balancing) whose slip could be taken
  std::size_t labels_lowered_by_traction = 0;  ///< of those, labels the traction margin lowers (counted with --no-traction too)
};

/// The data set, in memory; `writeDataset` (dataset_io.hpp) stores it.
struct Dataset {
  int patch_cells = 10;
  std::vector<float> patches;               ///< N × 7 × P × P (PatchChannel order)
  std::vector<float> velocity;              ///< N × 2: v [m/s] (the reference speed where known), ω [rad/s]
  std::vector<float> label;                 ///< N: ours: mean α, capped by the traction margin
  std::vector<float> slip;                  ///< N: slip at the sample (NaN: no reference there)
  std::vector<float> hdif_bandpower;        ///< N: raw band power [(m/s²)²]
  std::vector<float> hdif_cost;             ///< N: min–max normalised, clipped (HDIF's label is 1 − this)
  std::vector<std::int32_t> trajectory;     ///< N: drive index
  std::vector<float> time;                  ///< N: seconds since the drive's first odometry sample
  std::vector<float> view_distance;         ///< N: kFrame: robot's distance from the patch in its view [m]; 0 for kGlobalMap
  std::vector<std::int32_t> sequences;      ///< M × T sample indices
  std::vector<std::string> trajectory_names;
  std::vector<Semantics> trajectory_semantics;  ///< per drive: where its patches' classes come from (semantics.hpp)
  std::string segmenter;                    ///< the segmenter's weights file of the kSegmenter drives ("" without)
  std::vector<double> imu_rate;             ///< per drive: IMU rate [Hz] (1 / median interval), 0 without IMU
  RiskCalibration calibration;
  HdifNormalization hdif_normalization;
  DatasetCounts counts;
  std::size_t size() const { return label.size(); }
};

/// Per-scene balance of the data set (the paper's "ratio of low to high cost frames"): for the
/// drives whose name contains `pattern`, every high-cost sequence is kept and a seeded random subset
/// of the low-cost ones, so that low:high ≤ `low_per_high`. A sequence's cost is that of its last
/// sample (the one the network predicts); high cost = label below `high_below`.
struct BalanceRule {
  std::string pattern;
  double low_per_high = 1.0;
};

/// What balancing did to one rule's drives.
struct BalanceReport {
  std::string pattern;
  std::size_t drives = 0, high = 0, low_before = 0, low_kept = 0;
};

/// Rules as trav_dataset --balance takes them: comma-separated PATTERN=RATIO items, e.g.
/// "hill=2,forest=5"; empty text is no rule. The ratios are checked by balanceDataset.
/// @throw std::invalid_argument naming --balance and the item that is not PATTERN=RATIO or whose
///        ratio has trailing text; std::stod's own for a ratio that does not start with a number.
std::vector<BalanceRule> parseBalanceRules(const std::string& text);

/// Applies the rules (the first matching rule wins; drives no rule matches are left as they are) and
/// drops the samples no kept sequence uses (counted in counts.dropped_balance). `sequence_length` is
/// the T the sequences were built with. Deterministic for a seed.
/// @throw std::invalid_argument for an empty pattern, a ratio that is not > 0, or a T that does not
/// match the sequences.
std::vector<BalanceReport> balanceDataset(Dataset& data, const std::vector<BalanceRule>& rules, double high_below,
                                          int sequence_length, std::uint64_t seed = 1);

class DatasetBuilder {
 public:
  /// `first_trajectory`: the index this builder's first drive will have in the data set it is
  /// appended to (appendDrives). It seeds that drive's choice of views, so drives built in
  /// separate builders (in parallel) and appended in order give the data set of one builder.
  /// @throw std::invalid_argument for an invalid config or a negative first_trajectory.
  explicit DatasetBuilder(const DatasetConfig& config = {}, int first_trajectory = 0);

  /// Starts a new drive (its own global map and time base). `semantics`: where the classes of the
  /// clouds it is given come from, recorded per drive (Dataset::trajectory_semantics); a drive begun
  /// by addCloud/addOdometry/addImu without this call has kTruth.
  void beginTrajectory(const std::string& name, Semantics semantics = Semantics::kTruth);
  /// A cloud with the pose of its frame in odom (points in the cloud's own frame) and its stamp [s],
  /// on the odometry's clock. kFrame needs the stamp (the robot's pose then, from odometry, is the
  /// view's frame): @throw std::invalid_argument for a non-finite stamp under kFrame.
  void addCloud(const SemanticCloud& cloud, const Eigen::Isometry3d& odom_from_cloud,
                double stamp = std::numeric_limits<double>::quiet_NaN());
  void addOdometry(const OdometrySample& sample);
  void addImu(const ImuSample& sample);
  /// The reference the ground speed is compared with for the slip: the commanded speed (/cmd_vel)
  /// or the wheels' surface speed (wheel odometry), signed, at time t [s] on the odometry's clock.
  /// Out-of-order samples are skipped and counted; a drive without any has no traction term.
  void addReferenceSpeed(double t, double speed);
  /// Cuts the drive's samples (patches, velocities, raw IMU windows). Called by beginTrajectory and
  /// finish for the open drive.
  void endTrajectory();

  /// Moves `other`'s drives (its open one closed first) after this builder's (whose open drive is
  /// closed too), as if they had been added here. Both must have the same config. @throw
  /// std::invalid_argument when `other` was not made for this place (its first_trajectory is not
  /// this builder's first_trajectory + trajectoryCount()) or its patch size differs.
  void appendDrives(DatasetBuilder&& other);
  /// Drives begun so far.
  int trajectoryCount() const { return static_cast<int>(drives_.size()); }

  /// Calibrates, labels every drive, builds sequences. @throw std::invalid_argument when no
  /// steady motion was found to calibrate on (the message says what was searched).
  Dataset finish();

  const DatasetConfig& config() const { return config_; }

 private:
  struct Pending {  // a sample waiting for its labels
    float t;
    double t_abs;
    int trajectory;
  };
  struct CloudInOdom {  // kFrame: one cloud's points moved into odom, and its stamp
    double t;
    SemanticCloud points;
  };
  struct Drive {
    std::vector<ImuSample> imu;
    std::vector<MotionSample> motion;
    std::vector<double> odom_t, ground_speed, reference_speed;  // the slip's series, at the odometry's times
  };
  class DriveSampler;  // cuts the open drive's patches (dataset_builder.cpp)
  void appendSample(const float* patch, std::size_t floats, const OdometrySample& o, double t, double t0, int traj,
                    double view_distance);
  /// μ and σ of the risk levels from every drive's steady motion (or the fixed calibration).
  void calibrateRisk();
  /// Sample i of the drives' samples into `out` with its labels.
  void appendLabelledSample(std::size_t i, double label, double bandpower, double slip, Dataset& out) const;
  void slipSeries(Drive& drive) const;
  double drivenSpeed(const Drive& drive, const OdometrySample& o) const;
  DatasetConfig config_;
  int first_trajectory_ = 0;
  Dataset data_;
  std::vector<Pending> pending_;
  std::vector<Drive> drives_;
  bool open_ = false;
  GlobalMap map_;
  std::vector<OdometrySample> odom_;
  std::vector<ImuSample> imu_;
  std::vector<std::pair<double, double>> reference_;  // the open drive's (t, reference speed)
  std::vector<CloudInOdom> clouds_;
};

}  // namespace trav_costmap
