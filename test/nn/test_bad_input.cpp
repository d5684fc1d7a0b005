// Bad input never crashes: wrong patch shape, NaN, sequence length 0, bad indices, and weights files
// of another architecture or config each give an exception with a message that says what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "golden.hpp"
#include "trav_costmap/nn/cost_net.hpp"

using namespace trav_costmap::nn;
using namespace trav_costmap::nn::test;

namespace {

const char* kModel = "costnet_w4_noomega.safetensors";

/// A fixture's tensors and metadata, to edit and write back.
struct Editable {
  std::vector<TensorToWrite> tensors;
  std::map<std::string, std::string> meta;
  std::vector<std::uint8_t> bytes() const { return writeSafetensors(tensors, meta); }
  TensorToWrite& get(const std::string& name) {
    for (auto& t : tensors)
      if (t.name == name) return t;
    throw std::runtime_error("no " + name);
  }
};

Editable editable(const std::string& file) {
  const auto f = SafetensorsFile::load(dataPath(file));
  Editable e;
  e.meta = f.metadata();
  for (const auto& n : f.names()) e.tensors.push_back({n, f.info(n).shape, f.floats(n), {}, DType::F32});
  return e;
}

void expectLoadError(const Editable& e, const std::vector<std::string>& parts) {
  try {
    CostNet net(SafetensorsFile::fromBytes(e.bytes(), "edited.safetensors"));
    FAIL() << "loaded; expected an error mentioning " << parts.front();
  } catch (const WeightsError& ex) {
    const std::string m = ex.what();
    EXPECT_NE(m.find("edited.safetensors"), std::string::npos) << m;
    for (const auto& p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
  }
}

void expectInvalid(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    FAIL() << "no exception; expected one mentioning " << part;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(CostNetBadInput, EditedFileStillLoads) {  // the editing helper itself is faithful
  CostNet net(SafetensorsFile::fromBytes(editable(kModel).bytes(), "edited.safetensors"));
  EXPECT_EQ(net.config().trunk_width, 4);
}

TEST(CostNetBadInput, WeightsOfAnotherArchitecture) {
  {
    Editable e = editable(kModel);
    e.meta["architecture"] = "torchvision.ResNet18";
    expectLoadError(e, {"architecture"});
  }
  {
    Editable e = editable(kModel);
    e.meta.erase("config");
    expectLoadError(e, {"config"});
  }
  {
    Editable e = editable(kModel);
    e.meta["config"] = e.meta["config"].substr(0, 20);
    expectLoadError(e, {"config is not valid JSON"});
  }
  {  // config says 8 wide, tensors are 4 wide
    Editable e = editable(kModel);
    const auto pos = e.meta["config"].find("\"trunk_width\": 4");
    ASSERT_NE(pos, std::string::npos) << e.meta["config"];
    e.meta["config"].replace(pos, 16, "\"trunk_width\": 8");
    expectLoadError(e, {"trunk.conv1.weight", "shape"});
  }
  {
    Editable e = editable(kModel);
    e.tensors.erase(e.tensors.begin());
    expectLoadError(e, {e.tensors.size() ? "not found" : ""});
  }
  {
    Editable e = editable(kModel);
    e.tensors.push_back({"fc.weight", {1, 32}, std::vector<float>(32, 0.f), {}, DType::F32});
    expectLoadError(e, {"fc.weight", "not part of CostNet"});
  }
  {
    Editable e = editable(kModel);
    e.get("lstm.weight_hh_l0").f32[3] = std::numeric_limits<float>::quiet_NaN();
    expectLoadError(e, {"lstm.weight_hh_l0", "non-finite"});
  }
  {
    Editable e = editable(kModel);
    e.get("trunk.bn1.running_var").f32[0] = -1.f;
    expectLoadError(e, {"trunk.conv1", "variance"});
  }
}

TEST(CostNetBadInput, BadPatchesAndSequences) {
  CostNet net = CostNet::fromFile(dataPath(kModel));
  const auto& c = net.config();
  std::vector<float> patches(3 * c.patchFloats(), 0.f);
  std::vector<std::int32_t> seq = {0, 1, 2};
  float out[3];
  expectInvalid([&] { net.predict(PatchBatch{patches.data(), 3, c.in_channels, 8, 8}, {}, SequenceBatch{seq.data(), 1, 3}, out); },
                "patches are");
  expectInvalid([&] { net.predict(PatchBatch{patches.data(), 3, 3, c.patch_size, c.patch_size}, {}, SequenceBatch{seq.data(), 1, 3}, out); },
                "patches are");
  expectInvalid([&] { net.predict(std::vector<float>(c.patchFloats() + 1), {}, {0}, 1); }, "not a multiple");
  expectInvalid([&] { net.predict(patches, {}, seq, 0); }, "sequence length 0");
  const PatchBatch ok{patches.data(), 3, c.in_channels, c.patch_size, c.patch_size};
  expectInvalid([&] { net.predict(ok, {}, SequenceBatch{seq.data(), 1, 0}, out); }, "sequence length 0");
  std::vector<std::int32_t> bad = {0, 3, 1};
  expectInvalid([&] { net.predict(ok, {}, SequenceBatch{bad.data(), 1, 3}, out); }, "output 0, step 1");
  bad = {0, -1, 1};
  expectInvalid([&] { net.predict(ok, {}, SequenceBatch{bad.data(), 3, 1}, out); }, "patch index -1");
  expectInvalid([&] { net.predict(patches, {std::nan(""), 0.0}, seq, 3); }, "velocity");
  patches[2 * c.patchFloats() + 1 * c.patch_size * c.patch_size + 13] = std::numeric_limits<float>::infinity();
  expectInvalid([&] { net.predict(patches, {0.5, 0.0}, seq, 3); }, "patch 2, channel 1, row 1, column 3");
  patches[2 * c.patchFloats() + 1 * c.patch_size * c.patch_size + 13] = 0.f;
  // No outputs: nothing to do, no error; and the network still works after the errors above.
  EXPECT_NO_THROW(net.predict(ok, {}, SequenceBatch{seq.data(), 0, 3}, out));
  const auto t = net.predict(patches, {0.5, 0.1}, seq, 3);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(t[0] >= 0.f && t[0] <= 1.f);
  EXPECT_THROW(CostNet::fromFile(dataPath(kModel), 0), std::invalid_argument);
}
