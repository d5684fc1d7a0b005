#include "trav_costmap/costmap/tns.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "trav_costmap/core/checks.hpp"

namespace trav_costmap {

void TnsConfig::validate() const {
  requirePositive(critical_slope_deg, "TnsConfig: critical_slope_deg");
  requirePositive(critical_step, "TnsConfig: critical_step");
  requirePositive(critical_flatness, "TnsConfig: critical_flatness");
  if (!(w_slope >= 0 && w_step >= 0 && w_flatness >= 0) || std::abs(w_slope + w_step + w_flatness - 1.0) > 1e-6) {
    throw std::invalid_argument("TnsConfig: w_slope, w_step and w_flatness must be ≥ 0 and sum to 1");
  }
  for (std::size_t c = 0; c < class_score.size(); ++c) {
    if (!(class_score[c] >= 0.0f && class_score[c] <= 1.0f)) {
      throw std::invalid_argument("TnsConfig: class_score of '" + std::string(kSemanticClasses[c].name) +
                                  "' must be in [0, 1]");
    }
  }
}

void computeTns(const LocalGrid& grid, const TnsConfig& config, TraversabilityGrid& out) {
  config.validate();
  if (!out.geometry().sameCells(grid.geometry())) out = TraversabilityGrid(grid.geometry());
  const float* count = grid.layer(GridLayer::kCount);
  const float* sem = grid.layer(GridLayer::kSemantic);
  const float* slope = grid.layer(GridLayer::kSlope);
  const float* flat = grid.layer(GridLayer::kFlatness);
  const float* hdiff = grid.layer(GridLayer::kHeightDiff);
  const float* z = grid.layer(GridLayer::kMeanZ);
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      const std::size_t i = grid.index(ix, iy);
      if (count[i] <= 0.0f) {
        out.setUnknown(i);
        continue;
      }
      const auto cls = static_cast<std::size_t>(sem[i]);
      if (config.lethal_classes[cls]) {
        out.setLethal(i);
        continue;
      }
      double step = hdiff[i];
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (!grid.contains(ix + dx, iy + dy)) continue;
          const std::size_t j = grid.index(ix + dx, iy + dy);
          if (count[j] > 0.0f) step = std::max(step, static_cast<double>(std::abs(z[j] - z[i])));
        }
      }
      if (slope[i] >= config.critical_slope_deg || step >= config.critical_step ||
          flat[i] >= config.critical_flatness) {
        out.setLethal(i);
        continue;
      }
      const double geo = 1.0 - (config.w_slope * slope[i] / config.critical_slope_deg +
                                config.w_step * step / config.critical_step +
                                config.w_flatness * flat[i] / config.critical_flatness);
      out.set(i, static_cast<float>(std::clamp(config.class_score[cls] * geo, 0.0, 1.0)));
    }
  }
}

}  // namespace trav_costmap
