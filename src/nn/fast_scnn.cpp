// FastScnn in C++: weights loading with full shape checks, batch-norm folding, and the forward pass
// over the full-image layers (image_layers.hpp). The sequential parts (learning to downsample and the
// bottlenecks; the classifier) are LayerChains built from the config's list of blocks, with their
// buffers planned once per image size. Pyramid pooling and feature fusion are wired here
// (pyramidPooling(), featureFusion()): each combines several maps (a concatenation of the pooled
// levels with their input; a sum of two branches at the size of the 1/8 branch), which a chain of
// one-input steps cannot express, and a graph of named buffers would be longer than the two
// functions.
#include "trav_costmap/nn/fast_scnn.hpp"

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "layer_chain.hpp"
#include "thread_pool.hpp"
#include "trav_costmap/nn/image_layers.hpp"
#include "weights_util.hpp"

namespace trav_costmap::nn {

namespace {

using json = nlohmann::json;
using detail::getKey;

/// NCHW copy of an HWC map (one image).
std::vector<float> toNchw(const std::vector<float>& hwc, int c, MapSize s) {
  std::vector<float> out(hwc.size());
  const int p = s.pixels();
  for (int i = 0; i < p; ++i)
    for (int ch = 0; ch < c; ++ch) out[static_cast<std::size_t>(ch) * p + i] = hwc[static_cast<std::size_t>(i) * c + ch];
  return out;
}

}  // namespace

FastScnnConfig FastScnnConfig::fromJson(const std::string& text, const std::string& origin) {
  const json j = detail::parseConfig(text, origin,
                                     {"num_classes", "downsample_channels", "block_channels", "block_repeats",
                                      "block_strides", "expansion", "pyramid_bins", "fusion_channels", "input_mean",
                                      "input_std", "bn_eps"});
  FastScnnConfig c;
  c.num_classes = getKey<int>(j, "num_classes", origin);
  c.downsample_channels = getKey<std::vector<int>>(j, "downsample_channels", origin);
  c.block_channels = getKey<std::vector<int>>(j, "block_channels", origin);
  c.block_repeats = getKey<std::vector<int>>(j, "block_repeats", origin);
  c.block_strides = getKey<std::vector<int>>(j, "block_strides", origin);
  c.expansion = getKey<int>(j, "expansion", origin);
  c.pyramid_bins = getKey<std::vector<int>>(j, "pyramid_bins", origin);
  c.fusion_channels = getKey<int>(j, "fusion_channels", origin);
  c.input_mean = getKey<std::vector<float>>(j, "input_mean", origin);
  c.input_std = getKey<std::vector<float>>(j, "input_std", origin);
  c.bn_eps = getKey<double>(j, "bn_eps", origin);
  auto bad = [&](const std::string& what) { throw WeightsError(origin + ": config: " + what); };
  // Bounds keep a hostile config from requesting absurd buffers.
  auto channels = [&](const std::vector<int>& v, const char* name) {
    for (int x : v)
      if (x < 1 || x > 4096) bad(std::string(name) + " entries must be in [1, 4096]");
  };
  if (c.num_classes < 2 || c.num_classes > 256) bad("num_classes must be in [2, 256]");
  if (c.downsample_channels.size() != 3) bad("downsample_channels needs 3 entries");
  channels(c.downsample_channels, "downsample_channels");
  if (c.block_channels.empty() || c.block_repeats.size() != c.block_channels.size() ||
      c.block_strides.size() != c.block_channels.size())
    bad("block_channels, block_repeats and block_strides need the same, non-zero number of entries");
  channels(c.block_channels, "block_channels");
  for (int r : c.block_repeats)
    if (r < 1 || r > 64) bad("block_repeats entries must be in [1, 64]");
  for (int s : c.block_strides)
    if (s != 1 && s != 2) bad("block_strides entries must be 1 or 2");
  if (c.expansion < 1 || c.expansion > 64) bad("expansion must be in [1, 64]");
  if (c.pyramid_bins.empty() || c.pyramid_bins.size() > 16) bad("pyramid_bins needs 1 to 16 entries");
  for (int b : c.pyramid_bins)
    if (b < 1 || b > 64) bad("pyramid_bins entries must be in [1, 64]");
  if (c.block_channels.back() % static_cast<int>(c.pyramid_bins.size()) != 0)
    bad("the last block's channels must divide by the number of pyramid levels");
  if (c.fusion_channels < 1 || c.fusion_channels > 4096) bad("fusion_channels must be in [1, 4096]");
  detail::checkNormalisation(c.input_mean, c.input_std, 3, "3", origin);
  if (!(c.bn_eps >= 0)) bad("bn_eps must be >= 0");
  return c;
}

std::string FastScnnConfig::toJson() const {
  json j = {{"num_classes", num_classes}, {"downsample_channels", downsample_channels},
            {"block_channels", block_channels}, {"block_repeats", block_repeats}, {"block_strides", block_strides},
            {"expansion", expansion}, {"pyramid_bins", pyramid_bins}, {"fusion_channels", fusion_channels},
            {"input_mean", input_mean}, {"input_std", input_std}, {"bn_eps", bn_eps}};
  return j.dump();
}

struct FastScnn::Impl {
  FastScnnConfig cfg;
  std::string origin;
  /// Learning to downsample (conv1, two depthwise-separable convolutions) and the global feature
  /// extractor (the bottlenecks): 1/8 of the input, then 1/32 (with the default strides).
  LayerChain features;
  int conv1_step = 0, ds1_step = 0, ds2_step = 0;  ///< kept steps of `features` (stages, high branch)
  std::vector<PointwiseConv> ppm_levels;
  PointwiseConv ppm_out;
  DepthwiseConv ffm_dw;
  PointwiseConv ffm_low, ffm_high;
  LayerChain classifier;  ///< two depthwise-separable convolutions and the 1x1 head, at 1/8
  int cls2_step = 0, head_step = 0;
  std::unique_ptr<ThreadPool> pool;

  // ---- per image size ---------------------------------------------------------------------------
  MapSize in_size, eighth, low;  ///< input, 1/8 (high-resolution branch), the feature extractor's output
  std::vector<float> x;
  std::vector<std::vector<float>> pooled, level, level_up;
  std::vector<float> cat, s_ppm, up, fusion_dw, fusion_low, s_fusion, full;

  // ---- loading ----------------------------------------------------------------------------------
  std::function<std::vector<float>(const TensorSpec&)> source;
  std::set<std::string> used;

  std::vector<float> tensor(const std::string& name, std::vector<std::int64_t> shape, TensorRole role) {
    used.insert(name);
    return source({name, std::move(shape), role});
  }
  /// Folds batch norm `prefix` (read in this order: weight, bias, running mean, running variance).
  void foldBn(ImageConv& layer, const std::string& prefix, std::int64_t n) {
    const std::vector<float> gamma = tensor(prefix + ".weight", {n}, TensorRole::NormScale);
    const std::vector<float> beta = tensor(prefix + ".bias", {n}, TensorRole::NormShift);
    const std::vector<float> mean = tensor(prefix + ".running_mean", {n}, TensorRole::NormMean);
    const std::vector<float> var = tensor(prefix + ".running_var", {n}, TensorRole::NormVariance);
    layer.foldBatchNorm(gamma, beta, mean, var, cfg.bn_eps);
    used.insert(prefix + ".num_batches_tracked");  // training counter; tolerated, unused
  }
  /// `p`.0 = 1x1 convolution, `p`.1 = its batch norm.
  PointwiseConv pointwise(const std::string& p, int cin, int cout, Activation act) {
    PointwiseConv c(p, tensor(p + ".0.weight", {cout, cin, 1, 1}, TensorRole::Weight), {}, cin, cout);
    foldBn(c, p + ".1", cout);
    c.setActivation(act);
    return c;
  }
  /// `p`.0 = 3x3 depthwise convolution, `p`.1 = its batch norm; ReLU.
  DepthwiseConv depthwise(const std::string& p, int channels, int stride) {
    DepthwiseConv c(p, tensor(p + ".0.weight", {channels, 1, 3, 3}, TensorRole::Weight), {}, channels, 3, stride);
    foldBn(c, p + ".1", channels);
    c.setActivation(Activation::Relu);
    return c;
  }
  /// Depthwise 3x3 then pointwise 1x1, each with batch norm and ReLU (`p`.dw, `p`.pw). Returns the
  /// pointwise step.
  int addDepthwiseSeparable(LayerChain& chain, const std::string& p, int cin, int cout, int stride, bool keep) {
    chain.add(std::make_unique<DepthwiseConv>(depthwise(p + ".dw", cin, stride)));
    const int step = chain.next();
    chain.add(std::make_unique<PointwiseConv>(pointwise(p + ".pw", cin, cout, Activation::Relu)), keep);
    return step;
  }
  /// MobileNetV2 bottleneck: 1x1 expand (ReLU), 3x3 depthwise (ReLU), 1x1 project (linear), plus
  /// the block's input when stride 1 keeps the shape.
  void addBottleneck(const std::string& p, int cin, int cout, int stride) {
    const int e = cin * cfg.expansion, expand_step = features.next();
    features.add(std::make_unique<PointwiseConv>(pointwise(p + ".expand", cin, e, Activation::Relu)));
    features.add(std::make_unique<DepthwiseConv>(depthwise(p + ".dw", e, stride)));
    const bool residual = stride == 1 && cin == cout;
    features.add(std::make_unique<PointwiseConv>(pointwise(p + ".project", e, cout, Activation::None)), true,
                 residual ? expand_step : LayerChain::kNoResidual);
  }

  void build() {
    const auto& d = cfg.downsample_channels;
    features = LayerChain();
    DenseConv conv1("conv1", tensor("conv1.0.weight", {d[0], 3, 3, 3}, TensorRole::Weight), {}, 3, d[0], 3, 2);
    foldBn(conv1, "conv1.1", d[0]);
    conv1.setActivation(Activation::Relu);
    conv1_step = features.next();
    features.add(std::make_unique<DenseConv>(std::move(conv1)), true);
    ds1_step = addDepthwiseSeparable(features, "ds1", d[0], d[1], 2, true);
    ds2_step = addDepthwiseSeparable(features, "ds2", d[1], d[2], 2, true);
    int cin = d[2], index = 0;
    for (std::size_t g = 0; g < cfg.block_channels.size(); ++g)
      for (int r = 0; r < cfg.block_repeats[g]; ++r, ++index) {
        addBottleneck("blocks." + std::to_string(index), cin, cfg.block_channels[g], r == 0 ? cfg.block_strides[g] : 1);
        cin = cfg.block_channels[g];
      }
    const int f = cfg.fusion_channels, per_level = cin / static_cast<int>(cfg.pyramid_bins.size());
    ppm_levels.clear();
    for (std::size_t j = 0; j < cfg.pyramid_bins.size(); ++j)
      ppm_levels.push_back(pointwise("ppm.levels." + std::to_string(j), cin, per_level, Activation::Relu));
    ppm_out = pointwise("ppm.out", 2 * cin, f, Activation::Relu);
    ffm_dw = depthwise("ffm_dw", f, 1);
    ffm_low = pointwise("ffm_low", f, f, Activation::None);
    ffm_high = pointwise("ffm_high", d[2], f, Activation::Relu);
    classifier = LayerChain();
    addDepthwiseSeparable(classifier, "cls1", f, f, 1, false);
    cls2_step = addDepthwiseSeparable(classifier, "cls2", f, f, 1, true);
    const std::vector<float> head_w = tensor("head.weight", {cfg.num_classes, f, 1, 1}, TensorRole::Weight);
    const std::vector<float> head_b = tensor("head.bias", {cfg.num_classes}, TensorRole::Bias);
    head_step = classifier.next();
    classifier.add(std::make_unique<PointwiseConv>("head", head_w, head_b, f, cfg.num_classes), true);
  }

  void plan(int width, int height) {
    if (in_size == MapSize{height, width}) return;
    const int workers = pool->size();
    features.plan({3, {height, width}, 1}, workers);
    eighth = features.outputShape(ds2_step).map;
    low = features.outputShape(features.next() - 1).map;
    const int f = cfg.fusion_channels, cin = cfg.block_channels.back();
    x.assign(3 * static_cast<std::size_t>(width) * height, 0.f);
    pooled.resize(cfg.pyramid_bins.size());
    level.resize(cfg.pyramid_bins.size());
    level_up.resize(cfg.pyramid_bins.size());
    for (std::size_t j = 0; j < cfg.pyramid_bins.size(); ++j) {
      const std::size_t bins = static_cast<std::size_t>(cfg.pyramid_bins[j]) * cfg.pyramid_bins[j];
      const std::size_t lv = static_cast<std::size_t>(ppm_levels[j].outChannels());
      pooled[j].assign(static_cast<std::size_t>(cin) * bins, 0.f);
      level[j].assign(lv * bins, 0.f);
      level_up[j].assign(lv * low.pixels(), 0.f);
    }
    cat.assign(2 * static_cast<std::size_t>(cin) * low.pixels(), 0.f);
    s_ppm.assign(static_cast<std::size_t>(f) * low.pixels(), 0.f);
    up.assign(static_cast<std::size_t>(f) * eighth.pixels(), 0.f);
    fusion_dw.assign(up.size(), 0.f);
    fusion_low.assign(up.size(), 0.f);
    s_fusion.assign(up.size(), 0.f);
    classifier.plan({f, eighth, 1}, workers);
    in_size = {height, width};
  }

  /// Pyramid pooling: [x, up(conv(pool_b(x))) for each b] -> 1x1 conv, into s_ppm.
  void pyramidPooling(const float* x_low, ThreadPool* p) {
    const int cin = cfg.block_channels.back();
    const float* parts[17];
    int part_ch[17];
    parts[0] = x_low;
    part_ch[0] = cin;
    for (std::size_t j = 0; j < ppm_levels.size(); ++j) {
      const MapSize bins{cfg.pyramid_bins[j], cfg.pyramid_bins[j]};
      adaptiveAvgPool(x_low, cin, low, pooled[j].data(), bins);
      ppm_levels[j].forward(pooled[j].data(), {cin, bins, 1}, level[j].data(), LayerContext{});
      upsampleBilinear(level[j].data(), ppm_levels[j].outChannels(), bins, level_up[j].data(), low, p);
      parts[j + 1] = level_up[j].data();
      part_ch[j + 1] = ppm_levels[j].outChannels();
    }
    concatChannels(parts, part_ch, static_cast<int>(ppm_levels.size()) + 1, low.pixels(), cat.data());
    ppm_out.forward(cat.data(), {2 * cin, low, 1}, s_ppm.data(), LayerContext{nullptr, p, nullptr});
  }

  /// Feature fusion: relu(bn(conv1x1(relu(bn(dw(up(low)))))) + bn(conv1x1(high))), into s_fusion.
  void featureFusion(const float* high, ThreadPool* p) {
    const int f = cfg.fusion_channels;
    upsampleBilinear(s_ppm.data(), f, low, up.data(), eighth, p);
    ffm_dw.forward(up.data(), {f, eighth, 1}, fusion_dw.data(), LayerContext{nullptr, p, nullptr});
    ffm_low.forward(fusion_dw.data(), {f, eighth, 1}, fusion_low.data(), LayerContext{nullptr, p, nullptr});
    ffm_high.forward(high, {cfg.downsample_channels[2], eighth, 1}, s_fusion.data(),
                     LayerContext{nullptr, p, fusion_low.data()});
  }

  void run(const std::uint8_t* rgb, int width, int height, std::size_t row_bytes) {
    if (rgb == nullptr) throw std::invalid_argument("FastScnn: null image");
    if (width < kMinSide || height < kMinSide || width > kMaxSide || height > kMaxSide)
      throw std::invalid_argument("FastScnn: image of " + std::to_string(width) + " x " + std::to_string(height) +
                                  " px; each side must be in [" + std::to_string(kMinSide) + ", " +
                                  std::to_string(kMaxSide) + "]");
    if (row_bytes < 3 * static_cast<std::size_t>(width))
      throw std::invalid_argument("FastScnn: row_bytes " + std::to_string(row_bytes) + " < 3 x width " + std::to_string(width));
    plan(width, height);
    ThreadPool* p = pool.get();
    normalizeRgb8(rgb, width, height, row_bytes, cfg.input_mean.data(), cfg.input_std.data(), x.data());
    pyramidPooling(features.run(x.data(), p), p);
    featureFusion(features.output(ds2_step).data(), p);
    classifier.run(s_fusion.data(), p);
  }

  const std::vector<float>& lowResolutionLogits() const { return classifier.output(head_step); }

  double flops(MapSize in) const {
    const Shape image{3, in, 1};
    const MapSize lo = features.outShape(image).map, high = features.outShape(image, ds2_step).map;
    const int f = cfg.fusion_channels, cin = cfg.block_channels.back();
    double m = features.macs(image);
    for (std::size_t j = 0; j < ppm_levels.size(); ++j)
      m += ppm_levels[j].macs({cin, {cfg.pyramid_bins[j], cfg.pyramid_bins[j]}, 1});
    m += ppm_out.macs({2 * cin, lo, 1});
    m += ffm_dw.macs({f, high, 1}) + ffm_low.macs({f, high, 1}) + ffm_high.macs({cfg.downsample_channels[2], high, 1});
    return 2.0 * (m + classifier.macs({f, high, 1}));
  }
};

FastScnn::FastScnn(const SafetensorsFile& w, int threads) : impl_(std::make_unique<Impl>()) {
  if (threads < 1) throw std::invalid_argument("FastScnn: threads must be >= 1");
  Impl& m = *impl_;
  m.origin = w.origin();
  detail::checkArchitecture(w, kArchitecture, kFormatVersion);
  m.cfg = FastScnnConfig::fromJson(w.metadata("config"), m.origin);
  m.source = [&](const TensorSpec& t) { return detail::finiteTensor(w, t.name, t.shape); };
  try {
    m.build();
  } catch (const std::invalid_argument& e) {
    throw WeightsError(m.origin + ": " + e.what());
  }
  detail::refuseUnused(w, m.used, "Fast-SCNN");
  m.source = nullptr;
  m.pool = std::make_unique<ThreadPool>(threads);
}

std::vector<TensorSpec> FastScnn::tensorSpecs(const FastScnnConfig& config) {
  Impl m;
  m.cfg = FastScnnConfig::fromJson(config.toJson(), "FastScnn::tensorSpecs");  // the loader's bounds
  std::vector<TensorSpec> specs;
  m.source = [&](const TensorSpec& t) { return detail::recordSpec(t, specs); };
  m.build();
  return specs;
}

FastScnn FastScnn::fromFile(const std::string& path, int threads) { return FastScnn(SafetensorsFile::load(path), threads); }
FastScnn::FastScnn(FastScnn&&) noexcept = default;
FastScnn& FastScnn::operator=(FastScnn&&) noexcept = default;
FastScnn::~FastScnn() = default;

const FastScnnConfig& FastScnn::config() const { return impl_->cfg; }
int FastScnn::threads() const { return impl_->pool->size(); }
void FastScnn::setThreads(int threads) {
  if (threads < 1) throw std::invalid_argument("FastScnn: threads must be >= 1");
  if (threads == impl_->pool->size()) return;
  impl_->pool = std::make_unique<ThreadPool>(threads);
  impl_->in_size = {};  // per-worker scratch is sized by the thread count
}

void FastScnn::labels(const std::uint8_t* rgb, int width, int height, std::size_t row_bytes, std::uint8_t* labels) {
  if (labels == nullptr) throw std::invalid_argument("FastScnn: null label buffer");
  Impl& m = *impl_;
  m.run(rgb, width, height, row_bytes);
  upsampleBilinearArgmax(m.lowResolutionLogits().data(), m.cfg.num_classes, m.eighth, labels, m.in_size, m.pool.get());
}

std::vector<float> FastScnn::logits(const std::uint8_t* rgb, int width, int height, std::size_t row_bytes) {
  Impl& m = *impl_;
  m.run(rgb, width, height, row_bytes);
  m.full.resize(static_cast<std::size_t>(m.cfg.num_classes) * m.in_size.pixels());
  upsampleBilinear(m.lowResolutionLogits().data(), m.cfg.num_classes, m.eighth, m.full.data(), m.in_size, m.pool.get());
  return toNchw(m.full, m.cfg.num_classes, m.in_size);
}

std::vector<std::string> FastScnn::stageNames() {
  return {"conv1", "ds1", "ds2", "blocks", "ppm", "fusion", "cls2", "logits_low"};
}

std::vector<std::vector<float>> FastScnn::stages() const {
  const Impl& m = *impl_;
  if (m.in_size.pixels() == 0) return {};
  auto kept = [](const LayerChain& chain, int step) {
    const Shape s = chain.outputShape(step);
    return toNchw(chain.output(step), s.channels, s.map);
  };
  const int f = m.cfg.fusion_channels, last = m.features.next() - 1;
  return {kept(m.features, m.conv1_step), kept(m.features, m.ds1_step), kept(m.features, m.ds2_step),
          kept(m.features, last), toNchw(m.s_ppm, f, m.low), toNchw(m.s_fusion, f, m.eighth),
          kept(m.classifier, m.cls2_step), kept(m.classifier, m.head_step)};
}

double FastScnn::flops(int width, int height) const { return impl_->flops({height, width}); }

}  // namespace trav_costmap::nn
