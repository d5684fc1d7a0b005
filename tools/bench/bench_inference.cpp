// trav_bench inference: one costmap frame of CostNet (2116 patches, T-step sequences) on the Eigen
// engine. The PyTorch anchor is training/bench_torch.py (same fields); training/bench_compare.py runs
// both side by side.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <random>

#include "../cli.hpp"
#include "bench_registry.hpp"
#include "bench_util.hpp"
#include "testing/random_weights.hpp"
#include "trav_costmap/nn/cost_net.hpp"

namespace trav_costmap::bench {
namespace {

const char* kUsage = R"(usage: trav_bench inference [options]

CostNet on one costmap frame: --patches patches of CxPxP floats (the CNN once per patch) and one
output per patch whose sequence is the T patches on the straight line from the robot (grid centre)
towards it, one patch stride apart (launch_docs/method.md §5). Prints one JSON line with patches, threads,
ms_per_frame (median over the repeats; ms_min the fastest), gflops (useful work: valid kernel taps only) and the SIMD
instruction sets Eigen was compiled for.

options:
  --patches N    patches per frame (default: 2116 = 46 x 46)
  --threads N    threads (default: 1)
  --repeats N    timed frames (default: 15)
  --seq-len N    sequence length (default: the config's seq_len)
  --weights F    a weights file (default: random weights for --config)
  --config F     config JSON for random weights (default: )" TRAV_DEFAULT_CONFIG R"()
  --seed N       seed of the random weights and inputs (default: 1)
)";

int run(int argc, char** argv, int first) {
  cli::Options opt(argc, argv, first, kUsage, {"patches", "threads", "repeats", "seq-len", "weights", "config", "seed"});
  if (opt.helpRequested()) return 0;
  const long patches = opt.getInt("patches", 2116);
  const long threads = opt.getInt("threads", 1);
  const long repeats = opt.getInt("repeats", 15);
  const auto seed = static_cast<std::uint32_t>(opt.getInt("seed", 1));
  if (patches < 1) throw std::invalid_argument("--patches must be >= 1");
  if (threads < 1) throw std::invalid_argument("--threads must be >= 1");
  if (repeats < 1) throw std::invalid_argument("--repeats must be >= 1");
  nn::SafetensorsFile file =
      opt.has("weights")
          ? nn::SafetensorsFile::load(opt.get("weights", ""))
          : nn::SafetensorsFile::fromBytes(
                nn::synthetic::randomCostNetWeights(nn::CostNetConfig::fromJson(readTextFile(opt.get("config", TRAV_DEFAULT_CONFIG), "config (pass --config or --weights)"), "config"), seed),
                "random weights");
  nn::CostNet net(file, static_cast<int>(threads));
  const auto& c = net.config();
  const int len = static_cast<int>(opt.getInt("seq-len", c.seq_len));
  if (len < 1) throw std::invalid_argument("--seq-len must be >= 1");

  // Inputs in their physical ranges; 20 % unknown cells (features 0, mask 0).
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const std::size_t per = c.patchFloats(), hw = static_cast<std::size_t>(c.patch_size) * c.patch_size;
  std::vector<float> data(static_cast<std::size_t>(patches) * per);
  const float scale[] = {1.f, 1.f, 1.f, 45.f, 0.05f, 0.15f};
  for (long p = 0; p < patches; ++p)
    for (std::size_t cell = 0; cell < hw; ++cell) {
      const bool known = u(rng) > 0.2f;
      for (int ch = 0; ch < c.in_channels; ++ch) {
        float& v = data[static_cast<std::size_t>(p) * per + ch * hw + cell];
        v = ch == c.in_channels - 1 ? (known ? 1.f : 0.f) : (known ? u(rng) * scale[std::min(ch, 5)] : 0.f);
      }
    }
  // Sequences along the line from the grid centre to each patch of a side x side grid.
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(patches))));
  std::vector<std::int32_t> seq(static_cast<std::size_t>(patches) * len);
  const double cx = (side - 1) / 2.0;
  for (long p = 0; p < patches; ++p) {
    const double py = static_cast<double>(p / side), px = static_cast<double>(p % side);
    const double dy = py - cx, dx = px - cx, norm = std::max(1e-9, std::hypot(dx, dy));
    for (int t = 0; t < len; ++t) {
      const double back = len - 1 - t;
      const int qy = std::clamp(static_cast<int>(std::lround(py - back * dy / norm)), 0, side - 1);
      const int qx = std::clamp(static_cast<int>(std::lround(px - back * dx / norm)), 0, side - 1);
      seq[static_cast<std::size_t>(p) * len + t] = static_cast<std::int32_t>(std::min<long>(qy * side + qx, patches - 1));
    }
  }
  const nn::PatchBatch batch{data.data(), static_cast<std::size_t>(patches), c.in_channels, c.patch_size, c.patch_size};
  const nn::SequenceBatch sequences{seq.data(), static_cast<std::size_t>(patches), len};
  std::vector<float> out(static_cast<std::size_t>(patches));
  const nn::Velocity vel{0.6, 0.3};
  net.predict(batch, vel, sequences, out.data());  // warm-up: buffers, caches
  // Median and minimum: on a shared machine the minimum is the better estimate of an undisturbed frame.
  // Process CPU time per frame as well (see processCpuMs()).
  const double cpu0 = processCpuMs();
  std::vector<double> times;
  for (long r = 0; r < repeats; ++r) times.push_back(medianMs(1, [&] { net.predict(batch, vel, sequences, out.data()); }));
  std::sort(times.begin(), times.end());
  const double cpu_ms = (processCpuMs() - cpu0) / static_cast<double>(repeats);
  const double ms = times[times.size() / 2], ms_min = times.front();
  double mean = 0;
  for (float t : out) mean += t;
  mean /= static_cast<double>(out.size());
  const double flops = net.flops(static_cast<std::size_t>(patches), static_cast<std::size_t>(patches), len);
  std::printf("{\"benchmark\": \"inference\", \"engine\": \"eigen\", \"patches\": %ld, \"outputs\": %ld, \"seq_len\": %d, "
              "\"threads\": %ld, \"repeats\": %ld, \"ms_per_frame\": %.3f, \"ms_min\": %.3f, \"cpu_ms_per_frame\": %.3f, \"gflops\": %.2f, \"gflop_per_frame\": %.3f, "
              "\"trunk_width\": %d, \"use_lstm\": %s, \"simd\": \"%s\", \"mean_traversability\": %.4f}\n",
              patches, patches, len, threads, repeats, ms, ms_min, cpu_ms, flops / (ms * 1e6), flops * 1e-9, c.trunk_width,
              c.use_lstm ? "true" : "false", Eigen::SimdInstructionSetsInUse(), mean);
  return 0;
}

const BenchmarkRegistration kRegistration(
    "inference", {"CostNet (Eigen engine) on one 2116-patch costmap frame", kUsage, run});

}  // namespace
}  // namespace trav_costmap::bench
