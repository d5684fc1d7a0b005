// The safetensors reader: round trip, dtype conversions, and one clear error per kind of defect.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "golden.hpp"
#include "trav_costmap/nn/safetensors.hpp"

using namespace trav_costmap::nn;
using trav_costmap::nn::test::dataPath;

namespace {

std::vector<std::uint8_t> image(const std::string& header_json, std::size_t data_bytes) {
  std::vector<std::uint8_t> out(8 + header_json.size() + data_bytes, 0);
  const std::uint64_t n = header_json.size();
  std::memcpy(out.data(), &n, 8);
  std::memcpy(out.data() + 8, header_json.data(), header_json.size());
  return out;
}

/// Expects WeightsError whose message contains every one of `parts`.
void expectError(const std::vector<std::uint8_t>& bytes, const std::vector<std::string>& parts) {
  try {
    SafetensorsFile::fromBytes(bytes, "test.safetensors");
    FAIL() << "no exception; expected one mentioning " << parts.front();
  } catch (const WeightsError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test.safetensors"), std::string::npos) << msg;
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

}  // namespace

TEST(Safetensors, RoundTripF32F16I32) {
  std::vector<TensorToWrite> t(3);
  t[0] = {"a", {2, 3}, {1.f, -2.f, 3.5f, 0.f, 1e-3f, 65504.f}, {}, DType::F32};
  t[1] = {"b", {2, 3}, t[0].f32, {}, DType::F16};
  t[2] = {"c", {4}, {}, {1, -2, 3, 2147483647}, DType::I32};
  const auto f = SafetensorsFile::fromBytes(writeSafetensors(t, {{"k", "v"}}), "mem");
  EXPECT_EQ(f.metadata("k"), "v");
  EXPECT_EQ(f.floats("a"), t[0].f32);
  const auto b = f.floats("b", {2, 3});
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b[i], t[0].f32[i], std::fabs(t[0].f32[i]) * 1e-3 + 1e-7);
  EXPECT_EQ(f.ints("c"), (std::vector<std::int64_t>{1, -2, 3, 2147483647}));
  EXPECT_THROW(f.floats("a", {3, 2}), WeightsError);
  EXPECT_THROW(f.ints("a"), WeightsError);
  EXPECT_THROW(f.info("missing"), WeightsError);
  EXPECT_THROW(f.metadata("missing"), WeightsError);
}

TEST(Safetensors, HalfConversionIsExactOnAllHalves) {
  for (std::uint32_t h = 0; h < 65536; ++h) {
    const float f = halfToFloat(static_cast<std::uint16_t>(h));
    if (std::isnan(f)) continue;
    EXPECT_EQ(floatToHalf(f), h) << h;
  }
  EXPECT_EQ(halfToFloat(0x3C00), 1.0f);
  EXPECT_EQ(halfToFloat(0x0001), std::ldexp(1.0f, -24));  // smallest subnormal
  EXPECT_EQ(floatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3C00);  // tie -> even
}

TEST(Safetensors, ReadsTheCommittedWeights) {
  const auto f = SafetensorsFile::load(dataPath("costnet_w8.safetensors"));
  EXPECT_EQ(f.metadata("architecture"), "trav_costmap.CostNet");
  EXPECT_EQ(f.info("trunk.conv1.weight").shape, (std::vector<std::int64_t>{8, 7, 7, 7}));
  const auto h = SafetensorsFile::load(dataPath("costnet_w8_f16.safetensors"));
  EXPECT_EQ(h.info("trunk.conv1.weight").dtype, DType::F16);
}

TEST(Safetensors, RejectsEachDefectWithANamedError) {
  expectError({1, 2, 3}, {"too short"});
  {
    auto b = image("{}", 0);
    b[0] = 200;  // header length 200 in a 10-byte file
    expectError(b, {"runs past the end"});
  }
  {
    auto b = image("{}", 0);
    const std::uint64_t huge = std::uint64_t{1} << 40;
    std::memcpy(b.data(), &huge, 8);
    expectError(b, {"exceeds the limit"});
  }
  expectError(image("{\"a\":", 0), {"not valid JSON"});
  expectError(image("[1,2]", 0), {"not an object"});
  expectError(image("{\"a\":{\"dtype\":\"F99\",\"shape\":[1],\"data_offsets\":[0,4]}}", 4), {"'a'", "unknown dtype"});
  expectError(image("{\"a\":{\"dtype\":\"F32\",\"shape\":[2],\"data_offsets\":[0,4]}}", 4), {"'a'", "does not match shape"});
  expectError(image("{\"a\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0,8]}}", 4), {"'a'", "beyond the data"});
  expectError(image("{\"a\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[4,0]}}", 4), {"'a'", "begin > end"});
  expectError(image("{\"a\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0,4]}}", 8), {"trailing"});
  expectError(image("{\"a\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0,4]},"
                    "\"b\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0,4]}}", 8),
              {"overlaps"});
  expectError(image("{\"a\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[4,8]}}", 8), {"'a'", "gap"});
  expectError(image("{\"a\":{\"dtype\":\"F32\",\"shape\":[-1],\"data_offsets\":[0,4]}}", 4), {"'a'", "non-negative"});
  expectError(image("{\"a\":{\"dtype\":\"F32\",\"shape\":[4294967296,4294967296],\"data_offsets\":[0,4]}}", 4), {"'a'", "too large"});
  expectError(image("{\"__metadata__\":{\"k\":1}}", 0), {"__metadata__"});
  expectError(image(std::string(100, '[') + std::string(100, ']'), 0), {"nested too deeply"});
  EXPECT_THROW(SafetensorsFile::load(dataPath("does_not_exist.safetensors")), WeightsError);
  // A directory (a weights folder given instead of the file): a named error, not std::bad_alloc.
  try {
    SafetensorsFile::load(std::string(TRAV_TEST_DATA_DIR));
    ADD_FAILURE() << "no exception";
  } catch (const WeightsError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}
