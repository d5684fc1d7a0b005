// Batched layers of the inference engine (layout: see layers.hpp).
#include "trav_costmap/nn/layers.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>

namespace trav_costmap::nn {

using Eigen::Index;
using CMap = Eigen::Map<const Eigen::MatrixXf>;
using MMap = Eigen::Map<Eigen::MatrixXf>;

namespace {
std::string shapeText(const Shape& s) {
  return std::to_string(s.channels) + " x " + std::to_string(s.map.h) + " x " + std::to_string(s.map.w);
}
}  // namespace

void toCPN(const float* nchw, int n, int c, int h, int w, float* dst) {
  const int hw = h * w;
  for (int j = 0; j < n; ++j)
    for (int ch = 0; ch < c; ++ch)
      for (int p = 0; p < hw; ++p) dst[(static_cast<std::size_t>(p) * n + j) * c + ch] = nchw[(static_cast<std::size_t>(j) * c + ch) * hw + p];
}

void fromCPN(const float* cpn, int n, int c, int h, int w, float* nchw) {
  const int hw = h * w;
  for (int j = 0; j < n; ++j)
    for (int ch = 0; ch < c; ++ch)
      for (int p = 0; p < hw; ++p) nchw[(static_cast<std::size_t>(j) * c + ch) * hw + p] = cpn[(static_cast<std::size_t>(p) * n + j) * c + ch];
}

Conv2d::Conv2d(std::string name, const std::vector<float>& weight, const std::vector<float>& bias, int in_ch,
               int out_ch, int kernel, int stride, int padding, int in_h, int in_w)
    : Layer(std::move(name)), in_ch_(in_ch), out_ch_(out_ch), kernel_(kernel), stride_(stride), padding_(padding),
      in_h_(in_h), in_w_(in_w) {
  if (in_ch < 1 || out_ch < 1 || kernel < 1 || stride < 1 || padding < 0 || in_h < 1 || in_w < 1)
    throw std::invalid_argument("Conv2d " + name_ + ": channels, kernel, stride and input size must be positive");
  out_h_ = (in_h + 2 * padding - kernel) / stride + 1;
  out_w_ = (in_w + 2 * padding - kernel) / stride + 1;
  if (in_h + 2 * padding < kernel || in_w + 2 * padding < kernel || out_h_ < 1 || out_w_ < 1)
    throw std::invalid_argument("Conv2d " + name_ + ": kernel " + std::to_string(kernel) + " does not fit the " +
                                std::to_string(in_h) + "x" + std::to_string(in_w) + " input");
  const std::size_t expect = static_cast<std::size_t>(out_ch) * in_ch * kernel * kernel;
  if (weight.size() != expect)
    throw std::invalid_argument("Conv2d " + name_ + ": weight has " + std::to_string(weight.size()) + " values, expected " +
                                std::to_string(expect));
  if (!bias.empty() && bias.size() != static_cast<std::size_t>(out_ch))
    throw std::invalid_argument("Conv2d " + name_ + ": bias has " + std::to_string(bias.size()) + " values, expected " +
                                std::to_string(out_ch));
  weight_oihw_ = weight;
  bias_ = bias.empty() ? Eigen::VectorXf::Zero(out_ch) : Eigen::Map<const Eigen::VectorXf>(bias.data(), out_ch).eval();
  buildTaps();
}

void Conv2d::buildTaps() {
  positions_.clear();
  tap_sets_.clear();
  weights_.clear();
  max_taps_ = 1;
  std::map<std::vector<int>, int> index;
  for (int oy = 0; oy < out_h_; ++oy) {
    for (int ox = 0; ox < out_w_; ++ox) {
      Position p;
      p.out_pos = oy * out_w_ + ox;
      std::vector<int> taps;
      for (int ky = 0; ky < kernel_; ++ky) {
        const int iy = oy * stride_ - padding_ + ky;
        if (iy < 0 || iy >= in_h_) continue;
        for (int kx = 0; kx < kernel_; ++kx) {
          const int ix = ox * stride_ - padding_ + kx;
          if (ix < 0 || ix >= in_w_) continue;
          taps.push_back(ky * kernel_ + kx);
          p.in_pos.push_back(iy * in_w_ + ix);
        }
      }
      auto it = index.find(taps);
      if (it == index.end()) {
        it = index.emplace(taps, static_cast<int>(tap_sets_.size())).first;
        tap_sets_.push_back(taps);
      }
      p.weight_index = it->second;
      for (std::size_t t = 0; t < p.in_pos.size(); ++t) {
        if (!p.runs.empty() && p.runs.back().first + p.runs.back().second == p.in_pos[t]) {
          ++p.runs.back().second;
        } else {
          p.runs.emplace_back(p.in_pos[t], 1);
        }
      }
      max_taps_ = std::max(max_taps_, taps.size());
      positions_.push_back(std::move(p));
    }
  }
  const int kk = kernel_ * kernel_;
  for (const auto& taps : tap_sets_) {
    // Column t * in_ch + c of the tap matrix multiplies channel c of the t-th valid tap.
    Eigen::MatrixXf w(out_ch_, static_cast<Index>(taps.size()) * in_ch_);
    for (int o = 0; o < out_ch_; ++o)
      for (std::size_t t = 0; t < taps.size(); ++t)
        for (int c = 0; c < in_ch_; ++c)
          w(o, static_cast<Index>(t) * in_ch_ + c) = weight_oihw_[(static_cast<std::size_t>(o) * in_ch_ + c) * kk + taps[t]];
    weights_.push_back(std::move(w));
  }
}

void foldBatchNorm(const std::string& what, std::vector<float>& weight, std::vector<float>& bias, int out_ch,
                   const std::vector<float>& gamma, const std::vector<float>& beta, const std::vector<float>& mean,
                   const std::vector<float>& var, double eps) {
  const std::size_t n = static_cast<std::size_t>(out_ch);
  if (gamma.size() != n || beta.size() != n || mean.size() != n || var.size() != n)
    throw std::invalid_argument(what + ": batch norm parameters need " + std::to_string(n) + " values each");
  if (n == 0 || bias.size() != n || weight.size() % n != 0)
    throw std::invalid_argument(what + ": weight/bias do not hold " + std::to_string(n) + " output channels");
  const std::size_t per_out = weight.size() / n;
  for (std::size_t o = 0; o < n; ++o) {
    const double denom = static_cast<double>(var[o]) + eps;
    if (!(denom > 0.0)) throw std::invalid_argument(what + ": batch norm variance + eps <= 0 in channel " + std::to_string(o));
    const double scale = static_cast<double>(gamma[o]) / std::sqrt(denom);
    for (std::size_t i = 0; i < per_out; ++i) weight[o * per_out + i] = static_cast<float>(weight[o * per_out + i] * scale);
    bias[o] = static_cast<float>((bias[o] - mean[o]) * scale + beta[o]);
  }
}

void Conv2d::foldBatchNorm(const std::vector<float>& gamma, const std::vector<float>& beta,
                           const std::vector<float>& mean, const std::vector<float>& var, double eps) {
  std::vector<float> bias(bias_.data(), bias_.data() + bias_.size());
  nn::foldBatchNorm("Conv2d " + name_, weight_oihw_, bias, out_ch_, gamma, beta, mean, var, eps);
  bias_ = Eigen::Map<const Eigen::VectorXf>(bias.data(), out_ch_);
  buildTaps();
}

double Conv2d::macsPerPatch() const {
  double m = 0;
  for (const auto& p : positions_) m += static_cast<double>(p.in_pos.size()) * in_ch_ * out_ch_;
  return m;
}

void Conv2d::forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const {
  const int n = in_shape.batch;
  float* col = ctx.scratch;
  const float* residual = ctx.residual;
  const bool rectify = relu();
  const CMap x(in, in_ch_, static_cast<Index>(in_h_) * in_w_ * n);
  const std::size_t block = static_cast<std::size_t>(out_ch_) * n;
  for (const Position& p : positions_) {
    MMap y(out + p.out_pos * block, out_ch_, n);
    const Eigen::MatrixXf& w = weights_[static_cast<std::size_t>(p.weight_index)];
    const std::size_t taps = p.in_pos.size();
    if (patch_major_) {
      const std::size_t k = taps * static_cast<std::size_t>(in_ch_);
      const std::size_t patch_floats = static_cast<std::size_t>(in_h_) * in_w_ * in_ch_;
      for (int j = 0; j < n; ++j) {
        float* dst = col + j * k;
        const float* src = in + j * patch_floats;
        for (const auto& [first, count] : p.runs) {
          std::memcpy(dst, src + static_cast<std::size_t>(first) * in_ch_, sizeof(float) * static_cast<std::size_t>(count) * in_ch_);
          dst += static_cast<std::size_t>(count) * in_ch_;
        }
      }
      y.noalias() = w * CMap(col, static_cast<Index>(k), n);
    } else if (taps == 1) {
      y.noalias() = w * x.middleCols(static_cast<Index>(p.in_pos[0]) * n, n);
    } else {
      // Gather the valid taps of this position: column j = [x(:, tap0, j); x(:, tap1, j); ...].
      const std::size_t k = taps * static_cast<std::size_t>(in_ch_);
      for (int j = 0; j < n; ++j)
        for (std::size_t t = 0; t < taps; ++t)
          std::memcpy(col + j * k + t * in_ch_, in + (static_cast<std::size_t>(p.in_pos[t]) * n + j) * in_ch_,
                      sizeof(float) * static_cast<std::size_t>(in_ch_));
      y.noalias() = w * CMap(col, static_cast<Index>(k), n);
    }
    if (residual) {
      y += CMap(residual + p.out_pos * block, out_ch_, n);
    }
    y.colwise() += bias_;
    if (rectify) y = y.cwiseMax(0.f);
  }
}

Shape Conv2d::outShape(const Shape& in) const {
  if (in.channels != in_ch_ || !(in.map == MapSize{in_h_, in_w_}) || in.batch < 1)
    throw std::invalid_argument("Conv2d " + name_ + ": built for " + shapeText({in_ch_, {in_h_, in_w_}}) +
                                " (C x H x W) inputs, got " + shapeText(in));
  return {out_ch_, {out_h_, out_w_}, in.batch};
}

std::size_t Conv2d::scratchFloats(const Shape& in, int) const { return colFloats(in.batch); }

MaxPool2d::MaxPool2d(int channels, int kernel, int stride, int padding, int in_h, int in_w)
    : Layer("max pool"), c_(channels), kernel_(kernel), stride_(stride), padding_(padding), in_h_(in_h), in_w_(in_w) {
  if (channels < 1 || kernel < 1 || stride < 1 || padding < 0 || 2 * padding > kernel)
    throw std::invalid_argument("MaxPool2d: invalid kernel/stride/padding");
  out_h_ = (in_h + 2 * padding - kernel) / stride + 1;
  out_w_ = (in_w + 2 * padding - kernel) / stride + 1;
  if (in_h + 2 * padding < kernel || in_w + 2 * padding < kernel || out_h_ < 1 || out_w_ < 1)
    throw std::invalid_argument("MaxPool2d: window does not fit the " + std::to_string(in_h) + "x" + std::to_string(in_w) + " input");
}

void MaxPool2d::forward(const float* in, const Shape& in_shape, float* out, const LayerContext&) const {
  const int n = in_shape.batch;
  const std::size_t block = static_cast<std::size_t>(c_) * n;
  for (int oy = 0; oy < out_h_; ++oy) {
    for (int ox = 0; ox < out_w_; ++ox) {
      MMap y(out + (oy * out_w_ + ox) * block, c_, n);
      bool any = false;
      for (int ky = 0; ky < kernel_; ++ky) {
        const int iy = oy * stride_ - padding_ + ky;
        if (iy < 0 || iy >= in_h_) continue;
        for (int kx = 0; kx < kernel_; ++kx) {
          const int ix = ox * stride_ - padding_ + kx;
          if (ix < 0 || ix >= in_w_) continue;
          const CMap x(in + (iy * in_w_ + ix) * block, c_, n);
          if (any) {
            y = y.cwiseMax(x);
          } else {
            y = x;
            any = true;
          }
        }
      }
    }
  }
}

Shape MaxPool2d::outShape(const Shape& in) const {
  if (in.channels != c_ || !(in.map == MapSize{in_h_, in_w_}) || in.batch < 1)
    throw std::invalid_argument("MaxPool2d: built for " + shapeText({c_, {in_h_, in_w_}}) + " (C x H x W) inputs, got " +
                                shapeText(in));
  return {c_, {out_h_, out_w_}, in.batch};
}

void globalAveragePool(const float* in, int n, int c, int hw, float* out) {
  MMap y(out, c, n);
  const std::size_t block = static_cast<std::size_t>(c) * n;
  y = CMap(in, c, n);
  for (int p = 1; p < hw; ++p) y += CMap(in + p * block, c, n);
  if (hw > 1) y *= 1.0f / static_cast<float>(hw);
}

Linear::Linear(const std::string& name, const std::vector<float>& weight, const std::vector<float>& bias, int in, int out) {
  if (weight.size() != static_cast<std::size_t>(in) * out || bias.size() != static_cast<std::size_t>(out))
    throw std::invalid_argument("Linear " + name + ": weight/bias sizes do not match " + std::to_string(out) + "x" + std::to_string(in));
  w_ = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(weight.data(), out, in);
  b_ = Eigen::Map<const Eigen::VectorXf>(bias.data(), out);
}

Lstm::Lstm(const std::string& name, const std::vector<float>& w_ih, const std::vector<float>& w_hh,
           const std::vector<float>& b_ih, const std::vector<float>& b_hh, int input, int hidden)
    : input_(input), hidden_(hidden) {
  const std::size_t g = 4 * static_cast<std::size_t>(hidden);
  if (w_ih.size() != g * input || w_hh.size() != g * hidden || b_ih.size() != g || b_hh.size() != g)
    throw std::invalid_argument("Lstm " + name + ": parameter sizes do not match input " + std::to_string(input) +
                                ", hidden " + std::to_string(hidden));
  using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  w_ih_ = Eigen::Map<const RowMat>(w_ih.data(), static_cast<Index>(g), input);
  w_hh_ = Eigen::Map<const RowMat>(w_hh.data(), static_cast<Index>(g), hidden);
  b_ = Eigen::Map<const Eigen::VectorXf>(b_ih.data(), static_cast<Index>(g)) + Eigen::Map<const Eigen::VectorXf>(b_hh.data(), static_cast<Index>(g));
}

void Lstm::step(Eigen::Ref<Eigen::MatrixXf> gates, Eigen::Ref<Eigen::MatrixXf> h, Eigen::Ref<Eigen::MatrixXf> c,
                bool first) const {
  const Index hd = hidden_;
  if (!first) gates.noalias() += w_hh_ * h;
  auto i = gates.topRows(hd).array();
  auto f = gates.middleRows(hd, hd).array();
  auto g = gates.middleRows(2 * hd, hd).array();
  auto o = gates.bottomRows(hd).array();
  i = i.logistic();
  g = g.tanh();
  o = o.logistic();
  if (first) {
    c.array() = i * g;
  } else {
    f = f.logistic();
    c.array() = f * c.array() + i * g;
  }
  h.array() = o * c.array().tanh();
}

}  // namespace trav_costmap::nn
