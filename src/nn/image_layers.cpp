// Full-image layers of the inference engine (layout: see image_layers.hpp).
#include "trav_costmap/nn/image_layers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "thread_pool.hpp"
#include "trav_costmap/nn/layers.hpp"

namespace trav_costmap::nn {

namespace {

using Eigen::Index;
using CArr = Eigen::Map<const Eigen::ArrayXf>;
using MArr = Eigen::Map<Eigen::ArrayXf>;

/// Source coordinates of align_corners=True resizing, as PyTorch computes them (float scale).
struct Lerp {
  int i0, i1;
  float l1;
};
Lerp lerpAt(int dst, int in, int out) {
  const float scale = out > 1 ? static_cast<float>(in - 1) / static_cast<float>(out - 1) : 0.f;
  const float src = scale * static_cast<float>(dst);
  const int i0 = std::min(static_cast<int>(src), in - 1);
  return {i0, i0 < in - 1 ? i0 + 1 : i0, src - static_cast<float>(i0)};
}

}  // namespace

MapSize convOutSize(MapSize in, int kernel, int stride) {
  const int pad = kernel / 2;
  return {(in.h + 2 * pad - kernel) / stride + 1, (in.w + 2 * pad - kernel) / stride + 1};
}

// ---- ImageConv ------------------------------------------------------------------------------------

using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

ImageConv::ImageConv(const char* kind, std::string name, const std::vector<float>& weight, const std::vector<float>& bias,
                     int out_ch, int cols)
    : Layer(std::string(kind) + " " + std::move(name)) {
  const std::size_t expect = static_cast<std::size_t>(out_ch) * cols;
  if (weight.size() != expect)
    throw std::invalid_argument(name_ + ": weight has " + std::to_string(weight.size()) + " values, expected " +
                                std::to_string(expect));
  w_ = Eigen::Map<const RowMajor>(weight.data(), out_ch, cols);
  if (!bias.empty() && bias.size() != static_cast<std::size_t>(out_ch))
    throw std::invalid_argument(name_ + ": bias has " + std::to_string(bias.size()) + " values, expected " +
                                std::to_string(out_ch));
  b_ = bias.empty() ? Eigen::VectorXf::Zero(out_ch) : Eigen::Map<const Eigen::VectorXf>(bias.data(), out_ch).eval();
}

void ImageConv::foldBatchNorm(const std::vector<float>& gamma, const std::vector<float>& beta,
                              const std::vector<float>& mean, const std::vector<float>& var, double eps) {
  // One implementation of the folding (layers.hpp), on the weight as out_ch row-major blocks.
  const int out = static_cast<int>(w_.rows());
  RowMajor rm = w_;
  std::vector<float> weight(rm.data(), rm.data() + rm.size());
  std::vector<float> bias(b_.data(), b_.data() + b_.size());
  nn::foldBatchNorm(name_, weight, bias, out, gamma, beta, mean, var, eps);
  w_ = Eigen::Map<const RowMajor>(weight.data(), out, w_.cols());
  b_ = Eigen::Map<const Eigen::VectorXf>(bias.data(), out);
  if (!panel_.empty()) packPanels();
}

// ---- the register-blocked product of the 1x1 and im2col convolutions ------------------------------
//
// out[p] = W x[p] + b for a few pixels p at a time: the accumulators of kTileRows pixels times one
// tile of output channels (kTilePackets SIMD packets) stay in registers over all input channels k;
// per k the tile's weights are kTilePackets contiguous loads from the panel and each pixel's x[p][k]
// one broadcast. The inputs are read where they lie (no packing per call), and the bias (the
// accumulators' start), residual and ReLU are applied before the single store of each output. The
// sums run over k in order, so every output is the same for any pixel split (any thread count).

namespace {

using GemmPacket = Eigen::internal::packet_traits<float>::type;
constexpr int kGemmPacket = Eigen::internal::packet_traits<float>::size;
constexpr int kTilePackets = 2;
constexpr int kTileWidth = kTilePackets * kGemmPacket;
/// Pixels per register block: 2 x 8 accumulators of the 32 AVX-512 registers, 2 x 6 of the 16 of
/// AVX/SSE, leaving registers for the weights and the broadcast.
constexpr int kTileRows = kGemmPacket >= 16 ? 8 : 6;

Index paddedChannels(Index co) { return (co + kGemmPacket - 1) / kGemmPacket * kGemmPacket; }

/// Where a register block reads its inputs: pixel r's inputs start at x + r * stride and come in
/// runs of `run` contiguous floats, run j at offset j * run_stride. One run: a 1x1 convolution or
/// an im2col matrix; k runs of k * C_in floats, one input row apart: a k x k convolution's window
/// read where it lies.
struct GemmInput {
  const float* x;
  Index stride, run, run_stride;
};

/// One register block: `R` pixels times `NP` packets of output channels starting at c0 (`valid`
/// of them real, the rest padding), over `ci` inputs, written to y (stride co).
template <int NP, int R>
EIGEN_STRONG_INLINE void gemmBlock(const GemmInput& in, Index ci, const float* panel, const float* bias, const float* res,
                                   float* y, Index co, int valid, bool relu) {
  using namespace Eigen::internal;
  GemmPacket acc[R][NP];
  for (int j = 0; j < NP; ++j) {
    const GemmPacket b = ploadu<GemmPacket>(bias + j * kGemmPacket);
    for (int r = 0; r < R; ++r) acc[r][j] = b;
  }
  const float* wk = panel;
  for (const float* run = in.x; wk < panel + ci * (NP * kGemmPacket); run += in.run_stride) {
    for (Index k = 0; k < in.run; ++k, wk += NP * kGemmPacket) {
      GemmPacket w[NP];
      for (int j = 0; j < NP; ++j) w[j] = ploadu<GemmPacket>(wk + j * kGemmPacket);
      for (int r = 0; r < R; ++r) {
        const GemmPacket xv = pset1<GemmPacket>(run[r * in.stride + k]);
        for (int j = 0; j < NP; ++j) acc[r][j] = pmadd(w[j], xv, acc[r][j]);
      }
    }
  }
  const GemmPacket zero = pset1<GemmPacket>(0.f);
  for (int r = 0; r < R; ++r) {
    float* yr = y + r * co;
    const float* rr = res ? res + r * co : nullptr;
    for (int j = 0; j < NP; ++j) {
      const int n = std::min(kGemmPacket, valid - j * kGemmPacket);
      if (n <= 0) break;
      GemmPacket v = acc[r][j];
      if (n == kGemmPacket) {
        if (rr) v = padd(v, ploadu<GemmPacket>(rr + j * kGemmPacket));
        if (relu) v = pmax(v, zero);
        pstoreu(yr + j * kGemmPacket, v);
      } else {  // the last, partial packet of output channels
        alignas(64) float tmp[kGemmPacket] = {};
        if (rr) {
          std::memcpy(tmp, rr + j * kGemmPacket, sizeof(float) * static_cast<std::size_t>(n));
          v = padd(v, ploadu<GemmPacket>(tmp));
        }
        if (relu) v = pmax(v, zero);
        pstoreu(tmp, v);
        std::memcpy(yr + j * kGemmPacket, tmp, sizeof(float) * static_cast<std::size_t>(n));
      }
    }
  }
}

/// Pixels [0, n) against one tile: whole blocks of kTileRows, then one block of the remainder.
template <int NP>
void gemmTile(GemmInput in, Index ci, Index n, const float* panel, const float* bias, const float* res, float* y,
              Index co, int valid, bool relu) {
  Index p = 0;
  for (; p + kTileRows <= n; p += kTileRows, in.x += kTileRows * in.stride)
    gemmBlock<NP, kTileRows>(in, ci, panel, bias, res ? res + p * co : nullptr, y + p * co, co, valid, relu);
  const float* rr = res ? res + p * co : nullptr;
  float* yr = y + p * co;
  switch (n - p) {
    case 7: gemmBlock<NP, 7>(in, ci, panel, bias, rr, yr, co, valid, relu); break;
    case 6: gemmBlock<NP, 6>(in, ci, panel, bias, rr, yr, co, valid, relu); break;
    case 5: gemmBlock<NP, 5>(in, ci, panel, bias, rr, yr, co, valid, relu); break;
    case 4: gemmBlock<NP, 4>(in, ci, panel, bias, rr, yr, co, valid, relu); break;
    case 3: gemmBlock<NP, 3>(in, ci, panel, bias, rr, yr, co, valid, relu); break;
    case 2: gemmBlock<NP, 2>(in, ci, panel, bias, rr, yr, co, valid, relu); break;
    case 1: gemmBlock<NP, 1>(in, ci, panel, bias, rr, yr, co, valid, relu); break;
    default: break;
  }
}

void gemmTiles(const GemmInput& in, Index ci, Index co, Index pixels, const std::vector<float>& panels,
               const std::vector<float>& bias_pad, float* out, const float* residual, bool relu) {
  const Index co_pad = paddedChannels(co);
  for (Index c0 = 0; c0 < co_pad; c0 += kTileWidth) {
    const float* panel = panels.data() + c0 * ci;
    const float* bias = bias_pad.data() + c0;
    const float* res = residual ? residual + c0 : nullptr;
    const int valid = static_cast<int>(std::min<Index>(kTileWidth, co - c0));
    if (co_pad - c0 >= kTileWidth)
      gemmTile<kTilePackets>(in, ci, pixels, panel, bias, res, out + c0, co, valid, relu);
    else
      gemmTile<1>(in, ci, pixels, panel, bias, res, out + c0, co, valid, relu);
  }
}

}  // namespace

void ImageConv::packPanels() {
  // Tile t covers output channels [t * kTileWidth, ...): kTilePackets packets, the last tile one
  // packet when the padded width leaves only one. Its block is cols x width, row-major, at
  // offset first_channel * cols.
  const Index co = w_.rows(), ci = w_.cols(), co_pad = paddedChannels(co);
  panel_.assign(static_cast<std::size_t>(co_pad * ci), 0.f);
  bias_pad_.assign(static_cast<std::size_t>(co_pad), 0.f);
  for (Index c0 = 0; c0 < co_pad; c0 += kTileWidth) {
    const Index width = std::min<Index>(kTileWidth, co_pad - c0);
    float* block = panel_.data() + c0 * ci;
    for (Index k = 0; k < ci; ++k)
      for (Index j = 0; j < width && c0 + j < co; ++j) block[k * width + j] = w_(c0 + j, k);
  }
  for (Index c = 0; c < co; ++c) bias_pad_[static_cast<std::size_t>(c)] = b_(c);
}

void ImageConv::gemm(const float* x, Index pixels, float* out, const float* residual, bool relu) const {
  gemmTiles({x, w_.cols(), w_.cols(), 0}, w_.cols(), w_.rows(), pixels, panel_, bias_pad_, out, residual, relu);
}

void ImageConv::gemmWindows(const float* x, Index stride, Index run, Index run_stride, Index pixels, float* out,
                            bool relu) const {
  gemmTiles({x, stride, run, run_stride}, w_.cols(), w_.rows(), pixels, panel_, bias_pad_, out, nullptr, relu);
}

Shape ImageConv::imageOutShape(const Shape& in, int in_ch, int out_ch, int kernel, int stride) const {
  if (in.channels != in_ch || in.batch != 1 || in.map.h < 1 || in.map.w < 1)
    throw std::invalid_argument(name_ + ": takes one image of " + std::to_string(in_ch) + " channels, got " +
                                std::to_string(in.batch) + " of " + std::to_string(in.channels) + " channels, " +
                                std::to_string(in.map.h) + " x " + std::to_string(in.map.w));
  return {out_ch, convOutSize(in.map, kernel, stride), 1};
}

// ---- PointwiseConv --------------------------------------------------------------------------------

namespace {
int positive(int v, const char* what, const std::string& name) {
  if (v < 1) throw std::invalid_argument(std::string(what) + " " + name + ": channels must be positive");
  return v;
}
}  // namespace

PointwiseConv::PointwiseConv(std::string name, const std::vector<float>& weight, const std::vector<float>& bias,
                             int in_ch, int out_ch)
    : ImageConv("PointwiseConv", name, weight, bias, positive(out_ch, "PointwiseConv", name),
                positive(in_ch, "PointwiseConv", name)) {
  packPanels();
}

void PointwiseConv::forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const {
  const int pixels = in_shape.columns();
  const float* residual = ctx.residual;
  const bool rectify = relu();
  const Index ci = w_.cols(), co = w_.rows();
  // Blocks of 64 pixels for the thread split: enough to amortise a task, small enough to balance.
  constexpr int kBlock = 64;
  const int blocks = (pixels + kBlock - 1) / kBlock;
  parallelRanges(ctx.pool, blocks, [&](int b0, int b1, int) {
    const Index p0 = static_cast<Index>(b0) * kBlock, p1 = std::min<Index>(static_cast<Index>(b1) * kBlock, pixels);
    gemm(in + p0 * ci, p1 - p0, out + p0 * co, residual ? residual + p0 * co : nullptr, rectify);
  });
}

Shape PointwiseConv::outShape(const Shape& in) const {
  if (in.channels != inChannels() || in.columns() < 1)
    throw std::invalid_argument(name_ + ": takes " + std::to_string(inChannels()) + " channels, got " +
                                std::to_string(in.channels) + " on " + std::to_string(in.columns()) + " pixels");
  return {outChannels(), in.map, in.batch};
}

// ---- DepthwiseConv --------------------------------------------------------------------------------

namespace {
/// Kernel and stride checks of the k x k convolutions, before the base class reads the weight;
/// returns `out_ch`.
int oddKernel(int out_ch, int kernel, int stride, const char* what, const std::string& name, int in_ch = 1) {
  if (out_ch < 1 || in_ch < 1 || kernel < 1 || kernel % 2 == 0 || stride < 1)
    throw std::invalid_argument(std::string(what) + " " + name + ": needs channels >= 1, an odd kernel and stride >= 1");
  return out_ch;
}
}  // namespace

DepthwiseConv::DepthwiseConv(std::string name, const std::vector<float>& weight, const std::vector<float>& bias,
                             int channels, int kernel, int stride)
    : ImageConv("DepthwiseConv", name, weight, bias, oddKernel(channels, kernel, stride, "DepthwiseConv", name),
                kernel * kernel),
      kernel_(kernel), stride_(stride) {}

namespace {

// The depthwise loops keep the accumulators of one packet of channels in registers over all taps
// (one store per output instead of one load and store per tap) and, in the image's interior, the
// packet's 3 x 3 weights too, for groups of four output pixels (four independent FMA chains).
// Every output channel is still bias + w_0 x_0 + w_1 x_1 + ... in tap order (ky, then kx), taps
// over the border skipped, with the multiply-add of the former per-pixel Eigen loop (fused where the
// build has FMA): the same numbers, bit for bit, in native and portable builds. Eigen's packet
// functions (internal, but stable since 3.3) give the build's SIMD width.
using Packet = Eigen::internal::packet_traits<float>::type;
constexpr int kPacket = Eigen::internal::packet_traits<float>::size;

/// One output row of a depthwise convolution.
struct DepthwiseRow {
  const float* in;  ///< the input map, c x (in.h * in.w)
  MapSize in_size;
  int c, k, s, pad, oy;
  const float* w;  ///< c x (k * k), column-major: tap t's c weights at w + t * c
  const float* b;
  float* out;  ///< the output row, c x out.w
  bool relu;
};

/// Calls f(weight offset, input offset) for each tap of output pixel ox of the row that lies inside
/// the input, in row-major tap order (the order the sums are formed in).
template <class F>
EIGEN_STRONG_INLINE void forEachTap(const DepthwiseRow& r, int ox, F&& f) {
  for (int ky = 0; ky < r.k; ++ky) {
    const int iy = r.oy * r.s - r.pad + ky;
    if (iy < 0 || iy >= r.in_size.h) continue;
    for (int kx = 0; kx < r.k; ++kx) {
      const int ix = ox * r.s - r.pad + kx;
      if (ix < 0 || ix >= r.in_size.w) continue;
      f(static_cast<Index>(ky * r.k + kx) * r.c, (static_cast<Index>(iy) * r.in_size.w + ix) * r.c);
    }
  }
}

/// Channels [c0, c) of output pixels [ox0, ox1) of the row, any odd k: per pixel and packet of
/// channels, the valid taps' products summed in registers; the last c % kPacket channels scalar.
void depthwiseAnyTaps(const DepthwiseRow& r, int ox0, int ox1, int c0) {
  using namespace Eigen::internal;
  const int c = r.c;
  for (int ox = ox0; ox < ox1; ++ox) {
    float* o = r.out + static_cast<Index>(ox) * c;
    int cb = c0;
    for (; cb + kPacket <= c; cb += kPacket) {
      Packet acc = ploadu<Packet>(r.b + cb);
      forEachTap(r, ox, [&](Index w, Index in) { acc = pmadd(ploadu<Packet>(r.w + w + cb), ploadu<Packet>(r.in + in + cb), acc); });
      if (r.relu) acc = pmax(acc, pset1<Packet>(0.f));
      pstoreu(o + cb, acc);
    }
    for (; cb < c; ++cb) {
      float acc = r.b[cb];
      forEachTap(r, ox, [&](Index w, Index in) { acc += r.w[w + cb] * r.in[in + cb]; });
      o[cb] = r.relu ? std::max(acc, 0.f) : acc;
    }
  }
}

/// G neighbouring output pixels of a 3 x 3 row, one packet of channels: `src` is input row 0's
/// channel cb at the first pixel's first tap (x = ox * s - 1), `step` the floats between the
/// pixels' first taps; rows ky = 0 / 2 only when Top / Bottom (inside the map).
template <int G, bool Top, bool Bottom>
EIGEN_STRONG_INLINE void depthwise3x3Group(const float* const src[3], Index step, Index c, const Packet wv[9],
                                           const Packet& bias, bool relu, float* o) {
  using namespace Eigen::internal;
  Packet acc[G];
  for (int g = 0; g < G; ++g) acc[g] = bias;
  for (int ky = Top ? 0 : 1; ky < (Bottom ? 3 : 2); ++ky)
    for (int g = 0; g < G; ++g)
      for (int kx = 0; kx < 3; ++kx) acc[g] = pmadd(wv[ky * 3 + kx], ploadu<Packet>(src[ky] + g * step + kx * c), acc[g]);
  for (int g = 0; g < G; ++g) pstoreu(o + g * c, relu ? pmax(acc[g], pset1<Packet>(0.f)) : acc[g]);
}

/// Output pixels [ox0, ox1) of a 3 x 3 row whose three column taps are all inside the map.
template <bool Top, bool Bottom>
void depthwise3x3Interior(const DepthwiseRow& r, int ox0, int ox1) {
  using namespace Eigen::internal;
  const Index c = r.c, step = static_cast<Index>(r.s) * c;
  const float* rows[3];
  for (int ky = 0; ky < 3; ++ky) {
    const int iy = r.oy * r.s - 1 + ky;
    rows[ky] = iy >= 0 && iy < r.in_size.h ? r.in + static_cast<Index>(iy) * r.in_size.w * c : r.in;
  }
  const Index vec_c = c - c % kPacket;
  for (Index cb = 0; cb < vec_c; cb += kPacket) {
    Packet wv[9];
    for (int t = 0; t < 9; ++t) wv[t] = ploadu<Packet>(r.w + t * c + cb);
    const Packet bias = ploadu<Packet>(r.b + cb);
    int ox = ox0;
    const auto at = [&](int x) {
      const Index off = (static_cast<Index>(x) * r.s - 1) * c + cb;
      return std::array<const float*, 3>{rows[0] + off, rows[1] + off, rows[2] + off};
    };
    for (; ox + 4 <= ox1; ox += 4)
      depthwise3x3Group<4, Top, Bottom>(at(ox).data(), step, c, wv, bias, r.relu, r.out + ox * c + cb);
    for (; ox < ox1; ++ox) depthwise3x3Group<1, Top, Bottom>(at(ox).data(), step, c, wv, bias, r.relu, r.out + ox * c + cb);
  }
  if (vec_c < c) depthwiseAnyTaps(r, ox0, ox1, static_cast<int>(vec_c));
}

}  // namespace

void DepthwiseConv::forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const {
  const MapSize in_size = in_shape.map, os = outSize(in_size);
  const bool rectify = relu();
  const int c = static_cast<int>(w_.rows());
  const int k = kernel_, pad = k / 2, s = stride_;
  // Columns whose 3 taps are inside the map: ox * s - 1 >= 0 and ox * s + 1 <= in.w - 1.
  const int x_lo = std::min(1, os.w);
  const int x_hi = k == 3 && in_size.w >= 2 ? std::clamp((in_size.w - 2) / s + 1, x_lo, os.w) : x_lo;
  parallelRanges(ctx.pool, os.h, [&](int y0, int y1, int) {
    for (int oy = y0; oy < y1; ++oy) {
      const DepthwiseRow r{in, in_size, c, k, s, pad, oy, w_.data(), b_.data(), out + static_cast<Index>(oy) * os.w * c, rectify};
      if (k != 3 || x_hi == x_lo) {
        depthwiseAnyTaps(r, 0, os.w, 0);
        continue;
      }
      depthwiseAnyTaps(r, 0, x_lo, 0);
      const bool top = oy * s - 1 >= 0, bottom = oy * s + 1 < in_size.h;
      if (top && bottom)
        depthwise3x3Interior<true, true>(r, x_lo, x_hi);
      else if (top)
        depthwise3x3Interior<true, false>(r, x_lo, x_hi);
      else if (bottom)
        depthwise3x3Interior<false, true>(r, x_lo, x_hi);
      else
        depthwise3x3Interior<false, false>(r, x_lo, x_hi);
      depthwiseAnyTaps(r, x_hi, os.w, 0);
    }
  });
}

Shape DepthwiseConv::outShape(const Shape& in) const {
  return imageOutShape(in, channels(), channels(), kernel_, stride_);
}

// ---- DenseConv ------------------------------------------------------------------------------------

DenseConv::DenseConv(std::string name, const std::vector<float>& weight, const std::vector<float>& bias, int in_ch,
                     int out_ch, int kernel, int stride)
    : ImageConv("DenseConv", name, weight, bias, oddKernel(out_ch, kernel, stride, "DenseConv", name, in_ch),
                in_ch * kernel * kernel),
      in_ch_(in_ch), kernel_(kernel), stride_(stride) {
  // The base class holds PyTorch's OIHW rows (column c * k*k + t); reorder to tap-major columns
  // (t * in_ch + c), so a pixel's im2col column is the k x k taps' channel vectors one after another.
  const int kk = kernel * kernel;
  const Eigen::MatrixXf oihw = w_;
  for (int c = 0; c < in_ch; ++c)
    for (int t = 0; t < kk; ++t) w_.col(static_cast<Index>(t) * in_ch + c) = oihw.col(static_cast<Index>(c) * kk + t);
  packPanels();
}

std::size_t DenseConv::colFloats(MapSize in) const {
  return static_cast<std::size_t>(w_.cols()) * static_cast<std::size_t>(outSize(in).w);
}

void DenseConv::forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const {
  const MapSize in_size = in_shape.map, os = outSize(in_size);
  const bool rectify = relu();
  float* col = ctx.scratch;
  const Index K = w_.cols(), co = w_.rows();
  const int k = kernel_, pad = k / 2, s = stride_, ci = in_ch_;
  const std::size_t col_floats = colFloats(in_size);
  // Pixels whose k x k window lies inside the input read it in place: the window's row ky is
  // k * ci contiguous floats, columns [ky * k * ci, (ky + 1) * k * ci) of the product, one input row
  // after row ky - 1. The others (a border of pad pixels) go through an im2col matrix with zeros
  // over the border.
  auto inside = [&](int o, int n) { return o * s - pad >= 0 && o * s - pad + k <= n; };
  int x_lo = 0, x_hi = os.w;
  while (x_lo < os.w && !inside(x_lo, in_size.w)) ++x_lo;
  while (x_hi > x_lo && !inside(x_hi - 1, in_size.w)) --x_hi;
  parallelRanges(ctx.pool, os.h, [&](int y0, int y1, int worker) {
    float* cb = col + static_cast<std::size_t>(worker) * col_floats;
    for (int oy = y0; oy < y1; ++oy) {
      float* row_out = out + static_cast<Index>(oy) * os.w * co;
      const bool row_inside = inside(oy, in_size.h) && x_lo < x_hi;
      // im2col columns of output pixels [a, b) of the row: the k x k x C_in taps, zero where the
      // kernel reaches over the border; then their product.
      auto viaColumns = [&](int a, int b) {
        if (a >= b) return;
        for (int ox = a; ox < b; ++ox) {
          float* dst = cb + static_cast<std::size_t>(ox - a) * K;
          for (int ky = 0; ky < k; ++ky) {
            const int iy = oy * s - pad + ky;
            for (int kx = 0; kx < k; ++kx, dst += ci) {
              const int ix = ox * s - pad + kx;
              if (iy < 0 || iy >= in_size.h || ix < 0 || ix >= in_size.w) {
                std::fill(dst, dst + ci, 0.f);
              } else {
                std::memcpy(dst, in + (static_cast<Index>(iy) * in_size.w + ix) * ci, sizeof(float) * ci);
              }
            }
          }
        }
        gemm(cb, b - a, row_out + static_cast<Index>(a) * co, nullptr, rectify);
      };
      if (!row_inside) {
        viaColumns(0, os.w);
        continue;
      }
      viaColumns(0, x_lo);
      const float* first = in + (static_cast<Index>(oy * s - pad) * in_size.w + (x_lo * s - pad)) * ci;
      gemmWindows(first, static_cast<Index>(s) * ci, static_cast<Index>(k) * ci, static_cast<Index>(in_size.w) * ci,
                  x_hi - x_lo, row_out + static_cast<Index>(x_lo) * co, rectify);
      viaColumns(x_hi, os.w);
    }
  });
}

Shape DenseConv::outShape(const Shape& in) const { return imageOutShape(in, in_ch_, outChannels(), kernel_, stride_); }

// ---- resizing, pooling, concatenation -------------------------------------------------------------

namespace {
/// Calls fn(out_pixel, a, b, d, e, wy0, wy1, wx0, wx1) for every output pixel of an align_corners
/// resize: a, b (d, e) are the channel vectors of the two source pixels of the upper (lower) row.
template <typename F>
void forEachBilinear(const float* in, int c, MapSize is, MapSize os, ThreadPool* pool, F&& fn) {
  parallelRanges(pool, os.h, [&](int y0, int y1, int) {
    for (int oy = y0; oy < y1; ++oy) {
      const Lerp ly = lerpAt(oy, is.h, os.h);
      const float* row0 = in + static_cast<Index>(ly.i0) * is.w * c;
      const float* row1 = in + static_cast<Index>(ly.i1) * is.w * c;
      for (int ox = 0; ox < os.w; ++ox) {
        const Lerp lx = lerpAt(ox, is.w, os.w);
        fn(static_cast<Index>(oy) * os.w + ox, row0 + static_cast<Index>(lx.i0) * c, row0 + static_cast<Index>(lx.i1) * c,
           row1 + static_cast<Index>(lx.i0) * c, row1 + static_cast<Index>(lx.i1) * c, 1.f - ly.l1, ly.l1, 1.f - lx.l1, lx.l1);
      }
    }
  });
}
}  // namespace

void upsampleBilinear(const float* in, int c, MapSize is, float* out, MapSize os, ThreadPool* pool) {
  forEachBilinear(in, c, is, os, pool,
                  [&](Index q, const float* a, const float* b, const float* d, const float* e, float wy0, float wy1,
                      float wx0, float wx1) {
                    // PyTorch's order of the terms: h0lambda * (w0lambda * a + w1lambda * b) + h1lambda * (...).
                    MArr(out + q * c, c) = wy0 * (wx0 * CArr(a, c) + wx1 * CArr(b, c)) + wy1 * (wx0 * CArr(d, c) + wx1 * CArr(e, c));
                  });
}

void upsampleBilinearArgmax(const float* in, int c, MapSize is, std::uint8_t* labels, MapSize os, ThreadPool* pool) {
  if (c < 1 || c > 256) throw std::invalid_argument("upsampleBilinearArgmax: needs 1 to 256 channels");
  // Separable: per output row the two source rows are blended once (one vectorised pass over
  // in.w * c floats); then the output pixels between two source columns (a run: the same pair of
  // channel vectors a, b, ~8 pixels for the network's x8) are done a SIMD packet of pixels at a
  // time, each lane its own weights, the channels in order with a running maximum. Equal to
  // the 2-D formula up to float rounding (~1e-7), which only matters at ties.
  using namespace Eigen::internal;
  // Lanes of 8 floats (4 without AVX): a run is about 8 pixels.
  using LanePacket = find_best_packet<float, 8>::type;
  constexpr int kLanes = unpacket_traits<LanePacket>::size;
  const float sx = os.w > 1 ? static_cast<float>(is.w - 1) / static_cast<float>(os.w - 1) : 0.f;
  auto column0 = [&](int ox) { return std::min(static_cast<int>(sx * static_cast<float>(ox)), is.w - 1); };
  const Index row_floats = static_cast<Index>(is.w) * c;
  parallelRanges(pool, os.h, [&](int y0, int y1, int) {
    // The blended row lives on this thread's stack (64 KB: source rows up to 16,384 floats, e.g.
    // 1,489 px of 11 classes at 1/8 of the input width), so no call allocates; wider rows take a
    // heap buffer per range.
    constexpr Index kStackFloats = 16384;
    std::array<float, kStackFloats> stack_row;
    std::vector<float> heap_row;
    if (row_floats > kStackFloats) heap_row.resize(static_cast<std::size_t>(row_floats));
    float* const row = row_floats > kStackFloats ? heap_row.data() : stack_row.data();
    for (int oy = y0; oy < y1; ++oy) {
      const Lerp ly = lerpAt(oy, is.h, os.h);
      MArr(row, row_floats) = (1.f - ly.l1) * CArr(in + static_cast<Index>(ly.i0) * row_floats, row_floats) +
                              ly.l1 * CArr(in + static_cast<Index>(ly.i1) * row_floats, row_floats);
      std::uint8_t* out = labels + static_cast<std::size_t>(oy) * os.w;
      for (int s = 0; s < os.w;) {
        const int x0 = column0(s);
        // The run ends where sx * ox reaches x0 + 1: estimated, then corrected against column0()
        // itself (float rounding may put the estimate one pixel off).
        int e = os.w;
        if (x0 < is.w - 1 && sx > 0.f)
          e = std::clamp(static_cast<int>(std::ceil(static_cast<float>(x0 + 1) / sx)), s + 1, os.w);
        while (e > s + 1 && column0(e - 1) != x0) --e;
        while (e < os.w && column0(e) == x0) ++e;
        const float* a = row + static_cast<Index>(x0) * c;
        const float* b = row + static_cast<Index>(x0 < is.w - 1 ? x0 + 1 : x0) * c;
        for (int t0 = s; t0 < e; t0 += kLanes) {
          const LanePacket w1 = psub(pmul(pset1<LanePacket>(sx), plset<LanePacket>(static_cast<float>(t0))),
                                     pset1<LanePacket>(static_cast<float>(x0)));
          const LanePacket w0 = psub(pset1<LanePacket>(1.f), w1);
          LanePacket best = pmadd(w0, pset1<LanePacket>(a[0]), pmul(w1, pset1<LanePacket>(b[0])));
          LanePacket arg = pset1<LanePacket>(0.f);
          for (int ch = 1; ch < c; ++ch) {
            const LanePacket v = pmadd(w0, pset1<LanePacket>(a[ch]), pmul(w1, pset1<LanePacket>(b[ch])));
            const LanePacket greater = pcmp_lt(best, v);  // strict: the first maximum wins, as torch.argmax
            best = pselect(greater, v, best);
            arg = pselect(greater, pset1<LanePacket>(static_cast<float>(ch)), arg);
          }
          alignas(64) float lanes[kLanes];
          pstoreu(lanes, arg);
          const int n = std::min(kLanes, e - t0);
          for (int t = 0; t < n; ++t) out[t0 + t] = static_cast<std::uint8_t>(lanes[t]);
        }
        s = e;
      }
    }
  });
}

void adaptiveAvgPool(const float* in, int c, MapSize is, float* out, MapSize os) {
  for (int oy = 0; oy < os.h; ++oy) {
    const int ya = oy * is.h / os.h, yb = ((oy + 1) * is.h + os.h - 1) / os.h;
    for (int ox = 0; ox < os.w; ++ox) {
      const int xa = ox * is.w / os.w, xb = ((ox + 1) * is.w + os.w - 1) / os.w;
      MArr o(out + (static_cast<Index>(oy) * os.w + ox) * c, c);
      o.setZero();
      for (int y = ya; y < yb; ++y)
        for (int x = xa; x < xb; ++x) o += CArr(in + (static_cast<Index>(y) * is.w + x) * c, c);
      o /= static_cast<float>((yb - ya) * (xb - xa));
    }
  }
}

void concatChannels(const float* const* parts, const int* channels, int count, int pixels, float* out) {
  int total = 0;
  for (int k = 0; k < count; ++k) total += channels[k];
  for (int p = 0; p < pixels; ++p) {
    float* dst = out + static_cast<std::size_t>(p) * total;
    for (int k = 0; k < count; ++k) {
      std::memcpy(dst, parts[k] + static_cast<std::size_t>(p) * channels[k], sizeof(float) * channels[k]);
      dst += channels[k];
    }
  }
}

void normalizeRgb8(const std::uint8_t* rgb, int width, int height, std::size_t row_bytes, const float mean[3],
                   const float stdev[3], float* out) {
  float scale[3], shift[3];
  for (int c = 0; c < 3; ++c) {
    scale[c] = 1.f / (255.f * stdev[c]);
    shift[c] = -mean[c] / stdev[c];
  }
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = rgb + static_cast<std::size_t>(y) * row_bytes;
    float* dst = out + static_cast<std::size_t>(y) * width * 3;
    for (int i = 0; i < 3 * width; ++i) dst[i] = static_cast<float>(src[i]) * scale[i % 3] + shift[i % 3];
  }
}

}  // namespace trav_costmap::nn
