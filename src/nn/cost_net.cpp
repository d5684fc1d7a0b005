// CostNet in C++: weights loading with full shape checks, batch-norm folding, the batched trunk run
// in chunks of patches on a thread pool, and the per-frame velocity / per-output LSTM stages.
#include "trav_costmap/nn/cost_net.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>

#include "thread_pool.hpp"
#include "trav_costmap/nn/layers.hpp"
#include "weights_util.hpp"

namespace trav_costmap::nn {

namespace {

using Eigen::Index;
using json = nlohmann::json;
using CMap = Eigen::Map<const Eigen::MatrixXf>;
using MMap = Eigen::Map<Eigen::MatrixXf>;

/// ResNet18's trunk: stages of basic blocks.
constexpr int kStages = 4;
constexpr int kBlocksPerStage = 2;
/// Most patches per trunk task. Wider GEMMs amortise Eigen's packing of the weight matrix (measured:
/// 128 beats 64 by ~15 % on a 2116-patch frame; 256 no longer fits a task's activations in L2).
constexpr int kChunk = 128;
/// Sequences per LSTM task.
constexpr int kSeqChunk = 128;
constexpr double kTwoPi = 6.283185307179586476925286766559;

/// The output's sigmoid, one value at a time. Eigen's vectorised exp over a buffer that is not
/// aligned gives its first elements the scalar exp and the rest the packet one, which differ in the
/// last bit, so an output would depend on where the caller's buffer happens to lie in memory.
float sigmoid(float logit) { return 1.0f / (1.0f + std::exp(-logit)); }

using detail::getKey;

}  // namespace

CostNetConfig CostNetConfig::fromJson(const std::string& text, const std::string& origin) {
  const json j = detail::parseConfig(text, origin,
                                     {"in_channels", "patch_size", "trunk_width", "fourier_m", "fourier_sigma",
                                      "velocity_scale", "use_omega", "mlp_widths", "use_lstm", "lstm_hidden", "seq_len",
                                      "input_mean", "input_std", "bn_eps"});
  CostNetConfig c;
  c.in_channels = getKey<int>(j, "in_channels", origin);
  c.patch_size = getKey<int>(j, "patch_size", origin);
  c.trunk_width = getKey<int>(j, "trunk_width", origin);
  c.fourier_m = getKey<int>(j, "fourier_m", origin);
  c.fourier_sigma = getKey<double>(j, "fourier_sigma", origin);
  const auto vs = getKey<std::vector<double>>(j, "velocity_scale", origin);
  c.use_omega = getKey<bool>(j, "use_omega", origin);
  c.mlp_widths = getKey<std::vector<int>>(j, "mlp_widths", origin);
  c.use_lstm = getKey<bool>(j, "use_lstm", origin);
  c.lstm_hidden = getKey<int>(j, "lstm_hidden", origin);
  c.seq_len = getKey<int>(j, "seq_len", origin);
  c.input_mean = getKey<std::vector<float>>(j, "input_mean", origin);
  c.input_std = getKey<std::vector<float>>(j, "input_std", origin);
  c.bn_eps = getKey<double>(j, "bn_eps", origin);
  auto bad = [&](const std::string& what) { throw WeightsError(origin + ": config: " + what); };
  // Bounds keep a hostile config from requesting absurd buffers.
  if (c.in_channels < 1 || c.in_channels > 64) bad("in_channels must be in [1, 64]");
  // Scratch grows with patch_size^2 x the chunk of 128 patches; 64 cells (6.4 m) is far above the
  // 10-cell patches of launch_docs/method.md §5 and keeps a corrupted config from asking for gigabytes.
  if (c.patch_size < 1 || c.patch_size > 64) bad("patch_size must be in [1, 64]");
  if (c.trunk_width < 1 || c.trunk_width > 1024) bad("trunk_width must be in [1, 1024]");
  if (c.fourier_m < 1 || c.fourier_m > 4096) bad("fourier_m must be in [1, 4096]");
  if (vs.size() != 2 || !(vs[0] > 0) || !(vs[1] > 0)) bad("velocity_scale needs two positive values");
  c.velocity_scale[0] = vs[0];
  c.velocity_scale[1] = vs[1];
  if (c.mlp_widths.empty()) bad("mlp_widths is empty");
  for (int w : c.mlp_widths)
    if (w < 1 || w > 65536) bad("mlp_widths entries must be in [1, 65536]");
  if (c.lstm_hidden < 1 || c.lstm_hidden > 65536) bad("lstm_hidden must be in [1, 65536]");
  if (c.seq_len < 1) bad("seq_len must be >= 1");
  detail::checkNormalisation(c.input_mean, c.input_std, static_cast<std::size_t>(c.in_channels), "in_channels", origin);
  if (!(c.bn_eps >= 0)) bad("bn_eps must be >= 0");
  return c;
}

std::string CostNetConfig::toJson() const {
  json j = {{"in_channels", in_channels}, {"patch_size", patch_size}, {"trunk_width", trunk_width},
            {"fourier_m", fourier_m}, {"fourier_sigma", fourier_sigma},
            {"velocity_scale", {velocity_scale[0], velocity_scale[1]}}, {"use_omega", use_omega},
            {"mlp_widths", mlp_widths}, {"use_lstm", use_lstm}, {"lstm_hidden", lstm_hidden}, {"seq_len", seq_len},
            {"input_mean", input_mean}, {"input_std", input_std}, {"bn_eps", bn_eps}};
  return j.dump();
}

struct CostNet::Impl {
  struct Block {
    Conv2d conv1, conv2;
    std::optional<Conv2d> down;
  };
  /// Per-thread scratch of one trunk task.
  struct Workspace {
    std::vector<float> x, t, d, y, col;
    Eigen::MatrixXf gates, h, c;
  };

  CostNetConfig cfg;
  std::string origin;
  std::string output_calibration;  // __metadata__["calibration"], or ""
  std::optional<Conv2d> stem;
  std::optional<MaxPool2d> max_pool;
  std::vector<Block> blocks;
  std::vector<float> fourier_b;
  std::vector<Linear> mlp;
  Lstm lstm;
  Eigen::MatrixXf w_features;  ///< LSTM: W_ih's CNN-feature columns [4H x F]; no LSTM: head's [1 x F]
  Eigen::MatrixXf w_velocity;  ///< the velocity columns [4H x U] or [1 x U]
  Eigen::VectorXf head_w;      ///< LSTM head [H]
  float head_b = 0;
  Eigen::VectorXf lstm_b;  ///< b_ih + b_hh
  std::size_t act_floats = 0, col_floats = 0;  ///< per-patch scratch sizes

  std::unique_ptr<ThreadPool> thread_pool;
  std::vector<Workspace> workspaces;
  Eigen::MatrixXf features;  ///< F x patches
  Eigen::MatrixXf proj;      ///< 4H x patches (LSTM) or 1 x patches (no LSTM)
  Eigen::VectorXf frame_bias;
  std::vector<double> fourier_buf;  ///< per-frame scratch of the velocity path
  std::vector<float> vel_a, vel_b;
  std::atomic<bool> nonfinite{false};

  // ---- loading -----------------------------------------------------------------------------------
  std::function<std::vector<float>(const TensorSpec&)> source;  ///< the file's tensors while loading
  std::set<std::string> used;

  std::vector<float> tensor(const std::string& name, std::vector<std::int64_t> shape, TensorRole role) {
    used.insert(name);
    return source({name, std::move(shape), role});
  }

  /// Convolution `conv` (no bias) with batch norm `bn` folded in, on `in`-shaped patches.
  Conv2d convBn(const std::string& conv, const std::string& bn, int out_ch, int kernel, int stride, const Shape& in,
                Activation act) {
    const int in_ch = in.channels, pad = kernel / 2;
    Conv2d c(conv, tensor(conv + ".weight", {out_ch, in_ch, kernel, kernel}, TensorRole::Weight), {}, in_ch, out_ch,
             kernel, stride, pad, in.map.h, in.map.w);
    std::vector<float> gamma = tensor(bn + ".weight", {out_ch}, TensorRole::NormScale);
    std::vector<float> beta = tensor(bn + ".bias", {out_ch}, TensorRole::NormShift);
    std::vector<float> mean = tensor(bn + ".running_mean", {out_ch}, TensorRole::NormMean);
    std::vector<float> var = tensor(bn + ".running_var", {out_ch}, TensorRole::NormVariance);
    c.foldBatchNorm(gamma, beta, mean, var, cfg.bn_eps);
    used.insert(bn + ".num_batches_tracked");  // training counter; tolerated, unused
    c.setActivation(act);
    return c;
  }

  void load(const SafetensorsFile& f) {
    origin = f.origin();
    detail::checkArchitecture(f, CostNet::kArchitecture, CostNet::kFormatVersion);
    cfg = CostNetConfig::fromJson(f.metadata("config"), origin);
    output_calibration = f.metadata().count("calibration") ? f.metadata("calibration") : std::string();
    source = [&](const TensorSpec& t) { return detail::finiteTensor(f, t.name, t.shape); };
    try {
      build();
    } catch (const std::invalid_argument& e) {
      throw WeightsError(origin + ": " + e.what());
    }
    detail::refuseUnused(f, used, "CostNet");
    source = nullptr;
  }

  /// ResNet18's trunk (launch_docs/method.md §7): 7x7/2 stem and 3x3/2 max pool, then four stages of
  /// two basic blocks (3x3, 3x3 + identity); stage k has trunk_width * 2^k channels and its first
  /// block halves the map (but in the first stage), its identity through a 1x1 convolution then.
  void buildTrunk() {
    const int w = cfg.trunk_width;
    Shape shape{cfg.in_channels, {cfg.patch_size, cfg.patch_size}, 1};
    stem.emplace(convBn("trunk.conv1", "trunk.bn1", w, 7, 2, shape, Activation::Relu));
    stem->setPatchMajorInput(true);
    sizeScratch(*stem, shape);
    shape = stem->outShape(shape);
    max_pool.emplace(w, 3, 2, 1, shape.map.h, shape.map.w);
    sizeScratch(*max_pool, shape);
    shape = max_pool->outShape(shape);
    blocks.clear();
    for (int stage = 0; stage < kStages; ++stage) {
      for (int b = 0; b < kBlocksPerStage; ++b) {
        const std::string p = "trunk.layer" + std::to_string(stage + 1) + "." + std::to_string(b);
        const int out_ch = w << stage, stride = (stage > 0 && b == 0) ? 2 : 1;
        Conv2d c1 = convBn(p + ".conv1", p + ".bn1", out_ch, 3, stride, shape, Activation::Relu);
        const Shape mid = c1.outShape(shape);
        Conv2d c2 = convBn(p + ".conv2", p + ".bn2", out_ch, 3, 1, mid, Activation::Relu);
        Block blk{std::move(c1), std::move(c2), {}};
        if (stride != 1 || shape.channels != out_ch)
          blk.down.emplace(convBn(p + ".downsample.0", p + ".downsample.1", out_ch, 1, stride, shape, Activation::None));
        sizeScratch(blk.conv1, shape);
        sizeScratch(blk.conv2, mid);
        if (blk.down) sizeScratch(*blk.down, shape);
        shape = mid;
        blocks.push_back(std::move(blk));
      }
    }
  }

  /// Grows the per-patch activation and im2col sizes to what `layer` needs on `in`.
  void sizeScratch(const Layer& layer, const Shape& in) {
    act_floats = std::max({act_floats, in.floats(), layer.outShape(in).floats()});
    col_floats = std::max(col_floats, layer.scratchFloats(in, 1));
  }

  /// Velocity MLP (Linear + ReLU each) and the LSTM with its head, or the head alone.
  void buildHead() {
    const int features_dim = cfg.featureDim();
    fourier_b = tensor("fourier_b", {cfg.fourier_m}, TensorRole::Frequencies);
    int width = cfg.fourierDim();
    mlp.clear();
    for (std::size_t i = 0; i < cfg.mlp_widths.size(); ++i) {
      const std::string p = "velocity_mlp." + std::to_string(2 * i);  // Linear, ReLU, Linear, ...
      const int out = cfg.mlp_widths[i];
      std::vector<float> weight = tensor(p + ".weight", {out, width}, TensorRole::Weight);
      mlp.emplace_back(p, weight, tensor(p + ".bias", {out}, TensorRole::Bias), width, out);
      width = out;
    }
    const int step = features_dim + width;
    Eigen::RowVectorXf head_row;
    if (cfg.use_lstm) {
      const int hd = cfg.lstm_hidden;
      std::vector<float> w_ih = tensor("lstm.weight_ih_l0", {4 * hd, step}, TensorRole::Weight);
      std::vector<float> w_hh = tensor("lstm.weight_hh_l0", {4 * hd, hd}, TensorRole::Weight);
      std::vector<float> b_ih = tensor("lstm.bias_ih_l0", {4 * hd}, TensorRole::Bias);
      lstm = Lstm("lstm", w_ih, w_hh, b_ih, tensor("lstm.bias_hh_l0", {4 * hd}, TensorRole::Bias), step, hd);
      w_features = lstm.weightIh().leftCols(features_dim);
      w_velocity = lstm.weightIh().rightCols(width);
      lstm_b = lstm.bias();
      const std::vector<float> hw = tensor("head.weight", {1, hd}, TensorRole::Weight);
      head_w = Eigen::Map<const Eigen::VectorXf>(hw.data(), hd);
      head_b = tensor("head.bias", {1}, TensorRole::Bias)[0];
    } else {
      const std::vector<float> hw = tensor("head.weight", {1, step}, TensorRole::Weight);
      const Eigen::Map<const Eigen::RowVectorXf> row(hw.data(), step);
      w_features = row.leftCols(features_dim);
      w_velocity = row.rightCols(width);
      head_b = tensor("head.bias", {1}, TensorRole::Bias)[0];
      lstm_b = Eigen::VectorXf::Constant(1, head_b);
    }
  }

  void build() {
    act_floats = col_floats = 0;
    buildTrunk();
    buildHead();
  }

  void setThreads(int threads) {
    if (threads < 1) throw std::invalid_argument("CostNet: threads must be >= 1, got " + std::to_string(threads));
    thread_pool = std::make_unique<ThreadPool>(threads);
    fourier_buf.reserve(static_cast<std::size_t>(cfg.fourierDim()));
    vel_a.assign(maxVelocityWidth(), 0.f);
    vel_b.assign(maxVelocityWidth(), 0.f);
    frame_bias.setZero(w_velocity.rows());
    workspaces.assign(static_cast<std::size_t>(threads), Workspace{});
    for (auto& s : workspaces) {
      s.x.assign(act_floats * kChunk, 0.f);
      s.t = s.d = s.y = s.x;
      s.col.assign(col_floats * kChunk, 0.f);
      const Index g = cfg.use_lstm ? 4 * cfg.lstm_hidden : 1;
      s.gates.resize(g, kSeqChunk);
      s.h.resize(cfg.use_lstm ? cfg.lstm_hidden : 1, kSeqChunk);
      s.c.resize(s.h.rows(), kSeqChunk);
    }
  }

  void reserve(std::size_t patches) {
    if (static_cast<std::size_t>(features.cols()) < patches) {
      features.resize(cfg.featureDim(), static_cast<Index>(patches));
      proj.resize(w_features.rows(), static_cast<Index>(patches));
    }
  }

  // ---- running -----------------------------------------------------------------------------------
  void checkShape(const PatchBatch& p, const char* fn) const {
    if (p.channels != cfg.in_channels || p.height != cfg.patch_size || p.width != cfg.patch_size)
      throw std::invalid_argument(std::string("CostNet::") + fn + ": patches are " + std::to_string(p.channels) + "x" +
                                  std::to_string(p.height) + "x" + std::to_string(p.width) + " (CxHxW), the network in " +
                                  origin + " takes " + std::to_string(cfg.in_channels) + "x" + std::to_string(cfg.patch_size) +
                                  "x" + std::to_string(cfg.patch_size));
    if (p.count > 0 && p.data == nullptr) throw std::invalid_argument(std::string("CostNet::") + fn + ": patch data is null");
    if (p.count > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
      throw std::invalid_argument(std::string("CostNet::") + fn + ": too many patches");
  }

  [[noreturn]] void throwNonfinite(const PatchBatch& p, const char* fn) const {
    const std::size_t per = cfg.patchFloats(), hw = static_cast<std::size_t>(cfg.patch_size) * cfg.patch_size;
    for (std::size_t i = 0; i < p.count * per; ++i) {
      if (!std::isfinite(p.data[i])) {
        const std::size_t patch = i / per, c = (i % per) / hw, cell = i % hw;
        throw std::invalid_argument(std::string("CostNet::") + fn + ": non-finite value in patch " + std::to_string(patch) +
                                    ", channel " + std::to_string(c) + ", row " + std::to_string(cell / cfg.patch_size) +
                                    ", column " + std::to_string(cell % cfg.patch_size) +
                                    " (unknown cells must be 0 with mask 0)");
      }
    }
    throw std::invalid_argument(std::string("CostNet::") + fn + ": non-finite input");
  }

  /// Normalises patches [first, first + n) into workspaces.x (CPN) and runs the trunk; stage outputs are
  /// left in the workspace. Returns a pointer to the final map (C_last x (hw * n)).
  const float* trunk(const float* patches, int n, Workspace& s, std::vector<std::vector<float>>* stages) {
    const int c = cfg.in_channels, hw = cfg.patch_size * cfg.patch_size;
    float* in = s.y.data();
    bool bad = false;
    // Normalise into the stem's patch-major layout (a per-patch CHW -> HWC transpose, in cache).
    for (int j = 0; j < n; ++j) {
      float* dst = in + static_cast<std::size_t>(j) * hw * c;
      for (int ch = 0; ch < c; ++ch) {
        const float* src = patches + (static_cast<std::size_t>(j) * c + ch) * hw;
        const float mean = cfg.input_mean[static_cast<std::size_t>(ch)];
        const float inv = 1.0f / cfg.input_std[static_cast<std::size_t>(ch)];
        for (int p = 0; p < hw; ++p) {
          const float v = src[p];
          bad |= !std::isfinite(v);
          dst[static_cast<std::size_t>(p) * c + ch] = (v - mean) * inv;
        }
      }
    }
    if (bad) nonfinite.store(true, std::memory_order_relaxed);
    auto keep = [&](const float* buf, const Shape& sh) {
      if (!stages) return;
      std::vector<float> out(sh.floats());
      fromCPN(buf, n, sh.channels, sh.map.h, sh.map.w, out.data());
      stages->push_back(std::move(out));
    };
    const LayerContext plain{s.col.data(), nullptr, nullptr};
    Shape shape{c, {cfg.patch_size, cfg.patch_size}, n};
    stem->forward(in, shape, s.t.data(), plain);
    shape = stem->outShape(shape);
    keep(s.t.data(), shape);
    max_pool->forward(s.t.data(), shape, s.x.data(), plain);
    shape = max_pool->outShape(shape);
    keep(s.x.data(), shape);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const Block& blk = blocks[b];
      blk.conv1.forward(s.x.data(), shape, s.t.data(), plain);
      const float* identity = s.x.data();
      if (blk.down) {
        blk.down->forward(s.x.data(), shape, s.d.data(), plain);
        identity = s.d.data();
      }
      const Shape mid = blk.conv1.outShape(shape);
      blk.conv2.forward(s.t.data(), mid, s.y.data(), LayerContext{s.col.data(), nullptr, identity});
      std::swap(s.x, s.y);
      shape = mid;
      if (b % kBlocksPerStage == kBlocksPerStage - 1) keep(s.x.data(), shape);
    }
    return s.x.data();
  }

  /// Patches per task: at most kChunk, and a task count that is a multiple of the thread count so no
  /// thread idles at the end of a frame. Depends on the batch size and thread count only.
  std::size_t chunkSize(std::size_t count) const {
    const std::size_t threads = static_cast<std::size_t>(thread_pool->size());
    std::size_t tasks = (count + kChunk - 1) / kChunk;
    tasks = (tasks + threads - 1) / threads * threads;
    return std::max<std::size_t>(1, (count + tasks - 1) / tasks);
  }

  void featuresChunk(const PatchBatch& p, std::size_t chunk, int task, int worker) {
    const std::size_t first = static_cast<std::size_t>(task) * chunk;
    if (first >= p.count) return;
    const int n = static_cast<int>(std::min<std::size_t>(chunk, p.count - first));
    Workspace& s = workspaces[static_cast<std::size_t>(worker)];
    const float* last = trunk(p.data + first * cfg.patchFloats(), n, s, nullptr);
    const Conv2d& lc = blocks.back().conv2;
    MMap f(features.data() + first * features.rows(), features.rows(), n);
    globalAveragePool(last, n, lc.outChannels(), lc.outH() * lc.outW(), f.data());
    // The CNN part of the LSTM input projection (or of the head), once per patch.
    MMap(proj.data() + first * proj.rows(), proj.rows(), n).noalias() = w_features * f;
  }

  void computeFeatures(const PatchBatch& p, const char* fn) {
    checkShape(p, fn);
    reserve(p.count);
    nonfinite.store(false);
    const std::size_t chunk = chunkSize(p.count);
    const int tasks = static_cast<int>((p.count + chunk - 1) / chunk);
    auto task_fn = [&](int task, int worker) { featuresChunk(p, chunk, task, worker); };
    thread_pool->run(tasks, task_fn);
    if (nonfinite.load()) throwNonfinite(p, fn);
  }

  /// Fourier features into `out` (fourierDim() values; no allocation once sized).
  void fourierInto(Velocity v, std::vector<double>& out) const {
    if (!std::isfinite(v.v) || !std::isfinite(v.omega))
      throw std::invalid_argument("CostNet: velocity is not finite (v " + std::to_string(v.v) + " m/s, omega " +
                                  std::to_string(v.omega) + " rad/s)");
    const double comps[2] = {v.v / cfg.velocity_scale[0], v.omega / cfg.velocity_scale[1]};
    out.clear();
    // Double precision: 2*pi*b*v reaches a few hundred radians (sigma = 10), where float rounding of
    // the argument alone would cost ~1e-5.
    for (int c = 0; c < (cfg.use_omega ? 2 : 1); ++c) {
      for (float b : fourier_b) out.push_back(std::cos(kTwoPi * comps[c] * static_cast<double>(b)));
      for (float b : fourier_b) out.push_back(std::sin(kTwoPi * comps[c] * static_cast<double>(b)));
    }
  }

  std::vector<double> fourier(Velocity v) const {
    std::vector<double> out;
    fourierInto(v, out);
    return out;
  }

  /// Velocity MLP output, computed in the scratch buffers a and b (each maxVelocityWidth() floats;
  /// no allocation once sized). The result points into a or b.
  Eigen::Map<const Eigen::VectorXf> velocityFeaturesInto(Velocity v, std::vector<double>& four, std::vector<float>& a,
                                                         std::vector<float>& b) const {
    fourierInto(v, four);
    float* x = a.data();
    float* y = b.data();
    Eigen::Map<Eigen::VectorXf>(x, static_cast<Index>(four.size())) =
        Eigen::Map<const Eigen::VectorXd>(four.data(), static_cast<Index>(four.size())).cast<float>();
    Index width = static_cast<Index>(four.size());
    for (const Linear& l : mlp) {
      Eigen::Map<Eigen::VectorXf> out(y, l.out());
      out.noalias() = l.weight() * Eigen::Map<const Eigen::VectorXf>(x, width);
      out = (out + l.bias()).cwiseMax(0.f);
      width = l.out();
      std::swap(x, y);
    }
    return Eigen::Map<const Eigen::VectorXf>(x, width);
  }

  std::size_t maxVelocityWidth() const {
    std::size_t w = static_cast<std::size_t>(cfg.fourierDim());
    for (int m : cfg.mlp_widths) w = std::max(w, static_cast<std::size_t>(m));
    return w;
  }

  Eigen::VectorXf velocityFeatures(Velocity v) const {
    std::vector<double> four;
    std::vector<float> a(maxVelocityWidth()), b(maxVelocityWidth());
    return velocityFeaturesInto(v, four, a, b);
  }

  void sequencesChunk(const SequenceBatch& sq, int task, int worker, float* out) {
    const std::size_t first = static_cast<std::size_t>(task) * kSeqChunk;
    const Index n = static_cast<Index>(std::min<std::size_t>(kSeqChunk, sq.count - first));
    const std::int32_t* idx = sq.indices + first * static_cast<std::size_t>(sq.length);
    const int len = sq.length;
    if (!cfg.use_lstm) {
      for (Index k = 0; k < n; ++k) {
        const float logit = proj(0, idx[k * len + len - 1]) + frame_bias[0];
        out[first + static_cast<std::size_t>(k)] = sigmoid(logit);
      }
      return;
    }
    Workspace& s = workspaces[static_cast<std::size_t>(worker)];
    auto gates = s.gates.leftCols(n);
    auto h = s.h.leftCols(n);
    auto c = s.c.leftCols(n);
    for (int t = 0; t < len; ++t) {
      for (Index k = 0; k < n; ++k) gates.col(k) = proj.col(idx[k * len + t]) + frame_bias;
      lstm.step(gates, h, c, t == 0);
    }
    float* o = out + first;
    Eigen::Map<Eigen::RowVectorXf>(o, n).noalias() = head_w.transpose() * h;
    for (Index k = 0; k < n; ++k) o[k] = sigmoid(o[k] + head_b);
  }

  void predict(const PatchBatch& p, Velocity v, const SequenceBatch& sq, float* out) {
    checkShape(p, "predict");
    if (sq.length < 1) throw std::invalid_argument("CostNet::predict: sequence length " + std::to_string(sq.length) + " (must be >= 1)");
    if (sq.count == 0) return;
    if (sq.indices == nullptr || out == nullptr) throw std::invalid_argument("CostNet::predict: null sequence indices or output");
    for (std::size_t k = 0; k < sq.count; ++k)
      for (int t = 0; t < sq.length; ++t) {
        const std::int32_t i = sq.indices[k * static_cast<std::size_t>(sq.length) + static_cast<std::size_t>(t)];
        if (i < 0 || static_cast<std::size_t>(i) >= p.count)
          throw std::invalid_argument("CostNet::predict: output " + std::to_string(k) + ", step " + std::to_string(t) +
                                      ": patch index " + std::to_string(i) + " outside the batch of " + std::to_string(p.count));
      }
    const Eigen::Map<const Eigen::VectorXf> u = velocityFeaturesInto(v, fourier_buf, vel_a, vel_b);  // validates v before any work
    computeFeatures(p, "predict");
    // The velocity part of the LSTM input projection plus both biases, once per frame.
    // (Two statements: a product inside a sum would be evaluated into a heap temporary.)
    frame_bias.noalias() = w_velocity * u;
    frame_bias += lstm_b;  // no LSTM: lstm_b holds the head's bias
    const int tasks = static_cast<int>((sq.count + kSeqChunk - 1) / kSeqChunk);
    auto fn = [&](int task, int worker) { sequencesChunk(sq, task, worker, out); };
    thread_pool->run(tasks, fn);
  }

  double flops(std::size_t patches, std::size_t outputs, int len) const {
    double macs = stem->macsPerPatch();
    for (const auto& b : blocks) macs += b.conv1.macsPerPatch() + b.conv2.macsPerPatch() + (b.down ? b.down->macsPerPatch() : 0.0);
    macs += static_cast<double>(w_features.size());
    double total = 2.0 * macs * static_cast<double>(patches);
    if (cfg.use_lstm) {
      const double hd = cfg.lstm_hidden;
      total += static_cast<double>(outputs) * (2.0 * 4 * hd * hd * std::max(0, len - 1) + 2.0 * hd);
    }
    return total;
  }
};

CostNet::CostNet(const SafetensorsFile& weights, int threads) : impl_(std::make_unique<Impl>()) {
  impl_->load(weights);
  impl_->setThreads(threads);
}

CostNet CostNet::fromFile(const std::string& path, int threads) { return CostNet(SafetensorsFile::load(path), threads); }
CostNet::CostNet(CostNet&&) noexcept = default;
CostNet& CostNet::operator=(CostNet&&) noexcept = default;
CostNet::~CostNet() = default;

const CostNetConfig& CostNet::config() const { return impl_->cfg; }
const std::string& CostNet::outputCalibration() const { return impl_->output_calibration; }
const std::string& CostNet::origin() const { return impl_->origin; }
int CostNet::threads() const { return impl_->thread_pool->size(); }
void CostNet::setThreads(int threads) { impl_->setThreads(threads); }
void CostNet::reserve(std::size_t patches, std::size_t) { impl_->reserve(patches); }

void CostNet::predict(const PatchBatch& patches, Velocity velocity, const SequenceBatch& sequences, float* traversability) {
  impl_->predict(patches, velocity, sequences, traversability);
}

std::vector<float> CostNet::predict(const std::vector<float>& patches, Velocity velocity,
                                    const std::vector<std::int32_t>& sequences, int seq_len) {
  const std::size_t per = impl_->cfg.patchFloats();
  if (patches.size() % per != 0)
    throw std::invalid_argument("CostNet::predict: " + std::to_string(patches.size()) + " patch floats is not a multiple of " +
                                std::to_string(per) + " (channels x patch_size^2)");
  if (seq_len < 1) throw std::invalid_argument("CostNet::predict: sequence length " + std::to_string(seq_len) + " (must be >= 1)");
  if (sequences.size() % static_cast<std::size_t>(seq_len) != 0)
    throw std::invalid_argument("CostNet::predict: " + std::to_string(sequences.size()) + " indices is not a multiple of the sequence length " + std::to_string(seq_len));
  const auto& c = impl_->cfg;
  std::vector<float> out(sequences.size() / static_cast<std::size_t>(seq_len));
  predict(PatchBatch{patches.data(), patches.size() / per, c.in_channels, c.patch_size, c.patch_size}, velocity,
          SequenceBatch{sequences.data(), out.size(), seq_len}, out.data());
  return out;
}

std::vector<float> CostNet::patchFeatures(const PatchBatch& patches) {
  impl_->computeFeatures(patches, "patchFeatures");
  const Index f = impl_->features.rows();
  std::vector<float> out(static_cast<std::size_t>(f) * patches.count);
  std::copy(impl_->features.data(), impl_->features.data() + out.size(), out.data());
  return out;
}

std::vector<std::vector<float>> CostNet::trunkStages(const PatchBatch& patches) {
  impl_->checkShape(patches, "trunkStages");
  std::vector<std::vector<float>> all;
  for (std::size_t first = 0; first < patches.count; first += kChunk) {
    const int n = static_cast<int>(std::min<std::size_t>(kChunk, patches.count - first));
    std::vector<std::vector<float>> st;
    impl_->nonfinite.store(false);
    impl_->trunk(patches.data + first * impl_->cfg.patchFloats(), n, impl_->workspaces[0], &st);
    if (impl_->nonfinite.load()) impl_->throwNonfinite(patches, "trunkStages");
    if (all.empty()) all.resize(st.size());
    for (std::size_t i = 0; i < st.size(); ++i) all[i].insert(all[i].end(), st[i].begin(), st[i].end());
  }
  return all;
}

std::vector<float> CostNet::fourierFeatures(Velocity velocity) const {
  const std::vector<double> f = impl_->fourier(velocity);
  return std::vector<float>(f.begin(), f.end());
}

std::vector<float> CostNet::velocityFeatures(Velocity velocity) const {
  const Eigen::VectorXf u = impl_->velocityFeatures(velocity);
  return std::vector<float>(u.data(), u.data() + u.size());
}

std::vector<TensorSpec> CostNet::tensorSpecs(const CostNetConfig& config) {
  Impl impl;
  impl.cfg = CostNetConfig::fromJson(config.toJson(), "CostNet::tensorSpecs");  // the loader's bounds
  std::vector<TensorSpec> specs;
  impl.source = [&](const TensorSpec& t) { return detail::recordSpec(t, specs); };
  impl.build();
  return specs;
}

double CostNet::flops(std::size_t patches, std::size_t outputs, int seq_len) const {
  return impl_->flops(patches, outputs, seq_len);
}

}  // namespace trav_costmap::nn
