#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "trav_costmap/core/rollover_risk.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/dataset/dataset_builder.hpp"

using namespace trav_costmap;

namespace {

// A straight 20 s drive along +x at 0.8 m/s over flat ground seen ahead by the camera, smooth except
// for a rough stretch between x = 8 m and x = 11 m; IMU at 200 Hz, odometry at 50 Hz, clouds at 2 Hz
// covering `near` (default 0.5 m behind) to 5 m ahead of the robot, every 4 cm.
// `tilt` pitches the whole drive (a steady climb; a_z = 9.81·cos(tilt) + noise), `orientation`
// says whether the IMU reports it.
Dataset drive(DatasetBuilder& b, const std::string& name, double rough_sigma, int gap_from = -1, int gap_to = -1,
              double tilt = 0.0, bool orientation = true, double near = -0.5) {
  b.beginTrajectory(name);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const double speed = 0.8;
  for (int i = 0; i <= 20 * 50; ++i) {
    const double t = 100.0 + i * 0.02;
    Eigen::Isometry3d pose(Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()));
    pose.translation() = Eigen::Vector3d(speed * (t - 100.0), 0.0, 0.132);
    const double x = pose.translation().x();
    if (x > 8.0 && x < 11.0) pose.rotate(Eigen::AngleAxisd(0.1 * std::sin(20.0 * t), Eigen::Vector3d::UnitY()));  // bumps pitch
    b.addOdometry({t, pose, speed, 0.0});
    if (i % 25 == 0) {  // a cloud: ground from 0.5 m behind to 5 m ahead, 4 cm spacing
      SemanticCloud cloud;
      for (double x = pose.translation().x() + near; x < pose.translation().x() + 5.0; x += 0.04) {
        for (double y = -2.0; y < 2.0; y += 0.04) {
          SemanticPoint p;
          p.x = static_cast<float>(x);
          p.y = static_cast<float>(y);
          p.z = 0.0f;
          p.rgba = packedColor(semantic::kGround);
          p.label = semantic::kGround;
          cloud.push_back(p);
        }
      }
      b.addCloud(cloud, Eigen::Isometry3d::Identity(), t);
    }
  }
  for (int i = 0; i <= 20 * 200; ++i) {
    if (i >= gap_from && i < gap_to) continue;
    const double t = 100.0 + i * 0.005;
    const double x = speed * (t - 100.0);
    const double sigma = (x > 8.0 && x < 11.0) ? rough_sigma : 0.05;
    ImuSample s{t, 9.81 * std::cos(tilt) + sigma * n(rng)};
    if (orientation) s.up = std::cos(tilt); else s.has_orientation = false;
    b.addImu(s);
  }
  b.endTrajectory();
  return {};
}

}  // namespace

TEST(DatasetBuilder, SamplesPatchesLabelsAndSequences) {
  DatasetBuilder b;
  drive(b, "flat_rough", 0.8);
  const Dataset d = b.finish();
  // 20 s at 0.1 s → 201 samples minus those without a full 1 s HDIF window at either end.
  // The first 0.6 s have no frame from at least 0.5 m back (clouds come every 0.4 m).
  EXPECT_EQ(d.counts.samples + d.counts.dropped_no_hdif + d.counts.dropped_no_label + d.counts.dropped_sparse_patch +
                d.counts.dropped_no_view,
            201u);
  EXPECT_GE(d.counts.dropped_no_view, 5u);
  EXPECT_LE(d.counts.dropped_no_view, 7u);
  EXPECT_GE(d.size(), 180u);
  ASSERT_EQ(d.patches.size(), d.size() * 700);
  ASSERT_EQ(d.velocity.size(), 2 * d.size());
  EXPECT_NEAR(d.calibration.mu, 9.81, 0.01);
  // σ is the RMS over all steady driving, the rough stretch included (3.75 s of the ~19 s the
  // steady-motion windows cover): sqrt((15.25·0.05² + 3.75·0.8²) / 19) ≈ 0.357.
  const double sigma = d.calibration.sigma;
  EXPECT_NEAR(sigma, std::sqrt((15.25 * 0.05 * 0.05 + 3.75 * 0.8 * 0.8) / 19.0), 0.03);
  double smooth = 0, rough = 0;
  int ns = 0, nr = 0;
  double hdif_smooth = 0, hdif_rough = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double x = 0.8 * d.time[i];
    if (x > 8.6 && x < 10.4) {
      rough += d.label[i];
      hdif_rough += d.hdif_cost[i];
      ++nr;
    } else if (x < 7.0 || x > 12.0) {
      smooth += d.label[i];
      hdif_smooth += d.hdif_cost[i];
      ++ns;
    }
    EXPECT_FLOAT_EQ(d.velocity[2 * i], 0.8f);
  }
  // For a_z ~ N(μ, s²) the mean of α = erfc(|a_z − μ|/(σ√2)) is 1 − (2/π)·atan(s/σ).
  auto expected = [&](double s) { return 1.0 - 2.0 / 3.14159265358979 * std::atan(s / sigma); };
  EXPECT_NEAR(smooth / ns, expected(0.05), 0.03);  // ≈ 0.91: the ordinary ride is smooth
  EXPECT_NEAR(rough / nr, expected(0.8), 0.05);    // ≈ 0.27
  EXPECT_LT(rough / nr, 0.5 * smooth / ns);
  EXPECT_GT(hdif_rough / nr, 5 * hdif_smooth / ns);
  // The patch under the robot on flat ground: fully known, level.
  const std::size_t mid = d.size() / 4;
  for (int c = 0; c < 100; ++c) {
    EXPECT_EQ(d.patches[mid * 700 + 6 * 100 + c], 1.0f);              // valid mask
    EXPECT_NEAR(d.patches[mid * 700 + 3 * 100 + c], 0.0f, 1e-3);       // slope [deg]
    EXPECT_NEAR(d.patches[mid * 700 + 0 * 100 + c], 139.0f / 255, 1e-5);  // ground's colour
  }
  // Sequences: T = 5 consecutive samples of one drive.
  ASSERT_EQ(d.sequences.size() % 5, 0u);
  EXPECT_EQ(d.sequences.size() / 5, d.size() - 4);
  // Every patch came from one frame 0.5–5.5 m back (the clouds reach 5 m ahead, a patch 0.5 m on).
  ASSERT_EQ(d.view_distance.size(), d.size());
  for (float v : d.view_distance) {
    EXPECT_GE(v, 0.5f);
    EXPECT_LE(v, 5.5f);
  }
  for (std::size_t s = 0; s < d.sequences.size(); s += 5)
    for (int k = 1; k < 5; ++k) EXPECT_EQ(d.sequences[s + k], d.sequences[s + k - 1] + 1);
}

TEST(DatasetBuilder, GapsAndOutOfOrderAreCountedNotHidden) {
  DatasetBuilder b;
  drive(b, "a", 0.8);
  drive(b, "with_gap", 0.8, 1000, 1400);  // 2 s without IMU from t = 105 s
  b.beginTrajectory("late");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  b.addOdometry({10.0, pose, 0.0, 0.0});
  b.addOdometry({9.0, pose, 0.0, 0.0});  // out of order: skipped, counted
  b.addImu({10.0, 9.81});
  b.addImu({10.0, 9.81});                // repeated stamp: skipped, counted
  const Dataset d = b.finish();
  EXPECT_EQ(d.counts.out_of_order, 2u);
  EXPECT_EQ(d.trajectory_names.size(), 3u);
  EXPECT_GT(d.counts.dropped_no_label, 10u);  // the gap
  EXPECT_EQ(d.counts.samples, d.size());
  // No sequence crosses a gap or two drives.
  for (std::size_t s = 0; s < d.sequences.size(); s += 5) {
    EXPECT_EQ(d.trajectory[d.sequences[s]], d.trajectory[d.sequences[s + 4]]);
    EXPECT_NEAR(d.time[d.sequences[s + 4]] - d.time[d.sequences[s]], 0.4f, 1e-3);
  }
}

TEST(DatasetBuilder, NoSteadyMotionIsAClearError) {
  DatasetBuilder b;
  b.beginTrajectory("parked");
  for (int i = 0; i < 100; ++i) {
    b.addOdometry({i * 0.02, Eigen::Isometry3d::Identity(), 0.0, 0.0});
    b.addImu({i * 0.02, 9.81});
  }
  try {
    b.finish();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("steady motion"), std::string::npos);
  }
  DatasetConfig bad;
  bad.sample_period = 0;
  EXPECT_THROW(DatasetBuilder{bad}, std::invalid_argument);
}

#include <filesystem>

#include "trav_costmap/dataset/dataset_io.hpp"

TEST(DatasetIo, RoundTripThroughSafetensors) {
  DatasetBuilder b;
  drive(b, "a", 0.8);
  const Dataset d = b.finish();
  const std::string path = (std::filesystem::temp_directory_path() / "trav_dataset_test.safetensors").string();
  writeDataset(d, b.config(), path);
  const Dataset r = readDataset(path);
  ASSERT_EQ(r.size(), d.size());
  EXPECT_EQ(r.sequences, d.sequences);
  EXPECT_EQ(r.trajectory, d.trajectory);
  EXPECT_EQ(r.trajectory_names, d.trajectory_names);
  EXPECT_EQ(r.label, d.label);
  EXPECT_EQ(r.view_distance, d.view_distance);
  EXPECT_NEAR(r.calibration.sigma, d.calibration.sigma, 1e-6);  // metadata by std::to_string: 6 decimals
  ASSERT_EQ(r.patches.size(), d.patches.size());
  for (std::size_t i = 0; i < d.patches.size(); ++i) {
    // Patches are stored as F16: 11 significant bits.
    EXPECT_NEAR(r.patches[i], d.patches[i], 1e-3 * std::max(1.0f, std::abs(d.patches[i])));
  }
}

TEST(DatasetBuilder, FixedCalibrationLabelsLikeTheTrainingSplit) {
  DatasetConfig cfg;
  cfg.fixed_calibration = RiskCalibration{9.81, 0.05, 0};  // σ at the noise floor: labels move down
  cfg.fixed_hdif_normalization = HdifNormalization{0.0, 100.0};
  DatasetBuilder fixed(cfg), fitted;
  drive(fixed, "a", 0.8);
  drive(fitted, "a", 0.8);
  const Dataset a = fixed.finish(), b = fitted.finish();
  EXPECT_DOUBLE_EQ(a.hdif_normalization.max, 100.0);
  ASSERT_EQ(a.size(), b.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a.label[i];
    mb += b.label[i];
    EXPECT_LT(a.hdif_cost[i], 0.1f);
  }
  EXPECT_DOUBLE_EQ(a.calibration.sigma, 0.05);
  EXPECT_LT(ma / a.size(), mb / b.size() - 0.2);
}

TEST(DatasetBuilder, TiltIsCompensatedWithTheImuOrientation) {
  // A flat drive calibrates μ; a smooth steady climb at 15° (a_z = μ·cos 15° + noise) is labelled
  // as smooth with the IMU's orientation, while without it the slope alone reads as a constant bump.
  const double tilt = 15.0 * 3.14159265358979 / 180.0;
  auto build = [&](bool orientation) {
    DatasetBuilder b;
    drive(b, "flat", 0.05);
    drive(b, "climb", 0.05, -1, -1, tilt, orientation);
    return b.finish();
  };
  const Dataset with = build(true), without = build(false);
  EXPECT_EQ(with.counts.imu_without_orientation, 0u);
  EXPECT_EQ(without.counts.imu_without_orientation, 4001u);
  auto mean_alpha = [](const Dataset& d, int traj) {
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < d.size(); ++i)
      if (d.trajectory[i] == traj) sum += d.label[i], ++n;
    return n ? sum / n : -1.0;
  };
  EXPECT_NEAR(with.calibration.sigma, 0.05, 0.005);
  EXPECT_NEAR(mean_alpha(with, 1), mean_alpha(with, 0), 0.05);  // the climb rides like the flat
  EXPECT_GT(mean_alpha(with, 1), 0.4);                          // uniform α on noise: mean ≈ 0.5
  EXPECT_LT(mean_alpha(without, 1), 0.25);                      // 0.33 m/s² off μ
}

TEST(DatasetBuilder, BalanceKeepsEveryHighCostSequenceAndTheRatio) {
  DatasetBuilder b;
  drive(b, "scene_a_1", 0.8);
  drive(b, "scene_b_1", 0.8);
  Dataset d = b.finish();
  const std::size_t before = d.size(), sequences_before = d.sequences.size() / 5;
  auto count = [](const Dataset& x, int traj, bool high) {
    std::size_t n = 0;
    for (std::size_t s = 0; s < x.sequences.size(); s += 5) {
      const auto last = std::size_t(x.sequences[s + 4]);
      if (x.trajectory[last] == traj && (x.label[last] < 0.5) == high) ++n;
    }
    return n;
  };
  const std::size_t high_a = count(d, 0, true), low_b = count(d, 1, false), high_b = count(d, 1, true);
  ASSERT_GT(high_a, 5u);
  ASSERT_GT(count(d, 0, false), 2 * high_a);  // so that the rule has something to drop
  const auto reports = balanceDataset(d, {{"scene_a", 2.0}}, 0.5, 5, 7);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].drives, 1u);
  EXPECT_EQ(reports[0].high, high_a);
  EXPECT_EQ(reports[0].low_kept, 2 * high_a);
  EXPECT_EQ(count(d, 0, true), high_a);
  EXPECT_EQ(count(d, 0, false), 2 * high_a);
  EXPECT_EQ(count(d, 1, false), low_b);  // no rule for scene_b: untouched
  EXPECT_EQ(count(d, 1, true), high_b);
  EXPECT_LT(d.sequences.size() / 5, sequences_before);
  EXPECT_EQ(d.counts.dropped_balance, before - d.size());
  EXPECT_EQ(d.counts.samples, d.size());
  ASSERT_EQ(d.patches.size(), d.size() * 700);
  // Every sequence is still T consecutive samples of one drive, every sample is used.
  std::vector<bool> used(d.size(), false);
  for (std::size_t s = 0; s < d.sequences.size(); s += 5) {
    for (int k = 0; k < 5; ++k) used[std::size_t(d.sequences[s + k])] = true;
    EXPECT_EQ(d.trajectory[d.sequences[s]], d.trajectory[d.sequences[s + 4]]);
    EXPECT_NEAR(d.time[d.sequences[s + 4]] - d.time[d.sequences[s]], 0.4f, 1e-3);
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
  EXPECT_THROW(balanceDataset(d, {{"", 2.0}}, 0.5, 5), std::invalid_argument);
  EXPECT_THROW(balanceDataset(d, {{"a", 0.0}}, 0.5, 5), std::invalid_argument);
  EXPECT_THROW(balanceDataset(d, {{"a", 1.0}}, 0.5, 3), std::invalid_argument);
}

TEST(DatasetBuilder, FrameViewsAreSingleEarlierFramesInTheDistanceRange) {
  // Clouds that see only 2–5 m ahead of the robot: no single frame from 0.5–1.5 m back sees the
  // ground under the robot, while the whole drive's map does.
  DatasetConfig near_views;
  near_views.view_max_distance = 1.5;
  DatasetBuilder b(near_views);
  drive(b, "blind", 0.8, -1, -1, 0.0, true, 2.0);
  const Dataset none = b.finish();
  EXPECT_EQ(none.size(), 0u);
  EXPECT_GT(none.counts.dropped_sparse_patch, 150u);

  DatasetConfig map;
  map.patch_view = PatchView::kGlobalMap;
  DatasetBuilder m(map);
  drive(m, "blind", 0.8, -1, -1, 0.0, true, 2.0);
  const Dataset all = m.finish();
  EXPECT_GT(all.size(), 150u);
  for (float v : all.view_distance) EXPECT_EQ(v, 0.0f);

  // With the full range, views come from 2–5 m back, chosen at random but the same for a seed.
  DatasetBuilder f1, f2;
  drive(f1, "blind", 0.8, -1, -1, 0.0, true, 2.0);
  drive(f2, "blind", 0.8, -1, -1, 0.0, true, 2.0);
  const Dataset a = f1.finish(), c = f2.finish();
  ASSERT_GT(a.size(), 150u);
  EXPECT_EQ(a.view_distance, c.view_distance);
  EXPECT_EQ(a.patches, c.patches);
  float lo = 1e9f, hi = 0.0f;
  for (float v : a.view_distance) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GE(lo, 1.5f);  // part of the patch's 0.5 m half-width may be seen from 1.5 m
  EXPECT_LE(hi, 5.5f);
  EXPECT_GT(hi - lo, 1.5f);  // a spread, not always the nearest frame
  DatasetConfig other_seed;
  other_seed.view_seed = 7;
  DatasetBuilder f3(other_seed);
  drive(f3, "blind", 0.8, -1, -1, 0.0, true, 2.0);
  EXPECT_NE(f3.finish().view_distance, a.view_distance);
}

TEST(DatasetBuilder, FrameViewsNeedStampsAndValidDistances) {
  DatasetBuilder b;
  SemanticCloud cloud(1, 1);
  EXPECT_THROW(b.addCloud(cloud, Eigen::Isometry3d::Identity()), std::invalid_argument);
  DatasetConfig bad;
  bad.view_min_distance = 3.0;
  bad.view_max_distance = 2.0;
  EXPECT_THROW(DatasetBuilder{bad}, std::invalid_argument);
  EXPECT_THROW(parsePatchView("grid"), std::invalid_argument);
  EXPECT_EQ(parsePatchView("map"), PatchView::kGlobalMap);
  EXPECT_EQ(patchViewName(parsePatchView("frame")), "frame");
}

TEST(DatasetBuilder, RolloverTermCapsTheLabelOnSteepGround) {
  // The same smooth drives with and without the rollover term: on level ground nothing changes, on
  // a steady 45° tilt (margin 1 − tan 45° / tan 53.6° = 0.26) every label is at most the margin.
  const double tilt = 45.0 * M_PI / 180.0, crit = 53.6 * M_PI / 180.0;
  auto build = [&](bool rollover) {
    DatasetConfig cfg;
    if (rollover) cfg.rollover_stability_angle = crit;
    DatasetBuilder b(cfg);
    drive(b, "flat", 0.05);
    drive(b, "steep", 0.05, -1, -1, tilt, true);
    return b.finish();
  };
  const Dataset with = build(true), without = build(false);
  ASSERT_EQ(with.size(), without.size());
  const double margin = rolloverMargin(tilt, crit);
  double steep_without = 0;
  int steep = 0;
  for (std::size_t i = 0; i < with.size(); ++i) {
    if (with.trajectory[i] == 0) {
      EXPECT_FLOAT_EQ(with.label[i], without.label[i]);
    } else {
      EXPECT_LE(with.label[i], margin + 1e-6);
      steep_without += without.label[i];
      ++steep;
    }
  }
  ASSERT_GT(steep, 50);
  EXPECT_GT(steep_without / steep, margin + 0.15);  // without the term the slope reads as smooth
  DatasetConfig bad;
  bad.rollover_stability_angle = 2.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(DatasetBuilder, DrivesBuiltApartAndAppendedEqualOneBuilder) {
  // Frame views are drawn per drive from a seed and the drive's index: the second drive, built in
  // its own builder as trajectory 1, must draw the views it draws in one builder of both drives.
  DatasetBuilder whole;
  drive(whole, "a", 0.8);
  drive(whole, "b", 1.2, -1, -1, 0.0, true, 0.5);
  const Dataset one = whole.finish();

  DatasetBuilder first, second(DatasetConfig{}, 1);
  drive(first, "a", 0.8);
  drive(second, "b", 1.2, -1, -1, 0.0, true, 0.5);
  first.appendDrives(std::move(second));
  EXPECT_EQ(first.trajectoryCount(), 2);
  const Dataset apart = first.finish();
  ASSERT_GT(one.size(), 300u);
  EXPECT_EQ(apart.trajectory_names, one.trajectory_names);
  EXPECT_EQ(apart.patches, one.patches);
  EXPECT_EQ(apart.view_distance, one.view_distance);
  EXPECT_EQ(apart.label, one.label);
  EXPECT_EQ(apart.hdif_cost, one.hdif_cost);
  EXPECT_EQ(apart.trajectory, one.trajectory);
  EXPECT_EQ(apart.sequences, one.sequences);
  EXPECT_EQ(apart.calibration.mu, one.calibration.mu);
  EXPECT_EQ(apart.counts.cloud_points, one.counts.cloud_points);
  EXPECT_EQ(apart.counts.steady_imu, one.counts.steady_imu);

  // A drive built as trajectory 0 appended as trajectory 1 would draw other views: refused.
  DatasetBuilder base, misplaced;
  drive(base, "a", 0.8);
  drive(misplaced, "b", 1.2);
  EXPECT_THROW(base.appendDrives(std::move(misplaced)), std::invalid_argument);
  EXPECT_THROW(DatasetBuilder(DatasetConfig{}, -1), std::invalid_argument);
}
