// CostNet: the traversability network (launch_docs/method.md §7) run by the Eigen engine, built from a weights
// file written by training/trav_costmap/export.py. The file's __metadata__["config"] is the one source
// of the hyper-parameters; nothing here has defaults of its own.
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
/// training/trav_costmap/config.py for their meaning and defaults).
struct CostNetConfig {
  int in_channels = 0;                ///< patch channels
  int patch_size = 0;                 ///< patch side [cells]
  int trunk_width = 0;                ///< first ResNet18 stage's channels (features = 8x)
  int fourier_m = 0;                  ///< Fourier frequencies per velocity component
  double fourier_sigma = 0;           ///< std of the frequencies (informative; they are in the file)
  double velocity_scale[2] = {0, 0};  ///< v [m/s] and omega [rad/s] are divided by these
  bool use_omega = true;              ///< false: Fourier features of v only (ablation)
  std::vector<int> mlp_widths;        ///< velocity MLP widths (Linear + ReLU each)
  bool use_lstm = true;               ///< false: head on the last step's features (ablation)
  int lstm_hidden = 0;                ///< LSTM hidden size
  int seq_len = 0;                    ///< trained sequence length T
  std::vector<float> input_mean, input_std;  ///< per channel: x' = (x - mean) / std
  double bn_eps = 0;                  ///< batch-norm epsilon

  int featureDim() const { return 8 * trunk_width; }
  int fourierDim() const { return (use_omega ? 4 : 2) * fourier_m; }
  int velocityDim() const { return mlp_widths.empty() ? fourierDim() : mlp_widths.back(); }
  /// Floats of one patch: in_channels * patch_size^2.
  std::size_t patchFloats() const { return static_cast<std::size_t>(in_channels) * patch_size * patch_size; }

  /// Parses the config JSON; every key is required, unknown keys are refused.
  /// @throw WeightsError naming `origin` and the key
  static CostNetConfig fromJson(const std::string& json, const std::string& origin);
  std::string toJson() const;
};

/// Robot velocity of the frame.
struct Velocity {
  double v = 0;      ///< speed ||(v_x, v_y)|| [m/s]
  double omega = 0;  ///< yaw rate [rad/s]
};

/// A batch of patches, PyTorch NCHW: count x channels x height x width floats, row-major, in raw
/// feature units (colour [0, 1], slope [deg], flatness [m], height difference [m], mask {0, 1});
/// the network normalises them. Unknown cells: features 0 and mask 0. Values must be finite.
struct PatchBatch {
  const float* data = nullptr;
  std::size_t count = 0;
  int channels = 0, height = 0, width = 0;
};

/// count x length indices into a PatchBatch, row-major: row k is output k's sequence, oldest step
/// first; its last index is the patch whose traversability is predicted. Without the LSTM only the
/// last index is used (all are still range-checked).
struct SequenceBatch {
  const std::int32_t* indices = nullptr;
  std::size_t count = 0;
  int length = 0;  ///< steps per sequence, >= 1 (the trained T is config().seq_len)
};

class CostNet {
 public:
  /// __metadata__ "architecture" and "format_version" of the files this build reads.
  static constexpr const char* kArchitecture = "trav_costmap.CostNet";
  static constexpr int kFormatVersion = 1;

  /// Builds the network from a validated weights file. Every tensor's presence and shape is
  /// checked against the file's config; unknown tensors are refused (another architecture).
  /// @param threads  worker threads of predict() (>= 1; the caller's thread is one of them)
  /// @throw WeightsError naming the file and tensor; std::invalid_argument for threads < 1
  explicit CostNet(const SafetensorsFile& weights, int threads = 1);
  /// Loads `path`, see above.
  static CostNet fromFile(const std::string& path, int threads = 1);
  CostNet(CostNet&&) noexcept;
  CostNet& operator=(CostNet&&) noexcept;
  ~CostNet();

  const CostNetConfig& config() const;
  /// The file's __metadata__["calibration"] (JSON written by training/calibrate.py), "" without one.
  /// predict() does not apply it: it gives the network's own output (costmap/output_calibration.hpp).
  const std::string& outputCalibration() const;
  /// Where the weights came from (the file's path), for messages.
  const std::string& origin() const;
  int threads() const;
  /// @throw std::invalid_argument for threads < 1
  void setThreads(int threads);

  /// Traversability in [0, 1] of each sequence's last patch, for one frame's velocity.
  /// CNN features are computed once per patch and shared by all sequences that use the patch; the
  /// velocity MLP and its part of the LSTM input projection once per call.
  /// Allocation-free once buffers for the batch size exist (see reserve()); not re-entrant (one
  /// call at a time per CostNet).
  /// @param traversability  sequences.count floats
  /// @throw std::invalid_argument on a patch shape other than the config's, non-finite patch values
  ///        or velocity (the message names patch, channel and cell), sequence length < 1, or an
  ///        index outside the batch (names output and step). No output is written then.
  void predict(const PatchBatch& patches, Velocity velocity, const SequenceBatch& sequences, float* traversability);
  /// Convenience: patches as count * patchFloats() floats, sequences as count * seq_len indices.
  std::vector<float> predict(const std::vector<float>& patches, Velocity velocity,
                             const std::vector<std::int32_t>& sequences, int seq_len);

  /// Grows the per-patch buffers for `patches` patches (optional: predict() grows them on first
  /// use). `outputs` is accepted for symmetry; the sequence scratch is per task and already sized.
  void reserve(std::size_t patches, std::size_t outputs);

  /// CNN features of each patch: count x featureDim() floats, row-major. @throw as predict()
  std::vector<float> patchFeatures(const PatchBatch& patches);
  /// For tests: the trunk's intermediate outputs, NCHW: stem (conv1+bn1+relu), maxpool, layer1..4.
  std::vector<std::vector<float>> trunkStages(const PatchBatch& patches);
  /// Fourier features lambda(v, omega) (fourierDim() values, computed in double).
  std::vector<float> fourierFeatures(Velocity velocity) const;
  /// Output of the velocity MLP (velocityDim() values).
  std::vector<float> velocityFeatures(Velocity velocity) const;

  /// The tensors a weights file for `config` holds, in the order the loader reads them (tests and
  /// tools make random weights files from it: nn/testing/random_weights.hpp).
  /// @throw WeightsError when the config is invalid
  static std::vector<TensorSpec> tensorSpecs(const CostNetConfig& config);

  /// Useful floating-point operations of one predict() call (multiply-adds on valid kernel taps
  /// count 2; padding taps the engine skips are not counted) [FLOP].
  double flops(std::size_t patches, std::size_t outputs, int seq_len) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trav_costmap::nn
