// A small command-line option parser shared by the trav_* programs: `--name value` and `--flag`,
// `--help` printing the usage, and errors that name the offending option; and parsers of option
// values made of several numbers (test/tools/test_cli.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace trav_costmap::cli {

class Options {
 public:
  /// `usage` is printed for --help; `known` lists the value options, `flags` the boolean ones.
  Options(int argc, char** argv, int first, std::string usage, std::vector<std::string> known,
          std::vector<std::string> flags = {})
      : usage_(std::move(usage)) {
    for (int i = first; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") {
        help_ = true;
        continue;
      }
      if (a.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + a + "'");
      const std::string name = a.substr(2);
      if (contains(flags, name)) {
        values_[name] = "1";
      } else if (contains(known, name)) {
        if (i + 1 >= argc) throw std::invalid_argument("option --" + name + " needs a value");
        values_[name] = argv[++i];
      } else {
        throw std::invalid_argument("unknown option '" + a + "' (see --help)");
      }
    }
  }

  /// True when --help was given; the usage has then been printed.
  bool helpRequested() const {
    if (help_) std::cout << usage_;
    return help_;
  }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string get(const std::string& name, const std::string& fallback) const {
    const auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
  }
  long getInt(const std::string& name, long fallback) const {
    if (!has(name)) return fallback;
    const std::string v = values_.at(name);
    char* end = nullptr;
    const long r = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0') throw std::invalid_argument("--" + name + " needs an integer, got '" + v + "'");
    return r;
  }
  double getDouble(const std::string& name, double fallback) const {
    if (!has(name)) return fallback;
    const std::string v = values_.at(name);
    char* end = nullptr;
    const double r = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') throw std::invalid_argument("--" + name + " needs a number, got '" + v + "'");
    return r;
  }

 private:
  static bool contains(const std::vector<std::string>& v, const std::string& s) {
    for (const auto& x : v) if (x == s) return true;
    return false;
  }
  std::string usage_;
  bool help_ = false;
  std::map<std::string, std::string> values_;
};

/// "A,B,C": one or more finite numbers.
/// @throw std::invalid_argument "--<option> needs comma-separated numbers, got '<text>'" otherwise
///        (an empty item included).
inline std::vector<double> parseNumberList(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v))
      throw std::invalid_argument("--" + option + " needs comma-separated numbers, got '" + text + "'");
    out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

/// "A,B": two numbers. @throw std::invalid_argument "--<option>: '<text>' is not MIN,MAX in <unit>" otherwise.
inline std::pair<double, double> parsePair(const std::string& text, const std::string& option, const std::string& unit) {
  const std::invalid_argument bad("--" + option + ": '" + text + "' is not MIN,MAX in " + unit);
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw bad;
  std::size_t used_a = 0, used_b = 0;
  std::pair<double, double> v;
  try {
    v = {std::stod(text.substr(0, comma), &used_a), std::stod(text.substr(comma + 1), &used_b)};
  } catch (const std::exception&) {
    throw bad;
  }
  if (used_a != comma || used_b != text.size() - comma - 1) throw bad;
  return v;
}

}  // namespace trav_costmap::cli
