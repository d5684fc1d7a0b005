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

TEST(Intervals, WilsonMatchesTheTextbookValues) {
  const Interval seven_of_eight = wilsonInterval(7, 8);
  EXPECT_NEAR(seven_of_eight.lo, 0.529, 1e-3);
  EXPECT_NEAR(seven_of_eight.hi, 0.978, 1e-3);
  const Interval none = wilsonInterval(0, 10), all = wilsonInterval(10, 10);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.278, 1e-3);
  EXPECT_NEAR(all.lo, 0.722, 1e-3);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  // More trials at the same rate: a narrower interval that still holds the rate.
  const Interval many = wilsonInterval(70, 80);
  EXPECT_LT(many.hi - many.lo, seven_of_eight.hi - seven_of_eight.lo);
  EXPECT_TRUE(many.contains(0.875));
  EXPECT_DOUBLE_EQ(wilsonInterval(0, 0).hi, 1.0);
  EXPECT_THROW(wilsonInterval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilsonInterval(-1, 2), std::invalid_argument);
}

TEST(Intervals, BootstrapMeanIsSeededAndShrinksWithTheSample) {
  std::vector<double> small, large;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(10.0, 2.0);
  for (int i = 0; i < 10; ++i) small.push_back(noise(rng));
  for (int i = 0; i < 400; ++i) large.push_back(noise(rng));
  const Interval a = bootstrapMean(small, 1), b = bootstrapMean(small, 1), c = bootstrapMean(large, 1);
  EXPECT_DOUBLE_EQ(a.lo, b.lo);
  EXPECT_DOUBLE_EQ(a.hi, b.hi);
  EXPECT_LT(a.lo, a.hi);
  EXPECT_LT(c.hi - c.lo, 0.5 * (a.hi - a.lo));
  EXPECT_TRUE(c.contains(10.0)) << c.lo << " .. " << c.hi;
  // The 95 % interval of a mean of 400 draws with σ = 2 is about ±1.96 · 2 / 20 = ±0.2.
  EXPECT_NEAR(c.hi - c.lo, 0.39, 0.08);
  const Interval constant = bootstrapMean({4.0, 4.0, 4.0, NAN}, 2);
  EXPECT_DOUBLE_EQ(constant.lo, 4.0);
  EXPECT_DOUBLE_EQ(constant.hi, 4.0);
  EXPECT_TRUE(std::isnan(bootstrapMean({}, 1).lo));
}

TEST(Intervals, TallyScoresMatchTheExactScores) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> p1, p2;
  std::vector<std::uint8_t> t1, t2;
  for (int i = 0; i < 3000; ++i) {
    const bool pos = u(rng) < 0.7f;
    const float t = pos ? std::sqrt(u(rng)) : u(rng) * u(rng);
    (i % 3 ? p1 : p2).push_back(i % 97 == 0 ? NAN : t);
    (i % 3 ? t1 : t2).push_back(pos);
  }
  CostmapTally one, two, both;
  one.add(p1, t1);
  two.add(p2, t2);
  both.addScaled(one, 1.0);
  both.addScaled(two, 1.0);
  std::vector<float> p = p1;
  p.insert(p.end(), p2.begin(), p2.end());
  std::vector<std::uint8_t> t = t1;
  t.insert(t.end(), t2.begin(), t2.end());
  const CostmapScores exact = scoreCostmap(p, t), binned = both.scores();
  EXPECT_EQ(binned.cells, exact.cells);
  EXPECT_EQ(binned.traversable, exact.traversable);
  EXPECT_NEAR(binned.trav_accuracy, exact.trav_accuracy, 1e-12);
  EXPECT_NEAR(binned.all_accuracy, exact.all_accuracy, 1e-12);
  EXPECT_NEAR(binned.mse, exact.mse, 1e-9);
  EXPECT_NEAR(binned.mean_obstacle, exact.mean_obstacle, 1e-6);
  EXPECT_NEAR(binned.auc, exact.auc, 2e-3);
  // Weights are multiplicities: twice the same drive scores like once.
  CostmapTally twice;
  twice.addScaled(one, 2.0);
  EXPECT_NEAR(twice.scores().auc, one.scores().auc, 1e-12);
  EXPECT_EQ(twice.scores().cells, 2 * one.scores().cells);
  EXPECT_THROW(one.add({1.5f}, {1}), std::invalid_argument);
}
