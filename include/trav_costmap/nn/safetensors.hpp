// Reader and writer of safetensors files, the weights format shared with training/ (PyTorch).
//
// File layout: 8-byte little-endian header length N, N bytes of JSON mapping tensor name ->
// {"dtype", "shape", "data_offsets": [begin, end)} (offsets relative to the data section that follows
// the header) plus "__metadata__" (string -> string), then the raw little-endian tensor bytes.
// The reader validates all of it before anything is used (see SafetensorsFile::fromBytes).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace trav_costmap::nn {

/// Every malformed file, unknown dtype, missing or mismatching tensor: the message names the file
/// and, where there is one, the tensor.
class WeightsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class DType { F64, F32, F16, BF16, I64, I32, U8 };

/// Size of one element [bytes].
std::size_t dtypeSize(DType t);
/// "F32", ...
const char* dtypeName(DType t);

struct TensorInfo {
  std::string name;
  DType dtype = DType::F32;
  std::vector<std::int64_t> shape;
  std::size_t begin = 0;  ///< offset of the first byte in the data section [bytes]
  std::size_t end = 0;    ///< one past the last byte [bytes]
  std::size_t numel() const;
};

/// Largest header accepted [bytes] (the safetensors reference implementation uses the same bound).
constexpr std::size_t kMaxHeaderBytes = 100u * 1024u * 1024u;

/// A validated safetensors file held in memory.
class SafetensorsFile {
 public:
  /// Reads and validates `path`. @throw WeightsError naming the file (and tensor) on any defect.
  static SafetensorsFile load(const std::string& path);
  /// Validates a file image; `origin` names it in error messages. @throw WeightsError
  static SafetensorsFile fromBytes(std::vector<std::uint8_t> bytes, const std::string& origin);

  const std::string& origin() const { return origin_; }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  /// Metadata value. @throw WeightsError naming the file and key when absent.
  const std::string& metadata(const std::string& key) const;
  bool has(const std::string& name) const { return tensors_.count(name) > 0; }
  /// @throw WeightsError naming the file and tensor when absent.
  const TensorInfo& info(const std::string& name) const;
  std::vector<std::string> names() const;

  /// Tensor converted to float (from F64/F32/F16/BF16). @throw WeightsError for integer dtypes
  /// or when `expected_shape` is given and differs (the message shows both shapes).
  std::vector<float> floats(const std::string& name, const std::vector<std::int64_t>& expected_shape = {}) const;
  /// Tensor converted to double (from any float dtype).
  std::vector<double> doubles(const std::string& name) const;
  /// Tensor converted to int64 (from I64/I32/U8). @throw WeightsError for float dtypes.
  std::vector<std::int64_t> ints(const std::string& name) const;

 private:
  SafetensorsFile() = default;
  const std::uint8_t* data(const TensorInfo& t) const { return bytes_.data() + data_start_ + t.begin; }
  std::string origin_;
  std::vector<std::uint8_t> bytes_;
  std::size_t data_start_ = 0;
  std::map<std::string, TensorInfo> tensors_;
  std::map<std::string, std::string> metadata_;
};

/// A tensor to write: float32 or int32 data with its shape.
struct TensorToWrite {
  std::string name;
  std::vector<std::int64_t> shape;
  std::vector<float> f32;         ///< used when dtype is F32 or F16 (F16: rounded to nearest even)
  std::vector<std::int32_t> i32;  ///< used when dtype is I32
  DType dtype = DType::F32;
};

/// Serialises tensors (in the given order) and metadata to a safetensors image.
/// @throw WeightsError when a tensor's data size does not match its shape.
std::vector<std::uint8_t> writeSafetensors(const std::vector<TensorToWrite>& tensors,
                                           const std::map<std::string, std::string>& metadata);
/// Writes the image to `path`. @throw WeightsError naming the path when it cannot be written.
void saveSafetensors(const std::string& path, const std::vector<TensorToWrite>& tensors,
                     const std::map<std::string, std::string>& metadata);

/// IEEE half <-> float (round to nearest even; inf/NaN/subnormals kept).
float halfToFloat(std::uint16_t h);
std::uint16_t floatToHalf(float f);

}  // namespace trav_costmap::nn
