// FastScnn in C++: weights loading with full shape checks, batch-norm folding, and the forward pass
// over the full-image layers (image_layers.hpp) with buffers planned once per image size.
#include "trav_costmap/nn/fast_scnn.hpp"

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <stdexcept>

#include "thread_pool.hpp"
#include "trav_costmap/nn/image_layers.hpp"
#include "weights_util.hpp"

namespace trav_costmap::nn {

namespace {

using json = nlohmann::json;
constexpr const char* kArchitecture = "trav_costmap.FastSCNN";
constexpr int kFormatVersion = 1;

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
  struct DS {
    DepthwiseConv dw;
    PointwiseConv pw;
  };
  struct Bottleneck {
    PointwiseConv expand;
    DepthwiseConv dw;
    PointwiseConv project;
    bool residual = false;
  };
  using Source = std::function<std::vector<float>(const std::string&, const std::vector<std::int64_t>&)>;

  FastScnnConfig cfg;
  std::string origin;
  DenseConv conv1;
  DS ds1, ds2, cls1, cls2;
  std::vector<Bottleneck> blocks;
  std::vector<PointwiseConv> ppm_levels;
  PointwiseConv ppm_out;
  DepthwiseConv ffm_dw;
  PointwiseConv ffm_low, ffm_high, head;
  std::unique_ptr<ThreadPool> pool;

  // ---- per image size ---------------------------------------------------------------------------
  MapSize in_size, s1, s2, s3, low;  ///< input, 1/2, 1/4, 1/8 (high-resolution branch), 1/32
  std::vector<MapSize> block_in;     ///< input size of each bottleneck
  std::vector<float> x, col, tmp, s_conv1, s_ds1, s_ds2, s_ppm, s_fusion, s_cls2, s_logits, exp_buf, dw_buf;
  std::vector<std::vector<float>> s_blocks, pooled, level, level_up;
  std::vector<float> cat, up, fdw, flow, cls_mid, full;

  // ---- loading ----------------------------------------------------------------------------------
  Source source;
  std::set<std::string> used;

  std::vector<float> tensor(const std::string& name, const std::vector<std::int64_t>& shape) {
    used.insert(name);
    return source(name, shape);
  }
  void bn(const std::string& prefix, std::int64_t n, const std::function<void(const std::vector<float>&, const std::vector<float>&,
                                                                               const std::vector<float>&, const std::vector<float>&)>& fold) {
    fold(tensor(prefix + ".weight", {n}), tensor(prefix + ".bias", {n}), tensor(prefix + ".running_mean", {n}),
         tensor(prefix + ".running_var", {n}));
    used.insert(prefix + ".num_batches_tracked");  // training counter; tolerated, unused
  }
  PointwiseConv pw(const std::string& p, int cin, int cout, bool with_bn = true) {
    PointwiseConv c(p, tensor(p + (with_bn ? ".0.weight" : ".weight"), {cout, cin, 1, 1}), {}, cin, cout);
    if (with_bn)
      bn(p + ".1", cout, [&](const auto& g, const auto& b, const auto& m, const auto& v) { c.foldBatchNorm(g, b, m, v, cfg.bn_eps); });
    return c;
  }
  DepthwiseConv dw(const std::string& p, int ch, int stride) {
    DepthwiseConv c(p, tensor(p + ".0.weight", {ch, 1, 3, 3}), {}, ch, 3, stride);
    bn(p + ".1", ch, [&](const auto& g, const auto& b, const auto& m, const auto& v) { c.foldBatchNorm(g, b, m, v, cfg.bn_eps); });
    return c;
  }
  DS ds(const std::string& p, int cin, int cout, int stride) { return {dw(p + ".dw", cin, stride), pw(p + ".pw", cin, cout)}; }

  void build() {
    const auto& d = cfg.downsample_channels;
    conv1 = DenseConv("conv1", tensor("conv1.0.weight", {d[0], 3, 3, 3}), {}, 3, d[0], 3, 2);
    bn("conv1.1", d[0], [&](const auto& g, const auto& b, const auto& m, const auto& v) { conv1.foldBatchNorm(g, b, m, v, cfg.bn_eps); });
    ds1 = ds("ds1", d[0], d[1], 2);
    ds2 = ds("ds2", d[1], d[2], 2);
    int cin = d[2], index = 0;
    blocks.clear();
    for (std::size_t g = 0; g < cfg.block_channels.size(); ++g) {
      for (int r = 0; r < cfg.block_repeats[g]; ++r, ++index) {
        const int cout = cfg.block_channels[g], stride = r == 0 ? cfg.block_strides[g] : 1, e = cin * cfg.expansion;
        const std::string p = "blocks." + std::to_string(index);
        Bottleneck b{pw(p + ".expand", cin, e), dw(p + ".dw", e, stride), pw(p + ".project", e, cout), stride == 1 && cin == cout};
        blocks.push_back(std::move(b));
        cin = cout;
      }
    }
    const int f = cfg.fusion_channels, lv = cin / static_cast<int>(cfg.pyramid_bins.size());
    ppm_levels.clear();
    for (std::size_t j = 0; j < cfg.pyramid_bins.size(); ++j) ppm_levels.push_back(pw("ppm.levels." + std::to_string(j), cin, lv));
    ppm_out = pw("ppm.out", 2 * cin, f);
    ffm_dw = dw("ffm_dw", f, 1);
    ffm_low = pw("ffm_low", f, f);
    ffm_high = pw("ffm_high", d[2], f);
    cls1 = ds("cls1", f, f, 1);
    cls2 = ds("cls2", f, f, 1);
    head = PointwiseConv("head", tensor("head.weight", {cfg.num_classes, f, 1, 1}), tensor("head.bias", {cfg.num_classes}), f,
                         cfg.num_classes);
  }

  void plan(int width, int height) {
    if (in_size == MapSize{height, width}) return;
    in_size = {height, width};
    s1 = conv1.outSize(in_size);
    s2 = ds1.dw.outSize(s1);
    s3 = ds2.dw.outSize(s2);
    MapSize m = s3;
    block_in.clear();
    std::size_t exp_max = 0, dw_max = 0;
    s_blocks.resize(blocks.size());
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      block_in.push_back(m);
      const MapSize o = blocks[i].dw.outSize(m);
      exp_max = std::max(exp_max, static_cast<std::size_t>(blocks[i].expand.outChannels()) * m.pixels());
      dw_max = std::max(dw_max, static_cast<std::size_t>(blocks[i].dw.channels()) * o.pixels());
      s_blocks[i].assign(static_cast<std::size_t>(blocks[i].project.outChannels()) * o.pixels(), 0.f);
      m = o;
    }
    low = m;
    const auto& d = cfg.downsample_channels;
    const int f = cfg.fusion_channels, cin = cfg.block_channels.back(), lv = ppm_levels.front().outChannels();
    const std::size_t workers = static_cast<std::size_t>(pool->size());
    x.assign(3 * static_cast<std::size_t>(in_size.pixels()), 0.f);
    col.assign(workers * conv1.colFloats(in_size), 0.f);
    s_conv1.assign(static_cast<std::size_t>(d[0]) * s1.pixels(), 0.f);
    tmp.assign(std::max(static_cast<std::size_t>(d[0]) * s2.pixels(), static_cast<std::size_t>(d[1]) * s3.pixels()), 0.f);
    s_ds1.assign(static_cast<std::size_t>(d[1]) * s2.pixels(), 0.f);
    s_ds2.assign(static_cast<std::size_t>(d[2]) * s3.pixels(), 0.f);
    exp_buf.assign(exp_max, 0.f);
    dw_buf.assign(dw_max, 0.f);
    pooled.resize(cfg.pyramid_bins.size());
    level.resize(cfg.pyramid_bins.size());
    level_up.resize(cfg.pyramid_bins.size());
    for (std::size_t j = 0; j < cfg.pyramid_bins.size(); ++j) {
      const std::size_t bb = static_cast<std::size_t>(cfg.pyramid_bins[j]) * cfg.pyramid_bins[j];
      pooled[j].assign(static_cast<std::size_t>(cin) * bb, 0.f);
      level[j].assign(static_cast<std::size_t>(lv) * bb, 0.f);
      level_up[j].assign(static_cast<std::size_t>(lv) * low.pixels(), 0.f);
    }
    cat.assign(2 * static_cast<std::size_t>(cin) * low.pixels(), 0.f);
    s_ppm.assign(static_cast<std::size_t>(f) * low.pixels(), 0.f);
    up.assign(static_cast<std::size_t>(f) * s3.pixels(), 0.f);
    fdw.assign(up.size(), 0.f);
    flow.assign(up.size(), 0.f);
    s_fusion.assign(up.size(), 0.f);
    cls_mid.assign(up.size(), 0.f);
    s_cls2.assign(up.size(), 0.f);
    s_logits.assign(static_cast<std::size_t>(cfg.num_classes) * s3.pixels(), 0.f);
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
    // learning to downsample
    conv1.forward(x.data(), in_size, s_conv1.data(), true, col.data(), p);
    ds1.dw.forward(s_conv1.data(), s1, tmp.data(), true, p);
    ds1.pw.forward(tmp.data(), s2.pixels(), s_ds1.data(), nullptr, true, p);
    ds2.dw.forward(s_ds1.data(), s2, tmp.data(), true, p);
    ds2.pw.forward(tmp.data(), s3.pixels(), s_ds2.data(), nullptr, true, p);
    // global feature extractor
    const float* cur = s_ds2.data();
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const Bottleneck& b = blocks[i];
      const MapSize mi = block_in[i], mo = b.dw.outSize(mi);
      b.expand.forward(cur, mi.pixels(), exp_buf.data(), nullptr, true, p);
      b.dw.forward(exp_buf.data(), mi, dw_buf.data(), true, p);
      b.project.forward(dw_buf.data(), mo.pixels(), s_blocks[i].data(), b.residual ? cur : nullptr, false, p);
      cur = s_blocks[i].data();
    }
    // pyramid pooling: [x, up(conv(pool_b(x))) for each b] -> 1x1 conv
    const int cin = cfg.block_channels.back();
    const float* parts[17];
    int part_ch[17];
    parts[0] = cur;
    part_ch[0] = cin;
    for (std::size_t j = 0; j < ppm_levels.size(); ++j) {
      const MapSize bs{cfg.pyramid_bins[j], cfg.pyramid_bins[j]};
      adaptiveAvgPool(cur, cin, low, pooled[j].data(), bs);
      ppm_levels[j].forward(pooled[j].data(), bs.pixels(), level[j].data(), nullptr, true, nullptr);
      upsampleBilinear(level[j].data(), ppm_levels[j].outChannels(), bs, level_up[j].data(), low, p);
      parts[j + 1] = level_up[j].data();
      part_ch[j + 1] = ppm_levels[j].outChannels();
    }
    concatChannels(parts, part_ch, static_cast<int>(ppm_levels.size()) + 1, low.pixels(), cat.data());
    ppm_out.forward(cat.data(), low.pixels(), s_ppm.data(), nullptr, true, p);
    // feature fusion: relu(bn(conv1x1(relu(bn(dw(up(low)))))) + bn(conv1x1(high)))
    const int f = cfg.fusion_channels;
    upsampleBilinear(s_ppm.data(), f, low, up.data(), s3, p);
    ffm_dw.forward(up.data(), s3, fdw.data(), true, p);
    ffm_low.forward(fdw.data(), s3.pixels(), flow.data(), nullptr, false, p);
    ffm_high.forward(s_ds2.data(), s3.pixels(), s_fusion.data(), flow.data(), true, p);
    // classifier
    cls1.dw.forward(s_fusion.data(), s3, fdw.data(), true, p);
    cls1.pw.forward(fdw.data(), s3.pixels(), cls_mid.data(), nullptr, true, p);
    cls2.dw.forward(cls_mid.data(), s3, fdw.data(), true, p);
    cls2.pw.forward(fdw.data(), s3.pixels(), s_cls2.data(), nullptr, true, p);
    head.forward(s_cls2.data(), s3.pixels(), s_logits.data(), nullptr, false, p);
  }

  double flops(MapSize in) const {
    double m = conv1.macs(in);
    const MapSize a = conv1.outSize(in), b = ds1.dw.outSize(a), c = ds2.dw.outSize(b);
    m += ds1.dw.macs(a) + ds1.pw.macs(b.pixels()) + ds2.dw.macs(b) + ds2.pw.macs(c.pixels());
    MapSize s = c;
    for (const auto& bl : blocks) {
      const MapSize o = bl.dw.outSize(s);
      m += bl.expand.macs(s.pixels()) + bl.dw.macs(s) + bl.project.macs(o.pixels());
      s = o;
    }
    for (std::size_t j = 0; j < ppm_levels.size(); ++j) m += ppm_levels[j].macs(cfg.pyramid_bins[j] * cfg.pyramid_bins[j]);
    m += ppm_out.macs(s.pixels());
    m += ffm_dw.macs(c) + ffm_low.macs(c.pixels()) + ffm_high.macs(c.pixels());
    m += cls1.dw.macs(c) + cls1.pw.macs(c.pixels()) + cls2.dw.macs(c) + cls2.pw.macs(c.pixels()) + head.macs(c.pixels());
    return 2.0 * m;
  }
};

FastScnn::FastScnn(const SafetensorsFile& w, int threads) : impl_(std::make_unique<Impl>()) {
  if (threads < 1) throw std::invalid_argument("FastScnn: threads must be >= 1");
  Impl& m = *impl_;
  m.origin = w.origin();
  detail::checkArchitecture(w, kArchitecture, kFormatVersion);
  m.cfg = FastScnnConfig::fromJson(w.metadata("config"), m.origin);
  m.source = [&](const std::string& name, const std::vector<std::int64_t>& shape) {
    return detail::finiteTensor(w, name, shape);
  };
  try {
    m.build();
  } catch (const std::invalid_argument& e) {
    throw WeightsError(m.origin + ": " + e.what());
  }
  detail::refuseUnused(w, m.used, "Fast-SCNN");
  m.source = nullptr;
  m.pool = std::make_unique<ThreadPool>(threads);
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
  upsampleBilinearArgmax(m.s_logits.data(), m.cfg.num_classes, m.s3, labels, m.in_size, m.pool.get());
}

std::vector<float> FastScnn::logits(const std::uint8_t* rgb, int width, int height, std::size_t row_bytes) {
  Impl& m = *impl_;
  m.run(rgb, width, height, row_bytes);
  m.full.resize(static_cast<std::size_t>(m.cfg.num_classes) * m.in_size.pixels());
  upsampleBilinear(m.s_logits.data(), m.cfg.num_classes, m.s3, m.full.data(), m.in_size, m.pool.get());
  return toNchw(m.full, m.cfg.num_classes, m.in_size);
}

std::vector<std::string> FastScnn::stageNames() {
  return {"conv1", "ds1", "ds2", "blocks", "ppm", "fusion", "cls2", "logits_low"};
}

std::vector<std::vector<float>> FastScnn::stages() const {
  const Impl& m = *impl_;
  if (m.in_size.pixels() == 0) return {};
  const auto& d = m.cfg.downsample_channels;
  const int f = m.cfg.fusion_channels;
  return {toNchw(m.s_conv1, d[0], m.s1), toNchw(m.s_ds1, d[1], m.s2), toNchw(m.s_ds2, d[2], m.s3),
          toNchw(m.s_blocks.back(), m.cfg.block_channels.back(), m.low), toNchw(m.s_ppm, f, m.low),
          toNchw(m.s_fusion, f, m.s3), toNchw(m.s_cls2, f, m.s3), toNchw(m.s_logits, m.cfg.num_classes, m.s3)};
}

double FastScnn::flops(int width, int height) const { return impl_->flops({height, width}); }

std::vector<std::uint8_t> FastScnn::randomWeights(const FastScnnConfig& config, std::uint32_t seed) {
  // Validate through the parser, so random files obey the same bounds as loaded ones.
  const FastScnnConfig cfg = FastScnnConfig::fromJson(config.toJson(), "randomWeights");
  Impl m;
  m.cfg = cfg;
  std::mt19937 rng(seed);
  std::vector<TensorToWrite> tensors;
  m.source = [&](const std::string& name, const std::vector<std::int64_t>& shape) {
    std::size_t n = 1;
    for (auto d : shape) n *= static_cast<std::size_t>(d);
    const std::size_t fan_in = shape.size() > 1 ? n / static_cast<std::size_t>(shape[0]) : 1;
    std::vector<float> v(n);
    std::normal_distribution<float> normal(0.f, 1.f);
    std::uniform_real_distribution<float> uni(0.5f, 1.5f);
    const bool is_bn = shape.size() == 1 && name != "head.bias";
    const bool scale = name.size() > 7 && (name.compare(name.size() - 7, 7, ".weight") == 0 ||
                                           (name.size() > 12 && name.compare(name.size() - 12, 12, ".running_var") == 0));
    for (auto& x : v) {
      if (is_bn && scale) x = uni(rng);
      else if (shape.size() == 1) x = 0.1f * normal(rng);
      else x = normal(rng) * std::sqrt(2.0f / static_cast<float>(fan_in));  // He init
    }
    tensors.push_back({name, shape, v, {}, DType::F32});
    return v;
  };
  m.build();
  return writeSafetensors(tensors, {{"architecture", kArchitecture}, {"format_version", std::to_string(kFormatVersion)},
                                    {"config", cfg.toJson()}});
}

}  // namespace trav_costmap::nn
