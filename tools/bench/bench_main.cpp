// trav_bench: benchmark programs, one subcommand per part; each prints one JSON line on stdout.
#include <exception>
#include <iostream>
#include <string>

#include "bench_registry.hpp"

using trav_costmap::bench::registry;

namespace {
void printUsage() {
  std::cout << "usage: trav_bench <benchmark> [options]   (trav_bench <benchmark> --help for its options)\n\n"
               "Benchmarks print one JSON line each. Quote medians of several runs and compare against\n"
               "the anchor printed in the same line: the machine is shared and noisy.\n\nbenchmarks:\n";
  for (const auto& [name, b] : registry()) std::cout << "  " << name << "\t" << b.summary << "\n";
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    printUsage();
    return argc < 2 ? 1 : 0;
  }
  const auto it = registry().find(argv[1]);
  if (it == registry().end()) {
    std::cerr << "trav_bench: unknown benchmark '" << argv[1] << "' (see trav_bench --help)\n";
    return 2;
  }
  try {
    return it->second.run(argc, argv, 2);
  } catch (const std::exception& e) {
    std::cerr << "trav_bench " << it->first << ": " << e.what() << "\n";
    return 2;
  }
}
