#include "trav_costmap/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace trav_costmap::eval {

CostmapScores scoreCostmap(const std::vector<float>& prediction, const std::vector<std::uint8_t>& truth,
                           double threshold, int roc_points) {
  if (prediction.size() != truth.size()) {
    throw std::invalid_argument("scoreCostmap: " + std::to_string(prediction.size()) + " predictions but " +
                                std::to_string(truth.size()) + " ground-truth cells");
  }
  if (roc_points < 2) throw std::invalid_argument("scoreCostmap: roc_points must be ≥ 2");
  CostmapScores s;
  std::vector<std::pair<float, std::uint8_t>> scored;
  std::size_t trav_hit = 0, correct = 0;
  double se = 0.0, sum_pos = 0.0, sum_neg = 0.0;
  for (std::size_t i = 0; i < prediction.size(); ++i) {
    const float t = prediction[i];
    if (std::isnan(t) || truth[i] > 1) continue;
    if (!(t >= 0.0f && t <= 1.0f)) {
      throw std::invalid_argument("scoreCostmap: prediction " + std::to_string(t) + " at cell " + std::to_string(i) +
                                  " is outside [0, 1]");
    }
    const bool positive = truth[i] == 1, called = t >= threshold;
    ++s.cells;
    s.traversable += positive;
    trav_hit += positive && called;
    correct += positive == called;
    se += (t - double(truth[i])) * (t - double(truth[i]));
    (positive ? sum_pos : sum_neg) += t;
    scored.emplace_back(t, truth[i]);
  }
  if (s.cells == 0) return s;
  const std::size_t negatives = s.cells - s.traversable;
  s.trav_accuracy = s.traversable ? double(trav_hit) / double(s.traversable) : 0.0;
  s.all_accuracy = double(correct) / double(s.cells);
  s.mse = se / double(s.cells);
  s.mean_traversable = s.traversable ? sum_pos / double(s.traversable) : 0.0;
  s.mean_obstacle = negatives ? sum_neg / double(negatives) : 0.0;
  // AUC = P(score of a random positive > score of a random negative) + ½ P(equal): ranks with ties.
  std::sort(scored.begin(), scored.end());
  double rank_sum = 0.0;
  for (std::size_t i = 0; i < scored.size();) {
    std::size_t j = i;
    while (j < scored.size() && scored[j].first == scored[i].first) ++j;
    const double mid_rank = 0.5 * double(i + 1 + j);  // ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k)
      if (scored[k].second == 1) rank_sum += mid_rank;
    i = j;
  }
  if (s.traversable == 0 || negatives == 0) {
    s.auc = 0.5;
  } else {
    const double P = double(s.traversable), N = double(negatives);
    s.auc = (rank_sum - P * (P + 1) / 2) / (P * N);
  }
  // ROC: counts at or above each threshold, by binary search in the sorted scores.
  std::vector<std::size_t> pos_above(scored.size() + 1, 0);  // positives in scored[k..]
  for (std::size_t k = scored.size(); k-- > 0;) pos_above[k] = pos_above[k + 1] + (scored[k].second == 1);
  for (int r = 0; r < roc_points; ++r) {
    const double thr = double(r) / double(roc_points - 1);
    const auto it = std::lower_bound(scored.begin(), scored.end(), thr,
                                     [](const std::pair<float, std::uint8_t>& a, double v) { return a.first < v; });
    const std::size_t k = std::size_t(it - scored.begin());
    const double tp = double(pos_above[k]), fp = double(scored.size() - k) - tp;
    s.roc.push_back({thr, negatives ? fp / double(negatives) : 0.0, s.traversable ? tp / double(s.traversable) : 0.0});
  }
  return s;
}

Interval wilsonInterval(int k, int n, double z) {
  if (k < 0 || n < 0 || k > n) throw std::invalid_argument("wilsonInterval: need 0 <= successes <= trials");
  if (n == 0) return {0.0, 1.0};
  const double p = double(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Interval bootstrapInterval(std::size_t units, const std::function<double(const std::vector<int>&)>& statistic,
                           std::uint64_t seed, int resamples, double level) {
  const double nan = std::nan("");
  if (units == 0 || resamples < 1) return {nan, nan};
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, units - 1);
  std::vector<double> stats;
  std::vector<int> counts(units);
  for (int r = 0; r < resamples; ++r) {
    std::fill(counts.begin(), counts.end(), 0);
    for (std::size_t i = 0; i < units; ++i) ++counts[pick(rng)];
    const double v = statistic(counts);
    if (std::isfinite(v)) stats.push_back(v);
  }
  if (stats.empty()) return {nan, nan};
  std::sort(stats.begin(), stats.end());
  auto quantile = [&](double q) {
    const double pos = q * double(stats.size() - 1);
    const std::size_t i = std::size_t(pos);
    const double f = pos - double(i);
    return i + 1 < stats.size() ? stats[i] * (1 - f) + stats[i + 1] * f : stats[i];
  };
  return {quantile((1 - level) / 2), quantile((1 + level) / 2)};
}

Interval bootstrapMean(const std::vector<double>& values, std::uint64_t seed, int resamples) {
  return bootstrapInterval(values.size(), [&](const std::vector<int>& counts) {
    double sum = 0, n = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) continue;
      sum += counts[i] * values[i];
      n += counts[i];
    }
    return n > 0 ? sum / n : std::nan("");
  }, seed, resamples);
}

void CostmapTally::add(const std::vector<float>& prediction, const std::vector<std::uint8_t>& truth) {
  if (prediction.size() != truth.size()) throw std::invalid_argument("CostmapTally: prediction and truth sizes differ");
  for (std::size_t i = 0; i < prediction.size(); ++i) {
    const float t = prediction[i];
    if (std::isnan(t) || truth[i] > 1) continue;
    if (!(t >= 0.0f && t <= 1.0f)) throw std::invalid_argument("CostmapTally: prediction outside [0, 1]");
    const int bin = std::min(kBins - 1, int(std::floor(double(t) * (kBins - 1) + 1e-9)));
    const bool positive = truth[i] == 1;
    (positive ? pos_ : neg_)[std::size_t(bin)] += 1;
    cells_ += 1;
    traversable_ += positive;
    se_ += (t - double(truth[i])) * (t - double(truth[i]));
    (positive ? sum_pos_ : sum_neg_) += t;
  }
}

void CostmapTally::addScaled(const CostmapTally& o, double w) {
  for (int b = 0; b < kBins; ++b) {
    pos_[std::size_t(b)] += w * o.pos_[std::size_t(b)];
    neg_[std::size_t(b)] += w * o.neg_[std::size_t(b)];
  }
  cells_ += w * o.cells_;
  traversable_ += w * o.traversable_;
  se_ += w * o.se_;
  sum_pos_ += w * o.sum_pos_;
  sum_neg_ += w * o.sum_neg_;
}

CostmapScores CostmapTally::scores(double threshold) const {
  CostmapScores s;
  s.cells = std::size_t(std::llround(cells_));
  s.traversable = std::size_t(std::llround(traversable_));
  if (cells_ <= 0) return s;
  const double negatives = cells_ - traversable_;
  const int split = int(std::ceil(threshold * (kBins - 1) - 1e-9));  // bins ≥ split are called traversable
  double hit = 0, correct_neg = 0, neg_below = 0, pairs = 0;
  for (int b = 0; b < kBins; ++b) {
    const double p = pos_[std::size_t(b)], n = neg_[std::size_t(b)];
    if (b >= split) hit += p;
    else correct_neg += n;
    pairs += p * (neg_below + 0.5 * n);  // positives above the negatives of lower bins, ties half
    neg_below += n;
  }
  s.trav_accuracy = traversable_ > 0 ? hit / traversable_ : 0.0;
  s.all_accuracy = (hit + correct_neg) / cells_;
  s.mse = se_ / cells_;
  s.mean_traversable = traversable_ > 0 ? sum_pos_ / traversable_ : 0.0;
  s.mean_obstacle = negatives > 0 ? sum_neg_ / negatives : 0.0;
  s.auc = (traversable_ > 0 && negatives > 0) ? pairs / (traversable_ * negatives) : 0.5;
  return s;
}

}  // namespace trav_costmap::eval
