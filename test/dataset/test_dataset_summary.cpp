// trav_dataset's summary as text (dataset/summary.hpp) on a small hand-made data set, line by line,
// and its --balance rules read from text (parseBalanceRules).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "trav_costmap/dataset/dataset_builder.hpp"
#include "trav_costmap/dataset/summary.hpp"

using namespace trav_costmap;

namespace {

// Five samples of two drives: "a" with the recording's classes, "b" with the segmenter's.
Dataset smallDataset() {
  Dataset d;
  d.label = {0.05f, 0.15f, 0.95f, 1.0f, 0.45f};
  d.trajectory = {0, 0, 1, 1, 1};
  d.trajectory_names = {"a", "b"};
  d.trajectory_semantics = {Semantics::kTruth, Semantics::kSegmenter};
  d.imu_rate = {200.0, 0.0};
  d.view_distance = {5, 1, 4, 2, 3};
  d.calibration.mu = 9.81;
  d.calibration.sigma = 0.5;
  d.counts.steady_imu = 100;
  d.counts.driving_imu = 300;
  d.counts.dropped_no_label = 1;
  d.counts.dropped_no_hdif = 2;
  d.counts.dropped_sparse_patch = 3;
  d.counts.dropped_no_view = 4;
  d.counts.out_of_order = 5;
  d.counts.dropped_balance = 6;
  d.counts.reference_speeds = 10;
  d.counts.labels_with_slip = 4;
  d.counts.labels_lowered_by_traction = 1;
  return d;
}

const char* const kHistogram =
    "  label histogram (alpha, 0 = rough .. 1 = smooth):\n"
    "    0.0-0.1      1 ##########\n"
    "    0.1-0.2      1 ##########\n"
    "    0.2-0.3      0 \n"
    "    0.3-0.4      0 \n"
    "    0.4-0.5      1 ##########\n"
    "    0.5-0.6      0 \n"
    "    0.6-0.7      0 \n"
    "    0.7-0.8      0 \n"
    "    0.8-0.9      0 \n"
    "    0.9-1.0      2 ####################\n";

std::string balanceError(const std::string& text) {
  try {
    parseBalanceRules(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(DatasetSummary, SemanticsCountsSamplesAndDrivesOfEach) {
  Dataset d = smallDataset();
  EXPECT_EQ(semanticsSummary(d, SemanticsChoice::kMix),
            "  semantics mix: 2 samples of 1 drives with the recording's classes, 3 of 1 with the segmenter's\n");
  d.trajectory.push_back(2);  // a sample of a drive without semantics
  EXPECT_THROW(semanticsSummary(d, SemanticsChoice::kMix), std::out_of_range);
}

TEST(DatasetSummary, LabelsGiveCalibrationHistogramAndCostRatio) {
  const Dataset d = smallDataset();
  EXPECT_EQ(labelSummary(d, 0.5, {}, ""),
            std::string("  IMU calibration: mu = 9.8100 m/s^2 on 100 level steady samples, sigma = 0.5000 m/s^2 on 300 "
                        "steady driving samples\n") +
                kHistogram + "  low:high cost = 0.67:1 (high cost: label < 0.50, 3 samples)\n");
}

TEST(DatasetSummary, LabelsNameTheReferenceTheBalanceAndMissingOrientation) {
  Dataset d = smallDataset();
  d.counts.imu_without_orientation = 7;
  BalanceReport hill{"hill", 2, 4, 20, 8}, none{"forest", 1, 0, 5, 5};
  EXPECT_EQ(labelSummary(d, 0.01, {hill, none}, "train.safetensors"),
            std::string("  IMU calibration from train.safetensors: mu = 9.8100, sigma = 0.5000 m/s^2\n"
                        "  7 IMU samples had no orientation: labelled as if level (no tilt compensation)\n"
                        "  balance 'hill': 2 drives, 4 high-cost sequences, 8 of 20 low-cost kept -> low:high = 2.00:1\n"
                        "  balance 'forest': 1 drives, 0 high-cost sequences, 5 of 5 low-cost kept -> low:high = inf:1\n") +
                kHistogram + "  low:high cost = inf:1 (high cost: label < 0.01, 0 samples)\n");
}

TEST(DatasetSummary, DroppedSamplesViewDistancesAndTraction) {
  Dataset d = smallDataset();
  DatasetConfig config;
  const std::string dropped =
      "  dropped: 1 without a risk label (IMU gap), 2 without a full HDIF window, 3 sparse patches, 4 without an "
      "earlier view, 5 out-of-order stamps, 6 by balancing\n";
  const std::string traction = "  traction: 10 reference speeds; 4 labels with a slip, 1 of them lowered by the traction margin";
  config.patch_view = PatchView::kFrame;
  EXPECT_EQ(droppedSummary(d, config),
            dropped + "  patch views: one frame each, from 1.0 / 3.0 / 5.0 m away (10th / 50th / 90th percentile)\n" +
                traction + "\n");
  config.patch_view = PatchView::kGlobalMap;  // no views to tell of
  config.traction = false;
  EXPECT_EQ(droppedSummary(d, config), dropped + traction + " (--no-traction: not applied)\n");
}

TEST(DatasetSummary, ImuRatePerDriveWithTheLabelWindowsSamples) {
  const Dataset d = smallDataset();
  DatasetConfig config;
  config.label_window = 0.025;
  EXPECT_EQ(imuRateSummary(d, config),
            "  IMU rate a: 200.0 Hz, risk label over 0.025 s = 5 samples\n"
            "  IMU rate b (segmenter): 0.0 Hz, risk label over 0.025 s = 0 samples\n");
}

TEST(DatasetBalanceRules, PatternEqualsRatioCommaSeparated) {
  const std::vector<BalanceRule> rules = parseBalanceRules("hill=2,forest=5.5");
  ASSERT_EQ(rules.size(), 2u);
  EXPECT_EQ(rules[0].pattern, "hill");
  EXPECT_EQ(rules[0].low_per_high, 2.0);
  EXPECT_EQ(rules[1].pattern, "forest");
  EXPECT_EQ(rules[1].low_per_high, 5.5);
  EXPECT_TRUE(parseBalanceRules("").empty());
  for (const std::string bad : {"hill", "=2", "hill=", "hill=2,forest"}) {
    const std::string item = bad == "hill=2,forest" ? "forest" : bad;
    EXPECT_EQ(balanceError(bad), "--balance: '" + item + "' is not PATTERN=RATIO") << bad;
  }
  EXPECT_EQ(balanceError("hill=2x"), "--balance: 'hill=2x': the ratio '2x' is not a number");
  // Not std::stod's bare "stod" for a ratio that does not start with a number.
  EXPECT_EQ(balanceError("hill=x"), "--balance: 'hill=x': the ratio 'x' is not a number");
}
