// trav_bench costmap: one full costmap update (cloud → grid → method → costmap), per stage, and the
// memory over many consecutive updates.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "../cli.hpp"
#include "bench_registry.hpp"
#include "bench_util.hpp"
#include "trav_costmap/core/synthetic_scene.hpp"
#include "trav_costmap/costmap/methods.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "testing/random_weights.hpp"
#include "trav_costmap/nn/cost_net.hpp"

namespace trav_costmap::bench {
namespace {

const char* kUsage = R"(usage: trav_bench costmap [options]

One full costmap update on a synthetic 300,000-point frame: 10 m x 10 m grid at 0.1 m, then the
method (the network: 2116 patches of 1 m every 0.2 m, batched inference, averaging). Prints one JSON
line: the median of each stage over the updates (<stage>_ms, total_ms) and the resident memory
before and after (rss_start_mb, rss_end_mb).

options:
  --method NAME    network or tns (default: network)
  --weights PATH   network weights (safetensors; default: random weights of the default config,
                   the same work as trained ones)
  --threads N      inference threads (default: 2)
  --updates N      consecutive updates (default: 50; use 1000 for the memory check)
  --points N       cloud size (default: 300000)
)";

double rssMb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      double kb;
      status >> kb;
      return kb / 1024.0;
    }
    status.ignore(4096, '\n');
  }
  return -1.0;
}

int run(int argc, char** argv, int first) {
  cli::Options opt(argc, argv, first, kUsage, {"method", "weights", "threads", "updates", "points"});
  if (opt.helpRequested()) return 0;
  MethodConfig method;
  method.weights_path = opt.get("weights", "");
  method.method = opt.get("method", "network");
  std::string weights_note = method.weights_path;
  if (method.method == "network" && method.weights_path.empty()) {
    std::ifstream in(TRAV_DEFAULT_CONFIG);
    const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto bytes = nn::synthetic::randomCostNetWeights(nn::CostNetConfig::fromJson(json, TRAV_DEFAULT_CONFIG), 1);
    method.weights_path = (std::filesystem::temp_directory_path() / "trav_bench_costmap_random.safetensors").string();
    std::ofstream(method.weights_path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                               static_cast<std::streamsize>(bytes.size()));
    weights_note = "random";
  }
  method.num_threads = static_cast<int>(opt.getInt("threads", 2));
  const long updates = std::max(1L, opt.getInt("updates", 50));
  SyntheticSceneConfig scene;
  scene.num_points = static_cast<std::size_t>(std::max(1L, opt.getInt("points", 300000)));
  const SemanticCloud cloud = makeSyntheticScene(scene);

  CostmapPipeline pipeline(PipelineConfig{}, makeMethod(method));
  const Velocity velocity{0.8, 0.1};
  pipeline.update(cloud, velocity);  // warm-up
  const double rss_start = rssMb();
  std::vector<StageTimes> runs;
  runs.reserve(static_cast<std::size_t>(updates));
  for (long i = 0; i < updates; ++i) {
    pipeline.update(cloud, velocity);
    runs.push_back(pipeline.times());
  }
  const double rss_end = rssMb();
  // Median per stage (stages are the same every update).
  std::string json = "{\"benchmark\": \"costmap\", \"method\": \"" + method.method + "\", \"weights\": \"" +
                     weights_note + "\", \"points\": " +
                     std::to_string(cloud.size()) + ", \"threads\": " + std::to_string(method.num_threads) +
                     ", \"updates\": " + std::to_string(updates);
  char buf[96];
  const std::size_t stages = runs.front().stages.size();
  for (std::size_t s = 0; s <= stages; ++s) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(s < stages ? r.stages[s].second : r.total());
    std::sort(v.begin(), v.end());
    const std::string name = s < stages ? runs.front().stages[s].first : "total";
    std::snprintf(buf, sizeof buf, ", \"%s_ms\": %.3f", name.c_str(), v[v.size() / 2]);
    json += buf;
  }
  std::snprintf(buf, sizeof buf, ", \"rss_start_mb\": %.1f, \"rss_end_mb\": %.1f}", rss_start, rss_end);
  json += buf;
  std::printf("%s\n", json.c_str());
  return 0;
}

const BenchmarkRegistration kRegistration(
    "costmap", {"one full costmap update per stage, and memory over many updates", kUsage, run});

}  // namespace
}  // namespace trav_costmap::bench
