// trav_bench segmentation: Fast-SCNN (Eigen engine) on one camera image, RGB in, labels out, as the
// segmentation node runs it. The PyTorch anchor is `training/bench_torch.py --model fastscnn`
// (same fields).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "../cli.hpp"
#include "bench_registry.hpp"
#include "bench_util.hpp"
#include "testing/random_weights.hpp"
#include "trav_costmap/nn/fast_scnn.hpp"

namespace trav_costmap::bench {
namespace {

const char* kUsage = R"(usage: trav_bench segmentation [options]

Fast-SCNN on one RGB image of --width x --height (8-bit, a smooth random image with edges) to a
label image: input normalisation, the network, bilinear upsampling of the logits and the argmax.
Prints one JSON line with width, height, threads, ms_per_image (median over the repeats; ms_min the
fastest), cpu_ms_per_image (process CPU time, all threads), gflops, gflop_per_image (multiply-adds
x 2 of the convolutions) and the SIMD instruction sets Eigen was compiled for.

options:
  --width W      image width [px] (default: 640)
  --height H     image height [px] (default: 480)
  --threads N    threads (default: 1)
  --repeats N    timed images (default: 15)
  --weights F    a Fast-SCNN weights file (default: )" TRAV_FASTSCNN_WEIGHTS R"( when it exists,
                 else random weights for --config)
  --config F     config JSON for random weights (default: )" TRAV_FASTSCNN_DEFAULT_CONFIG R"()
  --random       random weights for --config even when the shipped weights exist
  --seed N       seed of the random weights and image (default: 1)
)";

int run(int argc, char** argv, int first) {
  cli::Options opt(argc, argv, first, kUsage, {"width", "height", "threads", "repeats", "weights", "config", "seed"},
                   {"random"});
  if (opt.helpRequested()) return 0;
  const long width = opt.getInt("width", 640), height = opt.getInt("height", 480);
  const long threads = opt.getInt("threads", 1);
  const long repeats = opt.getInt("repeats", 15);
  const auto seed = static_cast<std::uint32_t>(opt.getInt("seed", 1));
  if (threads < 1) throw std::invalid_argument("--threads must be >= 1");
  if (repeats < 1) throw std::invalid_argument("--repeats must be >= 1");
  std::string weights = opt.get("weights", TRAV_FASTSCNN_WEIGHTS);
  const bool random = opt.has("random") || (!opt.has("weights") && !std::filesystem::exists(weights));
  nn::SafetensorsFile file =
      random ? nn::SafetensorsFile::fromBytes(
                   nn::synthetic::randomFastScnnWeights(
                       nn::FastScnnConfig::fromJson(readTextFile(opt.get("config", TRAV_FASTSCNN_DEFAULT_CONFIG), "config"), "config"),
                       seed),
                   "random weights")
             : nn::SafetensorsFile::load(weights);
  nn::FastScnn net(file, static_cast<int>(threads));

  // A smooth random image with edges: blocks of 16 px with noise, in the range of camera images.
  std::mt19937 rng(seed + 1);
  std::uniform_int_distribution<int> block(30, 220), noise(-12, 12);
  const long bw = (width + 15) / 16, bh = (height + 15) / 16;
  std::vector<int> base(static_cast<std::size_t>(bw * bh * 3));
  for (auto& b : base) b = block(rng);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width * height * 3));
  for (long y = 0; y < height; ++y)
    for (long x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c)
        rgb[static_cast<std::size_t>((y * width + x) * 3 + c)] =
            static_cast<std::uint8_t>(std::clamp(base[static_cast<std::size_t>(((y / 16) * bw + x / 16) * 3 + c)] + noise(rng), 0, 255));
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(width * height));
  const auto w = static_cast<int>(width), h = static_cast<int>(height);
  net.labels(rgb.data(), w, h, 3 * static_cast<std::size_t>(w), labels.data());  // warm-up: buffers, caches
  const double cpu0 = processCpuMs();
  std::vector<double> times;
  for (long r = 0; r < repeats; ++r)
    times.push_back(medianMs(1, [&] { net.labels(rgb.data(), w, h, 3 * static_cast<std::size_t>(w), labels.data()); }));
  std::sort(times.begin(), times.end());
  const double cpu_ms = (processCpuMs() - cpu0) / static_cast<double>(repeats);
  const double ms = times[times.size() / 2], ms_min = times.front();
  const double flops = net.flops(w, h);
  std::printf("{\"benchmark\": \"segmentation\", \"engine\": \"eigen\", \"width\": %ld, \"height\": %ld, \"threads\": %ld, "
              "\"repeats\": %ld, \"ms_per_image\": %.3f, \"ms_min\": %.3f, \"cpu_ms_per_image\": %.3f, \"hz\": %.2f, "
              "\"gflops\": %.2f, \"gflop_per_image\": %.3f, \"weights\": \"%s\", \"simd\": \"%s\"}\n",
              width, height, threads, repeats, ms, ms_min, cpu_ms, 1e3 / ms, flops / (ms * 1e6), flops * 1e-9,
              random ? "random" : weights.c_str(), Eigen::SimdInstructionSetsInUse());
  return 0;
}

const BenchmarkRegistration kRegistration(
    "segmentation", {"Fast-SCNN (Eigen engine) on one RGB image to a label image", kUsage, run});

}  // namespace
}  // namespace trav_costmap::bench
