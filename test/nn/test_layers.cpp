// Standalone layers against PyTorch (float64 reference) from test/data/costnet_w8_golden.safetensors:
// convolutions with kernels, strides, paddings and biases the network itself does not use, max
// pooling, and the LSTM.
#include <gtest/gtest.h>

#include "golden.hpp"
#include "trav_costmap/nn/layers.hpp"
#include "trav_costmap/nn/safetensors.hpp"

using namespace trav_costmap::nn;
using namespace trav_costmap::nn::test;

namespace {
const SafetensorsFile& golden() {
  static const SafetensorsFile f = SafetensorsFile::load(dataPath("costnet_w8_golden.safetensors"));
  return f;
}
}  // namespace

TEST(Layers, Conv2dMatchesPyTorch) {
  const auto& g = golden();
  int cases = 0;
  for (int k = 0; g.has("conv" + std::to_string(k) + ".input"); ++k, ++cases) {
    const std::string p = "conv" + std::to_string(k);
    const auto& xs = g.info(p + ".input").shape;
    const auto& ws = g.info(p + ".weight").shape;
    const auto params = g.ints(p + ".params");
    const int n = static_cast<int>(xs[0]), ci = static_cast<int>(xs[1]), h = static_cast<int>(xs[2]), w = static_cast<int>(xs[3]);
    const int co = static_cast<int>(ws[0]), ks = static_cast<int>(ws[2]);
    Conv2d conv(p, g.floats(p + ".weight"), g.has(p + ".bias") ? g.floats(p + ".bias") : std::vector<float>{}, ci, co, ks,
                static_cast<int>(params[0]), static_cast<int>(params[1]), h, w);
    const auto& es = g.info(p + ".expected").shape;
    ASSERT_EQ(conv.outH(), es[2]) << p;
    ASSERT_EQ(conv.outW(), es[3]) << p;
    std::vector<float> x = g.floats(p + ".input"), xc(x.size()), yc(static_cast<std::size_t>(co) * conv.outH() * conv.outW() * n),
                       y(yc.size()), col(conv.colFloats(n));
    toCPN(x.data(), n, ci, h, w, xc.data());
    const Shape in{ci, {h, w}, n};
    const LayerContext ctx{col.data(), nullptr, nullptr};
    conv.forward(xc.data(), in, yc.data(), ctx);
    fromCPN(yc.data(), n, co, conv.outH(), conv.outW(), y.data());
    // The patch-major input path (used by the first convolution) gives the same bits.
    std::vector<float> xpm(x.size()), ypm(yc.size());
    for (int j = 0; j < n; ++j)
      for (int c = 0; c < ci; ++c)
        for (int q = 0; q < h * w; ++q) xpm[(static_cast<std::size_t>(j) * h * w + q) * ci + c] = x[(static_cast<std::size_t>(j) * ci + c) * h * w + q];
    conv.setPatchMajorInput(true);
    conv.forward(xpm.data(), in, ypm.data(), ctx);
    EXPECT_EQ(ypm, yc) << p << ": patch-major input";
    const double err = maxAbsDiff(y, g.floats(p + ".expected"), p);
    EXPECT_LE(err, kParityTol) << p;
    RecordProperty(p + "_max_abs_err", std::to_string(err));
  }
  EXPECT_GE(cases, 6);
}

TEST(Layers, Conv2dRejectsBadSizes) {
  EXPECT_THROW(Conv2d("c", std::vector<float>(10), {}, 1, 1, 3, 1, 1, 4, 4), std::invalid_argument);  // 10 != 9
  EXPECT_THROW(Conv2d("c", std::vector<float>(9), {}, 1, 1, 3, 1, 0, 2, 2), std::invalid_argument);   // does not fit
  EXPECT_THROW(Conv2d("c", std::vector<float>(9), {1.f, 2.f}, 1, 1, 3, 1, 1, 4, 4), std::invalid_argument);
  Conv2d ok("c", std::vector<float>(9, 1.f), {}, 1, 1, 3, 1, 1, 4, 4);
  EXPECT_THROW(ok.foldBatchNorm({1.f}, {0.f}, {0.f}, {-1.f}, 0.0), std::invalid_argument);
}

TEST(Layers, MaxPoolMatchesPyTorch) {
  const auto& g = golden();
  const auto& s = g.info("maxpool.input").shape;
  const int n = static_cast<int>(s[0]), c = static_cast<int>(s[1]), h = static_cast<int>(s[2]), w = static_cast<int>(s[3]);
  MaxPool2d pool(c, 3, 2, 1, h, w);
  std::vector<float> x = g.floats("maxpool.input"), xc(x.size()), yc(static_cast<std::size_t>(c) * pool.outH() * pool.outW() * n), y(yc.size());
  toCPN(x.data(), n, c, h, w, xc.data());
  pool.forward(xc.data(), Shape{c, {h, w}, n}, yc.data(), LayerContext{});
  fromCPN(yc.data(), n, c, pool.outH(), pool.outW(), y.data());
  EXPECT_EQ(maxAbsDiff(y, g.floats("maxpool.expected"), "maxpool"), 0.0);  // max is exact
}

TEST(Layers, LstmMatchesPyTorch) {
  const auto& g = golden();
  const auto& s = g.info("lstm.input").shape;
  const int b = static_cast<int>(s[0]), t = static_cast<int>(s[1]), in = static_cast<int>(s[2]);
  const int hd = static_cast<int>(g.info("lstm.weight_hh_l0").shape[1]);
  Lstm lstm("lstm", g.floats("lstm.weight_ih_l0"), g.floats("lstm.weight_hh_l0"), g.floats("lstm.bias_ih_l0"),
            g.floats("lstm.bias_hh_l0"), in, hd);
  const std::vector<float> x = g.floats("lstm.input"), expected = g.floats("lstm.expected");
  Eigen::MatrixXf gates(4 * hd, b), h(hd, b), c(hd, b);
  std::vector<float> got(expected.size());
  for (int step = 0; step < t; ++step) {
    for (int k = 0; k < b; ++k)
      gates.col(k) = lstm.weightIh() * Eigen::Map<const Eigen::VectorXf>(x.data() + (k * t + step) * in, in) + lstm.bias();
    lstm.step(gates, h, c, step == 0);
    for (int k = 0; k < b; ++k)
      for (int j = 0; j < hd; ++j) got[(static_cast<std::size_t>(k) * t + step) * hd + j] = h(j, k);
  }
  EXPECT_LE(maxAbsDiff(got, expected, "lstm"), kParityTol);
}
