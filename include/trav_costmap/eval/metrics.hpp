// Costmap quality against ground truth, as the paper's "Costmap Evaluation" defines it.
//
// Ground truth per cell: 1 (passable class: ground, trail, grass, stone) or 0 (trunk, bush, rock,
// fallen trunk), from the simulator's semantics. A prediction is a traversability t ∈ [0, 1] or NaN
// (the method did not observe the cell). Only observed cells count. With threshold 0.5:
//  - Trav. accuracy: of the observed traversable cells, the share predicted t ≥ 0.5;
//  - all-cell accuracy: of all observed cells, the share whose (t ≥ 0.5) equals the truth;
//  - ROC / AUC: traversable is the positive class and t the score; the curve sweeps the threshold,
//    the AUC is the Mann–Whitney statistic (ties count one half), exact;
//  - MSE: mean (t − truth)² over the observed cells.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace trav_costmap::eval {

struct RocPoint {
  double threshold;            ///< t ≥ threshold is "traversable"
  double false_positive_rate;  ///< obstacles called traversable / obstacles
  double true_positive_rate;   ///< traversable called traversable / traversable
};

struct CostmapScores {
  std::size_t cells = 0;        ///< observed cells with a ground truth
  std::size_t traversable = 0;  ///< of which truly traversable
  double trav_accuracy = 0.0;   ///< [0, 1]
  double all_accuracy = 0.0;    ///< [0, 1]
  double auc = 0.0;             ///< [0, 1]; 0.5 when one class is absent
  double mse = 0.0;
  double mean_traversable = 0.0;  ///< mean t on the truly traversable cells (diagnostic)
  double mean_obstacle = 0.0;     ///< mean t on the obstacle cells (diagnostic)
  std::vector<RocPoint> roc;    ///< from (1, 1) at threshold 0 down to (0, 0)
};

/// `truth[i]`: 0 or 1, any other value = no ground truth there (not scored). `prediction[i]`: t or
/// NaN (not observed). @throw std::invalid_argument when the sizes differ or a prediction is
/// outside [0, 1].
CostmapScores scoreCostmap(const std::vector<float>& prediction, const std::vector<std::uint8_t>& truth,
                           double threshold = 0.5, int roc_points = 101);

// --- Intervals ------------------------------------------------------------------------------------
//
// The experiments report 95 % intervals so that a table only orders what its trials can tell apart
// (launch_docs/evaluation.md, "Intervals").

struct Interval {
  double lo = 0.0, hi = 0.0;
  bool contains(double v) const { return v >= lo && v <= hi; }
};

/// Wilson score interval of a success rate k / n at the normal quantile z (1.96: 95 %); [0, 1] for
/// n = 0. @throw std::invalid_argument unless 0 ≤ k ≤ n.
Interval wilsonInterval(int successes, int trials, double z = 1.96);

/// Percentile bootstrap: `units` independent units (trials, or drives) are resampled with
/// replacement `resamples` times; `statistic` gets each resample as a multiplicity per unit and
/// returns the statistic (NaN results are skipped). Returns the (1 − level)/2 and (1 + level)/2
/// quantiles; NaN bounds when no resample gave a number. Seeded: the same seed, the same interval.
Interval bootstrapInterval(std::size_t units, const std::function<double(const std::vector<int>&)>& statistic,
                           std::uint64_t seed, int resamples = 2000, double level = 0.95);

/// Bootstrap interval of the mean of `values` (NaN entries are left out of every resample).
Interval bootstrapMean(const std::vector<double>& values, std::uint64_t seed, int resamples = 2000);

/// A costmap's cells in summable form, for bootstrapping the costmap metrics over drives: t binned
/// at 1/1000 per class (AUC with ties inside a bin), exact sums for MSE and the mean t.
class CostmapTally {
 public:
  static constexpr int kBins = 1001;
  /// Same arguments and checks as scoreCostmap.
  void add(const std::vector<float>& prediction, const std::vector<std::uint8_t>& truth);
  /// this += weight · other.
  void addScaled(const CostmapTally& other, double weight);
  /// Metrics from the bins (AUC to within the bin width; no ROC points).
  CostmapScores scores(double threshold = 0.5) const;

 private:
  std::array<double, kBins> pos_{}, neg_{};
  double cells_ = 0, traversable_ = 0, se_ = 0, sum_pos_ = 0, sum_neg_ = 0;
};

}  // namespace trav_costmap::eval
