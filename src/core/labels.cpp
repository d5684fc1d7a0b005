#include "trav_costmap/core/labels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace trav_costmap {
namespace {
constexpr double kPi = 3.14159265358979323846;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

void requireNonNegative(double v, const char* name) {
  if (!(v >= 0.0)) throw std::invalid_argument(std::string("SteadyMotionCriteria: ") + name + " must be ≥ 0");
}

double medianOf(std::vector<double> w) {
  const std::size_t h = w.size() / 2;
  std::nth_element(w.begin(), w.begin() + h, w.end());
  if (w.size() % 2) return w[h];
  const double hi = w[h];
  return 0.5 * (hi + *std::max_element(w.begin(), w.begin() + h));
}

// Running median over `n` samples centred on each (the window shrinks symmetrically at the ends).
std::vector<double> runningMedianSpeed(const std::vector<MotionSample>& motion, int n) {
  std::vector<double> out(motion.size());
  const std::size_t half = static_cast<std::size_t>(n / 2);
  std::vector<double> w;
  for (std::size_t i = 0; i < motion.size(); ++i) {
    const std::size_t h = std::min({half, i, motion.size() - 1 - i});
    w.clear();
    for (std::size_t j = i - h; j <= i + h; ++j) w.push_back(motion[j].speed);
    out[i] = medianOf(w);
  }
  return out;
}

const char* axisName(int axis, double sign) {
  static const char* names[3][2] = {{"+x", "-x"}, {"+y", "-y"}, {"+z", "-z"}};
  return names[axis][sign < 0.0 ? 1 : 0];
}
}  // namespace

RiskCalibration::RiskCalibration(double mu_, double sigma_, std::size_t samples_)
    : mu(mu_), sigma(sigma_), samples(samples_) {
  validate();
}

void RiskCalibration::validate() const {
  if (!std::isfinite(mu)) throw std::invalid_argument("RiskCalibration: mu must be finite, got " + std::to_string(mu));
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument("RiskCalibration: sigma must be a positive finite number [m/s²], got " +
                                std::to_string(sigma));
  }
}

std::vector<bool> steadyMotionMask(const std::vector<MotionSample>& motion, const SteadyMotionCriteria& c) {
  requireNonNegative(c.window, "window");
  requireNonNegative(c.min_speed, "min_speed");
  requireNonNegative(c.max_speed_change, "max_speed_change");
  requireNonNegative(c.max_yaw_rate, "max_yaw_rate");
  requireNonNegative(c.max_tilt, "max_tilt");
  if (c.speed_median_samples < 1 || c.speed_median_samples % 2 == 0) {
    throw std::invalid_argument("SteadyMotionCriteria: speed_median_samples must be odd and ≥ 1, got " +
                                std::to_string(c.speed_median_samples));
  }
  for (std::size_t i = 1; i < motion.size(); ++i) {
    if (!(motion[i].t >= motion[i - 1].t)) {
      throw std::invalid_argument("steadyMotionMask: motion samples are not sorted by time at index " +
                                  std::to_string(i) + " (t = " + std::to_string(motion[i].t) + " s)");
    }
  }
  const std::vector<double> speed = runningMedianSpeed(motion, c.speed_median_samples);
  std::vector<bool> steady(motion.size(), false);
  const double half = 0.5 * c.window;
  std::size_t lo = 0, hi = 0;  // window [lo, hi) around sample i
  for (std::size_t i = 0; i < motion.size(); ++i) {
    while (motion[lo].t < motion[i].t - half) ++lo;
    while (hi < motion.size() && motion[hi].t <= motion[i].t + half) ++hi;
    // The window must be covered by the recording, otherwise "steady" is not established.
    if (motion[i].t - half < motion.front().t || motion[i].t + half > motion.back().t) continue;
    bool ok = true;
    for (std::size_t j = lo; j < hi && ok; ++j) {
      const MotionSample& m = motion[j];
      ok = speed[j] >= c.min_speed && std::abs(speed[j] - speed[i]) <= c.max_speed_change &&
           std::abs(m.yaw_rate) <= c.max_yaw_rate && std::abs(m.roll) <= c.max_tilt &&
           std::abs(m.pitch) <= c.max_tilt;
    }
    steady[i] = ok;
  }
  return steady;
}

RiskCalibration calibrateRisk(const std::vector<double>& a_z) {
  double sum = 0.0;
  std::size_t n = 0;
  for (double v : a_z) {
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  if (n < 2) {
    throw std::invalid_argument("calibrateRisk: needs at least 2 finite a_z samples of steady motion, got " +
                                std::to_string(n));
  }
  const double mu = sum / n;
  double ss = 0.0;
  for (double v : a_z)
    if (std::isfinite(v)) ss += (v - mu) * (v - mu);
  const double sigma = std::sqrt(ss / (n - 1));
  if (!(sigma > 0.0)) throw std::invalid_argument("calibrateRisk: a_z is constant (σ = 0); is the IMU noise-free?");
  return {mu, sigma, n};
}

RiskCalibration calibrateRiskRobust(const std::vector<double>& a_z) {
  std::vector<double> v;
  for (double x : a_z)
    if (std::isfinite(x)) v.push_back(x);
  if (v.size() < 2) {
    throw std::invalid_argument("calibrateRiskRobust: needs at least 2 finite a_z samples of steady motion, got " +
                                std::to_string(v.size()));
  }
  const double mu = medianOf(v);
  for (double& x : v) x = std::abs(x - mu);
  const double sigma = 1.482602218505602 * medianOf(v);
  if (!(sigma > 0.0)) throw std::invalid_argument("calibrateRiskRobust: a_z is constant (σ = 0); is the IMU noise-free?");
  return {mu, sigma, v.size()};
}

RiskCalibration calibrateRiskOnDriving(const std::vector<double>& a_z_level, const std::vector<double>& a_z_driving,
                                       const std::vector<double>& up_driving) {
  if (a_z_driving.size() != up_driving.size()) {
    throw std::invalid_argument("calibrateRiskOnDriving: " + std::to_string(a_z_driving.size()) + " a_z samples but " +
                                std::to_string(up_driving.size()) + " tilt values");
  }
  RiskCalibration cal = calibrateRiskRobust(a_z_level);
  double ss = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a_z_driving.size(); ++i) {
    const double r = a_z_driving[i] - cal.mu * up_driving[i];
    if (!std::isfinite(r)) continue;
    ss += r * r;
    ++n;
  }
  if (n < 2) {
    throw std::invalid_argument("calibrateRiskOnDriving: needs at least 2 finite a_z samples of steady driving, got " +
                                std::to_string(n));
  }
  cal.sigma = std::sqrt(ss / double(n));
  if (!(cal.sigma > 0.0)) throw std::invalid_argument("calibrateRiskOnDriving: a_z is constant (σ = 0)");
  cal.samples = n;
  return cal;
}

double riskLevel(double a_z, const RiskCalibration& cal, double up) {
  cal.validate();
  if (!std::isfinite(a_z) || !std::isfinite(up)) return kNaN;
  return std::erfc(std::abs(a_z - cal.mu * up) / (cal.sigma * std::sqrt(2.0)));
}

std::vector<double> riskLevels(const std::vector<double>& a_z, const RiskCalibration& cal, const std::vector<double>& up) {
  if (!up.empty() && up.size() != a_z.size()) {
    throw std::invalid_argument("riskLevels: " + std::to_string(a_z.size()) + " a_z samples but " +
                                std::to_string(up.size()) + " tilt values");
  }
  std::vector<double> out(a_z.size());
  for (std::size_t i = 0; i < a_z.size(); ++i) out[i] = riskLevel(a_z[i], cal, up.empty() ? 1.0 : up[i]);
  return out;
}

double riskLabelAt(const std::vector<double>& imu_t, const std::vector<double>& alpha, double t,
                   std::size_t count, double max_gap) {
  if (imu_t.size() != alpha.size()) {
    throw std::invalid_argument("riskLabelAt: " + std::to_string(imu_t.size()) + " times but " +
                                std::to_string(alpha.size()) + " risk levels");
  }
  const auto unsorted = std::is_sorted_until(imu_t.begin(), imu_t.end());
  if (unsorted != imu_t.end()) {
    const auto i = static_cast<std::size_t>(unsorted - imu_t.begin());
    throw std::invalid_argument("riskLabelAt: IMU stamps are not sorted at index " + std::to_string(i) + " (t = " +
                                std::to_string(imu_t[i]) + " s after " + std::to_string(imu_t[i - 1]) + " s)");
  }
  if (imu_t.empty() || count == 0 || !std::isfinite(t)) return kNaN;
  const auto it = std::lower_bound(imu_t.begin(), imu_t.end(), t);
  std::size_t nearest = static_cast<std::size_t>(it - imu_t.begin());
  if (nearest == imu_t.size() || (nearest > 0 && t - imu_t[nearest - 1] < imu_t[nearest] - t)) --nearest;
  if (std::abs(imu_t[nearest] - t) > max_gap) return kNaN;
  const std::size_t n = std::min(count, imu_t.size());
  std::size_t first = nearest >= n / 2 ? nearest - n / 2 : 0;
  first = std::min(first, imu_t.size() - n);
  double sum = 0.0;
  std::size_t used = 0;
  for (std::size_t i = first; i < first + n; ++i) {
    if (std::isfinite(alpha[i])) {
      sum += alpha[i];
      ++used;
    }
  }
  return used ? sum / used : kNaN;
}

double welchBandpower(const std::vector<double>& signal, double rate, const BandpowerConfig& c) {
  if (!(rate > 0.0) || !std::isfinite(rate)) throw std::invalid_argument("welchBandpower: rate must be > 0 [Hz]");
  if (!(c.f_min >= 0.0 && c.f_max > c.f_min)) {
    throw std::invalid_argument("welchBandpower: the band [f_min, f_max] must be non-empty and f_min ≥ 0");
  }
  if (c.f_max > 0.5 * rate + 1e-9) {
    throw std::invalid_argument("welchBandpower: the band's f_max (" + std::to_string(c.f_max) +
                                " Hz) is above the Nyquist frequency of the " + std::to_string(rate) + " Hz signal (" +
                                std::to_string(0.5 * rate) + " Hz)");
  }
  const int nseg = static_cast<int>(std::lround(c.segment_seconds * rate));
  if (nseg < 4) throw std::invalid_argument("welchBandpower: segment_seconds × rate gives fewer than 4 samples");
  if (static_cast<int>(signal.size()) < nseg) {
    throw std::invalid_argument("welchBandpower: " + std::to_string(signal.size()) +
                                " samples are shorter than one segment of " + std::to_string(nseg));
  }
  for (double v : signal)
    if (!std::isfinite(v)) throw std::invalid_argument("welchBandpower: the signal holds a non-finite sample");

  // Periodic Hann window, as scipy.signal.welch uses.
  std::vector<double> w(nseg);
  double w2 = 0.0;
  for (int i = 0; i < nseg; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * i / nseg);
    w2 += w[i] * w[i];
  }
  const int step = nseg / 2;
  const int bins = nseg / 2 + 1;
  std::vector<double> psd(bins, 0.0);
  cv::Mat seg(1, nseg, CV_64F), spec;
  int segments = 0;
  for (std::size_t start = 0; start + nseg <= signal.size(); start += step, ++segments) {
    double mean = 0.0;
    for (int i = 0; i < nseg; ++i) mean += signal[start + i];
    mean /= nseg;
    for (int i = 0; i < nseg; ++i) seg.at<double>(0, i) = (signal[start + i] - mean) * w[i];
    cv::dft(seg, spec, cv::DFT_COMPLEX_OUTPUT);
    for (int k = 0; k < bins; ++k) {
      const cv::Vec2d z = spec.at<cv::Vec2d>(0, k);
      double p = (z[0] * z[0] + z[1] * z[1]) / (rate * w2);
      // One-sided: every bin but DC and (for even lengths) Nyquist carries its mirror image too.
      if (k != 0 && !(nseg % 2 == 0 && k == nseg / 2)) p *= 2.0;
      psd[k] += p;
    }
  }
  const double df = rate / nseg;
  double power = 0.0;
  for (int k = 0; k < bins; ++k) {
    const double f = k * df;
    if (f >= c.f_min - 1e-9 && f <= c.f_max + 1e-9) power += psd[k] / segments * df;
  }
  return power;
}

std::size_t labelWindowSamples(double window, double rate) {
  if (!(window > 0.0) || !std::isfinite(window)) {
    throw std::invalid_argument("label window must be a positive finite number [s], got " + std::to_string(window));
  }
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    throw std::invalid_argument("IMU rate must be a positive finite number [Hz], got " + std::to_string(rate));
  }
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(window * rate)));
}

double imuRate(const std::vector<double>& stamps) {
  if (stamps.size() < 2) return 0.0;
  std::vector<double> dt;
  for (std::size_t i = 1; i < stamps.size(); ++i) dt.push_back(stamps[i] - stamps[i - 1]);
  const double m = medianOf(dt);
  return m > 0.0 ? 1.0 / m : 0.0;
}

double slipRatio(double ground_speed, double reference_speed, double min_reference) {
  if (!(min_reference > 0.0) || !std::isfinite(min_reference))
    throw std::invalid_argument("slipRatio: min_reference must be a positive finite speed, got " +
                                std::to_string(min_reference));
  if (!std::isfinite(ground_speed) || !std::isfinite(reference_speed) || std::abs(reference_speed) < min_reference)
    return std::numeric_limits<double>::quiet_NaN();
  return 1.0 - ground_speed / reference_speed;
}

double slipAt(const std::vector<double>& t, const std::vector<double>& ground_speed,
              const std::vector<double>& reference_speed, double at, double window, double min_reference) {
  if (ground_speed.size() != t.size() || reference_speed.size() != t.size())
    throw std::invalid_argument("slipAt: " + std::to_string(t.size()) + " times, " +
                                std::to_string(ground_speed.size()) + " ground speeds and " +
                                std::to_string(reference_speed.size()) + " reference speeds");
  if (!(window >= 0.0) || !std::isfinite(window))
    throw std::invalid_argument("slipAt: window must be >= 0 and finite, got " + std::to_string(window));
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] >= t[i - 1])) throw std::invalid_argument("slipAt: times not sorted at index " + std::to_string(i));
  const auto first = std::lower_bound(t.begin(), t.end(), at - 0.5 * window);
  double ground = 0.0, reference = 0.0;
  std::size_t n = 0;
  for (auto it = first; it != t.end() && *it <= at + 0.5 * window; ++it) {
    const std::size_t i = std::size_t(it - t.begin());
    if (!std::isfinite(ground_speed[i]) || !std::isfinite(reference_speed[i])) continue;
    ground += ground_speed[i];
    reference += reference_speed[i];
    ++n;
  }
  if (n == 0) return slipRatio(0.0, std::numeric_limits<double>::quiet_NaN(), min_reference);  // NaN, or the throw
  return slipRatio(ground / double(n), reference / double(n), min_reference);
}

void SlipConfig::validate() const {
  if (!(window >= 0.0) || !std::isfinite(window))
    throw std::invalid_argument("SlipConfig: window must be >= 0 and finite, got " + std::to_string(window));
  if (!(settle >= 0.0) || !std::isfinite(settle))
    throw std::invalid_argument("SlipConfig: settle must be >= 0 and finite, got " + std::to_string(settle));
  if (!(min_reference > 0.0) || !std::isfinite(min_reference))
    throw std::invalid_argument("SlipConfig: min_reference must be > 0 and finite, got " +
                                std::to_string(min_reference));
  if (!(settle_tolerance > 0.0) || !std::isfinite(settle_tolerance))
    throw std::invalid_argument("SlipConfig: settle_tolerance must be > 0 and finite, got " +
                                std::to_string(settle_tolerance));
}

double settledSlipAt(const std::vector<double>& t, const std::vector<double>& ground_speed,
                     const std::vector<double>& reference_speed, double at, const SlipConfig& config) {
  config.validate();
  const double slip = slipAt(t, ground_speed, reference_speed, at, config.window, config.min_reference);
  if (std::isnan(slip) || t.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double from = at - 0.5 * config.window - config.settle, to = at + 0.5 * config.window;
  if (t.front() > from) return std::numeric_limits<double>::quiet_NaN();  // not seen for long enough
  const auto nearest = std::lower_bound(t.begin(), t.end(), at);
  const std::size_t k = std::min<std::size_t>(std::size_t(nearest - t.begin()), t.size() - 1);
  const double value = reference_speed[k];
  for (auto it = std::lower_bound(t.begin(), t.end(), from); it != t.end() && *it <= to; ++it) {
    const double r = reference_speed[std::size_t(it - t.begin())];
    if (!std::isfinite(r) || std::abs(r - value) > config.settle_tolerance) return std::numeric_limits<double>::quiet_NaN();
  }
  return slip;
}

double tractionMargin(double slip) {
  if (std::isnan(slip)) return slip;
  return std::clamp(1.0 - slip, 0.0, 1.0);
}

double withTraction(double label, double slip) {
  const double margin = tractionMargin(slip);
  return std::isnan(margin) ? label : std::min(label, margin);
}

GravityCheck checkGravityUp(const std::vector<std::array<double, 3>>& f, const std::string& frame,
                            double tolerance_deg) {
  GravityCheck g;
  std::size_t n = 0;
  for (const auto& a : f) {
    if (!std::isfinite(a[0]) || !std::isfinite(a[1]) || !std::isfinite(a[2])) continue;
    for (int k = 0; k < 3; ++k) g.mean[k] += a[k];
    ++n;
  }
  if (n == 0) throw std::invalid_argument("gravity check in frame '" + frame + "': no finite IMU samples");
  for (double& m : g.mean) m /= double(n);
  const double norm = std::sqrt(g.mean[0] * g.mean[0] + g.mean[1] * g.mean[1] + g.mean[2] * g.mean[2]);
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(g.mean[k]) > std::abs(g.mean[axis])) axis = k;
  g.axis = axisName(axis, g.mean[axis]);
  g.tilt_deg = norm > 0.0 ? std::acos(std::clamp(g.mean[2] / norm, -1.0, 1.0)) * 180.0 / kPi : 180.0;
  char mean[96], tilt[32];
  std::snprintf(mean, sizeof mean, "(%.2f, %.2f, %.2f) m/s^2", g.mean[0], g.mean[1], g.mean[2]);
  std::snprintf(tilt, sizeof tilt, "%.1f deg", g.tilt_deg);
  if (norm < 5.0 || norm > 15.0) {
    throw std::invalid_argument("gravity check in frame '" + frame + "': the mean specific force " + mean +
                                " is not near g (9.81 m/s^2); are the accelerations in m/s^2?");
  }
  if (g.tilt_deg > tolerance_deg) {
    throw std::invalid_argument("gravity check in frame '" + frame + "': gravity is on the " + g.axis +
                                " axis, mean specific force " + mean + ", " + tilt +
                                " from +z; the labels need a_z along the vertical, up");
  }
  return g;
}

HdifNormalization HdifNormalization::fit(const std::vector<double>& b) {
  if (b.empty()) throw std::invalid_argument("HdifNormalization::fit: no band powers");
  HdifNormalization n{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (double v : b) {
    if (!std::isfinite(v)) throw std::invalid_argument("HdifNormalization::fit: a band power is not finite");
    n.min = std::min(n.min, v);
    n.max = std::max(n.max, v);
  }
  return n;
}

double HdifNormalization::cost(double b) const {
  if (!(max > min)) return 0.0;
  return std::clamp((b - min) / (max - min), 0.0, 1.0);
}

}  // namespace trav_costmap
