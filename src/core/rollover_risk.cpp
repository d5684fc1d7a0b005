// Side-slope and rollover risk (include/trav_costmap/core/rollover_risk.hpp).
#include "trav_costmap/core/rollover_risk.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trav_costmap {

double staticStabilityAngle(const StabilityGeometry& g) {
  for (const auto& [value, name] : {std::pair{g.half_track, "half_track"}, {g.half_wheelbase, "half_wheelbase"},
                                    {g.com_height, "com_height"}})
    if (!(std::isfinite(value) && value > 0))
      throw std::invalid_argument(std::string("StabilityGeometry: ") + name + " must be finite and > 0");
  return std::atan(std::min(g.half_track, g.half_wheelbase) / g.com_height);
}

double rolloverMargin(double tilt, double stability_angle) {
  if (!(stability_angle > 0 && stability_angle < M_PI / 2))
    throw std::invalid_argument("rolloverMargin: the stability angle must lie in (0, pi/2) rad");
  if (std::isnan(tilt)) return NAN;
  const double t = std::abs(tilt);
  if (t >= M_PI / 2) return 0.0;
  return std::clamp(1.0 - std::tan(t) / std::tan(stability_angle), 0.0, 1.0);
}

std::vector<double> withRolloverRisk(const std::vector<double>& alpha, const std::vector<double>& up,
                                     double stability_angle) {
  if (alpha.size() != up.size())
    throw std::invalid_argument("withRolloverRisk: " + std::to_string(alpha.size()) + " risk levels but " +
                                std::to_string(up.size()) + " up values");
  std::vector<double> out(alpha.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) {
    const double tilt = std::acos(std::clamp(up[i], -1.0, 1.0));
    out[i] = std::isnan(alpha[i]) ? alpha[i] : std::min(alpha[i], rolloverMargin(tilt, stability_angle));
  }
  return out;
}

}  // namespace trav_costmap
