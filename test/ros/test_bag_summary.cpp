// trav_dataset's counts summary (ros_adapter::readingSummary): the data set's lines with those of
// reading the bags among them, in their order, and the optional ones only where they apply.
#include <gtest/gtest.h>

#include <string>

#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/dataset/dataset_io.hpp"
#include "trav_costmap/dataset/summary.hpp"
#include "trav_costmap/ros/bag_drives.hpp"

using namespace trav_costmap;
using ros_adapter::BagReport;

namespace {

Dataset oneDrive() {
  Dataset d;
  d.label = {0.5f, 0.9f};
  d.trajectory = {0, 0};
  d.trajectory_names = {"forest"};
  d.trajectory_semantics = {Semantics::kTruth};
  d.imu_rate = {200.0};
  d.view_distance = {1.0f, 2.0f};
  d.counts.clouds = 80;
  d.segmenter = "fastscnn.safetensors";
  return d;
}

}  // namespace

TEST(BagSummary, CloudsAndGapsBetweenTheDataSetsLines) {
  const Dataset d = oneDrive();
  const DatasetConfig config;
  BagReport total;
  total.tf_failures = 1;
  total.unlabelled_clouds = 2;
  total.imu_gaps = 3;
  total.odom_gaps = 4;
  EXPECT_EQ(ros_adapter::readingSummary(d, config, total, nullptr),
            droppedSummary(d, config) +
                "  clouds: 80 placed, 1 without transform, 2 without labels; gaps: 3 IMU, 4 odometry\n" +
                imuRateSummary(d, config) + countsJson(d.counts) + "\n");
}

TEST(BagSummary, LabelMapAndSegmenterLinesWhereTheyApply) {
  const Dataset d = oneDrive();
  const DatasetConfig config;
  const LabelMap map = LabelMap::fromYamlText("name: mine\nmap:\n  7: ground\n  8: low_grass\n");
  BagReport total;
  total.unmapped_points = 12;
  total.segmented_frames = 30;
  total.segmenter_seconds = 0.06;
  total.unmatched_frames = 2;
  total.bad_frames = 1;
  const std::string base = droppedSummary(d, config) +
                           "  clouds: 80 placed, 0 without transform, 0 without labels; gaps: 0 IMU, 0 odometry\n" +
                           imuRateSummary(d, config);
  const std::string map_line =
      "  label map 'mine': 2 ids mapped; 12 points carried an id it does not map (taken as unknown)\n";
  const std::string segmenter_line =
      "  segmenter fastscnn.safetensors: 30 camera frames in 0.1 s, 2.0 ms per frame (Fast-SCNN, obstacle spreading, "
      "cloud); skipped: 2 without depth or camera_info within 0.05 s, 1 refused\n";
  const std::string json = countsJson(d.counts) + "\n";
  EXPECT_EQ(ros_adapter::readingSummary(d, config, total, &map), base + map_line + segmenter_line + json);
  total.compared_pixels = 200;
  total.agreeing_pixels = 103;
  EXPECT_EQ(ros_adapter::readingSummary(d, config, total, nullptr),
            base + segmenter_line +
                "  segmenter labels agree with the recording's semantic images on 51.5 % of the pixels with a depth return\n" +
                json);
  // Every frame skipped is still a segmenter that ran.
  total = BagReport{};
  total.bad_frames = 1;
  EXPECT_NE(ros_adapter::readingSummary(d, config, total, nullptr).find("  segmenter fastscnn.safetensors: 0 camera frames"),
            std::string::npos);
}
