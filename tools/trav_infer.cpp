// trav_infer: runs CostNet from a weights file on inputs from a safetensors file and writes the
// outputs to another one. Used by the Python parity check (test/python/test_nn_parity.py) and handy
// for checking a freshly exported model by hand.
#include <cstdio>
#include <exception>
#include <iostream>

#include "cli.hpp"
#include "trav_costmap/nn/cost_net.hpp"

namespace {
const char* kUsage = R"(usage: trav_infer --weights W.safetensors --inputs IN.safetensors --out OUT.safetensors [--threads N]

IN holds "patches" (F32 [N, C, P, P], raw feature units), "sequences" (I32 [B, T], indices into the
patches, oldest first) and "velocity" (F64 or F32 [2]: v [m/s], omega [rad/s]). OUT receives
"traversability" (F32 [B]) and "features" (F32 [N, 8 * trunk_width], the CNN features).
)";
}  // namespace

int main(int argc, char** argv) {
  using namespace trav_costmap;
  try {
    cli::Options opt(argc, argv, 1, kUsage, {"weights", "inputs", "out", "threads"});
    if (opt.helpRequested()) return 0;
    if (!opt.has("weights") || !opt.has("inputs") || !opt.has("out")) throw std::invalid_argument("--weights, --inputs and --out are required");
    nn::CostNet net = nn::CostNet::fromFile(opt.get("weights", ""), static_cast<int>(opt.getInt("threads", 1)));
    const nn::SafetensorsFile in = nn::SafetensorsFile::load(opt.get("inputs", ""));
    const auto& ps = in.info("patches").shape;
    const auto& ss = in.info("sequences").shape;
    if (ps.size() != 4) throw std::invalid_argument("inputs: 'patches' must be [N, C, P, P]");
    if (ss.size() != 2) throw std::invalid_argument("inputs: 'sequences' must be [B, T]");
    const std::vector<float> patches = in.floats("patches");
    std::vector<std::int32_t> seq;
    for (auto i : in.ints("sequences")) seq.push_back(static_cast<std::int32_t>(i));
    const std::vector<double> v = in.doubles("velocity");
    if (v.size() != 2) throw std::invalid_argument("inputs: 'velocity' must have 2 values");
    const nn::PatchBatch batch{patches.data(), static_cast<std::size_t>(ps[0]), static_cast<int>(ps[1]), static_cast<int>(ps[2]),
                               static_cast<int>(ps[3])};
    std::vector<float> out(static_cast<std::size_t>(ss[0]));
    net.predict(batch, {v[0], v[1]}, nn::SequenceBatch{seq.data(), out.size(), static_cast<int>(ss[1])}, out.data());
    const std::vector<float> features = net.patchFeatures(batch);
    nn::saveSafetensors(opt.get("out", ""),
                        {{"traversability", {ss[0]}, out, {}, nn::DType::F32},
                         {"features", {ps[0], net.config().featureDim()}, features, {}, nn::DType::F32}},
                        {{"weights", opt.get("weights", "")}});
    std::printf("trav_infer: %zu outputs written to %s\n", out.size(), opt.get("out", "").c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "trav_infer: " << e.what() << "\n";
    return 2;
  }
}
