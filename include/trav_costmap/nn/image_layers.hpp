// The inference engine's layers for one full-resolution image (Fast-SCNN, nn/fast_scnn.hpp).
//
// Layout ("HWC"): an image's activations with C channels on an H x W map are one column-major
// C x (H*W) float matrix; column y * W + x holds the C channels of pixel (x, y). It is the CPN layout
// of nn/layer.hpp with one patch (Shape::batch = 1), so a 1x1 convolution is one GEMM (W [C_out x
// C_in] times the image), and a depthwise convolution runs over contiguous channel vectors (SIMD
// over channels). Rows of
// the output are split over a ThreadPool (nullptr: the caller's thread only); every layer gives the
// same result for any number of threads.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "trav_costmap/nn/layer.hpp"

namespace trav_costmap::nn {

/// Output size of a k x k convolution with padding k / 2 and `stride` (PyTorch's formula).
MapSize convOutSize(MapSize in, int kernel, int stride);

/// What the image convolutions share: a weight matrix whose rows are the output channels, a bias,
/// and batch-norm folding. They are Layers (nn/layer.hpp) over one image (Shape::batch = 1) of any
/// size, run through Layer::forward(); the rows of the output are split over ctx.pool.
class ImageConv : public Layer {
 public:
  /// See foldBatchNorm() in layers.hpp. @throw std::invalid_argument naming the layer
  void foldBatchNorm(const std::vector<float>& gamma, const std::vector<float>& beta, const std::vector<float>& mean,
                     const std::vector<float>& var, double eps);

 protected:
  ImageConv() = default;
  /// @param kind  "PointwiseConv", ...; @param cols  weights per output channel
  /// @throw std::invalid_argument naming the layer when weight/bias sizes differ from out_ch x cols
  ImageConv(const char* kind, std::string name, const std::vector<float>& weight, const std::vector<float>& bias,
            int out_ch, int cols);
  /// The output shape of a `kernel` x `kernel` convolution with `stride` (padding kernel / 2) and
  /// `out_ch` channels; @throw std::invalid_argument naming the layer when `in` has other than
  /// `in_ch` channels, an empty map, or batch > 1
  Shape imageOutShape(const Shape& in, int in_ch, int out_ch, int kernel, int stride) const;
  /// Copies w_ and b_ into the panels of gemm() (the layers that multiply by w_ call it after
  /// every change of w_; foldBatchNorm() repacks when panels exist).
  void packPanels();
  /// out = w_ x + b [+ residual], then ReLU if `relu`, for `pixels` columns of x (each `w_.cols()`
  /// floats, contiguous); out and residual: out_ch floats per pixel; out may alias residual, not x.
  /// Register-blocked (tiles of 2 SIMD packets of output channels times a few pixels), with the
  /// bias, residual and ReLU applied before the one store of each output.
  void gemm(const float* x, Eigen::Index pixels, float* out, const float* residual, bool relu) const;
  /// The same product, without a residual, with pixel p's inputs at x + p * stride in runs of
  /// `run` contiguous floats, run j at offset j * run_stride (a convolution's window read where it
  /// lies: one run per kernel row).
  void gemmWindows(const float* x, Eigen::Index stride, Eigen::Index run, Eigen::Index run_stride, Eigen::Index pixels,
                   float* out, bool relu) const;
  Eigen::MatrixXf w_;  ///< out_ch x cols
  Eigen::VectorXf b_;
  std::vector<float> panel_;     ///< w_ by tiles of output channels (see packPanels())
  std::vector<float> bias_pad_;  ///< b_ zero-padded to whole packets
};

/// 1x1 convolution (pointwise), stride 1, with an optional folded batch norm.
class PointwiseConv : public ImageConv {
 public:
  PointwiseConv() = default;
  /// @param weight  [out_ch, in_ch, 1, 1] (PyTorch layout); @param bias  out_ch values or empty
  /// @throw std::invalid_argument naming `name` on size mismatch
  PointwiseConv(std::string name, const std::vector<float>& weight, const std::vector<float>& bias, int in_ch,
                int out_ch);
  int inChannels() const { return static_cast<int>(w_.cols()); }
  int outChannels() const { return static_cast<int>(w_.rows()); }

  // Layer (per column, so any map size and batch); takes a residual.
  Shape outShape(const Shape& in) const override;
  double macs(const Shape& in) const override { return static_cast<double>(w_.size()) * in.columns(); }
  bool takesResidual() const override { return true; }
  /// out = activation(W in + b [+ residual]); in: in_ch x columns, out/residual: out_ch x columns.
  /// `out` must not alias `in`; unlike other layers it may alias ctx.residual (adds in place).
  void forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const override;
};

/// Depthwise k x k convolution (groups = channels), padding k / 2, stride 1 or 2, folded batch norm.
class DepthwiseConv : public ImageConv {
 public:
  DepthwiseConv() = default;
  /// @param weight  [channels, 1, k, k]; @throw std::invalid_argument naming `name`
  DepthwiseConv(std::string name, const std::vector<float>& weight, const std::vector<float>& bias, int channels,
                int kernel, int stride);
  MapSize outSize(MapSize in) const { return convOutSize(in, kernel_, stride_); }
  int channels() const { return static_cast<int>(w_.rows()); }

  // Layer
  Shape outShape(const Shape& in) const override;
  double macs(const Shape& in) const override { return static_cast<double>(w_.size()) * outSize(in.map).pixels(); }
  /// in: channels x in.pixels(); out: channels x outSize(in).pixels(); out must not alias in.
  void forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const override;

 private:
  int kernel_ = 3, stride_ = 1;  ///< w_: channels x (k*k), column ky * k + kx
};

/// Full k x k convolution, padding k / 2, any stride, folded batch norm: the image's first layer.
/// Per output row the k x k x C_in taps are gathered (im2col) into per-worker scratch, then one GEMM.
class DenseConv : public ImageConv {
 public:
  DenseConv() = default;
  /// @param weight  [out_ch, in_ch, k, k]; @throw std::invalid_argument naming `name`
  DenseConv(std::string name, const std::vector<float>& weight, const std::vector<float>& bias, int in_ch, int out_ch,
            int kernel, int stride);
  MapSize outSize(MapSize in) const { return convOutSize(in, kernel_, stride_); }
  /// Scratch floats per worker for an input of `in` (see forward()).
  std::size_t colFloats(MapSize in) const;
  int inChannels() const { return in_ch_; }
  int outChannels() const { return static_cast<int>(w_.rows()); }

  // Layer: scratch workers x colFloats(in)
  Shape outShape(const Shape& in) const override;
  std::size_t scratchFloats(const Shape& in, int workers) const override {
    return static_cast<std::size_t>(workers) * colFloats(in.map);
  }
  double macs(const Shape& in) const override { return static_cast<double>(w_.size()) * outSize(in.map).pixels(); }
  /// in: in_ch x in.pixels(); out: out_ch x outSize(in).pixels(); ctx.scratch: scratchFloats(in,
  /// workers) floats for a pool of `workers` threads.
  void forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const override;

 private:
  int in_ch_ = 0, kernel_ = 3, stride_ = 1;  ///< w_: out_ch x (k*k*in_ch), column (ky * k + kx) * in_ch + c
};

/// Bilinear resize with align_corners = true (PyTorch F.interpolate(..., mode="bilinear",
/// align_corners=True)): source coordinate = destination * (in - 1) / (out - 1).
/// in: c x in.pixels(), out: c x out.pixels(); out must not alias in.
void upsampleBilinear(const float* in, int c, MapSize in_size, float* out, MapSize out_size, ThreadPool* pool);

/// The same resize fused with an argmax over the c channels: `labels` gets, per output pixel
/// (row-major), the index of the largest interpolated value (the first one on ties, as torch.argmax).
/// @throw std::invalid_argument for c outside [1, 256]
void upsampleBilinearArgmax(const float* in, int c, MapSize in_size, std::uint8_t* labels, MapSize out_size,
                            ThreadPool* pool);

/// Adaptive average pooling (PyTorch's bins: [floor(i*in/out), ceil((i+1)*in/out))); the output may
/// be larger than the input. in: c x in.pixels(), out: c x out.pixels().
void adaptiveAvgPool(const float* in, int c, MapSize in_size, float* out, MapSize out_size);

/// Channel concatenation (torch.cat(dim=1)): part k has channels[k] rows; out has their sum.
void concatChannels(const float* const* parts, const int* channels, int count, int pixels, float* out);

/// Fills out[i] = (rgb[3i + c] / 255 - mean[c]) / std[c]: 8-bit interleaved RGB, rows of
/// `row_bytes` bytes, to a 3 x (width*height) HWC float map.
void normalizeRgb8(const std::uint8_t* rgb, int width, int height, std::size_t row_bytes, const float mean[3],
                   const float stdev[3], float* out);

}  // namespace trav_costmap::nn
