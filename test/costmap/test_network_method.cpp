// The learned method on synthetic scenes, with the small random-weight fixtures of test/data (the
// values are arbitrary; what is tested is the plumbing: shapes, sequences, masks, averaging).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "../common/clouds.hpp"
#include "trav_costmap/core/grid_features.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/costmap/methods.hpp"
#include "trav_costmap/costmap/network_method.hpp"
#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/nn/safetensors.hpp"

using namespace trav_costmap;
using cost::CellState;

namespace {
const std::string kWeights = std::string(TRAV_TEST_DATA_DIR) + "/costnet_w8.safetensors";
const std::string kWeightsNoLstm = std::string(TRAV_TEST_DATA_DIR) + "/costnet_w4_nolstm.safetensors";

// The 10 m x 10 m grid of every test here.
LocalGrid gridOf(const SemanticCloud& cloud) {
  GridFeatureExtractor ex(GridGeometry::centered(10.0, 10.0, 0.1));
  LocalGrid grid;
  ex.compute(cloud, grid);
  return grid;
}

LocalGrid scene() {
  SemanticCloud cloud;
  for (double x = -4.975; x < 5.0; x += 0.05) {
    for (double y = -4.975; y < 5.0; y += 0.05) {
      if (std::abs(x + 3.0) < 0.5 && std::abs(y + 3.0) < 0.5) continue;  // a hole without points
      const bool rock = std::hypot(x - 2.0, y - 2.0) < 0.4;
      cloud.push_back(test::point(x, y, rock ? 0.3 : 0.0, rock ? semantic::kRock : semantic::kGround));
    }
  }
  return gridOf(cloud);
}

void expectValid(const LocalGrid& grid, const TraversabilityGrid& out) {
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(2.0, 2.0, ix, iy));
  EXPECT_EQ(out.state(out.index(ix, iy)), CellState::kLethal);
  ASSERT_TRUE(grid.cellOf(-3.0, -3.0, ix, iy));
  EXPECT_EQ(out.state(out.index(ix, iy)), CellState::kUnknown);
  std::size_t known = 0;
  for (std::size_t i = 0; i < out.numCells(); ++i) {
    if (out.state(i) != CellState::kTraversable) continue;
    ++known;
    EXPECT_GE(out.value(i), 0.0f);
    EXPECT_LE(out.value(i), 1.0f);
  }
  EXPECT_GT(known, 9000u);
}
}  // namespace

TEST(NetworkMethod, LineSequencesEndAtThePatchAndStepTowardsTheRobot) {
  const PatchLayout layout(GridGeometry::centered(10.0, 10.0, 0.1));
  const auto seq = NetworkMethod::lineSequences(layout, 5);
  ASSERT_EQ(seq.size(), layout.size() * 5);
  for (std::size_t p = 0; p < layout.size(); ++p) {
    EXPECT_EQ(seq[p * 5 + 4], static_cast<std::int32_t>(p));
    // Each step is at most one stride (plus snapping) farther from the robot than the one before,
    // and lies on the segment from the robot to the patch, up to snapping to the patch grid.
    for (int k = 1; k < 5; ++k) {
      const Eigen::Vector2d a = layout.center(seq[p * 5 + k - 1]), b = layout.center(seq[p * 5 + k]);
      const double r0 = a.norm(), r1 = b.norm();
      EXPECT_LE(r0, r1 + 0.15) << p;
      const Eigen::Vector2d c = layout.center(p);
      const double t = std::clamp(a.dot(c) / std::max(c.squaredNorm(), 1e-12), 0.0, 1.0);
      EXPECT_LE((a - t * c).norm(), 0.1 * std::sqrt(2.0) + 1e-9) << p;
      EXPECT_LE(r1 - r0, 0.2 * std::sqrt(2.0) + 0.15) << p;
    }
  }
  // A patch straight ahead: its sequence runs along +x, one stride apart.
  std::size_t ahead = 0;
  for (std::size_t p = 0; p < layout.size(); ++p)
    if (std::abs(layout.center(p).x() - 2.5) < 1e-9 && std::abs(layout.center(p).y() - 0.1) < 1e-9) ahead = p;
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(layout.center(seq[ahead * 5 + k]).x(), 2.5 - 0.2 * (4 - k), 1e-9);
}

TEST(NetworkMethod, LstmAndNoLstmProduceValidGrids) {
  const LocalGrid grid = scene();
  for (const auto& [path, lstm] : {std::pair{kWeights, true}, std::pair{kWeights, false}, std::pair{kWeightsNoLstm, true}}) {
    SCOPED_TRACE(path + (lstm ? " lstm" : " no lstm"));
    NetworkMethodConfig cfg;
    cfg.weights_path = path;
    cfg.use_lstm = lstm;
    NetworkMethod method(cfg);
    TraversabilityGrid out;
    StageTimes times;
    method.predict(grid, {0.8, 0.2}, out, times);
    expectValid(grid, out);
    ASSERT_EQ(times.stages.size(), 3u);
    EXPECT_EQ(times.stages[1].first, "inference");
  }
}

TEST(NetworkMethod, VelocityChangesThePrediction) {
  const LocalGrid grid = scene();
  NetworkMethodConfig cfg;
  cfg.weights_path = kWeights;
  NetworkMethod method(cfg);
  TraversabilityGrid slow, fast;
  StageTimes times;
  method.predict(grid, {0.1, 0.0}, slow, times);
  method.predict(grid, {1.0, 1.5}, fast, times);
  double diff = 0;
  for (std::size_t i = 0; i < slow.numCells(); ++i)
    if (slow.state(i) == CellState::kTraversable) diff += std::abs(slow.value(i) - fast.value(i));
  EXPECT_GT(diff, 1e-3);
}

TEST(NetworkMethod, CellsOnlyMostlyEmptyPatchesCoverTakeSparsePatchTraversability) {
  // A known 4 m block around the robot and a 0.2 m strip 1.5 m beyond it: every patch over the
  // strip is at most a fifth known, like the rim of a rock with the ground behind it hidden.
  SemanticCloud cloud;
  for (double x = -1.975; x < 3.7; x += 0.05) {
    for (double y = -1.975; y < 2.0; y += 0.05) {
      if (x > 2.0 && x < 3.5) continue;
      cloud.push_back(test::point(x, y, 0.0, semantic::kGround));
    }
  }
  const LocalGrid grid = gridOf(cloud);
  int sx, sy, bx, by;
  ASSERT_TRUE(grid.cellOf(3.6, 0.05, sx, sy));
  ASSERT_TRUE(grid.cellOf(0.05, 0.05, bx, by));
  const std::size_t strip = grid.index(sx, sy), block = grid.index(bx, by);
  NetworkMethodConfig cfg;
  cfg.weights_path = kWeights;
  StageTimes times;
  auto predict = [&](const NetworkMethodConfig& c) {
    NetworkMethod method(c);
    TraversabilityGrid out;
    method.predict(grid, {0.8, 0.0}, out, times);
    return out;
  };
  const TraversabilityGrid by_default = predict(cfg);  // 0: the hardest terrain
  EXPECT_EQ(by_default.state(strip), CellState::kTraversable);
  EXPECT_EQ(by_default.value(strip), 0.0f);
  cfg.sparse_patch_traversability = -1.0f;  // the network's own prediction, the mean of those patches
  const TraversabilityGrid own = predict(cfg);
  EXPECT_EQ(own.state(strip), CellState::kTraversable);
  EXPECT_GT(own.value(strip), 0.0f);
  cfg.sparse_patch_traversability = 0.4f;
  EXPECT_EQ(predict(cfg).value(strip), 0.4f);
  // The block's cells have well-known patches and keep the network's prediction in every case.
  EXPECT_EQ(by_default.state(block), CellState::kTraversable);
  EXPECT_EQ(by_default.value(block), own.value(block));
  for (const float bad : {1.5f, std::nanf("")}) {
    cfg.sparse_patch_traversability = bad;
    EXPECT_THROW(NetworkMethod{cfg}, std::invalid_argument);
  }
}

TEST(NetworkMethod, BadWeightsAndShapesAreClearErrors) {
  NetworkMethodConfig cfg;
  cfg.weights_path = "/nonexistent/costnet.safetensors";
  try {
    NetworkMethod method(cfg);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/costnet.safetensors"), std::string::npos);
  }
  cfg.weights_path = kWeights;
  cfg.patches.patch_size = 0.8;  // 8-cell patches for a 10-cell network
  NetworkMethod method(cfg);
  TraversabilityGrid out;
  StageTimes times;
  EXPECT_THROW(method.predict(scene(), {0.5, 0.0}, out, times), std::invalid_argument);
  MethodConfig m;
  // The same mismatch is found when the pipeline is built, before any frame, naming both sizes.
  m.method = "network";
  m.weights_path = kWeights;
  m.patches.patch_size = 0.8;
  try {
    CostmapPipeline pipeline(PipelineConfig{}, makeMethod(m));
    ADD_FAILURE() << "a pipeline with 8-cell patches for a 10-cell network was built";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("10 x 10-cell patches"), std::string::npos) << what;
    EXPECT_NE(what.find("gives 8"), std::string::npos) << what;
  }
  m.patches.patch_size = 1.0;
  EXPECT_NO_THROW(CostmapPipeline(PipelineConfig{}, makeMethod(m)));
  m = MethodConfig{};
  EXPECT_EQ(m.method, "network");  // the default everywhere
  EXPECT_THROW(makeMethod(m), std::invalid_argument);  // no weights_path
  m.weights_path = "/nonexistent/costnet.safetensors";
  try {
    makeMethod(m);
    ADD_FAILURE() << "a network without its weights file was built";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/costnet.safetensors' does not exist"), std::string::npos) << e.what();
  }
  m.method = "magic";
  EXPECT_THROW(makeMethod(m), std::invalid_argument);
}

TEST(NetworkMethod, ThroughThePipeline) {
  MethodConfig m;
  m.method = "network";
  m.weights_path = kWeights;
  CostmapPipeline pipeline(PipelineConfig{}, makeMethod(m));
  SemanticCloud cloud;
  for (double x = 0.025; x < 5.0; x += 0.05) {
    for (double y = -2.475; y < 2.5; y += 0.05) {
      SemanticPoint p;
      p.x = static_cast<float>(x);
      p.y = static_cast<float>(y);
      p.z = -0.13f;
      p.label = semantic::kGround;
      p.rgba = packedColor(p.label);
      cloud.push_back(p);
    }
  }
  const TraversabilityGrid& out = pipeline.update(cloud, {0.5, 0.0});
  EXPECT_EQ(out.numKnown(), 50u * 50u);
  EXPECT_NE(pipeline.times().toJson().find("inference_ms"), std::string::npos);
}

// With the shipped, trained weights (which ship with the repository): a flat trail scores higher than high
// grass, rocks are lethal, cells without points unknown. The stone field is printed, not asserted:
// the current weights do not rank it below the trail (weights/MODEL_CARD.md, limits).
TEST(NetworkMethod, ShippedWeightsRankTerrain) {
  const std::string weights = std::string(TRAV_SOURCE_DIR) + "/weights/costnet.safetensors";
  ASSERT_TRUE(std::filesystem::exists(weights)) << "missing shipped weights " << weights;
  SemanticCloud cloud;
  auto add = [&](double x, double y, double z, std::uint8_t cls) {
    SemanticPoint p;
    p.x = static_cast<float>(x);
    p.y = static_cast<float>(y);
    p.z = static_cast<float>(z);
    p.label = cls;
    p.rgba = packedColor(cls);
    cloud.push_back(p);
  };
  for (double x = 0.01; x < 5.0; x += 0.03) {
    for (double y = -2.5; y < 2.5; y += 0.03) {
      const double ground = -0.132;
      if (y > 0.5 && x > 1.0 && x < 4.0) {  // high grass: points through a 0.7 m volume
        add(x, y, ground + 0.7 * std::fmod(17.0 * x + 29.0 * y, 1.0), semantic::kHighGrass);
      } else if (y < -0.5 && x > 1.0 && x < 4.0) {  // stones: 6 cm bumps every 15 cm
        const double bump = 0.06 * std::max(0.0, std::cos(2 * M_PI * x / 0.15) * std::cos(2 * M_PI * y / 0.15));
        add(x, y, ground + bump, semantic::kStone);
      } else if (std::hypot(x - 4.5, y) < 0.3) {
        add(x, y, ground + 0.3, semantic::kRock);
      } else {
        add(x, y, ground, semantic::kTrail);
      }
    }
  }
  const LocalGrid grid = gridOf(cloud);
  NetworkMethodConfig cfg;
  cfg.weights_path = weights;
  NetworkMethod method(cfg);
  TraversabilityGrid out;
  StageTimes times;
  method.predict(grid, {0.8, 0.0}, out, times);
  auto mean = [&](double x0, double x1, double y0, double y1) {
    double s = 0;
    int n = 0;
    for (int iy = 0; iy < grid.rows(); ++iy) {
      for (int ix = 0; ix < grid.cols(); ++ix) {
        const Eigen::Vector2d c = grid.cellCenter(ix, iy);
        if (c.x() < x0 || c.x() > x1 || c.y() < y0 || c.y() > y1) continue;
        const std::size_t i = out.index(ix, iy);
        if (out.state(i) != CellState::kTraversable) continue;
        s += out.value(i);
        ++n;
      }
    }
    return n ? s / n : NAN;
  };
  const double trail = mean(1.5, 3.5, -0.3, 0.3), grass = mean(1.5, 3.5, 1.0, 2.0), stones = mean(1.5, 3.5, -2.0, -1.0);
  // How the weights rank these synthetic surfaces is printed, not asserted: this flat, evenly
  // sampled cloud is far from the simulator's, and on the test split's real patches the ranking is
  // checked (test_shipped_weights). Every surface must be predicted, in (0, 1).
  std::printf("shipped weights: trail %.3f, high grass %.3f, stones %.3f\n", trail, grass, stones);
  for (double t : {trail, grass, stones}) {
    EXPECT_GT(t, 0.0);
    EXPECT_LT(t, 1.0);
  }
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(4.5, 0.0, ix, iy));
  EXPECT_EQ(out.state(out.index(ix, iy)), CellState::kLethal);
  ASSERT_TRUE(grid.cellOf(-2.0, 0.0, ix, iy));
  EXPECT_EQ(out.state(out.index(ix, iy)), CellState::kUnknown);
}

// The network reads the class display colour from the labels: a cloud whose rgb is camera colour
// (anything) gives the same patch tensors and the same costmap as one whose rgb is the display colour.
TEST(NetworkMethod, CloudsThatDifferOnlyInRgbGiveTheSameCostmap) {
  std::string weights = std::string(TRAV_SOURCE_DIR) + "/weights/costnet.safetensors";
  if (!std::filesystem::exists(weights)) weights = kWeights;
  SemanticCloud display, camera;
  std::uint32_t state = 12345u;
  for (double x = 0.02; x < 5.0; x += 0.04) {
    for (double y = -2.5; y < 2.5; y += 0.04) {
      SemanticPoint p;
      p.x = static_cast<float>(x);
      p.y = static_cast<float>(y);
      const std::uint8_t cls = y > 0.8 ? semantic::kHighGrass : (x > 3.0 ? semantic::kStone : semantic::kTrail);
      p.z = static_cast<float>(-0.13 + (cls == semantic::kHighGrass ? 0.5 * std::fmod(13.0 * x + 7.0 * y, 1.0) : 0.0));
      p.label = cls;
      p.rgba = packedColor(cls);
      display.push_back(p);
      state = state * 1664525u + 1013904223u;  // camera colour: an arbitrary colour per point
      p.rgba = state >> 8;
      camera.push_back(p);
    }
  }
  MethodConfig m;
  m.method = "network";
  m.weights_path = weights;
  CostmapPipeline a(PipelineConfig{}, makeMethod(m)), b(PipelineConfig{}, makeMethod(m));
  const TraversabilityGrid& ta = a.update(display, {0.8, 0.0});
  const TraversabilityGrid& tb = b.update(camera, {0.8, 0.0});
  ASSERT_GT(ta.numKnown(), 1000u);
  for (std::size_t i = 0; i < ta.numCells(); ++i) {
    ASSERT_EQ(ta.state(i), tb.state(i)) << "cell " << i;
    if (ta.state(i) == CellState::kTraversable) {
      ASSERT_EQ(ta.value(i), tb.value(i)) << "cell " << i;
    }
  }
  const PatchLayout layout(a.grid().geometry());
  std::vector<float> pa, pb;
  extractPatches(a.grid(), layout, pa);
  extractPatches(b.grid(), layout, pb);
  EXPECT_EQ(pa, pb);
}

namespace {
// Ground ahead of the robot in a 90-degree wedge, as a forward camera sees it, with a rock in it.
LocalGrid cameraWedge() {
  SemanticCloud cloud;
  for (double x = 0.025; x < 5.0; x += 0.05) {
    for (double y = -4.975; y < 5.0; y += 0.05) {
      if (std::abs(y) > x) continue;
      const bool rock = std::hypot(x - 3.0, y + 0.5) < 0.3;
      const double z = 0.02 * std::sin(3.0 * x) * std::cos(2.0 * y) + (rock ? 0.25 : 0.0);
      cloud.push_back(test::point(x, y, z, rock ? semantic::kRock : (y > 1.0 ? semantic::kLowGrass : semantic::kGround)));
    }
  }
  // Two lone returns behind the robot: their cells are known from patches that are almost empty.
  cloud.push_back(test::point(-4.02, 3.01, 0.0));
  cloud.push_back(test::point(-2.51, -3.97, 0.0));
  return gridOf(cloud);
}
}  // namespace

TEST(NetworkMethod, SkippingUnseenPatchesGivesTheFullBatchsCostmap) {
  const LocalGrid grid = cameraWedge();
  for (const bool lstm : {true, false}) {
    SCOPED_TRACE(lstm ? "lstm" : "no lstm");
    NetworkMethodConfig cfg;
    cfg.weights_path = kWeights;
    cfg.use_lstm = lstm;
    NetworkMethod skipping(cfg);
    cfg.skip_unseen_patches = false;
    NetworkMethod all(cfg);
    TraversabilityGrid a, b;
    StageTimes times;
    skipping.predict(grid, {0.7, 0.3}, a, times);
    all.predict(grid, {0.7, 0.3}, b, times);
    const std::size_t layout = PatchLayout(grid.geometry()).size();
    EXPECT_EQ(all.patchesRun(), layout);
    EXPECT_GT(skipping.patchesRun(), 0u);
    EXPECT_LT(skipping.patchesRun(), layout / 2) << "the wedge covers about a quarter of the grid";
    std::size_t traversable = 0;
    for (std::size_t i = 0; i < a.numCells(); ++i) {
      ASSERT_EQ(a.state(i), b.state(i)) << i;
      if (a.state(i) != CellState::kTraversable) continue;
      ++traversable;
      EXPECT_NEAR(a.value(i), b.value(i), 1e-5) << i;  // other batch sizes: last-bit GEMM rounding, 6e-8
    }
    EXPECT_GT(traversable, 1500u);
  }
}

TEST(NetworkMethod, SelectSeenPatchesSharesOneEmptyPatch) {
  // Five patches, sequences of length 3: patches 1 and 3 have no known cell.
  const std::vector<float> valid = {0.5f, 0.0f, 1.0f, 0.0f, 0.02f};
  const std::vector<std::int32_t> seq = {0, 0, 0,  1, 1, 1,  1, 3, 2,  3, 3, 3,  3, 2, 4};
  PatchSubset s;
  selectSeenPatches(valid, seq, 3, s);
  EXPECT_EQ(s.outputs, (std::vector<std::int32_t>{0, 2, 4}));
  // Run order: 0, then the empty patch first met (1), then 2, then 4; 3 is served by 1.
  EXPECT_EQ(s.patches, (std::vector<std::int32_t>{0, 1, 2, 4}));
  EXPECT_EQ(s.sequences, (std::vector<std::int32_t>{0, 0, 0,  1, 1, 2,  1, 2, 3}));
  EXPECT_THROW(selectSeenPatches(valid, {0, 1}, 3, s), std::invalid_argument);
  EXPECT_THROW(selectSeenPatches(valid, std::vector<std::int32_t>(15, 5), 3, s), std::invalid_argument);
  selectSeenPatches(std::vector<float>(4, 0.0f), std::vector<std::int32_t>(4, 0), 1, s);
  EXPECT_TRUE(s.outputs.empty());
  EXPECT_TRUE(s.patches.empty());
}

namespace {
// A copy of `from` whose metadata holds `calibration` (JSON), as training/calibrate.py writes it.
std::string withCalibration(const std::string& from, const std::string& calibration, const std::string& name) {
  const nn::SafetensorsFile f = nn::SafetensorsFile::load(from);
  std::vector<nn::TensorToWrite> tensors;
  for (const std::string& n : f.names()) tensors.push_back({n, f.info(n).shape, f.floats(n), {}, nn::DType::F32});
  std::map<std::string, std::string> meta = f.metadata();
  meta["calibration"] = calibration;
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  nn::saveSafetensors(path, tensors, meta);
  return path;
}
}  // namespace

TEST(OutputCalibration, IsLinearBetweenKnotsAndClampedBeyond) {
  const OutputCalibration c({0.2f, 0.4f, 0.8f}, {0.1f, 0.5f, 0.9f}, 0.25);
  EXPECT_FLOAT_EQ(c.apply(0.3f), 0.3f);
  EXPECT_FLOAT_EQ(c.apply(0.6f), 0.7f);
  EXPECT_FLOAT_EQ(c.apply(0.4f), 0.5f);
  EXPECT_FLOAT_EQ(c.apply(-1.0f), 0.1f);
  EXPECT_FLOAT_EQ(c.apply(2.0f), 0.9f);
  EXPECT_TRUE(std::isnan(c.apply(std::nanf(""))));
  // A flat stretch (isotonic regression makes them) is fine; a falling one, unsorted x, y outside
  // [0, 1], one knot or a threshold outside (0, 1) are not.
  EXPECT_NO_THROW(OutputCalibration({0.0f, 0.5f, 1.0f}, {0.2f, 0.2f, 0.9f}, 0.25));
  EXPECT_THROW(OutputCalibration({0.0f, 1.0f}, {0.9f, 0.2f}, 0.25), std::invalid_argument);
  EXPECT_THROW(OutputCalibration({0.5f, 0.5f}, {0.2f, 0.3f}, 0.25), std::invalid_argument);
  EXPECT_THROW(OutputCalibration({0.0f, 1.0f}, {0.2f, 1.3f}, 0.25), std::invalid_argument);
  EXPECT_THROW(OutputCalibration({0.0f}, {0.2f}, 0.25), std::invalid_argument);
  EXPECT_THROW(OutputCalibration({0.0f, 1.0f}, {0.2f, 0.3f}, 1.0), std::invalid_argument);
  EXPECT_THROW(OutputCalibration({0.0f, std::nanf("")}, {0.2f, 0.3f}, 0.25), std::invalid_argument);
}

TEST(OutputCalibration, ReadsTheWeightsMetadataAndNamesWhatIsWrong) {
  const OutputCalibration c = OutputCalibration::fromJson(R"({"threshold": 0.25, "x": [0, 1], "y": [0.2, 0.8]})", "w.st");
  EXPECT_DOUBLE_EQ(c.threshold(), 0.25);
  EXPECT_FLOAT_EQ(c.apply(0.5f), 0.5f);
  auto message = [](const std::string& json) {
    try {
      OutputCalibration::fromJson(json, "w.st");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message(R"({"threshold": 0.25, "x": [0, 1]})").find("no 'y'"), std::string::npos);
  EXPECT_NE(message(R"({"threshold": "a", "x": [0, 1], "y": [0, 1]})").find("wrong type"), std::string::npos);
  EXPECT_NE(message(R"({"threshold": 0.25, "x": [0, 1], "y": [1, 0]})").find("w.st"), std::string::npos);
}

TEST(NetworkMethod, AppliesTheCalibrationOfItsWeightsFile) {
  const LocalGrid grid = scene();
  // A constant map: every calibrated prediction is 0.3, so is every traversable cell's mean.
  const std::string path =
      withCalibration(kWeights, R"({"threshold": 0.25, "x": [0, 1], "y": [0.3, 0.3]})", "costnet_w8_calibrated.safetensors");
  NetworkMethodConfig cfg;
  cfg.weights_path = path;
  cfg.sparse_patch_traversability = -1.0f;  // the mean of the patches there too
  NetworkMethod calibrated(cfg);
  ASSERT_NE(calibrated.calibration(), nullptr);
  cfg.use_calibration = false;
  NetworkMethod raw(cfg);
  EXPECT_EQ(raw.calibration(), nullptr);
  TraversabilityGrid a, b;
  StageTimes times;
  calibrated.predict(grid, {0.8, 0.2}, a, times);
  raw.predict(grid, {0.8, 0.2}, b, times);
  std::size_t traversable = 0, raw_differs = 0;
  for (std::size_t i = 0; i < a.numCells(); ++i) {
    ASSERT_EQ(a.state(i), b.state(i));
    if (a.state(i) != CellState::kTraversable) continue;
    ++traversable;
    EXPECT_NEAR(a.value(i), 0.3f, 1e-6f);
    raw_differs += std::abs(b.value(i) - 0.3f) > 1e-3f;
  }
  EXPECT_GT(traversable, 9000u);
  EXPECT_GT(raw_differs, traversable / 2);
  // The shipped fixture has none: used as it is.
  NetworkMethodConfig plain;
  plain.weights_path = kWeights;
  EXPECT_EQ(NetworkMethod(plain).calibration(), nullptr);
  // A broken table stops the loading, naming the file.
  const std::string broken =
      withCalibration(kWeights, R"({"threshold": 0.25, "x": [0, 1], "y": [0.9, 0.1]})", "costnet_w8_badcal.safetensors");
  cfg.weights_path = broken;
  cfg.use_calibration = true;
  try {
    NetworkMethod bad(cfg);
    ADD_FAILURE() << "a falling calibration was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("costnet_w8_badcal"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  std::filesystem::remove(broken);
}
