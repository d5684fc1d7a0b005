// What became of each cloud, and whether the input is healthy: the counts, the staleness rule and
// the diagnostics' contents that traversability_node and the layer plugin both report (ROS-free,
// times in seconds of any one clock).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace trav_costmap {

/// What became of one cloud. Everything but kPredicted leaves the previous result in place.
enum class CloudOutcome : int {
  kPredicted = 0,    ///< a result with at least one observed cell
  kMalformed,        ///< the message's layout or fields cannot be read
  kNoFinitePoints,   ///< no point has finite x, y, z (e.g. a driver's all-NaN cloud)
  kUnlabelled,       ///< a label field, but every finite point is unknown (0): the segmentation failed
  kNoTransform,      ///< the cloud could not be placed (no transform at its stamp)
  kNothingObserved,  ///< no point fell into the grid (all too high, too far, or filtered)
  kFailed,           ///< the prediction itself threw
};
inline constexpr int kNumCloudOutcomes = 7;
/// Short snake_case name, for logs and diagnostics ("predicted", "no_finite_points", ...).
const char* cloudOutcomeName(CloudOutcome outcome);

/// How many clouds met each outcome, plus those replaced by a newer cloud before they were used
/// (`superseded`) and those dropped while the consumer was disabled.
struct CloudCounts {
  std::array<std::uint64_t, kNumCloudOutcomes> by_outcome{};
  std::uint64_t received = 0, superseded = 0, disabled = 0;
  void add(CloudOutcome o) { ++by_outcome[static_cast<int>(o)]; }
  std::uint64_t count(CloudOutcome o) const { return by_outcome[static_cast<int>(o)]; }
  /// Clouds that produced no result (every outcome but kPredicted).
  std::uint64_t rejected() const;
  /// "received 12, predicted 9, superseded 1, no_finite_points 2" (zero counts left out).
  std::string summary() const;
};

/// One input (a topic): its counts, when it last gave a usable frame, and its last rejection.
/// Stale when it has given no usable frame for longer than `expected_update_rate` (0: never stale),
/// measured from the receipt of that frame's message.
class InputHealth {
 public:
  explicit InputHealth(double expected_update_rate = 0.0) : expected_update_rate_(expected_update_rate) {}

  /// A message arrived at `now`; `replaces_waiting`: it replaces one that was never used.
  void received(bool replaces_waiting);
  /// What became of a message received at `received_at`; a rejection keeps `error`.
  void record(CloudOutcome outcome, double received_at, const std::string& error = {});

  double expectedUpdateRate() const { return expected_update_rate_; }
  const CloudCounts& counts() const { return counts_; }
  CloudCounts& counts() { return counts_; }
  const std::string& lastRejection() const { return last_error_; }
  /// Seconds since the last usable frame's receipt; negative when there was none.
  double age(double now) const { return last_usable_ < 0.0 ? -1.0 : now - last_usable_; }
  /// Receipt time of the last usable frame; negative when none.
  double lastUsable() const { return last_usable_; }
  bool stale(double now) const;
  /// The diagnostics' message: "stale: no usable frame for more than 1 s; received 12, ..." or the
  /// counts alone.
  std::string message(double now) const;
  /// The diagnostics' key-value pairs: received, superseded, one per outcome, age_of_last_frame_s
  /// ("none" before the first), and last_rejection when there was one.
  std::vector<std::pair<std::string, std::string>> values(double now) const;

 private:
  double expected_update_rate_;
  CloudCounts counts_;
  double last_usable_ = -1.0;
  std::string last_error_;
};

}  // namespace trav_costmap
