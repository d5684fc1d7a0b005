// Fast-SCNN in the Eigen engine against PyTorch (float64 references written by
// training/make_golden_fastscnn.py): the image layers alone, every stage and the logits of a small
// random network on images of several sizes, the labels, threading, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>

#include "golden.hpp"
#include "trav_costmap/nn/fast_scnn.hpp"
#include "trav_costmap/nn/image_layers.hpp"
#include "testing/random_weights.hpp"
#include "trav_costmap/nn/safetensors.hpp"

using namespace trav_costmap::nn;
using namespace trav_costmap::nn::test;

namespace {

/// End-to-end tolerance of the issue (fp32 engine against float64 PyTorch) [absolute].
constexpr double kEndToEndTol = 1e-4;

const SafetensorsFile& layerGolden() {
  static const SafetensorsFile f = SafetensorsFile::load(dataPath("fastscnn_layers_golden.safetensors"));
  return f;
}
const SafetensorsFile& netGolden() {
  static const SafetensorsFile f = SafetensorsFile::load(dataPath("fastscnn_small_golden.safetensors"));
  return f;
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

/// NCHW (one image) -> HWC.
std::vector<float> toHwc(const std::vector<float>& nchw, int c, int h, int w) {
  std::vector<float> out(nchw.size());
  for (int ch = 0; ch < c; ++ch)
    for (int p = 0; p < h * w; ++p) out[static_cast<std::size_t>(p) * c + ch] = nchw[static_cast<std::size_t>(ch) * h * w + p];
  return out;
}
std::vector<float> toNchw(const std::vector<float>& hwc, int c, int h, int w) {
  std::vector<float> out(hwc.size());
  for (int ch = 0; ch < c; ++ch)
    for (int p = 0; p < h * w; ++p) out[static_cast<std::size_t>(ch) * h * w + p] = hwc[static_cast<std::size_t>(p) * c + ch];
  return out;
}

struct Tensor4 {
  int c, h, w;
};
Tensor4 shape4(const SafetensorsFile& g, const std::string& name) {
  const auto& s = g.info(name).shape;
  return {static_cast<int>(s[1]), static_cast<int>(s[2]), static_cast<int>(s[3])};
}

/// Runs `layer` the way the networks do: through Layer::forward() with activation `act`, on this
/// thread only.
void runLayer(Layer& layer, Activation act, const float* in, const Shape& in_shape, float* out,
              const float* residual = nullptr, float* scratch = nullptr) {
  layer.setActivation(act);
  layer.forward(in, in_shape, out, LayerContext{scratch, nullptr, residual});
}

Activation reluIf(bool relu) { return relu ? Activation::Relu : Activation::None; }

}  // namespace

TEST(ImageLayers, DepthwiseConvMatchesPyTorch) {
  const auto& g = layerGolden();
  int cases = 0;
  for (int k = 0; g.has("dw" + std::to_string(k) + ".input"); ++k, ++cases) {
    const std::string p = "dw" + std::to_string(k);
    const Tensor4 s = shape4(g, p + ".input"), e = shape4(g, p + ".expected");
    DepthwiseConv conv(p, g.floats(p + ".weight"), g.floats(p + ".bias"), s.c, 3, static_cast<int>(g.ints(p + ".stride")[0]));
    ASSERT_EQ(conv.outSize({s.h, s.w}), (MapSize{e.h, e.w})) << p;
    std::vector<float> y(static_cast<std::size_t>(e.c) * e.h * e.w);
    runLayer(conv, Activation::None, toHwc(g.floats(p + ".input"), s.c, s.h, s.w).data(), {s.c, {s.h, s.w}, 1}, y.data());
    EXPECT_LE(maxAbsDiff(toNchw(y, e.c, e.h, e.w), g.floats(p + ".expected"), p), kParityTol) << p;
  }
  EXPECT_GE(cases, 4);
}

namespace {
/// Uniform values in [-1, 1) from a fixed linear congruential stream.
struct Lcg {
  std::uint32_t state;
  float operator()() {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / 8388608.f - 1.f;
  }
  std::vector<float> values(std::size_t n) {
    std::vector<float> v(n);
    for (float& f : v) f = (*this)();
    return v;
  }
};
}  // namespace

// The PyTorch cases above have at most 16 channels; the engine's depthwise loops block the channels
// in SIMD packets (16 floats with AVX-512) and the pixels of a row in groups of four, with other
// paths for border columns, border rows and the channels left over. This runs every combination
// against a plain double loop: channel counts below, at and between packets, maps of one row or
// column up to several groups wide, both strides, ReLU, and kernels other than 3 x 3.
TEST(ImageLayers, DepthwiseConvMatchesAPlainLoopForAnyChannelCountAndMapSize) {
  Lcg next{12345};
  int cases = 0;
  for (int k : {3, 1, 5})
    for (int c : {1, 7, 16, 17, 40, 64})
      for (MapSize in : {MapSize{1, 1}, MapSize{1, 6}, MapSize{5, 1}, MapSize{2, 3}, MapSize{7, 9}, MapSize{10, 13}})
        for (int s : {1, 2}) {
          const auto w = next.values(static_cast<std::size_t>(c) * k * k), b = next.values(static_cast<std::size_t>(c)),
                     x = next.values(static_cast<std::size_t>(c) * in.pixels());
          DepthwiseConv conv("wide", w, b, c, k, s);  // w: [c, 1, k, k]
          const MapSize os = conv.outSize(in);
          for (bool relu : {false, true}) {
            std::vector<float> y(static_cast<std::size_t>(c) * os.pixels(), std::nanf("")), ref(y.size());
            runLayer(conv, reluIf(relu), x.data(), {c, in, 1}, y.data());
            for (int oy = 0; oy < os.h; ++oy)
              for (int ox = 0; ox < os.w; ++ox)
                for (int ch = 0; ch < c; ++ch) {
                  double acc = b[ch];
                  for (int ky = 0; ky < k; ++ky)
                    for (int kx = 0; kx < k; ++kx) {
                      const int iy = oy * s - k / 2 + ky, ix = ox * s - k / 2 + kx;
                      if (iy >= 0 && iy < in.h && ix >= 0 && ix < in.w)
                        acc += static_cast<double>(w[(static_cast<std::size_t>(ch) * k + ky) * k + kx]) *
                               x[(static_cast<std::size_t>(iy) * in.w + ix) * c + ch];
                    }
                  ref[(static_cast<std::size_t>(oy) * os.w + ox) * c + ch] = static_cast<float>(relu ? std::max(acc, 0.0) : acc);
                }
            const std::string what = "k " + std::to_string(k) + ", c " + std::to_string(c) + ", " + std::to_string(in.h) +
                                     " x " + std::to_string(in.w) + ", stride " + std::to_string(s) + (relu ? ", relu" : "");
            EXPECT_LE(maxAbsDiff(y, ref, what), kParityTol) << what;
            EXPECT_TRUE(std::all_of(y.begin(), y.end(), [](float v) { return std::isfinite(v); })) << what << ": unwritten outputs";
            ++cases;
          }
        }
  EXPECT_EQ(cases, 3 * 6 * 6 * 2 * 2);
}

// The 1x1 convolution's product works on tiles of two SIMD packets of output channels (the last
// tile one packet, its last packet partly padding) times blocks of 8 (AVX-512) or 6 pixels, with
// every smaller block for the pixels left over, and the bias, residual (separate or the output
// itself) and ReLU applied in registers. Every combination against a plain double loop.
TEST(ImageLayers, PointwiseConvMatchesAPlainLoopForAnyChannelAndPixelCount) {
  Lcg next{777};
  int cases = 0;
  for (int ci : {1, 3, 16, 37})
    for (int co : {1, 5, 16, 17, 32, 33, 48, 70})
      for (int pixels : {1, 5, 7, 8, 9, 15, 64, 131}) {
        const auto w = next.values(static_cast<std::size_t>(co) * ci), b = next.values(static_cast<std::size_t>(co)),
                   x = next.values(static_cast<std::size_t>(ci) * pixels),
                   r = next.values(static_cast<std::size_t>(co) * pixels);
        PointwiseConv conv("plain", w, b, ci, co);
        for (int residual = 0; residual < 3; ++residual)  // none, separate, in place
          for (bool relu : {false, true}) {
            std::vector<float> y(static_cast<std::size_t>(co) * pixels, std::nanf("")), ref(y.size());
            if (residual == 2) y = r;
            runLayer(conv, reluIf(relu), x.data(), {ci, {1, pixels}, 1}, y.data(),
                     residual == 1 ? r.data() : residual == 2 ? y.data() : nullptr);
            for (int p = 0; p < pixels; ++p)
              for (int o = 0; o < co; ++o) {
                double acc = b[static_cast<std::size_t>(o)];
                for (int i = 0; i < ci; ++i)
                  acc += static_cast<double>(w[static_cast<std::size_t>(o) * ci + i]) * x[static_cast<std::size_t>(p) * ci + i];
                if (residual) acc += r[static_cast<std::size_t>(p) * co + o];
                ref[static_cast<std::size_t>(p) * co + o] = static_cast<float>(relu ? std::max(acc, 0.0) : acc);
              }
            const std::string what = "ci " + std::to_string(ci) + ", co " + std::to_string(co) + ", " +
                                     std::to_string(pixels) + " px, residual " + std::to_string(residual) +
                                     (relu ? ", relu" : "");
            EXPECT_LE(maxAbsDiff(y, ref, what), kParityTol) << what;
            EXPECT_TRUE(std::all_of(y.begin(), y.end(), [](float v) { return std::isfinite(v); })) << what;
            ++cases;
          }
      }
  EXPECT_EQ(cases, 4 * 8 * 8 * 3 * 2);
}

// The dense k x k convolution reads the windows that lie inside the input in place (one run of
// k x C_in floats per kernel row) and builds im2col columns for the border pixels only; maps too
// small to have an inside pixel take the im2col path alone.
TEST(ImageLayers, DenseConvMatchesAPlainLoopInsideAndOnTheBorder) {
  Lcg next{4242};
  int cases = 0;
  for (int k : {3, 1, 5})
    for (int ci : {1, 3, 8})
      for (int co : {4, 17, 32})
        for (MapSize in : {MapSize{1, 1}, MapSize{2, 3}, MapSize{4, 17}, MapSize{9, 12}})
          for (int s : {1, 2}) {
            const auto w = next.values(static_cast<std::size_t>(co) * ci * k * k),
                       b = next.values(static_cast<std::size_t>(co)), x = next.values(static_cast<std::size_t>(ci) * in.pixels());
            DenseConv conv("plain", w, b, ci, co, k, s);  // w: [co, ci, k, k]
            const MapSize os = conv.outSize(in);
            std::vector<float> col(conv.colFloats(in)), y(static_cast<std::size_t>(co) * os.pixels(), std::nanf("")),
                ref(y.size());
            runLayer(conv, Activation::Relu, x.data(), {ci, in, 1}, y.data(), nullptr, col.data());
            for (int oy = 0; oy < os.h; ++oy)
              for (int ox = 0; ox < os.w; ++ox)
                for (int o = 0; o < co; ++o) {
                  double acc = b[static_cast<std::size_t>(o)];
                  for (int c = 0; c < ci; ++c)
                    for (int ky = 0; ky < k; ++ky)
                      for (int kx = 0; kx < k; ++kx) {
                        const int iy = oy * s - k / 2 + ky, ix = ox * s - k / 2 + kx;
                        if (iy >= 0 && iy < in.h && ix >= 0 && ix < in.w)
                          acc += static_cast<double>(w[((static_cast<std::size_t>(o) * ci + c) * k + ky) * k + kx]) *
                                 x[(static_cast<std::size_t>(iy) * in.w + ix) * ci + c];
                      }
                  ref[(static_cast<std::size_t>(oy) * os.w + ox) * co + o] = static_cast<float>(std::max(acc, 0.0));
                }
            const std::string what = "k " + std::to_string(k) + ", ci " + std::to_string(ci) + ", co " +
                                     std::to_string(co) + ", " + std::to_string(in.h) + " x " + std::to_string(in.w) +
                                     ", stride " + std::to_string(s);
            // Sums of up to 200 products of [-1, 1) values: float rounding grows like sqrt(terms).
            const double tol = kParityTol * std::max(1.0, std::sqrt(static_cast<double>(ci * k * k) / 16.0));
            EXPECT_LE(maxAbsDiff(y, ref, what), tol) << what;
            EXPECT_TRUE(std::all_of(y.begin(), y.end(), [](float v) { return std::isfinite(v); })) << what;
            ++cases;
          }
  EXPECT_EQ(cases, 3 * 3 * 3 * 4 * 2);
}

TEST(ImageLayers, PointwiseConvMatchesPyTorchWithReluAndResidual) {
  const auto& g = layerGolden();
  int cases = 0;
  for (int k = 0; g.has("pw" + std::to_string(k) + ".input"); ++k, ++cases) {
    const std::string p = "pw" + std::to_string(k);
    const Tensor4 s = shape4(g, p + ".input"), e = shape4(g, p + ".expected");
    PointwiseConv conv(p, g.floats(p + ".weight"), g.floats(p + ".bias"), s.c, e.c);
    const int px = s.h * s.w;
    std::vector<float> x = toHwc(g.floats(p + ".input"), s.c, s.h, s.w), y(static_cast<std::size_t>(e.c) * px);
    const Shape in_shape{s.c, {s.h, s.w}, 1};
    runLayer(conv, Activation::None, x.data(), in_shape, y.data());
    const std::vector<float> expect = g.floats(p + ".expected");
    EXPECT_LE(maxAbsDiff(toNchw(y, e.c, e.h, e.w), expect, p), kParityTol) << p;
    // relu(conv + residual) with the residual in place (out aliases residual) and separate.
    std::vector<float> res(y.size());
    for (std::size_t i = 0; i < res.size(); ++i) res[i] = std::sin(static_cast<float>(i));
    std::vector<float> in_place = res, separate(y.size());
    runLayer(conv, Activation::Relu, x.data(), in_shape, in_place.data(), in_place.data());
    runLayer(conv, Activation::Relu, x.data(), in_shape, separate.data(), res.data());
    std::vector<float> want(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) want[i] = std::max(0.f, y[i] + res[i]);
    EXPECT_LE(maxAbsDiff(in_place, want, p + " in place"), 1e-5) << p;
    EXPECT_LE(maxAbsDiff(separate, want, p + " separate"), 1e-5) << p;
  }
  EXPECT_GE(cases, 3);
}

TEST(ImageLayers, DenseConvMatchesPyTorch) {
  const auto& g = layerGolden();
  int cases = 0;
  for (int k = 0; g.has("dense" + std::to_string(k) + ".input"); ++k, ++cases) {
    const std::string p = "dense" + std::to_string(k);
    const Tensor4 s = shape4(g, p + ".input"), e = shape4(g, p + ".expected");
    DenseConv conv(p, g.floats(p + ".weight"), g.floats(p + ".bias"), s.c, e.c, 3, static_cast<int>(g.ints(p + ".stride")[0]));
    ASSERT_EQ(conv.outSize({s.h, s.w}), (MapSize{e.h, e.w})) << p;
    std::vector<float> y(static_cast<std::size_t>(e.c) * e.h * e.w), col(conv.colFloats({s.h, s.w}));
    runLayer(conv, Activation::None, toHwc(g.floats(p + ".input"), s.c, s.h, s.w).data(), {s.c, {s.h, s.w}, 1}, y.data(),
             nullptr, col.data());
    EXPECT_LE(maxAbsDiff(toNchw(y, e.c, e.h, e.w), g.floats(p + ".expected"), p), kParityTol) << p;
  }
  EXPECT_GE(cases, 3);
}

TEST(ImageLayers, BilinearAlignCornersMatchesPyTorchUpAndDown) {
  const auto& g = layerGolden();
  int cases = 0;
  for (int k = 0; g.has("up" + std::to_string(k) + ".input"); ++k, ++cases) {
    const std::string p = "up" + std::to_string(k);
    const Tensor4 s = shape4(g, p + ".input"), e = shape4(g, p + ".expected");
    std::vector<float> y(static_cast<std::size_t>(e.c) * e.h * e.w);
    const auto in = toHwc(g.floats(p + ".input"), s.c, s.h, s.w);
    upsampleBilinear(in.data(), s.c, {s.h, s.w}, y.data(), {e.h, e.w}, nullptr);
    const auto expect = g.floats(p + ".expected");
    EXPECT_LE(maxAbsDiff(toNchw(y, e.c, e.h, e.w), expect, p), kParityTol) << p;
    // The fused argmax picks the channel of the largest expected value (where it is not a near-tie).
    std::vector<std::uint8_t> labels(static_cast<std::size_t>(e.h) * e.w);
    upsampleBilinearArgmax(in.data(), s.c, {s.h, s.w}, labels.data(), {e.h, e.w}, nullptr);
    int checked = 0;
    for (int q = 0; q < e.h * e.w; ++q) {
      int best = 0;
      float second = -INFINITY;
      for (int c = 1; c < e.c; ++c)
        if (expect[static_cast<std::size_t>(c) * e.h * e.w + q] > expect[static_cast<std::size_t>(best) * e.h * e.w + q]) best = c;
      for (int c = 0; c < e.c; ++c)
        if (c != best) second = std::max(second, expect[static_cast<std::size_t>(c) * e.h * e.w + q]);
      if (expect[static_cast<std::size_t>(best) * e.h * e.w + q] - second < 1e-4) continue;
      EXPECT_EQ(labels[static_cast<std::size_t>(q)], best) << p << " pixel " << q;
      ++checked;
    }
    EXPECT_GT(checked, 0) << p;
  }
  EXPECT_GE(cases, 6);
}

// The fused resize + argmax walks the output row in runs of pixels between two source columns;
// against the plain resize followed by an argmax, for ratios up, down, odd and one pixel wide.
TEST(ImageLayers, FusedArgmaxEqualsResizeThenArgmaxForAnySizes) {
  Lcg next{99};
  int checked = 0;
  for (MapSize is : {MapSize{1, 1}, MapSize{3, 5}, MapSize{7, 9}, MapSize{60, 80}})
    for (MapSize os : {MapSize{1, 1}, MapSize{1, 7}, MapSize{4, 3}, MapSize{17, 23}, MapSize{61, 81}, MapSize{480, 640}})
      for (int c : {1, 2, 11}) {
        const auto x = next.values(static_cast<std::size_t>(c) * is.pixels());
        std::vector<float> up(static_cast<std::size_t>(c) * os.pixels());
        std::vector<std::uint8_t> labels(static_cast<std::size_t>(os.pixels()), 255);
        upsampleBilinear(x.data(), c, is, up.data(), os, nullptr);
        upsampleBilinearArgmax(x.data(), c, is, labels.data(), os, nullptr);
        for (int q = 0; q < os.pixels(); ++q) {
          const float* v = up.data() + static_cast<std::size_t>(q) * c;
          int best = 0;
          float second = -INFINITY;
          for (int ch = 1; ch < c; ++ch)
            if (v[ch] > v[best]) best = ch;
          for (int ch = 0; ch < c; ++ch)
            if (ch != best) second = std::max(second, v[ch]);
          if (v[best] - second < 1e-5f) continue;  // a near-tie: rounding may pick either
          ASSERT_EQ(labels[static_cast<std::size_t>(q)], best)
              << is.h << "x" << is.w << " -> " << os.h << "x" << os.w << ", c " << c << ", pixel " << q;
          ++checked;
        }
      }
  EXPECT_GT(checked, 900000);
}

TEST(ImageLayers, AdaptiveAvgPoolMatchesPyTorchIncludingBinsLargerThanTheMap) {
  const auto& g = layerGolden();
  int cases = 0;
  for (int k = 0; g.has("pool" + std::to_string(k) + ".input"); ++k, ++cases) {
    const std::string p = "pool" + std::to_string(k);
    const Tensor4 s = shape4(g, p + ".input"), e = shape4(g, p + ".expected");
    std::vector<float> y(static_cast<std::size_t>(e.c) * e.h * e.w);
    adaptiveAvgPool(toHwc(g.floats(p + ".input"), s.c, s.h, s.w).data(), s.c, {s.h, s.w}, y.data(), {e.h, e.w});
    EXPECT_LE(maxAbsDiff(toNchw(y, e.c, e.h, e.w), g.floats(p + ".expected"), p), kParityTol) << p;
  }
  EXPECT_GE(cases, 6);
}

TEST(ImageLayers, ConcatStacksChannelsPerPixel) {
  const std::vector<float> a = {1, 2, 3, 4}, b = {10, 20, 30, 40, 50, 60};  // a: 2 ch x 2 px, b: 3 ch x 2 px
  const float* parts[] = {a.data(), b.data()};
  const int ch[] = {2, 3};
  std::vector<float> out(10);
  concatChannels(parts, ch, 2, 2, out.data());
  EXPECT_EQ(out, (std::vector<float>{1, 2, 10, 20, 30, 3, 4, 40, 50, 60}));
}

TEST(ImageLayers, RejectBadSizes) {
  EXPECT_THROW(PointwiseConv("p", std::vector<float>(5), {}, 2, 3), std::invalid_argument);
  EXPECT_THROW(DepthwiseConv("d", std::vector<float>(9), {}, 2, 3, 1), std::invalid_argument);
  EXPECT_THROW(DepthwiseConv("d", std::vector<float>(8), {}, 2, 2, 1), std::invalid_argument);  // even kernel
  EXPECT_THROW(DenseConv("c", std::vector<float>(27), {1.f}, 3, 2, 3, 2), std::invalid_argument);
  PointwiseConv ok("p", std::vector<float>(6, 1.f), {}, 2, 3);
  EXPECT_THROW(ok.foldBatchNorm({1, 1, 1}, {0, 0, 0}, {0, 0, 0}, {1, -2, 1}, 0.0), std::invalid_argument);
  EXPECT_THROW(ok.foldBatchNorm({1}, {0}, {0}, {1}, 0.0), std::invalid_argument);
}

// ---- the network ----------------------------------------------------------------------------------

TEST(FastScnn, EveryStageMatchesPyTorch) {
  const auto& g = netGolden();
  FastScnn net = FastScnn::fromFile(dataPath("fastscnn_small.safetensors"));
  const auto& is = g.info("case0.image").shape;
  const int h = static_cast<int>(is[0]), w = static_cast<int>(is[1]);
  const auto img = g.ints("case0.image");
  std::vector<std::uint8_t> rgb(img.begin(), img.end());
  net.logits(rgb.data(), w, h, 3 * static_cast<std::size_t>(w));
  const auto stages = net.stages();
  const auto names = FastScnn::stageNames();
  ASSERT_EQ(stages.size(), names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double err = maxAbsDiff(stages[k], g.floats("stage." + names[k]), names[k]);
    EXPECT_LE(err, kEndToEndTol) << names[k];
    RecordProperty(names[k] + "_max_abs_err", sci(err));
  }
}

TEST(FastScnn, LogitsAndLabelsMatchPyTorchOnSeveralSizesAndThreadCounts) {
  const auto& g = netGolden();
  FastScnn net = FastScnn::fromFile(dataPath("fastscnn_small.safetensors"));
  const int classes = net.config().num_classes;
  int cases = 0;
  for (int k = 0; g.has("case" + std::to_string(k) + ".image"); ++k, ++cases) {
    const std::string p = "case" + std::to_string(k);
    const auto& is = g.info(p + ".image").shape;
    const int h = static_cast<int>(is[0]), w = static_cast<int>(is[1]);
    const auto img = g.ints(p + ".image");
    const std::vector<std::uint8_t> rgb(img.begin(), img.end());
    const auto expect = g.floats(p + ".expected");
    const auto want_labels = g.ints(p + ".labels");
    std::vector<float> first;
    for (int threads : {1, 3}) {
      net.setThreads(threads);
      const std::vector<float> logits = net.logits(rgb.data(), w, h, 3 * static_cast<std::size_t>(w));
      const double err = maxAbsDiff(logits, expect, p);
      EXPECT_LE(err, kEndToEndTol) << p << " (" << w << "x" << h << ", " << threads << " threads)";
      RecordProperty(p + "_max_abs_err", sci(err));
      if (first.empty()) first = logits;
      else EXPECT_EQ(logits, first) << p << ": the thread count changed the result";
      std::vector<std::uint8_t> labels(static_cast<std::size_t>(w) * h);
      net.labels(rgb.data(), w, h, 3 * static_cast<std::size_t>(w), labels.data());
      int mismatches = 0;
      for (int q = 0; q < w * h; ++q) {
        if (labels[static_cast<std::size_t>(q)] == want_labels[static_cast<std::size_t>(q)]) continue;
        // Only a near-tie of the two classes may flip.
        const float a = expect[static_cast<std::size_t>(labels[static_cast<std::size_t>(q)]) * w * h + q];
        const float b = expect[static_cast<std::size_t>(want_labels[static_cast<std::size_t>(q)]) * w * h + q];
        EXPECT_LE(std::fabs(a - b), 2 * kEndToEndTol) << p << " pixel " << q;
        ++mismatches;
      }
      EXPECT_LE(mismatches, w * h / 1000 + 1) << p;
    }
    ASSERT_EQ(first.size(), static_cast<std::size_t>(classes) * w * h);
  }
  EXPECT_GE(cases, 3);
}

TEST(FastScnn, PaddedRowsGiveTheSameLabels) {
  FastScnn net = FastScnn::fromFile(dataPath("fastscnn_small.safetensors"), 2);
  const int w = 64, h = 48;
  std::vector<std::uint8_t> tight(3 * w * h), padded(static_cast<std::size_t>(3 * w + 7) * h, 0);
  for (std::size_t i = 0; i < tight.size(); ++i) tight[i] = static_cast<std::uint8_t>((i * 37 + i / 191) % 251);
  for (int y = 0; y < h; ++y)
    std::copy(tight.begin() + 3 * w * y, tight.begin() + 3 * w * (y + 1), padded.begin() + static_cast<std::ptrdiff_t>(y) * (3 * w + 7));
  std::vector<std::uint8_t> a(w * h), b(w * h);
  net.labels(tight.data(), w, h, 3 * w, a.data());
  net.labels(padded.data(), w, h, 3 * w + 7, b.data());
  EXPECT_EQ(a, b);
}

TEST(FastScnn, BadInputIsRefusedWithAClearMessage) {
  FastScnn net = FastScnn::fromFile(dataPath("fastscnn_small.safetensors"));
  std::vector<std::uint8_t> rgb(3 * 64 * 48, 100), labels(64 * 48);
  EXPECT_THROW(net.labels(nullptr, 64, 48, 192, labels.data()), std::invalid_argument);
  EXPECT_THROW(net.labels(rgb.data(), 64, 48, 192, nullptr), std::invalid_argument);
  EXPECT_THROW(net.labels(rgb.data(), 64, 48, 100, labels.data()), std::invalid_argument);  // row_bytes < 3 w
  try {
    net.labels(rgb.data(), 16, 48, 48, labels.data());
    FAIL() << "a 16 px wide image was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("16 x 48"), std::string::npos) << e.what();
  }
  EXPECT_THROW(net.setThreads(0), std::invalid_argument);
  EXPECT_THROW(FastScnn::fromFile(dataPath("fastscnn_small.safetensors"), 0), std::invalid_argument);
  // The network still works after refused calls.
  EXPECT_NO_THROW(net.labels(rgb.data(), 64, 48, 192, labels.data()));
}

TEST(FastScnn, BadWeightsFilesAreRefused) {
  // A cost network file is not a Fast-SCNN file.
  try {
    FastScnn::fromFile(dataPath("costnet_w8.safetensors"));
    FAIL() << "a CostNet file was accepted";
  } catch (const WeightsError& e) {
    EXPECT_NE(std::string(e.what()).find("another network's file"), std::string::npos) << e.what();
  }
  const SafetensorsFile good = SafetensorsFile::load(dataPath("fastscnn_small.safetensors"));
  auto rewrite = [&](const std::function<void(std::vector<TensorToWrite>&, std::map<std::string, std::string>&)>& edit) {
    std::vector<TensorToWrite> t;
    for (const auto& n : good.names()) t.push_back({n, good.info(n).shape, good.floats(n), {}, DType::F32});
    auto meta = good.metadata();
    edit(t, meta);
    return SafetensorsFile::fromBytes(writeSafetensors(t, meta), "edited");
  };
  EXPECT_THROW(FastScnn(rewrite([](auto& t, auto&) { t.pop_back(); })), WeightsError);  // missing tensor
  EXPECT_THROW(FastScnn(rewrite([](auto& t, auto&) { t.push_back({"extra.weight", {1}, {1.f}, {}, DType::F32}); })), WeightsError);
  EXPECT_THROW(FastScnn(rewrite([](auto& t, auto&) { t[0].shape = {static_cast<std::int64_t>(t[0].f32.size())}; })),
               WeightsError);  // wrong shape
  EXPECT_THROW(FastScnn(rewrite([](auto& t, auto&) { t[0].f32[0] = NAN; })), WeightsError);
  EXPECT_THROW(FastScnn(rewrite([](auto&, auto& m) { m["format_version"] = "99"; })), WeightsError);
  EXPECT_THROW(FastScnn(rewrite([](auto&, auto& m) {
                 auto j = nlohmann::json::parse(m["config"]);
                 j["surprise"] = 1;
                 m["config"] = j.dump();
               })),
               WeightsError);
  EXPECT_THROW(FastScnn(rewrite([](auto&, auto& m) {
                 auto j = nlohmann::json::parse(m["config"]);
                 j["num_classes"] = 100000;
                 m["config"] = j.dump();
               })),
               WeightsError);
}

TEST(FastScnn, RandomWeightsOfTheDefaultConfigAreThePublishedNetwork) {
  std::ifstream f(TRAV_FASTSCNN_DEFAULT_CONFIG);
  ASSERT_TRUE(f) << TRAV_FASTSCNN_DEFAULT_CONFIG;
  const std::string json((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const FastScnnConfig cfg = FastScnnConfig::fromJson(json, "default config");
  FastScnn net(SafetensorsFile::fromBytes(synthetic::randomFastScnnWeights(cfg, 7), "random"), 2);
  EXPECT_EQ(net.config().toJson(), cfg.toJson());
  // The published network at 640 x 480: about 0.95 G multiply-adds (counted from the layer table).
  const double gflop = net.flops(640, 480) * 1e-9;
  EXPECT_GT(gflop, 1.7);
  EXPECT_LT(gflop, 2.1);
  std::vector<std::uint8_t> rgb(3 * 160 * 120, 90), labels(160 * 120, 255);
  net.labels(rgb.data(), 160, 120, 480, labels.data());
  for (auto l : labels) ASSERT_LT(l, cfg.num_classes);
}
