// The inference engine's layers, batched over many patches.
//
// Activation layout ("CPN", nn/layer.hpp): the activations of n patches with C channels on an H x W
// map are one column-major C x (H*W*n) float matrix; column (pos * n + j) holds the C channels of
// patch j at map position pos = y * W + x. A channel vector is contiguous (the GEMM's K dimension),
// and the n patches at one position are n adjacent columns, so one output position of a convolution
// is one GEMM over the whole batch. toCPN/fromCPN convert from/to PyTorch's NCHW.
//
// Conv2d and MaxPool2d are Layers (nn/layer.hpp; Shape::batch = n); Linear and Lstm are the
// per-frame and per-sequence parts of CostNet, used as matrices by its loader and LSTM step.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "trav_costmap/nn/layer.hpp"

namespace trav_costmap::nn {

/// NCHW (n patches) -> CPN. `dst` holds c*h*w*n floats.
void toCPN(const float* nchw, int n, int c, int h, int w, float* dst);
/// CPN -> NCHW.
void fromCPN(const float* cpn, int n, int c, int h, int w, float* nchw);

/// Folds eval-mode batch norm y = gamma (x - mean) / sqrt(var + eps) + beta into a convolution:
/// `weight` holds out_ch equal blocks (output channel o's weights are block o, PyTorch's OIHW), `bias`
/// out_ch values. Computed in double, so folding adds no rounding beyond the final cast to float.
/// @throw std::invalid_argument naming `what` on size mismatch or var + eps <= 0
void foldBatchNorm(const std::string& what, std::vector<float>& weight, std::vector<float>& bias, int out_ch,
                   const std::vector<float>& gamma, const std::vector<float>& beta, const std::vector<float>& mean,
                   const std::vector<float>& var, double eps);

/// 2-D convolution (square kernel, stride, zero padding, optional bias) with an optional batch norm
/// folded in at construction, specialised for one input size.
///
/// Why per output position: on the tiny maps of a 10 x 10 patch (5x5 ... 1x1) most kernel taps of
/// border positions see only zero padding. Each output position gets the list of its valid taps and
/// a weight matrix restricted to them (positions with the same tap set share it), and the input
/// columns of those taps are gathered into one K = taps * C_in block: out = W_taps * col, one GEMM
/// per position, no multiplications by padding. The result is the exact convolution.
class Conv2d : public Layer {
 public:
  /// @param weight  OIHW [out_ch, in_ch, kernel, kernel] (PyTorch layout)
  /// @param bias    out_ch values, or empty for none
  /// @param in_h, in_w  input map size [cells]
  /// @throw std::invalid_argument naming `name` when sizes are inconsistent or the output is empty
  Conv2d(std::string name, const std::vector<float>& weight, const std::vector<float>& bias, int in_ch, int out_ch,
         int kernel, int stride, int padding, int in_h, int in_w);

  /// Folds eval-mode batch norm y = gamma (x - mean) / sqrt(var + eps) + beta into weight and bias.
  /// @throw std::invalid_argument naming the layer on size mismatch or var + eps <= 0
  void foldBatchNorm(const std::vector<float>& gamma, const std::vector<float>& beta, const std::vector<float>& mean,
                     const std::vector<float>& var, double eps);

  /// Makes forward() read its input patch-major ("PHWC": patch j's map at in + j*in_h*in_w*in_ch,
  /// channels innermost) instead of CPN. For the first convolution: a kernel row's valid taps are then
  /// one contiguous run per patch, gathered with one copy instead of one per tap.
  void setPatchMajorInput(bool on) { patch_major_ = on; }

  // Layer: in = in_ch x (in_h x in_w) x n patches (CPN, or patch-major, see above); scratch
  // colFloats(n) in ctx.scratch; takes a residual (CPN out_ch x (out_h*out_w*n)).
  Shape outShape(const Shape& in) const override;
  std::size_t scratchFloats(const Shape& in, int workers) const override;
  double macs(const Shape& in) const override { return macsPerPatch() * in.batch; }
  bool takesResidual() const override { return true; }
  /// out = activation(conv(in) + bias [+ residual]); `out` must not alias `in`, the scratch or the
  /// residual. Runs on the caller's thread (ctx.pool is not used: CostNet runs one chunk of patches
  /// per thread).
  void forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const override;

  int inChannels() const { return in_ch_; }
  int outChannels() const { return out_ch_; }
  int outH() const { return out_h_; }
  int outW() const { return out_w_; }
  std::size_t colFloats(int n) const { return max_taps_ * static_cast<std::size_t>(in_ch_) * static_cast<std::size_t>(n); }
  /// Multiply-adds per patch actually performed (valid taps only).
  double macsPerPatch() const;

 private:
  struct Position {
    int out_pos = 0;
    int weight_index = 0;       ///< into weights_
    std::vector<int> in_pos;    ///< input position of each valid tap, in the weight's tap order
    std::vector<std::pair<int, int>> runs;  ///< (first input position, taps) of consecutive taps
  };
  void buildTaps();
  int in_ch_, out_ch_, kernel_, stride_, padding_, in_h_, in_w_, out_h_, out_w_;
  std::vector<float> weight_oihw_;  ///< the (folded) full kernel, kept to rebuild the tap matrices
  Eigen::VectorXf bias_;
  std::vector<Eigen::MatrixXf> weights_;  ///< per distinct tap set: out_ch x (taps * in_ch)
  std::vector<std::vector<int>> tap_sets_;
  std::vector<Position> positions_;
  std::size_t max_taps_ = 1;
  bool patch_major_ = false;
};

/// Max pooling (square window, stride, padding that never wins: PyTorch's -inf padding).
class MaxPool2d : public Layer {
 public:
  /// @throw std::invalid_argument when the window does not fit
  MaxPool2d(int channels, int kernel, int stride, int padding, int in_h, int in_w);
  int outH() const { return out_h_; }
  int outW() const { return out_w_; }

  // Layer: in = channels x (in_h x in_w) x n patches; no activation (the maximum of ReLU outputs).
  Shape outShape(const Shape& in) const override;
  double macs(const Shape&) const override { return 0; }
  void forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const override;

 private:
  int c_, kernel_, stride_, padding_, in_h_, in_w_, out_h_, out_w_;
};

/// Mean over the map positions (adaptive average pooling to 1 x 1): CPN c x (hw*n) -> c x n.
void globalAveragePool(const float* in, int n, int c, int hw, float* out);

/// y = W x + b; W [out, in] row-major as PyTorch stores it.
class Linear {
 public:
  Linear() = default;
  /// @throw std::invalid_argument naming `name` on size mismatch
  Linear(const std::string& name, const std::vector<float>& weight, const std::vector<float>& bias, int in, int out);
  int in() const { return static_cast<int>(w_.cols()); }
  int out() const { return static_cast<int>(w_.rows()); }
  const Eigen::MatrixXf& weight() const { return w_; }
  const Eigen::VectorXf& bias() const { return b_; }

 private:
  Eigen::MatrixXf w_;
  Eigen::VectorXf b_;
};

/// One-layer LSTM with PyTorch's parameters: weight_ih [4H, I], weight_hh [4H, H], bias_ih, bias_hh
/// [4H], gate rows in PyTorch's order
///
///     rows [0, H) input gate i | [H, 2H) forget gate f | [2H, 3H) cell g | [3H, 4H) output gate o
///     i, f, o = sigmoid(.), g = tanh(.);  c' = f * c + i * g;  h' = o * tanh(c')
///
/// The two biases are summed at load. The input projection W_ih x is the caller's (CostNet splits it
/// into a per-patch and a per-frame part); step() adds the recurrent part. State contract: h = c = 0
/// before the first step of every sequence (step with `first` = true skips W_hh h, which is 0).
class Lstm {
 public:
  Lstm() = default;
  /// @throw std::invalid_argument naming `name` on size mismatch
  Lstm(const std::string& name, const std::vector<float>& w_ih, const std::vector<float>& w_hh,
       const std::vector<float>& b_ih, const std::vector<float>& b_hh, int input, int hidden);
  int hidden() const { return hidden_; }
  int input() const { return input_; }
  const Eigen::MatrixXf& weightIh() const { return w_ih_; }
  const Eigen::VectorXf& bias() const { return b_; }
  /// One step for n sequences: `gates` (4H x n) holds W_ih x + b on entry and is overwritten;
  /// h, c (H x n) are the state, updated in place.
  void step(Eigen::Ref<Eigen::MatrixXf> gates, Eigen::Ref<Eigen::MatrixXf> h, Eigen::Ref<Eigen::MatrixXf> c,
            bool first) const;

 private:
  int input_ = 0, hidden_ = 0;
  Eigen::MatrixXf w_ih_, w_hh_;
  Eigen::VectorXf b_;
};

}  // namespace trav_costmap::nn
