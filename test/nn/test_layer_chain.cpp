// The common Layer interface (nn/layer.hpp), LayerChain's buffer plan, the networks' tensor lists
// and the random weights files built from them (nn::synthetic).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <set>

#include "golden.hpp"
#include "layer_chain.hpp"
#include "testing/random_weights.hpp"
#include "trav_costmap/nn/cost_net.hpp"
#include "trav_costmap/nn/fast_scnn.hpp"
#include "trav_costmap/nn/image_layers.hpp"
#include "trav_costmap/nn/layers.hpp"

using namespace trav_costmap::nn;
using namespace trav_costmap::nn::test;

namespace {

std::vector<float> randomVector(std::size_t n, std::mt19937& rng) {
  std::normal_distribution<float> normal(0.f, 1.f);
  std::vector<float> v(n);
  for (auto& x : v) x = normal(rng);
  return v;
}

PointwiseConv pointwise(const std::string& name, int cin, int cout, Activation act, std::mt19937& rng) {
  PointwiseConv c(name, randomVector(static_cast<std::size_t>(cin) * cout, rng), randomVector(cout, rng), cin, cout);
  c.setActivation(act);
  return c;
}

DepthwiseConv depthwise(const std::string& name, int ch, int stride, std::mt19937& rng) {
  DepthwiseConv c(name, randomVector(static_cast<std::size_t>(ch) * 9, rng), randomVector(ch, rng), ch, 3, stride);
  c.setActivation(Activation::Relu);
  return c;
}

/// Names and shapes of `specs`, for comparison with a file.
std::set<std::pair<std::string, std::vector<std::int64_t>>> namesAndShapes(const std::vector<TensorSpec>& specs) {
  std::set<std::pair<std::string, std::vector<std::int64_t>>> out;
  for (const auto& s : specs) out.insert({s.name, s.shape});
  return out;
}

/// The same of a weights file, without PyTorch's batch-norm counters (which the loaders skip).
std::set<std::pair<std::string, std::vector<std::int64_t>>> namesAndShapes(const SafetensorsFile& f) {
  std::set<std::pair<std::string, std::vector<std::int64_t>>> out;
  for (const auto& name : f.names())
    if (name.find("num_batches_tracked") == std::string::npos) out.insert({name, f.info(name).shape});
  return out;
}

}  // namespace

// Layer::forward() is the only way to run a layer, so the activation set when the network is built
// must be what it applies: with ReLU, the output is max(0, the output without it), and the output
// without it has negative values (else the check would be empty). For each family.
TEST(Layer, ForwardAppliesTheActivationSetAtBuildTime) {
  std::mt19937 rng(3);
  const MapSize map{7, 9};
  const std::vector<float> x = randomVector(4 * static_cast<std::size_t>(map.pixels()), rng);
  const std::vector<float> res = randomVector(6 * static_cast<std::size_t>(map.pixels()), rng);
  auto bothActivations = [](Layer& layer, const float* in, const Shape& shape, const LayerContext& ctx) {
    std::vector<float> linear(layer.outShape(shape).floats()), rectified(linear.size());
    layer.setActivation(Activation::None);
    layer.forward(in, shape, linear.data(), ctx);
    layer.setActivation(Activation::Relu);
    layer.forward(in, shape, rectified.data(), ctx);
    EXPECT_TRUE(std::any_of(linear.begin(), linear.end(), [](float v) { return v < 0.f; })) << layer.name();
    for (std::size_t i = 0; i < linear.size(); ++i)
      ASSERT_EQ(rectified[i], std::max(0.f, linear[i])) << layer.name() << " at " << i;
  };
  PointwiseConv pw = pointwise("pw", 4, 6, Activation::None, rng);
  bothActivations(pw, x.data(), Shape{4, map, 1}, LayerContext{nullptr, nullptr, res.data()});
  DepthwiseConv dw = depthwise("dw", 4, 2, rng);
  EXPECT_EQ(dw.outShape({4, map, 1}).map, (MapSize{4, 5}));
  bothActivations(dw, x.data(), Shape{4, map, 1}, LayerContext{});
  DenseConv dense("dense", randomVector(5 * 4 * 9, rng), randomVector(5, rng), 4, 5, 3, 2);
  const Shape image{4, map, 1};
  std::vector<float> dense_col(dense.scratchFloats(image, 1));
  bothActivations(dense, x.data(), image, LayerContext{dense_col.data(), nullptr, nullptr});

  // A batched convolution: 3 patches of 2 x 5 x 5, its im2col scratch from scratchFloats().
  const int n = 3;
  Conv2d conv("c", randomVector(5 * 2 * 9, rng), randomVector(5, rng), 2, 5, 3, 1, 1, 5, 5);
  const Shape in{2, {5, 5}, n};
  const std::vector<float> xb = randomVector(in.floats(), rng);
  const std::vector<float> rb = randomVector(conv.outShape(in).floats(), rng);
  std::vector<float> col(conv.scratchFloats(in, 1));
  bothActivations(conv, xb.data(), in, LayerContext{col.data(), nullptr, rb.data()});
  EXPECT_DOUBLE_EQ(conv.macs(in), conv.macsPerPatch() * n);
}

TEST(Layer, OutShapeRefusesInputsTheLayerCannotTake) {
  std::mt19937 rng(4);
  const PointwiseConv pw = pointwise("pw", 4, 6, Activation::None, rng);
  EXPECT_THROW(pw.outShape({3, {5, 5}, 1}), std::invalid_argument);
  const DepthwiseConv dw = depthwise("dw", 4, 1, rng);
  EXPECT_THROW(dw.outShape({4, {5, 5}, 2}), std::invalid_argument);  // image layers take one image
  const Conv2d conv("c", std::vector<float>(9, 1.f), {}, 1, 1, 3, 1, 1, 4, 4);
  EXPECT_THROW(conv.outShape({1, {5, 4}, 1}), std::invalid_argument);  // built for 4 x 4
  try {
    conv.outShape({2, {4, 4}, 1});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Conv2d c"), std::string::npos) << e.what();
  }
}

// A chain of bottleneck-like steps with a residual gives what the same calls wired by hand give,
// and its kept outputs survive the steps after them.
TEST(LayerChain, RunEqualsHandWiredLayersAndKeepsKeptOutputs) {
  std::mt19937 rng(5);
  const PointwiseConv a = pointwise("a", 3, 8, Activation::Relu, rng);
  const DepthwiseConv b = depthwise("b", 8, 1, rng);
  const PointwiseConv c = pointwise("c", 8, 3, Activation::None, rng);
  const DepthwiseConv d = depthwise("d", 3, 2, rng);
  LayerChain chain;
  chain.add(std::make_unique<PointwiseConv>(a));
  chain.add(std::make_unique<DepthwiseConv>(b));
  chain.add(std::make_unique<PointwiseConv>(c), true, 0);  // + the chain's input
  chain.add(std::make_unique<DepthwiseConv>(d), true);
  const MapSize map{9, 11};
  const std::vector<float> x = randomVector(3 * static_cast<std::size_t>(map.pixels()), rng);
  chain.plan({3, map, 1}, 1);
  const float* out = chain.run(x.data(), nullptr);

  std::vector<float> ya(8 * static_cast<std::size_t>(map.pixels())), yb(ya.size()), yc(x.size());
  a.forward(x.data(), {3, map, 1}, ya.data(), LayerContext{});
  b.forward(ya.data(), {8, map, 1}, yb.data(), LayerContext{});
  c.forward(yb.data(), {8, map, 1}, yc.data(), LayerContext{nullptr, nullptr, x.data()});
  const MapSize half = d.outSize(map);
  std::vector<float> yd(3 * static_cast<std::size_t>(half.pixels()));
  d.forward(yc.data(), {3, map, 1}, yd.data(), LayerContext{});

  EXPECT_EQ(chain.output(2), yc);
  EXPECT_EQ(std::vector<float>(out, out + yd.size()), yd);
  EXPECT_EQ(chain.outShape({3, map, 1}).map, half);
  EXPECT_EQ(chain.outputShape(3).map, half);
  EXPECT_DOUBLE_EQ(chain.macs({3, map, 1}), a.macs(Shape{3, map, 1}) + b.macs(Shape{8, map, 1}) +
                                                c.macs(Shape{8, map, 1}) + d.macs(Shape{3, map, 1}));
  EXPECT_THROW(chain.output(1), std::invalid_argument);  // not kept
}

TEST(LayerChain, RefusesResidualsItCannotRead) {
  std::mt19937 rng(6);
  LayerChain chain;
  chain.add(std::make_unique<PointwiseConv>(pointwise("a", 3, 3, Activation::Relu, rng)));
  chain.add(std::make_unique<PointwiseConv>(pointwise("b", 3, 3, Activation::Relu, rng)));
  // Step 1's input is step 0's output, which is not kept: a later step may overwrite it.
  EXPECT_THROW(chain.add(std::make_unique<PointwiseConv>(pointwise("c", 3, 3, Activation::None, rng)), false, 1),
               std::invalid_argument);
  // Depthwise convolutions add no residual.
  EXPECT_THROW(chain.add(std::make_unique<DepthwiseConv>(depthwise("d", 3, 1, rng)), false, 0), std::invalid_argument);
  EXPECT_THROW(chain.add(std::make_unique<PointwiseConv>(pointwise("e", 3, 3, Activation::None, rng)), false, 3),
               std::invalid_argument);  // a later step
  // A residual of another shape is refused when the chain is planned.
  LayerChain widening;
  widening.add(std::make_unique<PointwiseConv>(pointwise("w", 3, 5, Activation::None, rng)), false, 0);
  EXPECT_THROW(widening.plan({3, {4, 4}, 1}, 1), std::invalid_argument);
}

// The loaders' tensor lists are what the committed weights files hold (names and shapes).
TEST(TensorSpecs, ListTheTensorsOfTheCommittedWeightsFiles) {
  for (const char* name : {"costnet_w8.safetensors", "costnet_w4_nolstm.safetensors", "costnet_w4_noomega.safetensors"}) {
    const SafetensorsFile f = SafetensorsFile::load(dataPath(name));
    const CostNetConfig cfg = CostNetConfig::fromJson(f.metadata("config"), name);
    EXPECT_EQ(namesAndShapes(CostNet::tensorSpecs(cfg)), namesAndShapes(f)) << name;
  }
  const SafetensorsFile f = SafetensorsFile::load(dataPath("fastscnn_small.safetensors"));
  const FastScnnConfig cfg = FastScnnConfig::fromJson(f.metadata("config"), "fastscnn_small");
  EXPECT_EQ(namesAndShapes(FastScnn::tensorSpecs(cfg)), namesAndShapes(f));
}

// Random weights files load, and each role gets its distribution.
TEST(RandomWeights, LoadAndDrawEachRoleFromItsDistribution) {
  const SafetensorsFile f = SafetensorsFile::load(dataPath("costnet_w4_nolstm.safetensors"));
  const CostNetConfig cfg = CostNetConfig::fromJson(f.metadata("config"), "costnet_w4_nolstm");
  const auto bytes = synthetic::randomCostNetWeights(cfg, 11);
  EXPECT_NO_THROW(CostNet(SafetensorsFile::fromBytes(bytes, "random")));
  EXPECT_EQ(bytes, synthetic::randomCostNetWeights(cfg, 11));  // reproducible from the seed
  EXPECT_NE(bytes, synthetic::randomCostNetWeights(cfg, 12));
  const std::vector<TensorSpec> specs = CostNet::tensorSpecs(cfg);
  std::mt19937 rng(1);
  const std::vector<TensorToWrite> tensors = synthetic::randomTensors(specs, rng, 10.0);
  ASSERT_EQ(tensors.size(), specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto& v = tensors[i].f32;
    double sum = 0, sq = 0;
    for (float x : v) sum += x, sq += static_cast<double>(x) * x;
    const double mean = sum / static_cast<double>(v.size()), rms = std::sqrt(sq / static_cast<double>(v.size()));
    const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
    switch (specs[i].role) {
      case TensorRole::NormScale:
      case TensorRole::NormVariance:
        EXPECT_GE(lo, 0.5) << specs[i].name;
        EXPECT_LE(hi, 1.5) << specs[i].name;
        break;
      case TensorRole::Frequencies: EXPECT_GT(rms, 3.0) << specs[i].name; break;  // sigma 10
      case TensorRole::Weight: EXPECT_GT(rms, 0.0) << specs[i].name; break;
      default: EXPECT_LT(std::fabs(mean), 0.2) << specs[i].name; EXPECT_LT(rms, 0.5) << specs[i].name;
    }
  }
  EXPECT_NO_THROW(FastScnn(SafetensorsFile::fromBytes(
      synthetic::randomFastScnnWeights(
          FastScnnConfig::fromJson(SafetensorsFile::load(dataPath("fastscnn_small.safetensors")).metadata("config"), "s"), 2),
      "random")));
}
