// FastScnn: the Fast-SCNN semantic segmentation network (training/trav_costmap/fastscnn.py) run by
// the Eigen engine on one RGB image, built from a weights file written by that module's export().
// The file's __metadata__["config"] is the one source of the hyper-parameters; nothing here has
// defaults of its own. OpenCV-free: trav_costmap/seg/segmenter.hpp wraps it for cv::Mat.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "trav_costmap/nn/layer.hpp"
#include "trav_costmap/nn/safetensors.hpp"
#include "trav_costmap/nn/tensor_spec.hpp"

namespace trav_costmap::nn {

/// The network's hyper-parameters, as stored in the weights file (keys of the same name; see
/// training/trav_costmap/fastscnn.py for their meaning).
struct FastScnnConfig {
  int num_classes = 0;                  ///< output classes (the semantic table's ids)
  std::vector<int> downsample_channels; ///< learning to downsample: conv, DSConv, DSConv
  std::vector<int> block_channels;      ///< bottleneck groups' output channels
  std::vector<int> block_repeats;       ///< bottlenecks per group
  std::vector<int> block_strides;       ///< stride of each group's first bottleneck (1 or 2)
  int expansion = 0;                    ///< bottleneck expansion factor t
  std::vector<int> pyramid_bins;        ///< pyramid pooling output sizes (b x b)
  int fusion_channels = 0;              ///< pyramid pooling output, feature fusion, classifier
  std::vector<float> input_mean, input_std;  ///< RGB in [0, 1]: x' = (x - mean) / std
  double bn_eps = 0;                    ///< batch-norm epsilon

  /// Parses the config JSON; every key is required, unknown keys are refused.
  /// @throw WeightsError naming `origin` and the key
  static FastScnnConfig fromJson(const std::string& json, const std::string& origin);
  std::string toJson() const;
};

class FastScnn {
 public:
  /// __metadata__ "architecture" and "format_version" of the files this build reads.
  static constexpr const char* kArchitecture = "trav_costmap.FastSCNN";
  static constexpr int kFormatVersion = 1;

  /// Builds the network from a validated weights file (architecture "trav_costmap.FastSCNN"). Every
  /// tensor's presence and shape is checked against the config; unknown tensors are refused.
  /// @param threads  worker threads of run() (>= 1; the caller's thread is one of them)
  /// @throw WeightsError naming the file and tensor; std::invalid_argument for threads < 1
  explicit FastScnn(const SafetensorsFile& weights, int threads = 1);
  static FastScnn fromFile(const std::string& path, int threads = 1);
  FastScnn(FastScnn&&) noexcept;
  FastScnn& operator=(FastScnn&&) noexcept;
  ~FastScnn();

  const FastScnnConfig& config() const;
  int threads() const;
  /// @throw std::invalid_argument for threads < 1
  void setThreads(int threads);

  /// Smallest accepted image side [px] (the network divides by 32; smaller maps make no sense).
  static constexpr int kMinSide = 32;
  /// Largest accepted image side [px] (bounds the buffers a bad caller can request).
  static constexpr int kMaxSide = 8192;

  /// Class id of every pixel (argmax of the logits upsampled to the input size), row-major
  /// width*height bytes. `rgb`: 8-bit interleaved R, G, B; rows of `row_bytes` bytes (>= 3*width).
  /// The buffers are planned for the image size on the first call and again when it changes (then it
  /// allocates); calls with the same size are allocation-free. Not re-entrant.
  /// @throw std::invalid_argument for a null pointer, a side outside [kMinSide, kMaxSide] or
  ///        row_bytes < 3*width
  void labels(const std::uint8_t* rgb, int width, int height, std::size_t row_bytes, std::uint8_t* labels);

  /// Logits at the input resolution, NCHW (num_classes x height x width floats), as PyTorch's
  /// forward(). @throw as labels()
  std::vector<float> logits(const std::uint8_t* rgb, int width, int height, std::size_t row_bytes);

  /// For tests: the intermediate outputs of the last labels()/logits() call, NCHW, in the order of
  /// stageNames() (PyTorch's FastSCNN.features()).
  std::vector<std::vector<float>> stages() const;
  static std::vector<std::string> stageNames();

  /// Multiply-adds x 2 of one image of this size [FLOP] (the convolutions; resizing not counted).
  double flops(int width, int height) const;

  /// The tensors a weights file for `config` holds, in the order the loader reads them (tests and
  /// tools make random weights files from it: nn/testing/random_weights.hpp).
  /// @throw WeightsError when the config is invalid
  static std::vector<TensorSpec> tensorSpecs(const FastScnnConfig& config);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trav_costmap::nn
