#include "trav_costmap/costmap/output_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

namespace trav_costmap {

OutputCalibration::OutputCalibration(std::vector<float> x, std::vector<float> y, double threshold, std::string origin)
    : x_(std::move(x)), y_(std::move(y)), threshold_(threshold) {
  const std::string where = (origin.empty() ? std::string("output calibration") : origin + ": output calibration");
  if (x_.size() != y_.size() || x_.size() < 2)
    throw std::invalid_argument(where + ": needs at least two knots and as many y as x (got " + std::to_string(x_.size()) +
                                " x, " + std::to_string(y_.size()) + " y)");
  if (!(threshold_ > 0.0 && threshold_ < 1.0))
    throw std::invalid_argument(where + ": threshold must lie in (0, 1), got " + std::to_string(threshold_));
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i]))
      throw std::invalid_argument(where + ": knot " + std::to_string(i) + " is not finite");
    if (y_[i] < 0.0f || y_[i] > 1.0f)
      throw std::invalid_argument(where + ": y[" + std::to_string(i) + "] = " + std::to_string(y_[i]) + " is outside [0, 1]");
    if (i > 0 && !(x_[i] > x_[i - 1]))
      throw std::invalid_argument(where + ": x is not strictly increasing at knot " + std::to_string(i));
    if (i > 0 && y_[i] < y_[i - 1])
      throw std::invalid_argument(where + ": y decreases at knot " + std::to_string(i) + " (the map must be monotone)");
  }
}

OutputCalibration OutputCalibration::fromJson(const std::string& json, const std::string& origin) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (const std::exception& e) {
    throw std::invalid_argument(origin + ": output calibration is not valid JSON: " + e.what());
  }
  auto field = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key))
      throw std::invalid_argument(origin + ": output calibration has no '" + std::string(key) + "'");
    return j.at(key);
  };
  try {
    return OutputCalibration(field("x").get<std::vector<float>>(), field("y").get<std::vector<float>>(),
                             field("threshold").get<double>(), origin);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(origin + ": output calibration has a field of the wrong type: " + e.what());
  }
}

float OutputCalibration::apply(float raw) const {
  if (std::isnan(raw)) return raw;
  if (raw <= x_.front()) return y_.front();
  if (raw >= x_.back()) return y_.back();
  const std::size_t k = std::size_t(std::upper_bound(x_.begin(), x_.end(), raw) - x_.begin());  // x[k-1] <= raw < x[k]
  const float w = (raw - x_[k - 1]) / (x_[k] - x_[k - 1]);
  return y_[k - 1] + w * (y_[k] - y_[k - 1]);
}

void OutputCalibration::apply(float* values, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) values[i] = apply(values[i]);
}

}  // namespace trav_costmap
