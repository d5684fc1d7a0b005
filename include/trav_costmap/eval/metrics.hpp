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

#include <cstddef>
#include <cstdint>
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

}  // namespace trav_costmap::eval
