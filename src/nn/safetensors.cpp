// safetensors reader/writer: everything in the header is checked before a byte of tensor data is
// read, so a truncated, corrupted or foreign file raises WeightsError and never reads out of bounds.
#include "trav_costmap/nn/safetensors.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

namespace trav_costmap::nn {
namespace {

using json = nlohmann::json;

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw WeightsError(origin + ": " + what);
}

bool parseDType(const std::string& s, DType& t) {
  static const std::pair<const char*, DType> kTable[] = {
      {"F64", DType::F64}, {"F32", DType::F32}, {"F16", DType::F16}, {"BF16", DType::BF16},
      {"I64", DType::I64}, {"I32", DType::I32}, {"U8", DType::U8}};
  for (const auto& [name, d] : kTable) {
    if (s == name) {
      t = d;
      return true;
    }
  }
  return false;
}

std::string shapeString(const std::vector<std::int64_t>& s) {
  std::string r = "[";
  for (std::size_t i = 0; i < s.size(); ++i) r += (i ? ", " : "") + std::to_string(s[i]);
  return r + "]";
}

template <typename T>
T loadLE(const std::uint8_t* p) {
  // The format is little-endian; so is every machine this builds for (x86-64, aarch64).
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace

std::size_t dtypeSize(DType t) {
  switch (t) {
    case DType::F64: case DType::I64: return 8;
    case DType::F32: case DType::I32: return 4;
    case DType::F16: case DType::BF16: return 2;
    case DType::U8: return 1;
  }
  return 0;
}

const char* dtypeName(DType t) {
  switch (t) {
    case DType::F64: return "F64";
    case DType::F32: return "F32";
    case DType::F16: return "F16";
    case DType::BF16: return "BF16";
    case DType::I64: return "I64";
    case DType::I32: return "I32";
    case DType::U8: return "U8";
  }
  return "?";
}

std::size_t TensorInfo::numel() const {
  std::size_t n = 1;
  for (auto d : shape) n *= static_cast<std::size_t>(d);
  return n;
}

float halfToFloat(std::uint16_t h) {
  const std::uint32_t sign = (h & 0x8000u) << 16;
  std::uint32_t exp = (h >> 10) & 0x1Fu;
  std::uint32_t mant = h & 0x3FFu;
  std::uint32_t bits;
  if (exp == 0x1F) {
    bits = sign | 0x7F800000u | (mant << 13);
  } else if (exp == 0) {
    if (mant == 0) {
      bits = sign;
    } else {  // subnormal: normalise
      int e = -1;
      do {
        ++e;
        mant <<= 1;
      } while ((mant & 0x400u) == 0);
      bits = sign | (static_cast<std::uint32_t>(127 - 15 - e) << 23) | ((mant & 0x3FFu) << 13);
    }
  } else {
    bits = sign | ((exp + 127 - 15) << 23) | (mant << 13);
  }
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

std::uint16_t floatToHalf(float f) {
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  const std::uint16_t sign = static_cast<std::uint16_t>((x >> 16) & 0x8000u);
  const std::uint32_t absx = x & 0x7FFFFFFFu;
  if (absx >= 0x7F800000u) return sign | 0x7C00u | (absx > 0x7F800000u ? 0x200u : 0u);
  if (absx >= 0x477FF000u) return sign | 0x7C00u;  // rounds to >= 65520: inf
  if (absx < 0x38800000u) {                        // below the smallest normal half: subnormal
    if (absx < 0x33000000u) return sign;           // < 2^-25 rounds to zero
    const std::uint32_t e = absx >> 23;
    const std::uint32_t m = (absx & 0x7FFFFFu) | 0x800000u;
    const std::uint32_t shift = 126 - e;  // 14 + (112 - e) + 1 - 1
    const std::uint32_t half_m = m >> shift;
    const std::uint32_t rem = m & ((1u << shift) - 1);
    const std::uint32_t halfway = 1u << (shift - 1);
    std::uint32_t r = half_m;
    if (rem > halfway || (rem == halfway && (half_m & 1u))) ++r;
    return sign | static_cast<std::uint16_t>(r);
  }
  std::uint32_t r = absx - 0x38000000u;  // rebias exponent 127 -> 15
  const std::uint32_t rem = r & 0x1FFFu;
  r >>= 13;
  if (rem > 0x1000u || (rem == 0x1000u && (r & 1u))) ++r;
  return sign | static_cast<std::uint16_t>(r);
}

SafetensorsFile SafetensorsFile::load(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    fail(path, "is a directory, not a weights file (give the .safetensors file inside it)");
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot open weights file");
  const std::streamoff size = in.tellg();
  if (size < 0) fail(path, "cannot determine the file size");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) fail(path, "read error");
  return fromBytes(std::move(bytes), path);
}

namespace {

/// The header JSON of `n` bytes after the 8-byte length.
json parseHeader(const std::vector<std::uint8_t>& bytes, std::uint64_t n, const std::string& origin) {
  const char* hb = reinterpret_cast<const char*>(bytes.data() + 8);
  json header;
  try {
    // Bounded nesting: a valid header is at most 3 levels deep; refusing deeper input early keeps
    // hostile headers ("[[[[...") from costing memory or time.
    header = json::parse(hb, hb + n, [&](int depth, json::parse_event_t, json&) {
      if (depth > 4) throw WeightsError(origin + ": header JSON nested too deeply");
      return true;
    });
  } catch (const WeightsError&) {
    throw;
  } catch (const std::exception& e) {
    fail(origin, std::string("header is not valid JSON: ") + e.what());
  }
  if (!header.is_object()) fail(origin, "header JSON is not an object");
  return header;
}

/// __metadata__'s string entries into `out`.
void readMetadata(const json& v, const std::string& origin, std::map<std::string, std::string>& out) {
  if (!v.is_object()) fail(origin, "__metadata__ is not an object");
  for (auto m = v.begin(); m != v.end(); ++m) {
    if (!m.value().is_string()) fail(origin, "__metadata__ entry '" + m.key() + "' is not a string");
    out[m.key()] = m.value().get<std::string>();
  }
}

/// A tensor entry's shape (at most 8 dimensions, at most 2^40 elements); `numel` gets its size.
std::vector<std::int64_t> readShape(const json& v, const std::string& where, const std::string& origin,
                                    std::size_t& numel) {
  const auto sh = v.find("shape");
  if (sh == v.end() || !sh->is_array()) fail(origin, where + "missing shape");
  if (sh->size() > 8) fail(origin, where + "more than 8 dimensions");
  std::vector<std::int64_t> shape;
  numel = 1;
  for (const auto& d : *sh) {
    if (!d.is_number_unsigned()) fail(origin, where + "shape entries must be non-negative integers");
    const std::uint64_t dim = d.get<std::uint64_t>();
    if (dim > (std::uint64_t{1} << 40) || (dim != 0 && numel > (std::uint64_t{1} << 40) / dim))
      fail(origin, where + "shape too large");
    numel *= static_cast<std::size_t>(dim);
    shape.push_back(static_cast<std::int64_t>(dim));
  }
  return shape;
}

/// One tensor entry {dtype, shape, data_offsets}, its byte range checked against the data section.
TensorInfo readTensorEntry(const std::string& name, const json& v, std::size_t data_size, const std::string& origin) {
  const std::string where = "tensor '" + name + "': ";
  if (!v.is_object()) fail(origin, where + "entry is not an object");
  TensorInfo t;
  t.name = name;
  const auto dt = v.find("dtype");
  if (dt == v.end() || !dt->is_string()) fail(origin, where + "missing dtype");
  if (!parseDType(dt->get<std::string>(), t.dtype)) fail(origin, where + "unknown dtype '" + dt->get<std::string>() + "'");
  std::size_t numel = 1;
  t.shape = readShape(v, where, origin, numel);
  const auto off = v.find("data_offsets");
  if (off == v.end() || !off->is_array() || off->size() != 2 || !(*off)[0].is_number_unsigned() ||
      !(*off)[1].is_number_unsigned())
    fail(origin, where + "data_offsets must be two non-negative integers");
  const std::uint64_t b = (*off)[0].get<std::uint64_t>(), e = (*off)[1].get<std::uint64_t>();
  if (b > e) fail(origin, where + "data_offsets begin > end");
  if (e > data_size) fail(origin, where + "data_offsets end " + std::to_string(e) + " beyond the data section (" + std::to_string(data_size) + " bytes): truncated?");
  if (e - b != numel * dtypeSize(t.dtype))
    fail(origin, where + "byte size " + std::to_string(e - b) + " does not match shape " + shapeString(t.shape) + " of " + dtypeName(t.dtype));
  for (auto k = v.begin(); k != v.end(); ++k)
    if (k.key() != "dtype" && k.key() != "shape" && k.key() != "data_offsets") fail(origin, where + "unknown key '" + k.key() + "'");
  t.begin = static_cast<std::size_t>(b);
  t.end = static_cast<std::size_t>(e);
  return t;
}

/// The tensors' data must tile the data section: no overlap, no gap, no trailing bytes.
void checkContiguous(const std::map<std::string, TensorInfo>& tensors, std::size_t data_size, const std::string& origin) {
  std::vector<const TensorInfo*> order;
  for (const auto& [name, t] : tensors) order.push_back(&t);
  std::sort(order.begin(), order.end(), [](const TensorInfo* a, const TensorInfo* b) {
    return a->begin != b->begin ? a->begin < b->begin : a->end < b->end;
  });
  std::size_t pos = 0;
  for (const TensorInfo* t : order) {
    if (t->begin < pos) fail(origin, "tensor '" + t->name + "': data overlaps the previous tensor");
    if (t->begin > pos) fail(origin, "tensor '" + t->name + "': gap before its data (not contiguous)");
    pos = t->end;
  }
  if (pos != data_size) fail(origin, std::to_string(data_size - pos) + " bytes of trailing data after the last tensor");
}

}  // namespace

SafetensorsFile SafetensorsFile::fromBytes(std::vector<std::uint8_t> bytes, const std::string& origin) {
  SafetensorsFile f;
  f.origin_ = origin;
  if (bytes.size() < 8) fail(origin, "file too short for a safetensors header (" + std::to_string(bytes.size()) + " bytes)");
  const std::uint64_t n = loadLE<std::uint64_t>(bytes.data());
  if (n > kMaxHeaderBytes) fail(origin, "header length " + std::to_string(n) + " exceeds the limit of " + std::to_string(kMaxHeaderBytes) + " bytes");
  if (n > bytes.size() - 8) fail(origin, "header length " + std::to_string(n) + " runs past the end of the file (" + std::to_string(bytes.size()) + " bytes): truncated?");
  const json header = parseHeader(bytes, n, origin);
  const std::size_t data_size = bytes.size() - 8 - static_cast<std::size_t>(n);
  for (auto it = header.begin(); it != header.end(); ++it) {
    if (it.key() == "__metadata__") {
      readMetadata(it.value(), origin, f.metadata_);
    } else {
      f.tensors_[it.key()] = readTensorEntry(it.key(), it.value(), data_size, origin);
    }
  }
  checkContiguous(f.tensors_, data_size, origin);
  f.data_start_ = 8 + static_cast<std::size_t>(n);
  f.bytes_ = std::move(bytes);
  return f;
}

const std::string& SafetensorsFile::metadata(const std::string& key) const {
  const auto it = metadata_.find(key);
  if (it == metadata_.end()) fail(origin_, "__metadata__ has no '" + key + "'");
  return it->second;
}

const TensorInfo& SafetensorsFile::info(const std::string& name) const {
  const auto it = tensors_.find(name);
  if (it == tensors_.end()) fail(origin_, "tensor '" + name + "' not found");
  return it->second;
}

std::vector<std::string> SafetensorsFile::names() const {
  std::vector<std::string> r;
  for (const auto& kv : tensors_) r.push_back(kv.first);
  return r;
}

std::vector<float> SafetensorsFile::floats(const std::string& name, const std::vector<std::int64_t>& expected_shape) const {
  const TensorInfo& t = info(name);
  if (!expected_shape.empty() && expected_shape != t.shape)
    fail(origin_, "tensor '" + name + "': shape " + shapeString(t.shape) + ", expected " + shapeString(expected_shape));
  std::vector<float> r(t.numel());
  const std::uint8_t* p = data(t);
  switch (t.dtype) {
    case DType::F32: if (!r.empty()) std::memcpy(r.data(), p, r.size() * 4); break;
    case DType::F64: for (std::size_t i = 0; i < r.size(); ++i) r[i] = static_cast<float>(loadLE<double>(p + 8 * i)); break;
    case DType::F16: for (std::size_t i = 0; i < r.size(); ++i) r[i] = halfToFloat(loadLE<std::uint16_t>(p + 2 * i)); break;
    case DType::BF16:
      for (std::size_t i = 0; i < r.size(); ++i) {
        const std::uint32_t bits = static_cast<std::uint32_t>(loadLE<std::uint16_t>(p + 2 * i)) << 16;
        std::memcpy(&r[i], &bits, 4);
      }
      break;
    default: fail(origin_, "tensor '" + name + "': dtype " + dtypeName(t.dtype) + " is not a float type");
  }
  return r;
}

std::vector<double> SafetensorsFile::doubles(const std::string& name) const {
  const TensorInfo& t = info(name);
  if (t.dtype == DType::F64) {
    std::vector<double> r(t.numel());
    if (!r.empty()) std::memcpy(r.data(), data(t), r.size() * 8);
    return r;
  }
  const std::vector<float> f = floats(name);
  return std::vector<double>(f.begin(), f.end());
}

std::vector<std::int64_t> SafetensorsFile::ints(const std::string& name) const {
  const TensorInfo& t = info(name);
  std::vector<std::int64_t> r(t.numel());
  const std::uint8_t* p = data(t);
  switch (t.dtype) {
    case DType::I64: for (std::size_t i = 0; i < r.size(); ++i) r[i] = loadLE<std::int64_t>(p + 8 * i); break;
    case DType::I32: for (std::size_t i = 0; i < r.size(); ++i) r[i] = loadLE<std::int32_t>(p + 4 * i); break;
    case DType::U8: for (std::size_t i = 0; i < r.size(); ++i) r[i] = p[i]; break;
    default: fail(origin_, "tensor '" + name + "': dtype " + dtypeName(t.dtype) + " is not an integer type");
  }
  return r;
}

std::vector<std::uint8_t> writeSafetensors(const std::vector<TensorToWrite>& tensors,
                                           const std::map<std::string, std::string>& metadata) {
  json header = json::object();
  header["__metadata__"] = json(metadata);
  std::size_t offset = 0;
  for (const auto& t : tensors) {
    std::size_t numel = 1;
    for (auto d : t.shape) numel *= static_cast<std::size_t>(d);
    const std::size_t have = t.dtype == DType::I32 ? t.i32.size() : t.f32.size();
    if (t.dtype != DType::F32 && t.dtype != DType::F16 && t.dtype != DType::I32)
      throw WeightsError("writeSafetensors: tensor '" + t.name + "': only F32, F16 and I32 can be written");
    if (have != numel) throw WeightsError("writeSafetensors: tensor '" + t.name + "': data size does not match shape " + shapeString(t.shape));
    const std::size_t nbytes = numel * dtypeSize(t.dtype);
    header[t.name] = {{"dtype", dtypeName(t.dtype)}, {"shape", t.shape}, {"data_offsets", {offset, offset + nbytes}}};
    offset += nbytes;
  }
  std::string h = header.dump();
  h.append((8 - h.size() % 8) % 8, ' ');
  std::vector<std::uint8_t> out(8 + h.size() + offset);
  const std::uint64_t n = h.size();
  std::memcpy(out.data(), &n, 8);
  std::memcpy(out.data() + 8, h.data(), h.size());
  std::uint8_t* p = out.data() + 8 + h.size();
  for (const auto& t : tensors) {
    if (t.dtype == DType::F32) {
      std::memcpy(p, t.f32.data(), t.f32.size() * 4);
      p += t.f32.size() * 4;
    } else if (t.dtype == DType::F16) {
      for (float v : t.f32) {
        const std::uint16_t hv = floatToHalf(v);
        std::memcpy(p, &hv, 2);
        p += 2;
      }
    } else {
      std::memcpy(p, t.i32.data(), t.i32.size() * 4);
      p += t.i32.size() * 4;
    }
  }
  return out;
}

void saveSafetensors(const std::string& path, const std::vector<TensorToWrite>& tensors,
                     const std::map<std::string, std::string>& metadata) {
  const std::vector<std::uint8_t> bytes = writeSafetensors(tensors, metadata);
  std::ofstream out(path, std::ios::binary);
  if (!out || !out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    throw WeightsError(path + ": cannot write");
}

}  // namespace trav_costmap::nn
