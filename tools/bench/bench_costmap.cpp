// trav_bench costmap: one full costmap update (cloud → grid → method → costmap), per stage, and the
// memory over many consecutive updates.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "../cli.hpp"
#include "bench_registry.hpp"
#include "bench_util.hpp"
#include "trav_costmap/core/synthetic_scene.hpp"
#include "trav_costmap/costmap/methods.hpp"
#include "trav_costmap/costmap/network_method.hpp"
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

The network runs only the patches the costmap reads (those covering a known cell, and the patches
their sequences need). --view keeps the points within a sensor's horizontal field of view ahead of
the robot, as a camera sees them: then fewer patches run. For the network the same frames also go
through a second pipeline that runs every patch (the anchor, updates alternating): all_patches_ms,
and patches_run against patches.

options:
  --method NAME    network or tns (default: network)
  --weights PATH   network weights (safetensors; default: random weights of the default config,
                   the same work as trained ones)
  --threads N      inference threads (default: 2)
  --updates N      consecutive updates (default: 50; use 1000 for the memory check)
  --points N       cloud size (default: 300000)
  --view DEG       horizontal field of view kept ahead of the robot, in (0, 360] (default: 360,
                   all points; a 90-degree camera: 90)
)";

// The points within view_deg / 2 of the robot's +x axis (the cloud is in the robot frame); invalid
// points are kept, as a camera delivers them.
SemanticCloud withinView(const SemanticCloud& cloud, double view_deg) {
  if (view_deg >= 360.0) return cloud;
  const double half = 0.5 * view_deg * M_PI / 180.0;
  SemanticCloud out;
  for (const SemanticPoint& p : cloud.points)
    if (!std::isfinite(p.x) || std::abs(std::atan2(p.y, p.x)) <= half) out.push_back(p);
  return out;
}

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
  cli::Options opt(argc, argv, first, kUsage, {"method", "weights", "threads", "updates", "points", "view"});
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
  const double view = opt.getDouble("view", 360.0);
  if (!(view > 0.0 && view <= 360.0)) throw std::invalid_argument("--view must be in (0, 360], got " + std::to_string(view));
  const SemanticCloud cloud = withinView(makeSyntheticScene(scene), view);

  const Velocity velocity{0.8, 0.1};
  CostmapPipeline pipeline(PipelineConfig{}, makeMethod(method));
  std::unique_ptr<CostmapPipeline> anchor;  // every patch through the network
  if (method.method == "network") {
    MethodConfig all = method;
    all.skip_unseen_patches = false;
    anchor = std::make_unique<CostmapPipeline>(PipelineConfig{}, makeMethod(all));
    anchor->update(cloud, velocity);  // warm-up
  }
  pipeline.update(cloud, velocity);  // warm-up
  const double rss_start = rssMb();
  std::vector<StageTimes> runs;
  std::vector<double> anchor_ms;
  runs.reserve(static_cast<std::size_t>(updates));
  for (long i = 0; i < updates; ++i) {
    pipeline.update(cloud, velocity);
    runs.push_back(pipeline.times());
    if (anchor) {
      anchor->update(cloud, velocity);
      anchor_ms.push_back(anchor->times().total());
    }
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
  if (anchor) {
    std::sort(anchor_ms.begin(), anchor_ms.end());
    std::snprintf(buf, sizeof buf, ", \"all_patches_ms\": %.3f", anchor_ms[anchor_ms.size() / 2]);
    json += buf;
    const auto& net = dynamic_cast<const NetworkMethod&>(pipeline.method());
    json += ", \"patches\": " + std::to_string(dynamic_cast<const NetworkMethod&>(anchor->method()).patchesRun()) +
            ", \"patches_run\": " + std::to_string(net.patchesRun());
  }
  std::snprintf(buf, sizeof buf, ", \"view_deg\": %.1f", view);
  json += buf;
  std::snprintf(buf, sizeof buf, ", \"rss_start_mb\": %.1f, \"rss_end_mb\": %.1f}", rss_start, rss_end);
  json += buf;
  std::printf("%s\n", json.c_str());
  return 0;
}

const BenchmarkRegistration kRegistration(
    "costmap", {"one full costmap update per stage, and memory over many updates", kUsage, run});

}  // namespace
}  // namespace trav_costmap::bench
