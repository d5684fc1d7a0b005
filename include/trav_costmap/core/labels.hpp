// Traversability labels from the IMU (launch_docs/method.md §3, paper "Traversability Labels Generation").
//
// Ours (risk-aware): the body-z specific force a_z is N(μ·u, σ²) on steady motion, u the up
// component of the body z axis (cos of the tilt; the IMU's orientation gives it, 1 when level or
// unknown). Each sample's |a_z − μ·u| / σ is taken as a value at risk of the half-normal
// distribution, and its risk level
//   α = P[Z > z] = erfc(|a_z − μ·u| / (σ √2))  ∈ (0, 1],  1 = smooth (lowest cost), → 0 = rough,
// is the label. A trajectory sample's label is the mean α of the IMU samples in a short window there,
// a time span (the paper: five samples at 100 Hz, 50 ms; the data set tool's default, 25 ms, is five
// samples at the simulator's 200 Hz); labelWindowSamples converts the span for the IMU's rate.
// The tilt term keeps a steady climb from reading as a bump (a 15° slope alone shifts a_z by
// 0.33 m/s²): the label is about roughness and bumpiness, slope is in the geometric features.
//
// HDIF baseline: the 1–30 Hz band power of a_z over a 1 s window (Welch's method), min–max
// normalised over the data set and clipped to [0, 1]; that is HDIF's cost, its traversability 1 − cost.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace trav_costmap {

// --- Risk-aware labels -----------------------------------------------------------------------------

/// μ and σ of a_z on steady motion [m/s²].
struct RiskCalibration {
  double mu = 9.81;
  double sigma = 0.05;
  std::size_t samples = 0;  ///< how many samples the calibration used

  RiskCalibration() = default;
  /// @throw std::invalid_argument naming the value: mu not finite, sigma ≤ 0 or not finite.
  RiskCalibration(double mu, double sigma, std::size_t samples = 0);
  /// The same check, for a calibration whose fields were assigned after construction.
  void validate() const;
};

/// One odometry sample, for choosing the steady segments.
struct MotionSample {
  double t;         ///< [s]
  double speed;     ///< ‖(v_x, v_y)‖ [m/s]
  double yaw_rate;  ///< ω [rad/s]
  double roll;      ///< [rad]
  double pitch;     ///< [rad]
};

/// Steady motion: driving straight at a constant speed on level ground. A motion sample is steady
/// when, over the whole window centred on it, the speed stays within max_speed_change of its own
/// speed and above min_speed, |ω| stays below max_yaw_rate, and roll and pitch stay below max_tilt.
/// Level ground matters: on a slope a_z = g·cos(slope) shifts μ.
/// The speed compared is a running median over `speed_median_samples` odometry samples (centred;
/// 1 = the raw speed): real wheel odometry at 20–50 Hz jitters by a few cm/s from sample to sample,
/// which alone exceeds max_speed_change with the raw speed, while a median of 5 keeps a real speed
/// change (it follows a step after 3 samples) and removes the jitter.
struct SteadyMotionCriteria {
  double window = 1.0;            ///< [s]
  double min_speed = 0.2;         ///< [m/s]
  double max_speed_change = 0.05; ///< [m/s]
  double max_yaw_rate = 0.05;     ///< [rad/s]
  double max_tilt = 0.05;         ///< [rad] (about 3°)
  int speed_median_samples = 5;   ///< odd, ≥ 1: running median of the speed (1: none)
};

/// Which motion samples are steady (same order as `motion`, which must be sorted by time).
/// @throw std::invalid_argument when the times are not sorted, a criterion is negative/NaN or
///        speed_median_samples is not odd and positive.
std::vector<bool> steadyMotionMask(const std::vector<MotionSample>& motion,
                                   const SteadyMotionCriteria& criteria = {});

/// Fits μ and σ (sample standard deviation) to a_z samples recorded on steady motion.
/// @throw std::invalid_argument for fewer than 2 finite samples or σ = 0.
RiskCalibration calibrateRisk(const std::vector<double>& a_z_steady);

/// Robust fit for samples that may hold a few rough moments the odometry took for steady motion:
/// μ = median, σ = 1.4826 · median |a_z − μ| (the MAD, consistent with σ for Gaussian data).
/// @throw std::invalid_argument for fewer than 2 finite samples or σ = 0.
RiskCalibration calibrateRiskRobust(const std::vector<double>& a_z_steady);

/// The calibration the data set tool uses (see launch_docs/labels.md): μ is the median a_z on level
/// steady motion (`a_z_level`), σ the root mean square of the tilt-compensated residual
/// a_z − μ·u over all steady driving, terrain included (`a_z_driving`, `up_driving`). The scale
/// against which a moment counts as risky is then the robot's ordinary ride, not the IMU's noise
/// floor: with σ at the noise floor every bump of the terrain saturates α at 0.
/// @throw std::invalid_argument for fewer than 2 finite samples in either set, sizes that differ,
/// or σ = 0.
RiskCalibration calibrateRiskOnDriving(const std::vector<double>& a_z_level, const std::vector<double>& a_z_driving,
                                       const std::vector<double>& up_driving);

/// α = erfc(|a_z − μ·up| / (σ √2)); `up` = cos of the tilt (1: level). Non-finite a_z gives NaN.
/// @throw std::invalid_argument for an invalid calibration (RiskCalibration::validate).
double riskLevel(double a_z, const RiskCalibration& calibration, double up = 1.0);

/// Risk levels of a sequence of samples (`up` empty: level; otherwise one per sample).
/// @throw std::invalid_argument when `up` is neither empty nor as long as `a_z`.
std::vector<double> riskLevels(const std::vector<double>& a_z, const RiskCalibration& calibration,
                               const std::vector<double>& up = {});

/// The label at time t: the mean α of `count` consecutive IMU samples centred on the sample nearest
/// to t (shifted inwards at the ends of the recording; NaN samples are skipped). `imu_t` sorted.
/// Returns NaN when t lies more than max_gap [s] from every IMU sample (a gap in the recording).
/// @throw std::invalid_argument when the sizes differ or `imu_t` is not sorted (naming the index).
double riskLabelAt(const std::vector<double>& imu_t, const std::vector<double>& alpha, double t,
                   std::size_t count = 5, double max_gap = 0.05);

/// How many IMU samples a label window of `window` seconds holds at `rate` Hz: round(window ·
/// rate), at least 1 (0.05 s: 5 at 100 Hz, 3 at 50 Hz, 2 at 30 Hz).
/// @throw std::invalid_argument naming the value when either is not a positive finite number.
std::size_t labelWindowSamples(double window, double rate);

/// The IMU rate [Hz] of sorted stamps: 1 / the median interval; 0 for fewer than 2 stamps.
double imuRate(const std::vector<double>& stamps);

// --- Slip and the traction term of the label (launch_docs/labels.md, "Traction") -----------------

/// Longitudinal slip: s = 1 − v_ground / v_ref, with v_ground the true ground speed along the
/// heading (signed; ground-truth odometry) and v_ref the commanded speed, or the wheels' surface
/// speed where the robot reports it (signed). 0: the wheels roll; 1: they spin and the robot stands;
/// above 1: it slides back against its wheels; below 0: it moves faster than its wheels (skidding
/// downhill). Where |v_ref| < min_reference [m/s] (standing, turning in place, starting off) the ratio
/// says nothing and would divide by about 0: NaN, as for a non-finite input.
/// @throw std::invalid_argument when min_reference is not a positive finite number.
double slipRatio(double ground_speed, double reference_speed, double min_reference = 0.1);

/// The slip at time `at` from series sampled at the sorted times `t`: slipRatio of the mean ground
/// and the mean reference speed over the samples within window / 2 of `at`, so that one noisy
/// odometry sample does not decide it. NaN when no sample lies in the window or the mean reference
/// is below min_reference.
/// @throw std::invalid_argument when the sizes differ, `t` is not sorted (naming the index), the
/// window is not ≥ 0 and finite, or min_reference is invalid.
double slipAt(const std::vector<double>& t, const std::vector<double>& ground_speed,
              const std::vector<double>& reference_speed, double at, double window = 0.5,
              double min_reference = 0.1);

/// Where and how slip is taken for the label's traction term.
struct SlipConfig {
  double window = 0.5;         ///< [s] the speeds are averaged over this span, centred (slipAt)
  double min_reference = 0.1;  ///< [m/s] below it the ratio says nothing (NaN)
  /// [s] a commanded reference must have held within settle_tolerance of its value for this long
  /// before the window, or the slip is NaN: after a new command the robot needs a moment to reach
  /// it, and that lag is the speed controller's, not the ground's. 0 for a wheel-speed reference,
  /// which measures what the wheels do.
  double settle = 1.0;
  double settle_tolerance = 0.05;  ///< [m/s]
  /// @throw std::invalid_argument naming the field: a window or settle < 0 or not finite, a
  /// min_reference or settle_tolerance ≤ 0 or not finite.
  void validate() const;
};

/// slipAt over `config.window`, NaN unless the reference has stayed within settle_tolerance of its
/// value at `at` over [at − window/2 − settle, at + window/2] (a series that starts inside that
/// span has not settled either). Same checks as slipAt, plus SlipConfig::validate.
double settledSlipAt(const std::vector<double>& t, const std::vector<double>& ground_speed,
                     const std::vector<double>& reference_speed, double at, const SlipConfig& config = {});

/// The traction margin of a slip, clip(1 − slip, 0, 1) = clip(v_ground / v_ref, 0, 1): the share of
/// the reference speed the ground gives back. 1 rolling (and faster than the wheels: skidding
/// downhill is not a loss of traction), 0 stalled or sliding back. NaN for a NaN slip.
double tractionMargin(double slip);

/// The label with its traction term: min(label, tractionMargin(slip)); `label` unchanged for a NaN
/// slip (no reference there).
double withTraction(double label, double slip);

// --- Gravity sanity check --------------------------------------------------------------------------

/// What checkGravityUp found.
struct GravityCheck {
  std::array<double, 3> mean{};  ///< mean specific force [m/s²] in the frame checked
  double tilt_deg = 0.0;         ///< angle between the mean and +z [deg]
  std::string axis;              ///< the axis nearest the mean: "+x", "-y", "+z", ...
};

/// A resting or driving IMU measures the reaction to gravity, pointing up: the mean specific force
/// over a drive must lie within `tolerance_deg` of +z of the frame the samples are expressed in
/// (the robot's base frame, z up, REP-103) and have a magnitude near g (5–15 m/s²). A z-down IMU
/// (gravity on −z) or one mounted on its side (gravity on ±x/±y) without the transform that says
/// so is rejected: its a_z labels would be wrong without any warning.
/// @throw std::invalid_argument naming `frame` and the axis that carries gravity, or saying there
///        are no finite samples.
GravityCheck checkGravityUp(const std::vector<std::array<double, 3>>& specific_force, const std::string& frame,
                            double tolerance_deg = 30.0);

// --- HDIF labels -----------------------------------------------------------------------------------

struct BandpowerConfig {
  double f_min = 1.0;             ///< [Hz]
  double f_max = 30.0;            ///< [Hz]
  double segment_seconds = 0.5;   ///< Welch segment length [s]; 50 % overlap, Hann window
};

/// Band power of `signal` sampled at `rate` [Hz] between f_min and f_max, by Welch's method:
/// Hann-windowed segments with 50 % overlap, each with its mean removed, one-sided power spectral
/// density averaged over segments, summed over the frequency bins inside [f_min, f_max] times the
/// bin width. Units: signal² (for a_z, (m/s²)²). A sinusoid of amplitude A inside the band gives A²/2.
/// @throw std::invalid_argument when the signal is shorter than one segment, the rate is not
///        positive, the band is empty, f_max is above the Nyquist frequency (rate / 2; the band
///        would be cut silently otherwise), or a sample is not finite.
double welchBandpower(const std::vector<double>& signal, double rate, const BandpowerConfig& config = {});

/// Min–max normalisation of HDIF band powers, fitted on a data set.
struct HdifNormalization {
  double min = 0.0;
  double max = 1.0;
  /// @throw std::invalid_argument for an empty set or non-finite values.
  static HdifNormalization fit(const std::vector<double>& bandpowers);
  /// HDIF's cost, clip((b − min) / (max − min), 0, 1); 0 when max == min.
  double cost(double bandpower) const;
  /// Its traversability, 1 − cost.
  double traversability(double bandpower) const { return 1.0 - cost(bandpower); }
};

}  // namespace trav_costmap
