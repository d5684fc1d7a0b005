#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/dataset/dataset_builder.hpp"

using namespace trav_costmap;

namespace {

// A straight 20 s drive along +x at 0.8 m/s over flat ground seen ahead by the camera, smooth except
// for a rough stretch between x = 8 m and x = 11 m; IMU at 200 Hz, odometry at 50 Hz, clouds at 2 Hz.
Dataset drive(DatasetBuilder& b, const std::string& name, double rough_sigma, int gap_from = -1, int gap_to = -1) {
  b.beginTrajectory(name);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const double speed = 0.8;
  for (int i = 0; i <= 20 * 50; ++i) {
    const double t = 100.0 + i * 0.02;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(speed * (t - 100.0), 0.0, 0.132);
    const double x = pose.translation().x();
    if (x > 8.0 && x < 11.0) pose.rotate(Eigen::AngleAxisd(0.1 * std::sin(20.0 * t), Eigen::Vector3d::UnitY()));  // bumps pitch
    b.addOdometry({t, pose, speed, 0.0});
    if (i % 25 == 0) {  // a cloud: ground from 0.5 m behind to 5 m ahead, 4 cm spacing
      SemanticCloud cloud;
      for (double x = pose.translation().x() - 0.5; x < pose.translation().x() + 5.0; x += 0.04) {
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
      b.addCloud(cloud, Eigen::Isometry3d::Identity());
    }
  }
  for (int i = 0; i <= 20 * 200; ++i) {
    if (i >= gap_from && i < gap_to) continue;
    const double t = 100.0 + i * 0.005;
    const double x = speed * (t - 100.0);
    const double sigma = (x > 8.0 && x < 11.0) ? rough_sigma : 0.05;
    b.addImu({t, 9.81 + sigma * n(rng)});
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
  EXPECT_EQ(d.counts.samples + d.counts.dropped_no_hdif + d.counts.dropped_no_label + d.counts.dropped_sparse_patch, 201u);
  EXPECT_GE(d.size(), 185u);
  ASSERT_EQ(d.patches.size(), d.size() * 700);
  ASSERT_EQ(d.velocity.size(), 2 * d.size());
  EXPECT_NEAR(d.calibration.mu, 9.81, 0.01);
  EXPECT_NEAR(d.calibration.sigma, 0.05, 0.005);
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
  // On smooth ground α is uniform, so the mean of five is about 0.5; rough ground is near 0.
  EXPECT_NEAR(smooth / ns, 0.5, 0.05);
  EXPECT_LT(rough / nr, 0.05);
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
  EXPECT_NEAR(r.calibration.sigma, d.calibration.sigma, 1e-6);
  ASSERT_EQ(r.patches.size(), d.patches.size());
  for (std::size_t i = 0; i < d.patches.size(); ++i) {
    // Patches are stored as F16: 11 significant bits.
    EXPECT_NEAR(r.patches[i], d.patches[i], 1e-3 * std::max(1.0f, std::abs(d.patches[i])));
  }
}

TEST(DatasetBuilder, FixedCalibrationLabelsLikeTheTrainingSplit) {
  DatasetConfig cfg;
  cfg.fixed_calibration = RiskCalibration{9.81, 0.5, 0};  // a rougher robot's σ: labels move up
  cfg.fixed_hdif_normalization = HdifNormalization{0.0, 100.0};
  DatasetBuilder fixed(cfg), fitted;
  drive(fixed, "a", 0.8);
  drive(fitted, "a", 0.8);
  const Dataset a = fixed.finish(), b = fitted.finish();
  EXPECT_DOUBLE_EQ(a.calibration.sigma, 0.5);
  EXPECT_DOUBLE_EQ(a.hdif_normalization.max, 100.0);
  ASSERT_EQ(a.size(), b.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a.label[i];
    mb += b.label[i];
    EXPECT_LT(a.hdif_cost[i], 0.1f);
  }
  EXPECT_GT(ma / a.size(), mb / b.size() + 0.2);
}
