// Registry of trav_bench's subcommands. Each part adds its benchmark in a file of its own
// (bench_<part>.cpp) with a static BenchmarkRegistration, so parts never edit each other's code.
#pragma once

#include <functional>
#include <map>
#include <string>

namespace trav_costmap::bench {

struct Benchmark {
  std::string summary;  ///< one line for trav_bench --help
  std::string usage;    ///< the options, for trav_bench <name> --help
  /// Runs with argv[first..] as the benchmark's options; prints one JSON line; returns the exit code.
  std::function<int(int argc, char** argv, int first)> run;
};

inline std::map<std::string, Benchmark>& registry() {
  static std::map<std::string, Benchmark> r;
  return r;
}

struct BenchmarkRegistration {
  BenchmarkRegistration(const std::string& name, Benchmark b) { registry()[name] = std::move(b); }
};

}  // namespace trav_costmap::bench
