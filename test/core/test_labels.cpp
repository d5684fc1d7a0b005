#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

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

TEST(RiskLabels, CalibrationIsValidatedOnConstruction) {
  auto message = [](double mu, double sigma) {
    try {
      RiskCalibration c(mu, sigma);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message(9.81, 0.0).find("sigma"), std::string::npos);
  EXPECT_NE(message(9.81, -0.1).find("sigma"), std::string::npos);
  EXPECT_NE(message(9.81, NAN).find("sigma"), std::string::npos);
  EXPECT_NE(message(9.81, INFINITY).find("sigma"), std::string::npos);
  EXPECT_NE(message(NAN, 0.1).find("mu"), std::string::npos);
  EXPECT_EQ(message(9.81, 0.1), "no exception");
  // A calibration edited after construction is checked where it is used.
  RiskCalibration c(9.81, 0.1);
  c.sigma = -0.1;
  EXPECT_THROW(riskLevel(9.81, c), std::invalid_argument);
}

TEST(RiskLabels, UnsortedStampsAreRefusedNamingTheIndex) {
  std::vector<double> t = {0.00, 0.01, 0.02, 0.015, 0.04}, a = {1, 1, 1, 0, 1};
  try {
    riskLabelAt(t, a, 0.02, 3);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("index 3"), std::string::npos) << e.what();
  }
}

TEST(RiskLabels, LabelWindowIsATimeSpan) {
  EXPECT_EQ(labelWindowSamples(0.05, 100.0), 5u);  // the paper's five samples at 100 Hz
  EXPECT_EQ(labelWindowSamples(0.05, 200.0), 10u);
  EXPECT_EQ(labelWindowSamples(0.05, 50.0), 3u);   // 2.5 rounds up
  EXPECT_EQ(labelWindowSamples(0.05, 30.0), 2u);
  EXPECT_EQ(labelWindowSamples(0.05, 10.0), 1u);   // never fewer than one
  EXPECT_THROW(labelWindowSamples(0.0, 100.0), std::invalid_argument);
  EXPECT_THROW(labelWindowSamples(0.05, NAN), std::invalid_argument);
  std::vector<double> t;
  for (int i = 0; i < 100; ++i) t.push_back(3.0 + i * 0.02 + (i % 7 == 0 ? 0.004 : 0.0));  // 50 Hz, jitter
  EXPECT_NEAR(imuRate(t), 50.0, 1e-6);
  EXPECT_EQ(imuRate({1.0}), 0.0);
}

TEST(HdifLabels, BandAboveNyquistIsRefused) {
  const std::vector<double> s = sinusoid(0.5, 5.0, 30.0, 2.0);
  try {
    welchBandpower(s, 30.0);  // 1-30 Hz at 30 Hz: Nyquist is 15 Hz
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Nyquist"), std::string::npos) << e.what();
  }
  BandpowerConfig c;
  c.f_max = 15.0;
  EXPECT_NEAR(welchBandpower(s, 30.0, c), 0.125, 0.01);  // the band up to Nyquist is fine
}

TEST(GravityCheck, UpIsAcceptedSidewaysAndDownAreNamed) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.3);
  auto samples = [&](double x, double y, double z) {
    std::vector<std::array<double, 3>> f(500);
    for (auto& a : f) a = {x + noise(rng), y + noise(rng), z + noise(rng)};
    return f;
  };
  const GravityCheck up = checkGravityUp(samples(0.5, -0.3, 9.79), "base_link");
  EXPECT_EQ(up.axis, "+z");
  EXPECT_LT(up.tilt_deg, 5.0);
  EXPECT_NO_THROW(checkGravityUp(samples(0.0, 9.81 * std::sin(0.35), 9.81 * std::cos(0.35)), "base_link"));  // 20°
  auto message = [&](const std::vector<std::array<double, 3>>& f) {
    try {
      checkGravityUp(f, "imu_link");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const std::string side = message(samples(0.0, 9.79, 0.08));  // the Husky: gravity on +y
  EXPECT_NE(side.find("'imu_link'"), std::string::npos) << side;
  EXPECT_NE(side.find("+y axis"), std::string::npos) << side;
  const std::string down = message(samples(0.0, 0.0, -9.81));  // z-down IMU
  EXPECT_NE(down.find("-z axis"), std::string::npos) << down;
  EXPECT_NE(message(samples(0.0, 0.0, 1.0)).find("not near g"), std::string::npos);  // in g, not m/s²
  EXPECT_NE(message({}).find("no finite"), std::string::npos);
}

// Real wheel odometry: 50 Hz, speed jitter of 3 cm/s (σ) around a constant 1 m/s. With the raw
// speed the ±5 cm/s criterion fails almost everywhere; the running median of 5 keeps most samples
// steady, and a real speed change is still seen.
TEST(RiskLabels, SteadyMotionToleratesNoisyLowRateWheelSpeed) {
  std::mt19937 rng(11);
  std::normal_distribution<double> jitter(0.0, 0.03);
  std::vector<MotionSample> m;
  for (int i = 0; i <= 1000; ++i) {  // 20 s at 50 Hz; from 10 s on, 1.3 m/s
    const double t = i * 0.02;
    m.push_back({t, (t < 10.0 ? 1.0 : 1.3) + jitter(rng), 0.0, 0.0, 0.0});
  }
  auto share = [&](const std::vector<bool>& s, double t0, double t1) {
    std::size_t n = 0, k = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (m[i].t < t0 || m[i].t > t1) continue;
      ++n;
      k += s[i];
    }
    return double(k) / double(n);
  };
  SteadyMotionCriteria raw;
  raw.speed_median_samples = 1;
  const std::vector<bool> filtered = steadyMotionMask(m), unfiltered = steadyMotionMask(m, raw);
  std::printf("steady share at constant speed: raw %.2f, running median of 5 %.2f\n", share(unfiltered, 1.0, 9.0),
              share(filtered, 1.0, 9.0));
  EXPECT_LT(share(unfiltered, 1.0, 9.0), 0.05);
  EXPECT_GT(share(filtered, 1.0, 9.0), 0.5);
  EXPECT_GT(share(filtered, 11.0, 19.0), 0.5);
  EXPECT_EQ(share(filtered, 9.6, 10.4), 0.0);  // the speed change is inside every window here
  raw.speed_median_samples = 4;
  EXPECT_THROW(steadyMotionMask(m, raw), std::invalid_argument);
}

TEST(Slip, RatioOfGroundToReferenceSpeedAndNaNWhenStanding) {
  EXPECT_DOUBLE_EQ(slipRatio(0.8, 0.8), 0.0);     // rolling
  EXPECT_DOUBLE_EQ(slipRatio(0.0, 0.8), 1.0);     // spinning in place
  EXPECT_NEAR(slipRatio(0.6, 0.8), 0.25, 1e-12);
  EXPECT_NEAR(slipRatio(-0.2, 0.8), 1.25, 1e-12);  // sliding back against the wheels
  EXPECT_NEAR(slipRatio(1.0, 0.8), -0.25, 1e-12);  // faster than the wheels
  EXPECT_NEAR(slipRatio(-0.4, -0.5), 0.2, 1e-12);  // reversing
  // No division by about 0: standing, turning in place, starting off.
  for (double ref : {0.0, 1e-12, -1e-9, 0.0999, -0.05}) {
    EXPECT_TRUE(std::isnan(slipRatio(0.01, ref))) << ref;
    EXPECT_TRUE(std::isnan(slipRatio(0.0, ref))) << ref;
  }
  EXPECT_NEAR(slipRatio(0.05, 0.1), 0.5, 1e-12);  // at the threshold it counts
  EXPECT_NEAR(slipRatio(0.01, 0.02, 0.01), 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(slipRatio(std::nan(""), 0.5)));
  EXPECT_TRUE(std::isnan(slipRatio(0.5, std::numeric_limits<double>::infinity())));
  EXPECT_THROW(slipRatio(0.5, 0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(slipRatio(0.5, 0.5, std::nan("")), std::invalid_argument);
}

TEST(Slip, ACommandCountsOnlyOnceItHasSettled) {
  // 50 Hz: commanded 0.2 m/s until 4 s, then 0.8 m/s; the ground lags the step by 0.4 s, then
  // follows at 0.6 m/s (slip 0.25).
  std::vector<double> t, ground, ref;
  for (int i = 0; i <= 500; ++i) {
    t.push_back(0.02 * i);
    ref.push_back(t.back() < 4.0 ? 0.2 : 0.8);
    ground.push_back(t.back() < 4.4 ? 0.2 : 0.6);
  }
  SlipConfig c;  // window 0.5 s, settle 1 s
  EXPECT_NEAR(settledSlipAt(t, ground, ref, 2.0, c), 0.0, 1e-9);
  // During the lag, and until the command has held for 1 s before the window: none.
  for (double at : {3.8, 4.2, 4.5, 5.0, 5.2}) EXPECT_TRUE(std::isnan(settledSlipAt(t, ground, ref, at, c))) << at;
  EXPECT_NEAR(settledSlipAt(t, ground, ref, 5.3, c), 0.25, 1e-9);
  // The start of a recording has not settled either.
  EXPECT_TRUE(std::isnan(settledSlipAt(t, ground, ref, 1.0, c)));
  EXPECT_NEAR(settledSlipAt(t, ground, ref, 1.3, c), 0.0, 1e-9);
  // A wheel-speed reference needs no settling: the lag is then slip as the wheels see it.
  c.settle = 0.0;
  EXPECT_FALSE(std::isnan(settledSlipAt(t, ground, ref, 4.3, c)));
  // Small changes of the command within the tolerance keep it settled.
  std::vector<double> jitter = ref;
  for (std::size_t i = 0; i < jitter.size(); i += 2) jitter[i] += 0.03;
  EXPECT_FALSE(std::isnan(settledSlipAt(t, ground, jitter, 2.0, SlipConfig{})));
  SlipConfig bad;
  bad.settle = -1.0;
  EXPECT_THROW(settledSlipAt(t, ground, ref, 2.0, bad), std::invalid_argument);
  bad = SlipConfig{};
  bad.settle_tolerance = 0.0;
  EXPECT_THROW(settledSlipAt(t, ground, ref, 2.0, bad), std::invalid_argument);
}

TEST(Slip, TractionMarginCapsTheLabel) {
  EXPECT_DOUBLE_EQ(tractionMargin(0.0), 1.0);
  EXPECT_DOUBLE_EQ(tractionMargin(0.25), 0.75);
  EXPECT_DOUBLE_EQ(tractionMargin(1.0), 0.0);
  EXPECT_DOUBLE_EQ(tractionMargin(1.4), 0.0);   // sliding back
  EXPECT_DOUBLE_EQ(tractionMargin(-0.3), 1.0);  // faster than the wheels: no loss of traction
  EXPECT_TRUE(std::isnan(tractionMargin(std::nan(""))));
  EXPECT_DOUBLE_EQ(withTraction(0.8, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(withTraction(0.3, 0.5), 0.3);  // the rougher danger wins
  EXPECT_DOUBLE_EQ(withTraction(0.8, std::nan("")), 0.8);  // no reference: the label as it was
}

TEST(Slip, WindowAveragesSpeedsBeforeTheRatio) {
  // 50 Hz odometry, commanded 0.5 m/s, ground 0.4 m/s with one sample at 0 (a glitch).
  std::vector<double> t, ground, ref;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(0.02 * i);
    ground.push_back(i == 50 ? 0.0 : 0.4);
    ref.push_back(0.5);
  }
  // The glitch alone would read slip 1; over the 0.5 s window (25 samples) it moves the mean a little.
  const double s = slipAt(t, ground, ref, 1.0);
  EXPECT_NEAR(s, 1.0 - (0.4 * 24 / 25) / 0.5, 1e-9);
  EXPECT_NEAR(slipAt(t, ground, ref, 0.2), 0.2, 1e-9);
  EXPECT_NEAR(slipAt(t, ground, ref, t[50], 0.0), 1.0, 1e-9);  // window 0: the sample at t alone
  // Nothing in the window, or the command too small on average: NaN.
  EXPECT_TRUE(std::isnan(slipAt(t, ground, ref, 5.0)));
  std::vector<double> stopping(ref.size(), 0.05);
  EXPECT_TRUE(std::isnan(slipAt(t, ground, stopping, 1.0)));
  // Non-finite samples are skipped.
  ground[10] = std::nan("");
  EXPECT_NEAR(slipAt(t, ground, ref, 0.2), 0.2, 1e-9);
  EXPECT_THROW(slipAt(t, {0.4}, ref, 1.0), std::invalid_argument);
  std::vector<double> unsorted = t;
  std::swap(unsorted[3], unsorted[4]);
  EXPECT_THROW(slipAt(unsorted, ground, ref, 1.0), std::invalid_argument);
  EXPECT_THROW(slipAt(t, ground, ref, 1.0, -1.0), std::invalid_argument);
}
