#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "trav_costmap/eval/metrics.hpp"

using namespace trav_costmap::eval;

TEST(CostmapMetrics, PerfectInvertedAndConstantPredictors) {
  const std::vector<std::uint8_t> truth = {1, 1, 1, 0, 0, 1, 0, 1};
  std::vector<float> perfect(truth.begin(), truth.end()), inverted;
  for (auto t : truth) inverted.push_back(1.0f - t);
  const CostmapScores p = scoreCostmap(perfect, truth);
  EXPECT_EQ(p.cells, 8u);
  EXPECT_EQ(p.traversable, 5u);
  EXPECT_DOUBLE_EQ(p.trav_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(p.all_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(p.auc, 1.0);
  EXPECT_DOUBLE_EQ(p.mse, 0.0);
  const CostmapScores q = scoreCostmap(inverted, truth);
  EXPECT_DOUBLE_EQ(q.trav_accuracy, 0.0);
  EXPECT_DOUBLE_EQ(q.all_accuracy, 0.0);
  EXPECT_DOUBLE_EQ(q.auc, 0.0);
  EXPECT_DOUBLE_EQ(q.mse, 1.0);
  // A constant 0.7: every cell called traversable; ties make the AUC exactly one half.
  const CostmapScores c = scoreCostmap(std::vector<float>(8, 0.7f), truth);
  EXPECT_DOUBLE_EQ(c.trav_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(c.all_accuracy, 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(c.auc, 0.5);
  EXPECT_NEAR(c.mse, (5 * 0.09 + 3 * 0.49) / 8.0, 1e-6);
  EXPECT_NEAR(c.mean_traversable, 0.7, 1e-6);
  EXPECT_NEAR(c.mean_obstacle, 0.7, 1e-6);
  EXPECT_DOUBLE_EQ(p.mean_traversable, 1.0);
  EXPECT_DOUBLE_EQ(p.mean_obstacle, 0.0);
}

TEST(CostmapMetrics, ThresholdIsInclusiveAndUnobservedCellsDoNotCount) {
  const std::vector<std::uint8_t> truth = {1, 1, 0, 0, 2, 1};
  const std::vector<float> pred = {0.5f, 0.49f, 0.2f, NAN, 0.9f, NAN};
  const CostmapScores s = scoreCostmap(pred, truth);
  EXPECT_EQ(s.cells, 3u);        // NaN predictions and the cell without ground truth (2) skipped
  EXPECT_EQ(s.traversable, 2u);
  EXPECT_DOUBLE_EQ(s.trav_accuracy, 0.5);  // 0.5 counts as traversable, 0.49 does not
  EXPECT_DOUBLE_EQ(s.all_accuracy, 2.0 / 3.0);
}

TEST(CostmapMetrics, AucMatchesPairCountingAndRocIsMonotone) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<float> pred(400);
  std::vector<std::uint8_t> truth(400);
  for (std::size_t i = 0; i < pred.size(); ++i) {
    truth[i] = u(rng) < 0.6f;
    pred[i] = std::round(std::clamp(0.5f * u(rng) + (truth[i] ? 0.3f : 0.0f), 0.0f, 1.0f) * 20) / 20;  // ties
  }
  double pairs = 0, wins = 0;
  for (std::size_t i = 0; i < pred.size(); ++i)
    for (std::size_t j = 0; j < pred.size(); ++j)
      if (truth[i] == 1 && truth[j] == 0) {
        pairs += 1;
        wins += pred[i] > pred[j] ? 1.0 : pred[i] == pred[j] ? 0.5 : 0.0;
      }
  const CostmapScores s = scoreCostmap(pred, truth);
  EXPECT_NEAR(s.auc, wins / pairs, 1e-12);
  ASSERT_EQ(s.roc.size(), 101u);
  EXPECT_DOUBLE_EQ(s.roc.front().true_positive_rate, 1.0);  // threshold 0: everything positive
  EXPECT_DOUBLE_EQ(s.roc.front().false_positive_rate, 1.0);
  for (std::size_t k = 1; k < s.roc.size(); ++k) {
    EXPECT_LE(s.roc[k].true_positive_rate, s.roc[k - 1].true_positive_rate);
    EXPECT_LE(s.roc[k].false_positive_rate, s.roc[k - 1].false_positive_rate);
  }
  // The curve at 0.5 is the binary classification the accuracies use.
  EXPECT_NEAR(s.roc[50].true_positive_rate, s.trav_accuracy, 1e-12);
}

TEST(CostmapMetrics, BadInputIsNamed) {
  EXPECT_THROW(scoreCostmap({0.5f}, {1, 0}), std::invalid_argument);
  EXPECT_THROW(scoreCostmap({1.5f}, {1}), std::invalid_argument);
  EXPECT_THROW(scoreCostmap({-0.1f}, {1}), std::invalid_argument);
  const CostmapScores empty = scoreCostmap({NAN}, {1});
  EXPECT_EQ(empty.cells, 0u);
}
