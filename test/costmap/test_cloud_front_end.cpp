// CloudFrontEnd (costmap/cloud_front_end.hpp): the checks, class recovery, decimation, levelling
// and accumulation every caller of the pipeline shares; and InputHealth, the node's and the layer's
// staleness rule.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/clouds.hpp"
#include "trav_costmap/costmap/cloud_front_end.hpp"

using namespace trav_costmap;

namespace {

CostmapConfig tnsConfig() {
  CostmapConfig c;
  c.method.method = "tns";
  return c;
}

// Flat ground around the robot with a trunk 2 m ahead.
SemanticCloud groundWithTrunk() {
  SemanticCloud cloud;
  test::forEachLatticePoint([&](double x, double y) {
    if (std::abs(x) < 3.0 && std::abs(y) < 3.0) cloud.push_back(test::point(x, y, 0.0));
  });
  for (double z = 0.0; z < 1.0; z += 0.05) cloud.push_back(test::point(2.02, 0.02, z, semantic::kTrunk));
  return cloud;
}

}  // namespace

TEST(CloudFrontEnd, GivesThePipelinesResultForALevelledCloud) {
  CloudFrontEnd front(tnsConfig());
  std::string error;
  ASSERT_EQ(front.process(groundWithTrunk(), CloudFields{}, CloudPoses{}, Velocity{0.5, 0.0}, "test", error),
            CloudOutcome::kPredicted)
      << error;
  CostmapPipeline direct(tnsConfig().pipeline, makeMethod(tnsConfig().method));
  const TraversabilityGrid& expected = direct.update(groundWithTrunk(), Velocity{0.5, 0.0});
  ASSERT_EQ(front.result().numCells(), expected.numCells());
  for (std::size_t i = 0; i < expected.numCells(); ++i) {
    ASSERT_EQ(front.result().state(i), expected.state(i)) << i;
  }
  EXPECT_GT(front.result().numLethal(), 0u);  // the trunk
  EXPECT_EQ(front.times().stages.front().first, "prepare");
}

TEST(CloudFrontEnd, PlacesTheCloudWithItsPose) {
  CloudFrontEnd front(tnsConfig());
  SemanticCloud raised = groundWithTrunk();
  for (auto& p : raised) p.z += 1.5f;  // a sensor frame 1.5 m above the robot
  CloudPoses poses;
  poses.levelled_from_cloud.translation() = Eigen::Vector3d(0.0, 0.0, -1.5);
  std::string error;
  ASSERT_EQ(front.process(raised, CloudFields{}, poses, Velocity{}, "test", error), CloudOutcome::kPredicted) << error;
  int ix = 0, iy = 0;
  ASSERT_TRUE(front.grid().cellOf(1.02, 1.02, ix, iy));
  EXPECT_NEAR(front.grid().at(GridLayer::kMeanZ, ix, iy), 0.0, 1e-5);  // float sums of 1.5 - 1.5
}

TEST(CloudFrontEnd, RejectsCloudsItCannotUseAndSaysWhy) {
  CloudFrontEnd front(tnsConfig());
  std::string error;
  SemanticCloud nan_cloud;
  nan_cloud.push_back(test::point(NAN, 0.0, 0.0));
  EXPECT_EQ(front.process(nan_cloud, CloudFields{}, CloudPoses{}, Velocity{}, "/points", error),
            CloudOutcome::kNoFinitePoints);
  EXPECT_NE(error.find("cloud on /points has 1 points and none with finite x, y, z"), std::string::npos) << error;
  SemanticCloud unknown = groundWithTrunk();
  for (auto& p : unknown) p.label = semantic::kUnknown;
  EXPECT_EQ(front.process(unknown, CloudFields{}, CloudPoses{}, Velocity{}, "/points", error),
            CloudOutcome::kUnlabelled);
  // The same cloud without a label field is geometry only, not a failed segmentation.
  EXPECT_EQ(front.process(unknown, CloudFields{false, false, 0}, CloudPoses{}, Velocity{}, "/points", error),
            CloudOutcome::kPredicted);
  EXPECT_NE(front.takeOneTimeWarning().find("neither a 'label' nor an 'rgb' field"), std::string::npos);
  SemanticCloud far;
  far.push_back(test::point(40.0, 0.0, 0.0));
  EXPECT_EQ(front.process(far, CloudFields{}, CloudPoses{}, Velocity{}, "/points", error),
            CloudOutcome::kNothingObserved);
  auto no_pose = [](CloudPoses&, std::string& why) { return why = "no tf", false; };
  EXPECT_EQ(front.process(groundWithTrunk(), CloudFields{}, no_pose, Velocity{}, "/points", error),
            CloudOutcome::kNoTransform);
  EXPECT_EQ(error, "no tf");
}

TEST(CloudFrontEnd, RecoversClassesFromDisplayColoursAndDecimates) {
  CostmapConfig c = tnsConfig();
  c.max_points = 5000;
  CloudFrontEnd front(c);
  SemanticCloud cloud = groundWithTrunk();
  const std::size_t n = cloud.size();
  for (auto& p : cloud) p.label = semantic::kUnknown;  // the colours still say trunk and ground
  std::string error;
  ASSERT_EQ(front.process(cloud, CloudFields{false, true, 0}, CloudPoses{}, Velocity{}, "/points", error),
            CloudOutcome::kPredicted)
      << error;
  const std::string warning = front.takeOneTimeWarning();
  // The last warning of the update: decimation (the colour warning came first and was replaced).
  EXPECT_NE(warning.find("more than max_points = 5000: keeping one point in " + std::to_string((n + 4999) / 5000)),
            std::string::npos)
      << warning;
  EXPECT_GT(front.result().numLethal(), 0u);  // the trunk's class came back from its colour
  EXPECT_LE(front.gridStats().input_points, 5000u);
  EXPECT_EQ(front.takeOneTimeWarning(), "");
}

TEST(CloudFrontEnd, AccumulationJudgesMapCloudsFromOnePoint) {
  CostmapConfig c = tnsConfig();
  ASSERT_GT(c.pipeline.safety_net.min_points, kMapCloudMinPoints);
  EXPECT_EQ(CloudFrontEnd(c).config().pipeline.safety_net.min_points, c.pipeline.safety_net.min_points);
  c.accumulate = "octomap";
  CloudFrontEnd front(c);
  EXPECT_EQ(front.config().pipeline.safety_net.min_points, kMapCloudMinPoints);
  ASSERT_NE(front.octomap(), nullptr);
  std::string error;
  ASSERT_EQ(front.process(groundWithTrunk(), CloudFields{}, CloudPoses{}, Velocity{}, "/points", error),
            CloudOutcome::kPredicted)
      << error;
  EXPECT_GT(front.octomap()->numOccupiedLeaves(), 0u);
  EXPECT_EQ(front.times().stages.at(1).first, "octomap");
}

TEST(InputHealth, StaleWithoutAUsableFrameForLongerThanTheRate) {
  InputHealth h(1.0);
  EXPECT_TRUE(h.stale(0.0));  // nothing yet
  h.received(false);
  h.record(CloudOutcome::kPredicted, 10.0);
  EXPECT_FALSE(h.stale(10.9));
  EXPECT_TRUE(h.stale(11.1));
  h.received(false);
  h.record(CloudOutcome::kNoTransform, 11.0, "no tf");  // a rejected cloud is no fresh input
  EXPECT_TRUE(h.stale(11.1));
  EXPECT_EQ(h.message(11.1).rfind("stale: no usable frame for more than 1 s; received 2, predicted 1", 0), 0u)
      << h.message(11.1);
  EXPECT_EQ(h.message(10.5), "received 2, predicted 1, no_transform 1");
  bool has_rejection = false;
  for (const auto& [key, value] : h.values(11.5)) {
    if (key == "last_rejection") has_rejection = value == "no tf";
    if (key == "age_of_last_frame_s") {
      EXPECT_NEAR(std::stod(value), 1.5, 1e-6);
    }
  }
  EXPECT_TRUE(has_rejection);
  EXPECT_FALSE(InputHealth(0.0).stale(100.0));  // 0: never stale
}
