// The shipped weights under weights/ against PyTorch: the Eigen engine reproduces PyTorch's
// prediction for every sequence of the committed test split (test/data/test_split.safetensors)
// within 1e-4, and the test MSE that training reported. Skipped, saying so, until weights ship.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "trav_costmap/dataset/dataset_io.hpp"
#include "trav_costmap/nn/cost_net.hpp"
#include "trav_costmap/nn/safetensors.hpp"

using namespace trav_costmap;

namespace {
const std::string kWeights = std::string(TRAV_SOURCE_DIR) + "/weights/costnet.safetensors";
const std::string kSplit = std::string(TRAV_TEST_DATA_DIR) + "/test_split.safetensors";
const std::string kGolden = std::string(TRAV_TEST_DATA_DIR) + "/costnet_shipped_golden.safetensors";
}  // namespace

TEST(ShippedWeights, ReproducePyTorchOnTheTestSplit) {
  if (!std::filesystem::exists(kWeights) || !std::filesystem::exists(kGolden)) {
    GTEST_SKIP() << "no shipped weights yet (" << kWeights << ")";
  }
  const Dataset split = readDataset(kSplit);
  const nn::SafetensorsFile golden = nn::SafetensorsFile::load(kGolden);
  const std::vector<float> expected = golden.floats("traversability");
  nn::CostNet net = nn::CostNet::fromFile(kWeights, 2);
  const int T = net.config().use_lstm ? net.config().seq_len : 1;
  const std::size_t sequences = split.sequences.size() / 5;
  ASSERT_EQ(expected.size(), sequences);
  const std::size_t floats = net.config().patchFloats();
  std::vector<float> patches(5 * floats);
  std::vector<std::int32_t> order = {0, 1, 2, 3, 4};
  std::vector<std::int32_t> seq(order.end() - T, order.end());
  // The event the calibrated t is the probability of: label >= threshold (costmap/output_calibration.hpp).
  ASSERT_FALSE(net.outputCalibration().empty()) << "the shipped weights carry no output calibration";
  const float threshold = nlohmann::json::parse(net.outputCalibration()).at("threshold").get<float>();
  double max_err = 0.0, sse = 0.0;
  std::vector<float> high, low;  // predictions of the high-risk (label < threshold) and the other sequences
  for (std::size_t s = 0; s < sequences; ++s) {
    for (int k = 0; k < 5; ++k) {
      const std::size_t i = static_cast<std::size_t>(split.sequences[s * 5 + k]);
      std::copy(split.patches.begin() + i * floats, split.patches.begin() + (i + 1) * floats, patches.begin() + k * floats);
    }
    const std::size_t last = static_cast<std::size_t>(split.sequences[s * 5 + 4]);
    float out = 0.0f;
    net.predict({patches.data(), 5, net.config().in_channels, net.config().patch_size, net.config().patch_size},
                {split.velocity[2 * last], split.velocity[2 * last + 1]}, {seq.data(), 1, T}, &out);
    max_err = std::max(max_err, static_cast<double>(std::abs(out - expected[s])));
    sse += (out - split.label[last]) * (out - split.label[last]);
    (split.label[last] < threshold ? high : low).push_back(out);
  }
  EXPECT_LT(max_err, 1e-4);  // float32 here and in PyTorch through the trunk: 1.9e-6 measured (AVX-512)
  const double mse = sse / sequences;
  EXPECT_NEAR(mse, std::stod(golden.metadata("test_mse")), 1e-5);  // |dMSE| <= 2 rmse max_err: 1.4e-9 here
  // The weights rank the test split's high-risk moments (label below the calibration's threshold,
  // 0.25) below the others: the Mann–Whitney AUC and the gap between the mean predictions (0.818;
  // 0.472 against 0.371). The weights shipped before, trained without the traction term and on the
  // true classes alone, reach 0.774 on this split, so 0.79 separates the two.
  ASSERT_GT(high.size(), 20u);
  ASSERT_GT(low.size(), 20u);
  double wins = 0.0, mean_high = 0.0, mean_low = 0.0;
  for (float l : low)
    for (float h : high) wins += l > h ? 1.0 : l == h ? 0.5 : 0.0;
  for (float h : high) mean_high += h / high.size();
  for (float l : low) mean_low += l / low.size();
  const double auc = wins / (double(low.size()) * double(high.size()));
  EXPECT_GT(auc, 0.79);
  EXPECT_GT(mean_low, mean_high + 0.05);
  std::printf("shipped weights: %zu test sequences, max |C++ - PyTorch| = %.2e, test MSE %.5f, AUC %.3f "
              "(mean prediction %.3f below, %.3f above the label threshold %.2f)\n",
              sequences, max_err, mse, auc, mean_high, mean_low, threshold);
}

namespace {

/// Predictions of every test sequence at each velocity of a sweep: [velocity][sequence].
std::vector<std::vector<float>> sweep(nn::CostNet& net, const Dataset& split, const std::vector<nn::Velocity>& velocities) {
  const int T = net.config().use_lstm ? net.config().seq_len : 1;
  const std::size_t sequences = split.sequences.size() / 5;
  std::vector<std::int32_t> seq;  // the last T steps of each stored 5-step sequence
  for (std::size_t s = 0; s < sequences; ++s)
    for (int k = 5 - T; k < 5; ++k) seq.push_back(split.sequences[s * 5 + std::size_t(k)]);
  const nn::PatchBatch patches{split.patches.data(), split.size(), net.config().in_channels, net.config().patch_size,
                               net.config().patch_size};
  std::vector<std::vector<float>> out;
  for (const nn::Velocity& v : velocities) {
    out.emplace_back(sequences);
    net.predict(patches, v, {seq.data(), sequences, T}, out.back().data());
  }
  return out;
}

struct SweepSummary {
  std::vector<double> mean;   ///< mean t over the sequences, per velocity
  double max_jump = 0;        ///< largest |mean change| between neighbouring velocities
  double median_tv = 0;       ///< median over sequences of the total variation of t along the sweep
};

SweepSummary summarise(const std::vector<std::vector<float>>& t, const std::vector<bool>& use) {
  SweepSummary s;
  std::vector<double> tv;
  for (std::size_t q = 0; q < use.size(); ++q) {
    if (!use[q]) continue;
    double sum = 0;
    for (std::size_t k = 1; k < t.size(); ++k) sum += std::abs(t[k][q] - t[k - 1][q]);
    tv.push_back(sum);
  }
  for (const auto& row : t) {
    double m = 0;
    for (std::size_t q = 0; q < use.size(); ++q) m += use[q] ? row[q] / double(tv.size()) : 0.0;
    s.mean.push_back(m);
  }
  for (std::size_t k = 1; k < s.mean.size(); ++k) s.max_jump = std::max(s.max_jump, std::abs(s.mean[k] - s.mean[k - 1]));
  std::nth_element(tv.begin(), tv.begin() + long(tv.size() / 2), tv.end());
  s.median_tv = tv[tv.size() / 2];
  return s;
}

std::vector<bool> everySequence(const Dataset& split) { return std::vector<bool>(split.sequences.size() / 5, true); }

}  // namespace

// The prediction changes smoothly with speed: a v sweep over [0, 2] m/s in 0.05 m/s steps (omega = 0,
// the training speeds are 0.2-1 m/s) moves the mean t by at most 0.03 between neighbours, and the
// median sequence's t has a total variation of at most 0.5 along it.
TEST(ShippedWeights, SmoothInSpeed) {
  if (!std::filesystem::exists(kWeights)) GTEST_SKIP() << "no shipped weights yet (" << kWeights << ")";
  const Dataset split = readDataset(kSplit);
  nn::CostNet net = nn::CostNet::fromFile(kWeights, 2);
  std::vector<nn::Velocity> vs;
  for (int k = 0; k <= 40; ++k) vs.push_back({0.05 * k, 0.0});
  const SweepSummary s = summarise(sweep(net, split, vs), everySequence(split));
  std::printf("v sweep 0..2 m/s: mean t %.3f at 0, %.3f at 0.5, %.3f at 1, %.3f at 2 m/s; max jump %.4f, median TV %.3f\n",
              s.mean[0], s.mean[10], s.mean[20], s.mean[40], s.max_jump, s.median_tv);
  EXPECT_LE(s.max_jump, 0.03);
  EXPECT_LE(s.median_tv, 0.5);
}

// The same for the yaw rate over the vehicle's range, -2..2 rad/s in 0.1 rad/s steps, at 0.8 m/s.
TEST(ShippedWeights, SmoothInYawRate) {
  if (!std::filesystem::exists(kWeights)) GTEST_SKIP() << "no shipped weights yet (" << kWeights << ")";
  const Dataset split = readDataset(kSplit);
  nn::CostNet net = nn::CostNet::fromFile(kWeights, 2);
  std::vector<nn::Velocity> vs;
  for (int k = -20; k <= 20; ++k) vs.push_back({0.8, 0.1 * k});
  const SweepSummary s = summarise(sweep(net, split, vs), everySequence(split));
  std::printf("omega sweep -2..2 rad/s at 0.8 m/s: mean t %.3f at -2, %.3f at 0, %.3f at 2; max jump %.4f, median TV %.3f\n",
              s.mean[0], s.mean[20], s.mean[40], s.max_jump, s.median_tv);
  EXPECT_LE(s.max_jump, 0.03);
  EXPECT_LE(s.median_tv, 0.5);
}

// On rough ground (sequences labelled < 0.5) driving faster never looks easier on average: along the
// v sweep over the trained speeds, 0.2-1.0 m/s (the training drives' commands; the samples are
// conditioned on the command, launch_docs/method.md §6), the mean t at any speed exceeds the mean
// at a lower speed by at most 0.01. Outside that range the network extrapolates and SmoothInSpeed
// alone holds it: it rises by up to 0.017 there (0 -> 0.3 m/s and 0.75 -> 1.55 m/s, model card).
TEST(ShippedWeights, RoughGroundDoesNotGetEasierWithSpeed) {
  if (!std::filesystem::exists(kWeights)) GTEST_SKIP() << "no shipped weights yet (" << kWeights << ")";
  const Dataset split = readDataset(kSplit);
  nn::CostNet net = nn::CostNet::fromFile(kWeights, 2);
  std::vector<bool> rough;
  for (std::size_t s = 0; s < split.sequences.size() / 5; ++s)
    rough.push_back(split.label[std::size_t(split.sequences[s * 5 + 4])] < 0.5f);
  ASSERT_GT(std::count(rough.begin(), rough.end(), true), 20);
  std::vector<nn::Velocity> vs;
  for (int k = 4; k <= 20; ++k) vs.push_back({0.05 * k, 0.0});
  const SweepSummary s = summarise(sweep(net, split, vs), rough);
  double lowest = s.mean[0], worst_rise = 0;
  for (double m : s.mean) {
    worst_rise = std::max(worst_rise, m - lowest);
    lowest = std::min(lowest, m);
  }
  std::printf("rough sequences: mean t %.3f at 0.2, %.3f at 0.6, %.3f at 1.0 m/s; largest rise %.4f\n",
              s.mean[0], s.mean[8], s.mean[16], worst_rise);
  EXPECT_LE(worst_rise, 0.01);
}
