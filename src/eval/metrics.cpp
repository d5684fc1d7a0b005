#include "trav_costmap/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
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

}  // namespace trav_costmap::eval
