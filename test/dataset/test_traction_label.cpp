// The label's traction term on drives of the simulator itself: a climb the vehicle cannot make
// and level driving, each recorded as trav_dataset reads a bag (IMU, ground-truth odometry, the
// command in force) and labelled by the data set builder.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/dataset/dataset_builder.hpp"
#include "trav_costmap/sim/climb.hpp"
#include "trav_costmap/sim/simulator.hpp"
#include "trav_costmap/sim/world.hpp"

using namespace trav_costmap;

namespace {

constexpr double kPlaneLength = 14.0;  // [m]
constexpr double kStartX = 8.0;        // [m] room below to slide back

// Every sensor sample of a drive, fed to the builder as trav_dataset feeds a bag's messages.
struct Feed : sim::SensorSink {
  DatasetBuilder& builder;
  explicit Feed(DatasetBuilder& b) : builder(b) {}
  void onImu(const sim::ImuSample& s) override {
    ImuSample imu{s.stamp_ns * 1e-9, s.linear_acceleration.z()};
    imu.up = s.orientation.toRotationMatrix()(2, 2);
    builder.addImu(imu);
  }
  void onOdometry(const sim::OdometrySample& o) override {
    const double t = o.stamp_ns * 1e-9;
    builder.addOdometry({t, o.pose, std::hypot(o.linear_velocity.x(), o.linear_velocity.y()), o.angular_velocity.z(),
                         o.linear_velocity.x()});
    builder.addReferenceSpeed(t, o.command.x());
  }
};

// The plane's surface as one cloud in odom (= world), so that every sample has a full patch.
SemanticCloud planeCloud(double slope_deg) {
  SemanticCloud cloud;
  const double k = std::tan(slope_deg * M_PI / 180.0);
  for (double x = 0.0; x <= kPlaneLength; x += 0.05)
    for (double y = -1.9; y <= 1.9; y += 0.05) {
      SemanticPoint p;
      p.x = float(x), p.y = float(y), p.z = float(k * x);
      p.label = semantic::kGround;
      cloud.push_back(p);
    }
  return cloud;
}

// The data set of a drive straight up a bare plane of `slope_deg` at 0.8 m/s for 6 s.
Dataset driveUphill(double slope_deg, bool traction, bool velocity_from_reference = true) {
  DatasetConfig config;
  config.patch_view = PatchView::kGlobalMap;
  config.traction = traction;
  config.velocity_from_reference = velocity_from_reference;
  config.fixed_calibration = RiskCalibration(9.81, 0.117);  // the ride's scale; a climb has no level driving
  DatasetBuilder builder(config);
  builder.beginTrajectory("climb");
  builder.addCloud(planeCloud(slope_deg), Eigen::Isometry3d::Identity());
  sim::SimConfig c;
  c.camera.enabled = false;
  c.routes.clear();
  c.vehicle.urdf = sim::defaultDataDir() + "/urdf/husky_like.urdf";
  sim::Simulator simulator(c, sim::inclinedPlane(kPlaneLength, slope_deg, sim::GroundCondition::kBare));
  Feed feed(builder);
  simulator.setSink(&feed);
  simulator.resetPose(kStartX, 0.0, 0.0);
  simulator.setCommand(0.8, 0.0);
  while (simulator.timeNs() < 6'000'000'000) simulator.step();
  return builder.finish();
}

// The mean label of a drive's samples from 2 s on (the command has settled, the robot is on the
// slope).
double meanLabelUphill(double slope_deg, bool traction) {
  const Dataset data = driveUphill(slope_deg, traction);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data.time[i] < 2.0) continue;
    sum += data.label[i];
    ++n;
  }
  EXPECT_GT(n, 30) << "too few labelled samples at " << slope_deg << " deg";
  return n ? sum / n : NAN;
}

}  // namespace

// Bare ground stops the vehicle between 35 and 36 deg (trav_sim --climb); at 40 deg it spins its
// wheels or slides back while the ride stays smooth, so only the traction term can say so.
TEST(TractionLabel, AStalledClimbIsCostlyAndLevelDrivingIsNot) {
  const double level = meanLabelUphill(0.0, true);
  const double stalled = meanLabelUphill(37.0, true);
  const double stalled_without_traction = meanLabelUphill(37.0, false);
  EXPECT_GT(level, 0.6) << "level driving at 0.8 m/s";
  EXPECT_LT(stalled, 0.1) << "a climb the vehicle cannot make";
  // The same drive labelled without the term: smooth, and cheap. This is what the term is for.
  EXPECT_GT(stalled_without_traction, 0.5);
  // On level ground the wheels roll: the term changes nothing there.
  EXPECT_NEAR(meanLabelUphill(0.0, false), level, 0.02);
}

// The stalled robot was driven at 0.8 m/s: its samples are conditioned on that speed, not on its
// ground speed, which would hand the network the label (a stall's ground speed is about 0, so
// slow would mean costly).
TEST(TractionLabel, SamplesAreConditionedOnTheSpeedTheRobotWasDrivenAt) {
  auto meanSpeed = [](const Dataset& data) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < data.size(); ++i)
      if (data.time[i] >= 2.0) sum += data.velocity[2 * i], ++n;
    return n ? sum / n : NAN;
  };
  EXPECT_NEAR(meanSpeed(driveUphill(37.0, true)), 0.8, 1e-3);
  // Conditioned on the odometry instead: the speed of its slide back, nothing like the command.
  EXPECT_GT(std::abs(meanSpeed(driveUphill(37.0, true, false)) - 0.8), 0.2);
}
