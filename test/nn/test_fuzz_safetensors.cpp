// Randomised corruption of a real weights file: bytes flipped (header and data), truncated,
// extended, header length changed, thousands of times. Every variant either loads and runs, or
// raises WeightsError; none may crash, hang or read out of bounds (run it under AddressSanitizer:
// see launch_docs/inference.md). Seeded: the same run every time.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <random>

#include "golden.hpp"
#include "trav_costmap/nn/cost_net.hpp"

using namespace trav_costmap::nn;
using namespace trav_costmap::nn::test;

TEST(SafetensorsFuzz, CorruptedFilesNeverCrash) {
  std::ifstream in(dataPath("costnet_w4_nolstm.safetensors"), std::ios::binary);
  const std::vector<std::uint8_t> orig((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(orig.size(), 1000u);
  std::uint64_t header = 0;
  std::memcpy(&header, orig.data(), 8);
  std::mt19937_64 rng(12345);
  const int iterations = 4000;
  int loaded = 0, rejected = 0;
  std::vector<float> patches;
  for (int it = 0; it < iterations; ++it) {
    std::vector<std::uint8_t> b = orig;
    const int op = static_cast<int>(rng() % 7);
    auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % std::max<std::size_t>(n, 1)); };
    switch (op) {
      case 0:  // flip bits in the header JSON
      case 1:
        for (int k = 0, n = 1 + static_cast<int>(rng() % 8); k < n; ++k) b[8 + pick(header)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      case 2:  // replace a header byte with a JSON-significant character
        b[8 + pick(header)] = static_cast<std::uint8_t>("{}[]\":,0123456789-e. "[rng() % 21]);
        break;
      case 3:  // truncate
        b.resize(pick(b.size()));
        break;
      case 4:  // extend with random bytes
        for (std::size_t k = 0, n = 1 + pick(64); k < n; ++k) b.push_back(static_cast<std::uint8_t>(rng()));
        break;
      case 5:  // flip bytes of the tensor data (may make weights non-finite: must be refused)
        for (int k = 0, n = 1 + static_cast<int>(rng() % 4); k < n; ++k)
          b[8 + header + pick(b.size() - 8 - header)] ^= static_cast<std::uint8_t>(rng());
        break;
      default: {  // change the header length
        std::uint64_t n = header;
        switch (rng() % 3) {
          case 0: n = rng(); break;
          case 1: n = header + (rng() % 17) - 8; break;
          default: n = pick(b.size()); break;
        }
        std::memcpy(b.data(), &n, 8);
      }
    }
    try {
      CostNet net(SafetensorsFile::fromBytes(std::move(b), "fuzz.safetensors"));
      const auto& c = net.config();
      patches.assign(2 * c.patchFloats(), 0.25f);
      const auto t = net.predict(patches, {0.3, 0.1}, {0, 1}, 2);
      ASSERT_EQ(t.size(), 1u);
      ++loaded;
    } catch (const WeightsError& e) {
      EXPECT_NE(std::string(e.what()).find("fuzz.safetensors"), std::string::npos) << e.what();
      ++rejected;
    }
  }
  std::printf("[ fuzz     ] %d variants: %d loaded and ran, %d rejected\n", iterations, loaded, rejected);
  EXPECT_EQ(loaded + rejected, iterations);
  EXPECT_GT(rejected, iterations / 2);
}
