// rosout prints text outside ASCII as "??": messages that reach ROS logs (often the ROS-free
// core's exception texts, which use ×, ≥, σ, ...) go through asciiLog first.
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <utility>

namespace trav_costmap::ros_adapter {

/// The text with the symbols the project's messages use spelled in ASCII; other non-ASCII
/// characters become '?'.
inline std::string asciiLog(const std::string& text) {
  static const std::pair<const char*, const char*> kSymbols[] = {
      {"×", "x"}, {"≥", ">="}, {"≤", "<="}, {"²", "^2"}, {"→", "->"}, {"←", "<-"}, {"ω", "w"}, {"σ", "sigma"},
      {"μ", "mu"}, {"α", "alpha"}, {"°", " deg"}, {"·", "*"}, {"—", "-"}, {"–", "-"}, {"‖", "|"}, {"√", "sqrt"},
      {"≠", "!="}, {"±", "+-"}, {"…", "..."}, {"’", "'"}};
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += text[i++];
      continue;
    }
    bool matched = false;
    for (const auto& [symbol, ascii] : kSymbols) {
      const std::string s(symbol);
      if (text.compare(i, s.size(), s) == 0) {
        out += ascii;
        i += s.size();
        matched = true;
        break;
      }
    }
    if (matched) continue;
    out += '?';
    ++i;
    while (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) ++i;  // the rest of it
  }
  return out;
}

/// A per-instance log throttle (ROS_*_THROTTLE is one per call site, shared by every instance of a
/// layer or node). Safe to call from any thread: a layer's worker, costmap_2d's update thread and
/// dynamic_reconfigure's may log through one.
class LogThrottle {
 public:
  /// True at the first call and then at most once per `period_s` seconds (steady clock).
  bool ready(double period_s) {
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    if (passed_ && std::chrono::duration<double>(now - last_).count() < period_s) return false;
    passed_ = true;
    last_ = now;
    return true;
  }

 private:
  std::mutex mutex_;
  bool passed_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace trav_costmap::ros_adapter
