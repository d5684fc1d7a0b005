// The one idea of a layer in the inference engine, shared by both families of layers:
//
//   * the batched layers of layers.hpp (Conv2d, MaxPool2d), which run many small patches at once
//     (CostNet's trunk; the batch is the GEMM's N dimension), and
//   * the image layers of image_layers.hpp (PointwiseConv, DepthwiseConv, DenseConv), which run one
//     full-resolution image with its rows split over a ThreadPool (Fast-SCNN).
//
// Both read and write activations in one layout ("CPN"): `channels` x (h * w * batch) column-major
// floats, column (y * w + x) * batch + j holding the channels of patch j at map position (x, y). An
// image is the case batch = 1 ("HWC"). A Layer says which output shape an input shape gives, how
// much scratch its forward() needs and how many multiply-adds it does, and computes
//
//     out = activation(layer(in) [+ residual])
//
// with the activation fixed when the network is built. forward() allocates nothing.
//
// Layer::forward() is the one way to run a layer: no layer has a second, typed forward of its own.
// What a hot path needs besides the input (im2col scratch, a thread pool, a residual) comes in
// LayerContext, sized beforehand through scratchFloats(), so the interface costs one virtual call
// per layer and call (a whole batch of patches or a whole image), nothing per position or pixel.
//
// The families differ in how they are specialised, not in this interface: a batched Conv2d is built
// for one map size (its per-position tap lists depend on it), an image layer takes any map size.
// Layers with several inputs (concatenation, resizing to another map's size, pyramid pooling) are
// free functions in image_layers.hpp: they do not map one input to one output.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace trav_costmap::nn {

class ThreadPool;

/// Size of a feature map [cells or pixels].
struct MapSize {
  int h = 0, w = 0;
  int pixels() const { return h * w; }
  bool operator==(const MapSize& o) const { return h == o.h && w == o.w; }
};

/// Shape of activations in the CPN layout: channels x (h * w * batch) floats.
struct Shape {
  int channels = 0;
  MapSize map;
  int batch = 1;  ///< patches (batched layers) or 1 (an image)
  std::size_t floats() const {
    return static_cast<std::size_t>(channels) * static_cast<std::size_t>(map.pixels()) * static_cast<std::size_t>(batch);
  }
  /// Columns of the C x columns matrix: h * w * batch.
  int columns() const { return map.pixels() * batch; }
};

/// What forward() gets besides its input and output.
struct LayerContext {
  float* scratch = nullptr;         ///< scratchFloats(in, workers) floats (layers that need it)
  ThreadPool* pool = nullptr;       ///< image layers split their rows over it; nullptr: this thread only
  const float* residual = nullptr;  ///< output-shaped values added before the activation, or nullptr
};

enum class Activation { None, Relu };

class Layer {
 public:
  virtual ~Layer() = default;

  /// The layer's name in error messages (its tensors' prefix in the weights file).
  const std::string& name() const { return name_; }
  Activation activation() const { return activation_; }
  /// The activation forward() applies (set when the network is built).
  void setActivation(Activation a) { activation_ = a; }

  /// Output shape for an input of shape `in`. @throw std::invalid_argument naming the layer when it
  /// cannot take `in` (channels, map size or batch)
  virtual Shape outShape(const Shape& in) const = 0;
  /// Scratch floats forward() needs for `in` when run with `workers` threads.
  virtual std::size_t scratchFloats(const Shape& in, int workers) const {
    (void)in;
    (void)workers;
    return 0;
  }
  /// Multiply-adds of one forward() on `in` (work the layer skips, such as padding taps, not counted).
  virtual double macs(const Shape& in) const = 0;
  /// Whether forward() adds LayerContext::residual (the others refuse one at build time).
  virtual bool takesResidual() const { return false; }
  /// out = activation(layer(in) [+ residual]). `in` must have a shape outShape() accepts (checked
  /// when the network is built, not here); `out` holds outShape(in).floats() and aliases nothing
  /// (PointwiseConv alone may write over its residual).
  virtual void forward(const float* in, const Shape& in_shape, float* out, const LayerContext& ctx) const = 0;

 protected:
  Layer() = default;
  explicit Layer(std::string name) : name_(std::move(name)) {}
  bool relu() const { return activation_ == Activation::Relu; }

  std::string name_;

 private:
  Activation activation_ = Activation::None;
};

}  // namespace trav_costmap::nn
