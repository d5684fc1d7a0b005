// End-to-end and per-layer parity of the C++ CostNet with PyTorch (float64 reference) on the committed
// fixtures: with and without the LSTM, without omega, F32 and F16 weights, batch 1 and > 1,
// sequence lengths 1, 3 and T = 5, 1 and 2 threads.
#include <gtest/gtest.h>

#include <cstdio>

#include "golden.hpp"
#include "trav_costmap/nn/cost_net.hpp"

using namespace trav_costmap::nn;
using namespace trav_costmap::nn::test;

namespace {

struct Fixture {
  const char* model;
  const char* golden;
};

class CostNetParity : public ::testing::TestWithParam<Fixture> {};

PatchBatch batchOf(const SafetensorsFile& g, const std::string& name, const std::vector<float>& data) {
  const auto& s = g.info(name).shape;
  return PatchBatch{data.data(), static_cast<std::size_t>(s[0]), static_cast<int>(s[1]), static_cast<int>(s[2]),
                    static_cast<int>(s[3])};
}

}  // namespace

TEST_P(CostNetParity, EndToEnd) {
  const auto golden = SafetensorsFile::load(dataPath(GetParam().golden));
  for (int threads : {1, 2}) {
    CostNet net = CostNet::fromFile(dataPath(GetParam().model), threads);
    int cases = 0;
    double worst = 0;
    for (int k = 0; golden.has("case" + std::to_string(k) + ".patches"); ++k, ++cases) {
      const std::string p = "case" + std::to_string(k);
      const std::vector<float> patches = golden.floats(p + ".patches");
      std::vector<std::int32_t> seq;
      for (auto i : golden.ints(p + ".sequences")) seq.push_back(static_cast<std::int32_t>(i));
      const int len = static_cast<int>(golden.info(p + ".sequences").shape[1]);
      const auto v = golden.doubles(p + ".velocity");
      const std::vector<float> got = net.predict(patches, Velocity{v[0], v[1]}, seq, len);
      const double err = maxAbsDiff(got, golden.floats(p + ".expected"), p);
      EXPECT_LE(err, kParityTol) << GetParam().model << " " << p << " (" << got.size() << " outputs, T=" << len
                                 << ", threads " << threads << ")";
      for (float t : got) {
        EXPECT_GE(t, 0.f);
        EXPECT_LE(t, 1.f);
      }
      worst = std::max(worst, err);
    }
    EXPECT_GE(cases, 5);
    std::printf("[ parity   ] %s threads %d: end-to-end max |err| = %.3g over %d cases\n", GetParam().model, threads,
                worst, cases);
  }
}

TEST_P(CostNetParity, EveryStage) {
  const auto golden = SafetensorsFile::load(dataPath(GetParam().golden));
  if (!golden.has("layers.patches")) GTEST_SKIP() << "fixture has no per-layer outputs";
  CostNet net = CostNet::fromFile(dataPath(GetParam().model), 1);
  const std::vector<float> patches = golden.floats("layers.patches");
  const PatchBatch batch = batchOf(golden, "layers.patches", patches);
  const auto stages = net.trunkStages(batch);
  const char* names[] = {"stem", "maxpool", "layer1", "layer2", "layer3", "layer4"};
  ASSERT_EQ(stages.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    const double err = maxAbsDiff(stages[static_cast<std::size_t>(i)], golden.floats(std::string("layers.") + names[i]), names[i]);
    EXPECT_LE(err, kParityTol) << names[i];
    std::printf("[ parity   ] %s %-8s max |err| = %.3g\n", GetParam().model, names[i], err);
  }
  EXPECT_LE(maxAbsDiff(net.patchFeatures(batch), golden.floats("layers.features"), "features"), kParityTol);
  const auto v = golden.doubles("layers.velocity");
  EXPECT_LE(maxAbsDiff(net.fourierFeatures({v[0], v[1]}), golden.floats("layers.fourier"), "fourier"), kParityTol);
  EXPECT_LE(maxAbsDiff(net.velocityFeatures({v[0], v[1]}), golden.floats("layers.velocity_mlp"), "velocity_mlp"), kParityTol);
}

TEST_P(CostNetParity, ThreadCountDoesNotChangeTheResult) {
  const auto golden = SafetensorsFile::load(dataPath(GetParam().golden));
  CostNet one = CostNet::fromFile(dataPath(GetParam().model), 1);
  CostNet two = CostNet::fromFile(dataPath(GetParam().model), 2);
  // The largest case, replicated past several chunks of patches and sequences.
  const std::string p = "case5";
  const std::vector<float> base = golden.floats(p + ".patches");
  const auto idx = golden.ints(p + ".sequences");
  const int len = static_cast<int>(golden.info(p + ".sequences").shape[1]);
  const std::size_t n = golden.info(p + ".patches").shape[0];
  std::vector<float> patches;
  std::vector<std::int32_t> seq;
  for (int r = 0; r < 8; ++r) {
    patches.insert(patches.end(), base.begin(), base.end());
    for (auto i : idx) seq.push_back(static_cast<std::int32_t>(i + r * static_cast<std::int64_t>(n)));
  }
  const auto a = one.predict(patches, {0.4, 0.3}, seq, len);
  const auto b = two.predict(patches, {0.4, 0.3}, seq, len);
  // The chunks of patches depend on the thread count (their number is a multiple of it), and Eigen's
  // products over another number of columns may round differently in the last bit.
  EXPECT_LE(maxAbsDiff(a, b, "1 vs 2 threads"), 1e-6);  // measured 6e-8: one ulp of the ~0.5 outputs
  // Replicated patches give replicated answers (up to the same last-bit effects).
  const std::size_t outputs = idx.size() / static_cast<std::size_t>(len);
  double rep = 0;
  for (std::size_t k = 0; k < a.size(); ++k) rep = std::max(rep, std::fabs(static_cast<double>(a[k]) - a[k % outputs]));
  EXPECT_LE(rep, 1e-6);
  std::printf("[ threads  ] %s: 1 vs 2 threads max |diff| %.3g, replicas %.3g\n", GetParam().model,
              maxAbsDiff(a, b, "1 vs 2"), rep);
}

// A run must not depend on where its buffers happen to lie: the same patches, copied to other
// offsets, with the outputs written at other offsets, by a second net of another thread count, give
// the same bits. (Eigen's vectorised functions treat the unaligned head of a buffer with their scalar
// forms, which round differently; a costmap then changed in the last bit from one run to the next.)
TEST_P(CostNetParity, OutputsDoNotDependOnWhereTheBuffersLie) {
  const auto golden = SafetensorsFile::load(dataPath(GetParam().golden));
  const std::string p = "case5";
  const std::vector<float> base = golden.floats(p + ".patches");
  std::vector<std::int32_t> seq;
  for (auto i : golden.ints(p + ".sequences")) seq.push_back(static_cast<std::int32_t>(i));
  const int len = static_cast<int>(golden.info(p + ".sequences").shape[1]);
  const auto& shape = golden.info(p + ".patches").shape;
  const std::size_t outputs = seq.size() / static_cast<std::size_t>(len);
  for (int threads : {1, 2}) {
    // The reference has the same thread count: another split of the batch may change the last bit
    // of a product (ThreadCountDoesNotChangeTheResult bounds that), and is not what this test is about.
    CostNet net = CostNet::fromFile(dataPath(GetParam().model), threads);
    const std::vector<float> reference = net.predict(base, {0.4, 0.3}, seq, len);
    ASSERT_EQ(reference.size(), outputs);
    for (std::size_t shift = 0; shift < 16; ++shift) {
      std::vector<float> in(shift + base.size());
      std::copy(base.begin(), base.end(), in.begin() + static_cast<std::ptrdiff_t>(shift));
      std::vector<float> out(shift + outputs, -1.0f);
      const PatchBatch batch{in.data() + shift, static_cast<std::size_t>(shape[0]), static_cast<int>(shape[1]),
                             static_cast<int>(shape[2]), static_cast<int>(shape[3])};
      net.predict(batch, {0.4, 0.3}, SequenceBatch{seq.data(), outputs, len}, out.data() + shift);
      for (std::size_t k = 0; k < outputs; ++k)
        ASSERT_EQ(out[shift + k], reference[k]) << GetParam().model << ": output " << k << ", buffers shifted by "
                                                << shift << " floats, " << threads << " threads";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, CostNetParity,
                         ::testing::Values(Fixture{"costnet_w8.safetensors", "costnet_w8_golden.safetensors"},
                                           Fixture{"costnet_w8_f16.safetensors", "costnet_w8_f16_golden.safetensors"},
                                           Fixture{"costnet_w4_nolstm.safetensors", "costnet_w4_nolstm_golden.safetensors"},
                                           Fixture{"costnet_w4_noomega.safetensors", "costnet_w4_noomega_golden.safetensors"}),
                         [](const auto& info) {
                           std::string s = info.param.model;
                           return s.substr(0, s.find('.'));
                         });
