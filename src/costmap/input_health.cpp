#include "trav_costmap/costmap/input_health.hpp"

#include <cstdio>

namespace trav_costmap {

const char* cloudOutcomeName(CloudOutcome outcome) {
  switch (outcome) {
    case CloudOutcome::kPredicted: return "predicted";
    case CloudOutcome::kMalformed: return "malformed";
    case CloudOutcome::kNoFinitePoints: return "no_finite_points";
    case CloudOutcome::kUnlabelled: return "unlabelled";
    case CloudOutcome::kNoTransform: return "no_transform";
    case CloudOutcome::kNothingObserved: return "nothing_observed";
    case CloudOutcome::kFailed: return "failed";
  }
  return "?";
}

std::uint64_t CloudCounts::rejected() const {
  std::uint64_t n = 0;
  for (int i = 1; i < kNumCloudOutcomes; ++i) n += by_outcome[i];
  return n;
}

std::string CloudCounts::summary() const {
  std::string s = "received " + std::to_string(received);
  auto item = [&s](const char* name, std::uint64_t n) {
    if (n > 0) s += std::string(", ") + name + " " + std::to_string(n);
  };
  item("predicted", by_outcome[0]);
  item("superseded", superseded);
  item("disabled", disabled);
  for (int i = 1; i < kNumCloudOutcomes; ++i) item(cloudOutcomeName(static_cast<CloudOutcome>(i)), by_outcome[i]);
  return s;
}

void InputHealth::received(bool replaces_waiting) {
  ++counts_.received;
  if (replaces_waiting) ++counts_.superseded;
}

void InputHealth::record(CloudOutcome outcome, double received_at, const std::string& error) {
  counts_.add(outcome);
  if (outcome == CloudOutcome::kPredicted) {
    last_usable_ = received_at;
  } else {
    last_error_ = error;
  }
}

bool InputHealth::stale(double now) const {
  if (expected_update_rate_ <= 0.0) return false;
  const double a = age(now);
  return a < 0.0 || a > expected_update_rate_;
}

std::string InputHealth::message(double now) const {
  if (!stale(now)) return counts_.summary();
  char limit[32];
  std::snprintf(limit, sizeof limit, "%g", expected_update_rate_);
  return std::string("stale: no usable frame for more than ") + limit + " s; " + counts_.summary();
}

std::vector<std::pair<std::string, std::string>> InputHealth::values(double now) const {
  std::vector<std::pair<std::string, std::string>> v;
  v.emplace_back("received", std::to_string(counts_.received));
  v.emplace_back("superseded", std::to_string(counts_.superseded));
  for (int i = 0; i < kNumCloudOutcomes; ++i) {
    v.emplace_back(cloudOutcomeName(static_cast<CloudOutcome>(i)), std::to_string(counts_.by_outcome[i]));
  }
  const double a = age(now);
  v.emplace_back("age_of_last_frame_s", a < 0.0 ? "none" : std::to_string(a));
  if (!last_error_.empty()) v.emplace_back("last_rejection", last_error_);
  return v;
}

}  // namespace trav_costmap
