#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "trav_costmap/core/labels.hpp"

using namespace trav_costmap;

namespace {
constexpr double kPi = 3.14159265358979323846;

std::vector<double> sinusoid(double amplitude, double freq, double rate, double seconds, double offset = 9.81) {
  std::vector<double> s(static_cast<std::size_t>(seconds * rate));
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = offset + amplitude * std::sin(2 * kPi * freq * i / rate + 0.3);
  return s;
}
}  // namespace

TEST(RiskLabels, GaussianInputGivesUniformAlpha) {
  std::mt19937 rng(42);
  std::normal_distribution<double> g(9.81, 0.2);
  std::vector<double> cal(20000), test(20000);
  for (auto& v : cal) v = g(rng);
  for (auto& v : test) v = g(rng);
  const RiskCalibration c = calibrateRisk(cal);
  EXPECT_NEAR(c.mu, 9.81, 0.01);
  EXPECT_NEAR(c.sigma, 0.2, 0.005);
  EXPECT_EQ(c.samples, cal.size());
  std::vector<double> a = riskLevels(test, c);
  std::sort(a.begin(), a.end());
  // Kolmogorov–Smirnov distance to U(0, 1); 1.63/√n is the 1 % critical value.
  double d = 0.0;
  const double n = static_cast<double>(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max({d, (i + 1) / n - a[i], a[i] - i / n});
  EXPECT_LT(d, 1.63 / std::sqrt(n));
  // And it can fail: a σ fitted too small makes α pile up near 0.
  RiskCalibration wrong = c;
  wrong.sigma *= 0.5;
  std::vector<double> b = riskLevels(test, wrong);
  std::sort(b.begin(), b.end());
  double d_wrong = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) d_wrong = std::max({d_wrong, (i + 1) / n - b[i], b[i] - i / n});
  EXPECT_GT(d_wrong, 5 * 1.63 / std::sqrt(n));
}

TEST(RiskLabels, OneAtTheMeanAndToZeroFarAway) {
  const RiskCalibration c{9.81, 0.1, 100};
  EXPECT_DOUBLE_EQ(riskLevel(9.81, c), 1.0);
  EXPECT_NEAR(riskLevel(9.81 + 0.1, c), std::erfc(1 / std::sqrt(2.0)), 1e-12);  // 0.3173
  EXPECT_DOUBLE_EQ(riskLevel(9.81 - 0.2, c), riskLevel(9.81 + 0.2, c));         // symmetric
  EXPECT_LT(riskLevel(9.81 + 0.5, c), 1e-6);
  EXPECT_LT(riskLevel(20.0, c), 1e-300);
  EXPECT_TRUE(std::isnan(riskLevel(NAN, c)));
}

TEST(RiskLabels, CalibrationOnDrivingUsesTheRideAndTheTilt) {
  std::mt19937 rng(3);
  std::normal_distribution<double> level(9.81, 0.05), ride(0.0, 0.3);
  std::vector<double> lvl(5000), az(20000), up(20000);
  for (auto& v : lvl) v = level(rng);
  for (std::size_t i = 0; i < az.size(); ++i) {
    up[i] = std::cos(0.3 * std::sin(i * 1e-3));  // slopes up to 17°
    az[i] = 9.81 * up[i] + ride(rng);
  }
  const RiskCalibration c = calibrateRiskOnDriving(lvl, az, up);
  EXPECT_NEAR(c.mu, 9.81, 0.005);
  EXPECT_NEAR(c.sigma, 0.3, 0.006);  // the ride's spread, not the level noise, and not the slopes
  EXPECT_EQ(c.samples, az.size());
  // Tilt-compensated α on the ride is uniform again (KS, 1 % critical value) ...
  std::vector<double> a = riskLevels(az, c, up);
  std::sort(a.begin(), a.end());
  const double n = double(a.size());
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max({d, (i + 1) / n - a[i], a[i] - i / n});
  EXPECT_LT(d, 1.63 / std::sqrt(n));
  // ... and without the tilt it is not.
  std::vector<double> b = riskLevels(az, c);
  std::sort(b.begin(), b.end());
  double d_level = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) d_level = std::max({d_level, (i + 1) / n - b[i], b[i] - i / n});
  EXPECT_GT(d_level, 3 * 1.63 / std::sqrt(n));
  EXPECT_THROW(calibrateRiskOnDriving(lvl, az, {1.0}), std::invalid_argument);
  EXPECT_THROW(calibrateRiskOnDriving(lvl, {}, {}), std::invalid_argument);
  EXPECT_THROW(riskLevels(az, c, {1.0, 1.0}), std::invalid_argument);
  EXPECT_NEAR(riskLevel(c.mu * 0.9, c, 0.9), 1.0, 1e-12);  // the expected a_z on the slope
  EXPECT_TRUE(std::isnan(riskLevel(9.81, c, NAN)));
}

TEST(RiskLabels, RobustCalibrationIgnoresAFewRoughMoments) {
  std::mt19937 rng(8);
  std::normal_distribution<double> smooth(9.81, 0.05), rough(9.81, 0.8);
  std::vector<double> a;
  for (int i = 0; i < 9000; ++i) a.push_back(smooth(rng));
  for (int i = 0; i < 1000; ++i) a.push_back(rough(rng));  // 10 % taken for steady by mistake
  const RiskCalibration plain = calibrateRisk(a), robust = calibrateRiskRobust(a);
  EXPECT_GT(plain.sigma, 0.2);                // the plain fit is ruined
  EXPECT_NEAR(robust.sigma, 0.05, 0.05 * 0.15);
  EXPECT_NEAR(robust.mu, 9.81, 0.005);
  std::vector<double> clean(a.begin(), a.begin() + 9000);
  EXPECT_NEAR(calibrateRiskRobust(clean).sigma, 0.05, 0.05 * 0.05);  // consistent on Gaussian data
  EXPECT_THROW(calibrateRiskRobust({1.0, 1.0, 1.0}), std::invalid_argument);
}

TEST(RiskLabels, CalibrationRejectsTooFewOrConstantSamples) {
  EXPECT_THROW(calibrateRisk({9.81}), std::invalid_argument);
  EXPECT_THROW(calibrateRisk({9.81, NAN, INFINITY}), std::invalid_argument);
  EXPECT_THROW(calibrateRisk({9.81, 9.81, 9.81}), std::invalid_argument);
}

TEST(RiskLabels, LabelIsTheMeanOfFiveSamplesAround) {
  std::vector<double> t, a;
  for (int i = 0; i < 20; ++i) {
    t.push_back(0.005 * i);  // 200 Hz
    a.push_back(i / 20.0);
  }
  EXPECT_NEAR(riskLabelAt(t, a, 0.05), (8 + 9 + 10 + 11 + 12) / 100.0, 1e-12);
  EXPECT_NEAR(riskLabelAt(t, a, 0.0511), (8 + 9 + 10 + 11 + 12) / 100.0, 1e-12);  // nearest is 10
  EXPECT_NEAR(riskLabelAt(t, a, 0.0), (0 + 1 + 2 + 3 + 4) / 100.0, 1e-12);        // shifted at the start
  EXPECT_NEAR(riskLabelAt(t, a, 0.095), (15 + 16 + 17 + 18 + 19) / 100.0, 1e-12); // and at the end
  EXPECT_TRUE(std::isnan(riskLabelAt(t, a, 0.5)));  // beyond the recording: a gap
  a[10] = NAN;
  EXPECT_NEAR(riskLabelAt(t, a, 0.05), (8 + 9 + 11 + 12) / 80.0, 1e-12);
  EXPECT_THROW(riskLabelAt(t, {1.0}, 0.0), std::invalid_argument);
}

TEST(RiskLabels, SteadySegmentsAreStraightConstantSpeedAndLevel) {
  std::vector<MotionSample> m;
  for (int i = 0; i <= 500; ++i) {  // 50 Hz, 10 s
    const double t = i * 0.02;
    MotionSample s{t, 0.8, 0.0, 0.0, 0.0};
    if (t > 3.0 && t < 4.0) s.yaw_rate = 0.5;  // a turn
    if (t > 6.0 && t < 6.5) s.pitch = 0.2;     // a bump
    m.push_back(s);
  }
  const std::vector<bool> steady = steadyMotionMask(m);
  auto at = [&](double t) { return steady[static_cast<std::size_t>(std::lround(t / 0.02))]; };
  EXPECT_FALSE(at(0.2));  // the window is not covered by the recording yet
  EXPECT_TRUE(at(1.5));
  EXPECT_FALSE(at(3.5));
  EXPECT_FALSE(at(2.8));  // the turn is inside its ±0.5 s window
  EXPECT_TRUE(at(5.0));
  EXPECT_FALSE(at(6.2));
  EXPECT_TRUE(at(8.0));
  std::swap(m[10], m[11]);
  EXPECT_THROW(steadyMotionMask(m), std::invalid_argument);
}

TEST(HdifLabels, SinusoidBandpowerMatchesAnalyticPower) {
  for (double rate : {100.0, 200.0}) {
    const double amplitude = 0.7;
    const double p10 = welchBandpower(sinusoid(amplitude, 10.0, rate, 1.0), rate);
    EXPECT_NEAR(p10, amplitude * amplitude / 2, 0.02 * amplitude * amplitude / 2) << rate;
    const double p45 = welchBandpower(sinusoid(amplitude, 45.0, rate, 1.0), rate);
    EXPECT_LT(p45, 0.01 * amplitude * amplitude / 2) << rate;  // outside 1–30 Hz
  }
  // A constant offset (gravity) carries no band power.
  EXPECT_LT(welchBandpower(std::vector<double>(200, 9.81), 200.0), 1e-20);
}

TEST(HdifLabels, WhiteNoiseBandpowerIsItsShareOfTheVariance) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.5);
  std::vector<double> s(20000);
  for (auto& v : s) v = g(rng);
  // White noise spreads σ² evenly over 0–50 Hz at 100 Hz. With 0.5 s segments the bins are 2 Hz
  // wide; the 15 bins centred in 1–30 Hz (2, 4, ..., 30 Hz) cover 30 of the 50 Hz.
  EXPECT_NEAR(welchBandpower(s, 100.0), 0.25 * 30.0 / 50.0, 0.25 * 0.6 * 0.03);
}

TEST(HdifLabels, BadInput) {
  EXPECT_THROW(welchBandpower(std::vector<double>(10, 0.0), 100.0), std::invalid_argument);  // too short
  EXPECT_THROW(welchBandpower(std::vector<double>(100, 0.0), 0.0), std::invalid_argument);
  std::vector<double> s(100, 0.0);
  s[5] = NAN;
  EXPECT_THROW(welchBandpower(s, 100.0), std::invalid_argument);
  BandpowerConfig c;
  c.f_max = 0.5;
  EXPECT_THROW(welchBandpower(std::vector<double>(100, 0.0), 100.0, c), std::invalid_argument);
}

TEST(HdifLabels, MinMaxNormalisationClips) {
  const HdifNormalization n = HdifNormalization::fit({0.2, 1.0, 0.6});
  EXPECT_DOUBLE_EQ(n.cost(0.6), 0.5);
  EXPECT_DOUBLE_EQ(n.cost(5.0), 1.0);
  EXPECT_DOUBLE_EQ(n.cost(0.0), 0.0);
  EXPECT_DOUBLE_EQ(n.traversability(0.2), 1.0);
  EXPECT_THROW(HdifNormalization::fit({}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(HdifNormalization::fit({0.3, 0.3}).cost(0.3), 0.0);
}
