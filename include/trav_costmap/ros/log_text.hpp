// rosout prints text outside ASCII as "??": messages that reach ROS logs (often the ROS-free
// core's exception texts, which use ×, ≥, σ, ...) go through asciiLog first.
#pragma once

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

}  // namespace trav_costmap::ros_adapter
