#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include <opencv2/imgcodecs.hpp>

#include "../common/clouds.hpp"
#include "../common/constant_method.hpp"
#include "trav_costmap/core/grid_features.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/costmap/cost_conversion.hpp"
#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/costmap/pipeline.hpp"
#include "trav_costmap/core/semantic_octomap.hpp"
#include "trav_costmap/costmap/safety_net.hpp"
#include "trav_costmap/costmap/tns.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"

using namespace trav_costmap;
using cost::CellState;

namespace {
using test::forEachLatticePoint;
using test::point;

// Flat ground with a rock (a 0.4 m hemisphere), a high-grass patch, a 20° ramp and a hole with no points.
LocalGrid scene() {
  SemanticCloud cloud;
  for (double x = -4.975; x < 5.0; x += 0.05) {
    for (double y = -4.975; y < 5.0; y += 0.05) {
      if (std::abs(x + 3.0) < 0.5 && std::abs(y + 3.0) < 0.5) continue;  // the hole
      if (std::hypot(x - 2.0, y - 2.0) < 0.4) {
        cloud.push_back(point(x, y, std::sqrt(0.16 - std::pow(std::hypot(x - 2.0, y - 2.0), 2)), semantic::kRock));
      } else if (x > -2.0 && x < -1.0 && y > 1.0 && y < 2.0) {
        for (int k = 0; k < 8; ++k) cloud.push_back(point(x, y, 0.1 * k, semantic::kHighGrass));
      } else if (x > 3.0 && y < -2.0) {
        cloud.push_back(point(x, y, std::tan(20.0 * M_PI / 180) * (x - 3.0), semantic::kGround));
      } else {
        cloud.push_back(point(x, y, 0.0, semantic::kGround));
      }
    }
  }
  GridFeatureExtractor ex(GridGeometry::centered(10.0, 10.0, 0.1));
  LocalGrid grid;
  ex.compute(cloud, grid);
  return grid;
}
}  // namespace

TEST(CostConversion, Table) {
  EXPECT_EQ(cost::toCostmapCost(CellState::kTraversable, 1.0f), 0);
  EXPECT_EQ(cost::toCostmapCost(CellState::kTraversable, 0.0f), 252);
  EXPECT_EQ(cost::toCostmapCost(CellState::kTraversable, 0.3f), 176);  // round(0.7·252) = 176.4 → 176
  EXPECT_EQ(cost::toCostmapCost(CellState::kTraversable, NAN), cost::kNoInformation);
  EXPECT_EQ(cost::toCostmapCost(CellState::kLethal, 0.9f), cost::kLethal);
  EXPECT_EQ(cost::toCostmapCost(CellState::kTraversable, 0.19f, 0.2f), cost::kLethal);
  EXPECT_EQ(cost::toCostmapCost(CellState::kTraversable, 0.2f, 0.2f), 202);
  for (int c = 0; c <= 252; ++c) {
    // The inverse is exact on every non-lethal cost.
    EXPECT_EQ(cost::toCostmapCost(CellState::kTraversable, cost::fromCostmapCost(static_cast<std::uint8_t>(c))), c);
  }
  EXPECT_TRUE(std::isnan(cost::fromCostmapCost(255)));
  EXPECT_EQ(cost::fromCostmapCost(254), 0.0f);
  // Monotone: more traversable never costs more.
  for (int i = 1; i <= 1000; ++i)
    EXPECT_LE(cost::toCostmapCost(CellState::kTraversable, i / 1000.0f),
              cost::toCostmapCost(CellState::kTraversable, (i - 1) / 1000.0f));
  EXPECT_EQ(cost::toOccupancy(CellState::kTraversable, 1.0f), 0);
  EXPECT_EQ(cost::toOccupancy(CellState::kLethal, 1.0f), 100);
  EXPECT_EQ(cost::toOccupancy(CellState::kUnknown, 1.0f), -1);
}

TEST(Patches, DefaultLayoutIs46By46) {
  PatchLayout layout(GridGeometry::centered(10.0, 10.0, 0.1));
  EXPECT_EQ(layout.patchCells(), 10);
  EXPECT_EQ(layout.strideCells(), 2);
  EXPECT_EQ(layout.patchesX(), 46);
  EXPECT_EQ(layout.size(), 2116u);
  EXPECT_EQ(layout.patchFloats(), 700u);
  EXPECT_NEAR(layout.center(0).x(), -4.5, 1e-12);
  EXPECT_NEAR(layout.center(2115).y(), 4.5, 1e-12);
}

TEST(Patches, BadConfigNamesTheParameter) {
  const GridGeometry g = GridGeometry::centered(10.0, 10.0, 0.1);
  auto message = [&](PatchConfig c) {
    try {
      PatchLayout l(g, c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("none");
  };
  EXPECT_NE(message({1.05, 0.2}).find("patch_size"), std::string::npos);
  EXPECT_NE(message({1.0, 0.0}).find("stride"), std::string::npos);
  EXPECT_NE(message({1.0, -0.2}).find("stride"), std::string::npos);
  EXPECT_NE(message({20.0, 0.2}).find("larger"), std::string::npos);
}

TEST(Patches, ExtractionCopiesTheLayersAndMasksUnknown) {
  const LocalGrid grid = scene();
  PatchLayout layout(grid.geometry());
  std::vector<float> patches;
  extractPatches(grid, layout, patches);
  ASSERT_EQ(patches.size(), 2116u * 700u);
  const std::size_t p = 23 * 46 + 17;
  const int x0 = layout.firstCellX(p), y0 = layout.firstCellY(p);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) {
      const float* base = patches.data() + p * 700 + y * 10 + x;
      EXPECT_FLOAT_EQ(base[3 * 100], grid.at(GridLayer::kSlope, x0 + x, y0 + y));
      EXPECT_FLOAT_EQ(base[0], grid.at(GridLayer::kRed, x0 + x, y0 + y) / 255.0f);
      EXPECT_FLOAT_EQ(base[6 * 100], 1.0f);
    }
  }
  // The patch over the hole: unknown cells are zero in every channel, mask 0.
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(-3.0, -3.0, ix, iy));
  const std::size_t hole = static_cast<std::size_t>((iy - 4) / 2) * 46 + (ix - 4) / 2;
  const int hx = ix - layout.firstCellX(hole), hy = iy - layout.firstCellY(hole);
  for (int c = 0; c < kPatchChannels; ++c) EXPECT_EQ(patches[hole * 700 + c * 100 + hy * 10 + hx], 0.0f);
  EXPECT_THROW(extractPatches(LocalGrid(GridGeometry::centered(5, 5, 0.1)), layout, patches), std::invalid_argument);
}

TEST(Patches, AveragingAtOverlapsIsTheMeanOfTheCoveringPatches) {
  const LocalGrid grid = scene();
  PatchLayout layout(grid.geometry());
  std::vector<float> pred(layout.size());
  for (std::size_t p = 0; p < pred.size(); ++p) pred[p] = static_cast<float>(p % 46) / 45.0f;  // by column
  TraversabilityGrid out;
  averagePatchPredictions(grid, layout, pred, ClassMask{}, out);
  // Cell ix = 20 is covered by patch columns px with 2·px ≤ 20 < 2·px + 10: px = 6..10.
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(-2.95, 0.05, ix, iy));
  ASSERT_EQ(ix, 20);
  EXPECT_NEAR(out.value(out.index(ix, iy)), (6 + 7 + 8 + 9 + 10) / 5.0f / 45.0f, 1e-6);
  // A corner cell is covered by one patch only.
  EXPECT_NEAR(out.value(out.index(0, 50)), 0.0f, 1e-6);
  EXPECT_NEAR(out.value(out.index(99, 50)), 1.0f, 1e-6);
  // No points → unknown, whatever the patches say.
  ASSERT_TRUE(grid.cellOf(-3.0, -3.0, ix, iy));
  EXPECT_EQ(out.state(out.index(ix, iy)), CellState::kUnknown);
  EXPECT_THROW(averagePatchPredictions(grid, layout, std::vector<float>(5), ClassMask{}, out), std::invalid_argument);
}

TEST(Patches, MostlyEmptyPatchesOnlyFillCellsNoBetterPatchCovers) {
  const LocalGrid grid = scene();
  PatchLayout layout(grid.geometry());
  std::vector<float> pred(layout.size()), valid(layout.size());
  for (std::size_t p = 0; p < pred.size(); ++p) {
    const bool good = (p % 46) >= 8;  // patch columns 0..7 count as mostly empty
    pred[p] = good ? 0.8f : 0.2f;
    valid[p] = good ? 0.9f : 0.1f;
  }
  TraversabilityGrid out;
  averagePatchPredictions(grid, layout, pred, ClassMask{}, out, &valid, 0.5f);
  // Cell ix = 20 is covered by patch columns 6..10: only 8, 9, 10 count.
  EXPECT_NEAR(out.value(out.index(20, 50)), 0.8f, 1e-6);
  // Cell ix = 5 is covered by columns 0..2 only, all mostly empty: the fallback averages them.
  EXPECT_NEAR(out.value(out.index(5, 50)), 0.2f, 1e-6);
  // ... or, with a sparse_patch_t in [0, 1], takes it; the cells better patches cover do not change.
  for (const float t : {0.0f, 0.35f}) {
    averagePatchPredictions(grid, layout, pred, ClassMask{}, out, &valid, 0.5f, t);
    EXPECT_EQ(out.state(out.index(5, 50)), CellState::kTraversable);
    EXPECT_EQ(out.value(out.index(5, 50)), t);
    EXPECT_NEAR(out.value(out.index(20, 50)), 0.8f, 1e-6);
  }
  EXPECT_THROW(averagePatchPredictions(grid, layout, pred, ClassMask{}, out, &valid, 0.5f, 1.5f), std::invalid_argument);
  EXPECT_THROW(averagePatchPredictions(grid, layout, pred, ClassMask{}, out, &valid, 0.5f, std::nanf("")),
               std::invalid_argument);
  // Without the shares (or with threshold 0) every patch counts: (0.2·2 + 0.8·3) / 5 at ix = 20.
  averagePatchPredictions(grid, layout, pred, ClassMask{}, out);
  EXPECT_NEAR(out.value(out.index(20, 50)), (0.4f + 2.4f) / 5.0f, 1e-6);
  std::vector<float> patches;
  extractPatches(grid, layout, patches);
  std::vector<float> shares;
  patchValidShares(patches, layout, shares);
  ASSERT_EQ(shares.size(), layout.size());
  for (float v : shares) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
  const std::vector<float> too_few(3, 1.0f);
  EXPECT_THROW(averagePatchPredictions(grid, layout, pred, ClassMask{}, out, &too_few, 0.5f), std::invalid_argument);
}

TEST(Patches, LethalClassesOverridePredictions) {
  const LocalGrid grid = scene();
  PatchLayout layout(grid.geometry());
  TraversabilityGrid out;
  averagePatchPredictions(grid, layout, std::vector<float>(layout.size(), 0.9f), impassableClassesFromTable(), out);
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(2.0, 2.0, ix, iy));
  EXPECT_EQ(out.state(out.index(ix, iy)), CellState::kLethal);
  EXPECT_EQ(out.toCostmapCosts()[out.index(ix, iy)], cost::kLethal);
  ASSERT_TRUE(grid.cellOf(0.0, 0.0, ix, iy));
  EXPECT_NEAR(out.value(out.index(ix, iy)), 0.9f, 1e-6);  // float32 mean of 25 patches: <= 5.6e-7 off
  EXPECT_EQ(out.toCostmapCosts()[out.index(ix, iy)], 25);  // round(0.1·252)
  const ClassMask only_bush = classMaskFromNames({"bush"});
  EXPECT_TRUE(only_bush[semantic::kBush]);
  EXPECT_FALSE(only_bush[semantic::kRock]);
  EXPECT_THROW(classMaskFromNames({"lava"}), std::invalid_argument);
}

TEST(Tns, FlatHighRockLethalRampBetweenHoleUnknown) {
  const LocalGrid grid = scene();
  TraversabilityGrid out;
  computeTns(grid, TnsConfig{}, out);
  auto at = [&](double x, double y) {
    int ix, iy;
    EXPECT_TRUE(grid.cellOf(x, y, ix, iy));
    return out.index(ix, iy);
  };
  EXPECT_GT(out.value(at(0.0, 0.0)), 0.95f);
  EXPECT_EQ(out.state(at(2.0, 2.0)), CellState::kLethal);
  EXPECT_EQ(out.state(at(-3.0, -3.0)), CellState::kUnknown);
  const float ramp = out.value(at(4.0, -3.5));  // 20° against a 30° limit
  EXPECT_GT(ramp, 0.4f);
  EXPECT_LT(ramp, 0.8f);
  // High grass looks like a 0.7 m obstacle to geometry: TNS marks it lethal (its known weakness).
  EXPECT_EQ(out.state(at(-1.5, 1.5)), CellState::kLethal);
  TnsConfig steep;
  steep.critical_slope_deg = 15.0;
  computeTns(grid, steep, out);
  EXPECT_EQ(out.state(at(4.0, -3.5)), CellState::kLethal);
  TnsConfig bad;
  bad.w_step = 0.9;
  EXPECT_THROW(computeTns(grid, bad, out), std::invalid_argument);
  bad = TnsConfig{};
  bad.critical_step = 0.0;
  EXPECT_THROW(computeTns(grid, bad, out), std::invalid_argument);
}

TEST(CostmapImage, RainbowEndsAndPng) {
  const cv::Vec3b red = rainbowColor(0.0f), purple = rainbowColor(1.0f), mid = rainbowColor(0.5f);
  EXPECT_EQ(red, cv::Vec3b(0, 0, 255));  // BGR
  EXPECT_GT(purple[0], 200);             // strong blue
  EXPECT_GT(purple[2], 100);             // and red: purple
  EXPECT_LT(purple[1], 10);
  EXPECT_GT(mid[1], 200);                // green in the middle
  const LocalGrid grid = scene();
  TraversabilityGrid out;
  computeTns(grid, TnsConfig{}, out);
  const std::string path = (std::filesystem::temp_directory_path() / "trav_tns_test.png").string();
  CostmapImageConfig cfg;
  cfg.transparent_unknown = true;
  cfg.title = "TNS";
  writeTraversabilityPng(out, path, cfg);
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.channels(), 4);
  EXPECT_EQ(img.cols, 400);
  EXPECT_THROW(writeTraversabilityPng(out, "/nonexistent-dir/x.png"), std::runtime_error);
}

TEST(CostmapImage, LethalCellsHaveTheirOwnColourApartFromTraversableZero) {
  // A traversable cell at t = 0 (the highest non-lethal cost) and a lethal one must not look alike.
  TraversabilityGrid g(GridGeometry::centered(0.3, 0.1, 0.1));  // 3 x 1 cells
  g.set(0, 0.0f);
  g.setLethal(1);
  CostmapImageConfig cfg;
  cfg.pixels_per_cell = 1;
  const cv::Mat img = renderTraversability(g, cfg);
  ASSERT_EQ(img.type(), CV_8UC4);
  // Cell ix is drawn at row cols - 1 - ix (x up); one row of cells, so column 0.
  auto bgr = [&](int ix) {
    const cv::Vec4b p = img.at<cv::Vec4b>(g.cols() - 1 - ix, 0);
    return cv::Vec3b(p[0], p[1], p[2]);
  };
  EXPECT_EQ(bgr(0), rainbowColor(0.0f));
  EXPECT_EQ(bgr(1), kLethalBgr);
  EXPECT_NE(bgr(1), rainbowColor(0.0f));
  EXPECT_EQ(bgr(2), cv::Vec3b(128, 128, 128));  // unknown
}

TEST(Pipeline, TnsEndToEndOnASyntheticFrame) {
  CostmapPipeline pipeline(PipelineConfig{}, std::make_unique<TnsMethod>());
  SemanticCloud cloud;
  for (double x = -4.975; x < 5.0; x += 0.05)
    for (double y = -4.975; y < 0.0; y += 0.05) cloud.push_back(point(x, y, 0.0, semantic::kGround));
  cloud.push_back(point(1.0, -1.0, 0.1, semantic::kTrunk));
  for (int i = 0; i < 30; ++i) cloud.push_back(point(1.02, -1.02, 0.05 * i, semantic::kTrunk));
  const TraversabilityGrid& out = pipeline.update(cloud, {0.5, 0.0});
  EXPECT_EQ(out.numKnown(), 100u * 50u);  // the right half (y < 0) was seen
  // The trunk's cell, and the cells whose window or neighbourhood sees the trunk's height (the
  // 5 × 5 window around it), are lethal; nothing further away.
  EXPECT_EQ(out.numLethal(), 25u);
  int ix, iy;
  ASSERT_TRUE(pipeline.grid().cellOf(1.02, -1.02, ix, iy));
  EXPECT_EQ(out.state(out.index(ix, iy)), CellState::kLethal);
  EXPECT_EQ(out.state(out.index(ix + 3, iy)), CellState::kTraversable);
  ASSERT_EQ(pipeline.times().stages.size(), 3u);
  EXPECT_EQ(pipeline.times().stages[0].first, "grid");
  EXPECT_EQ(pipeline.times().stages[2].first, "safety_net");
  EXPECT_NE(pipeline.times().toJson().find("\"tns_ms\""), std::string::npos);
  EXPECT_EQ(pipeline.gridStats().used_points, cloud.size());
  EXPECT_THROW(CostmapPipeline(PipelineConfig{}, nullptr), std::invalid_argument);
}

namespace {
using test::ConstantMethod;

// Flat ground with, all labelled ground (the semantics missed them): a 0.3 m box (a rock), a
// 0.1 m kerb (climbable), stones of 6 cm, and a 0.6 m high-grass patch labelled high grass.
SemanticCloud missedObstacleScene() {
  SemanticCloud cloud;
  forEachLatticePoint([&](double x, double y) {
    double z = 0.0;
    std::uint8_t cls = semantic::kGround;
    if (std::abs(x - 2.0) < 0.3 && std::abs(y - 2.0) < 0.3) z = 0.3;          // rock, seen as ground
    else if (x > -2.0 && x < -1.0 && y > -3.0 && y < 3.0) z = 0.1;            // kerb
    else if (std::abs(x - 3.0) < 0.5 && std::abs(y + 3.0) < 0.5) {           // stones
      z = 0.06 * ((int(std::floor(x * 20)) + int(std::floor(y * 20))) % 2);
      cls = semantic::kStone;
    } else if (x > 0.5 && x < 1.5 && y > -4.0 && y < -3.0) {                   // high grass
      for (int k = 0; k < 6; ++k) cloud.push_back(point(x, y, 0.1 * k, semantic::kHighGrass));
      return;
    }
    cloud.push_back(point(x, y, z, cls));
  });
  return cloud;
}
}  // namespace

TEST(SafetyNet, AMapCloudIsJudgedFromOnePointOn) {
  SafetyNetConfig net;
  ASSERT_GT(net.min_points, 1);
  const int column_min = net.column_min_points;
  useMapCloud(net);
  EXPECT_EQ(net.min_points, kMapCloudMinPoints);
  EXPECT_EQ(net.column_min_points, column_min);  // the column rule keeps its own minimum
  EXPECT_NO_THROW(net.validate());
}

TEST(SafetyNet, StepsBeyondTheVehicleAreLethalWhateverTheClass) {
  CostmapPipeline pipeline(PipelineConfig{}, std::make_unique<ConstantMethod>());
  const TraversabilityGrid& out = pipeline.update(missedObstacleScene(), {0.8, 0.0});
  auto state = [&](double x, double y) {
    int ix, iy;
    EXPECT_TRUE(pipeline.grid().cellOf(x, y, ix, iy));
    return out.state(out.index(ix, iy));
  };
  // The rock's top edge cells rise 0.3 m over the ground beside them: lethal although labelled ground.
  EXPECT_EQ(state(2.25, 2.0), CellState::kLethal);
  EXPECT_EQ(state(1.75, 2.25), CellState::kLethal);
  // The ground right beside the rock keeps its prediction: only the upper side of a step is marked.
  EXPECT_EQ(state(1.65, 2.0), CellState::kTraversable);
  EXPECT_EQ(state(2.0, 2.0), CellState::kLethal) << "the rock's flat top, followed from its rim";
  // A 0.1 m kerb, stones and the high grass (pushable) stay as predicted, and so does flat ground.
  EXPECT_EQ(state(-1.05, 0.0), CellState::kTraversable);
  EXPECT_EQ(state(3.0, -3.0), CellState::kTraversable);
  EXPECT_EQ(state(0.55, -3.5), CellState::kTraversable) << "the grass's edge rises 0.25 m, but grass is pushable";
  EXPECT_EQ(state(-4.0, 4.0), CellState::kTraversable);
  // The whole rock (0.6 m square: 6 × 6 cells) is what was added, and nothing else.
  EXPECT_EQ(pipeline.safetyNetCells(), out.numLethal());
  EXPECT_EQ(out.numLethal(), 36u);
}

namespace {
// A hillside rising `slope_deg` along x, labelled ground, with a 0.6 m square rock 0.3 m tall
// standing on it at (2, 2) (also labelled ground).
SemanticCloud rockOnSlope(double slope_deg) {
  SemanticCloud cloud;
  const double rise = std::tan(slope_deg * M_PI / 180.0);
  forEachLatticePoint([&](double x, double y) {
    double z = rise * x;
    if (std::abs(x - 2.0) < 0.3 && std::abs(y - 2.0) < 0.3) z += 0.3;
    cloud.push_back(point(x, y, z, semantic::kGround));
  });
  return cloud;
}
}  // namespace

TEST(SafetyNet, ReachSeesTheMiddleOfARockAndTheSlopeAllowanceSparesTheHillside) {
  auto lethalAt = [](const SafetyNetConfig& net, double slope_deg, double x, double y) {
    PipelineConfig c;
    c.safety_net = net;
    CostmapPipeline pipeline(c, std::make_unique<ConstantMethod>());
    const TraversabilityGrid& out = pipeline.update(rockOnSlope(slope_deg), {0.8, 0.0});
    int ix, iy;
    EXPECT_TRUE(pipeline.grid().cellOf(x, y, ix, iy));
    return std::make_pair(out.state(out.index(ix, iy)) == CellState::kLethal, out.numLethal());
  };
  SafetyNetConfig neighbours;  // the default: the 8 neighbours, no slope allowance
  neighbours.top_reach = 0.0;  // the rock's steps alone (its top is followed in the test below)
  SafetyNetConfig far = neighbours;
  far.reach = 0.3;
  SafetyNetConfig far_sloped = far;
  far_sloped.slope_allowance_deg = 25.0;
  // On flat ground the rock's flat middle is no step to its neighbours, but 0.3 m above the ground
  // two cells away.
  EXPECT_FALSE(lethalAt(neighbours, 0.0, 2.0, 2.0).first);
  EXPECT_TRUE(lethalAt(far, 0.0, 2.0, 2.0).first);
  EXPECT_EQ(lethalAt(far, 0.0, 2.0, 2.0).second, 36u) << "the whole rock (6 x 6 cells), nothing beside it";
  // A 25-degree hillside rises 0.047 m per cell (no step to the neighbours) but 0.14 m over 0.3 m:
  // without an allowance the long reach calls it a wall.
  EXPECT_FALSE(lethalAt(neighbours, 25.0, -3.0, -3.0).first);
  EXPECT_TRUE(lethalAt(far, 25.0, -3.0, -3.0).first);
  EXPECT_FALSE(lethalAt(far_sloped, 25.0, -3.0, -3.0).first);
  EXPECT_EQ(lethalAt(far_sloped, 0.0, 2.0, 2.0).second, 36u);
  // The rock on the hillside is still caught, middle included.
  EXPECT_TRUE(lethalAt(far_sloped, 25.0, 2.0, 2.0).first);
  EXPECT_TRUE(lethalAt(far_sloped, 25.0, 1.8, 1.8).first);

  PipelineConfig bad;
  bad.safety_net.reach = -0.1;
  EXPECT_THROW(CostmapPipeline(bad, std::make_unique<ConstantMethod>()), std::invalid_argument);
  bad.safety_net.reach = 0.3;
  bad.safety_net.slope_allowance_deg = 90.0;
  EXPECT_THROW(CostmapPipeline(bad, std::make_unique<ConstantMethod>()), std::invalid_argument);
}

namespace {
// Flat ground of 4 points per cell, all labelled ground, with a dome 0.8 m tall and 0.8 m in
// radius at (2, 0) (a bush the segmentation missed: steep at its rim, its cells within 0.6 m of its
// centre rise less than 0.13 m over each other), whose 0.3 m wide middle band has one point per
// cell and whose band 0.4 < y < 0.5 is labelled high grass; and a hillside at `slope_deg` beyond
// x = -1 (rising towards -x) with a 0.2 m stake at (-2.45, 0.05), one cell above its neighbours.
SemanticCloud domeAndHillside(double slope_deg) {
  SemanticCloud cloud;
  const double rise = std::tan(slope_deg * M_PI / 180.0);
  forEachLatticePoint([&](double x, double y) {
    const double r = std::hypot(x - 2.0, y);
    if (r < 0.8) {
      if (std::abs(y) < 0.15 && (std::fmod(x + 10.0, 0.1) > 0.05 || std::fmod(y + 10.0, 0.1) > 0.05)) return;
      const std::uint8_t cls = std::abs(y - 0.45) < 0.05 ? semantic::kHighGrass : semantic::kGround;
      cloud.push_back(point(x, y, 0.8 * std::sqrt(1.0 - r * r / 0.64), cls));
      return;
    }
    double z = x < -1.0 ? rise * (-1.0 - x) : 0.0;
    if (std::abs(x + 2.45) < 0.05 && std::abs(y - 0.05) < 0.05) z += 0.2;
    cloud.push_back(point(x, y, z, semantic::kGround));
  });
  return cloud;
}
}  // namespace

TEST(SafetyNet, FollowsAnObstaclesTopFromItsStepButNotAHillsideUp) {
  auto run = [](const SafetyNetConfig& net, double slope_deg, std::vector<std::pair<double, double>> at) {
    PipelineConfig c;
    c.safety_net = net;
    CostmapPipeline pipeline(c, std::make_unique<ConstantMethod>());
    const TraversabilityGrid& out = pipeline.update(domeAndHillside(slope_deg), {0.8, 0.0});
    std::vector<bool> lethal;
    for (const auto& [x, y] : at) {
      int ix, iy;
      EXPECT_TRUE(pipeline.grid().cellOf(x, y, ix, iy));
      lethal.push_back(out.state(out.index(ix, iy)) == CellState::kLethal);
    }
    return std::make_pair(lethal, out.numLethal());
  };
  // (x, y): the dome's middle (one point), a dense cell inside its rim, the ground beside it, the
  // stake, the hillside just above the stake and 0.5 m above it, a high-grass cell on the dome.
  const std::vector<std::pair<double, double>> at = {{2.05, 0.05}, {2.05, 0.25}, {1.15, 0.05}, {-2.45, 0.05},
                                                     {-2.65, 0.05}, {-2.95, 0.05}, {2.05, 0.45}};
  SafetyNetConfig steps_only;
  steps_only.top_reach = 0.0;
  const auto [plain, plain_n] = run(steps_only, 40.0, at);
  EXPECT_FALSE(plain[0]) << "the dome's middle rises little over its neighbours";
  EXPECT_FALSE(plain[1]);
  EXPECT_TRUE(plain[3]) << "the stake is a step";

  const auto [tops, tops_n] = run(SafetyNetConfig{}, 40.0, at);
  EXPECT_TRUE(tops[0]) << "followed from the rim, a cell of one point included";
  EXPECT_TRUE(tops[1]);
  EXPECT_FALSE(tops[2]) << "the ground beside the dome is not above the step's foot";
  EXPECT_TRUE(tops[3]);
  EXPECT_FALSE(tops[4]) << "a 40-degree hillside is not followed up from the stake";
  EXPECT_FALSE(tops[5]);
  EXPECT_GT(tops_n, plain_n + 60) << "the dome's inside is added";
  EXPECT_FALSE(tops[6]) << "a pushable class is not followed";
  SafetyNetConfig nothing_pushable;
  nothing_pushable.pushable_classes = ClassMask{};
  EXPECT_TRUE(run(nothing_pushable, 40.0, at).first[6]);

  SafetyNetConfig dense_only;
  dense_only.top_min_points = 3;
  EXPECT_FALSE(run(dense_only, 40.0, at).first[0]) << "the one-point middle needs top_min_points 1";
  EXPECT_TRUE(run(dense_only, 40.0, at).first[1]);
  SafetyNetConfig near;
  near.top_reach = 0.3;
  const auto [near_lethal, near_n] = run(near, 40.0, at);
  EXPECT_FALSE(near_lethal[0]) << "the middle is 0.7 m from the rim's foot";
  EXPECT_GT(near_n, plain_n) << "a ring inside the rim is followed";
  EXPECT_LT(near_n, tops_n);
  SafetyNetConfig level;
  level.top_slope_deg = 0.0;  // no slope taken off: the hillside is followed up from the stake
  EXPECT_TRUE(run(level, 40.0, at).first[5]);

  PipelineConfig bad;
  bad.safety_net.top_reach = 3.5;
  EXPECT_THROW(CostmapPipeline(bad, std::make_unique<ConstantMethod>()), std::invalid_argument);
  bad.safety_net.top_reach = NAN;
  EXPECT_THROW(CostmapPipeline(bad, std::make_unique<ConstantMethod>()), std::invalid_argument);
  bad.safety_net.top_reach = 1.0;
  bad.safety_net.top_slope_deg = 61.0;
  EXPECT_THROW(CostmapPipeline(bad, std::make_unique<ConstantMethod>()), std::invalid_argument);
  bad.safety_net.top_slope_deg = 15.0;
  bad.safety_net.top_min_points = 0;
  EXPECT_THROW(CostmapPipeline(bad, std::make_unique<ConstantMethod>()), std::invalid_argument);
}

TEST(SafetyNet, AtADropOffTheUpperGroundWithinTopReachIsLethal) {
  // Level ground 0.5 m up for x < 0, 0 m beyond: a drop-off along x = 0, all labelled ground.
  SemanticCloud cloud;
  forEachLatticePoint([&](double x, double y) { cloud.push_back(point(x, y, x < 0.0 ? 0.5 : 0.0, semantic::kGround)); });
  CostmapPipeline pipeline(PipelineConfig{}, std::make_unique<ConstantMethod>());
  const TraversabilityGrid& out = pipeline.update(cloud, {0.8, 0.0});
  auto lethal = [&](double x) {
    int ix, iy;
    EXPECT_TRUE(pipeline.grid().cellOf(x, 0.05, ix, iy));
    return out.state(out.index(ix, iy)) == CellState::kLethal;
  };
  EXPECT_TRUE(lethal(-0.05)) << "the upper edge is a step";
  EXPECT_TRUE(lethal(-0.55)) << "0.6 m from the foot: 0.5 - 0.6 tan 15° = 0.34 m above it";
  // Each cell keeps the foot of the step that reached it first, along a straight edge a diagonal
  // one: the band is 0.8 m wide, not top_reach's 1 m.
  EXPECT_TRUE(lethal(-0.75));
  EXPECT_FALSE(lethal(-0.85));
  EXPECT_FALSE(lethal(-1.25)) << "beyond top_reach of the foot";
  EXPECT_FALSE(lethal(0.05)) << "the lower side is not above anything";
}

TEST(SafetyNet, TheSpreadOfACellsOwnPointsIsJudgedOnlyWhenAskedFor) {
  // Flat ground, 4 points per cell, and in one cell 2 more points 0.3 m up (a thin stake, or two
  // noisy returns): its own points span 0.3 m, but its mean height is 0.1 m above its neighbours.
  SemanticCloud cloud;
  forEachLatticePoint([&](double x, double y) { cloud.push_back(point(x, y, 0.0, semantic::kGround)); });
  cloud.push_back(point(1.03, 1.03, 0.3, semantic::kGround));
  cloud.push_back(point(1.07, 1.07, 0.3, semantic::kGround));
  auto lethalCells = [&](bool own_points, bool& stake_lethal) {
    PipelineConfig c;
    c.safety_net.cell_height_difference = own_points;
    CostmapPipeline pipeline(c, std::make_unique<ConstantMethod>());
    const TraversabilityGrid& out = pipeline.update(cloud, {0.8, 0.0});
    int ix, iy;
    EXPECT_TRUE(pipeline.grid().cellOf(1.05, 1.05, ix, iy));
    EXPECT_NEAR(pipeline.grid().at(GridLayer::kHeightDiff, ix, iy), 0.3, 1e-4);
    stake_lethal = out.state(out.index(ix, iy)) == CellState::kLethal;
    return out.numLethal();
  };
  bool stake_lethal = true;
  EXPECT_EQ(lethalCells(false, stake_lethal), 0u) << "the default compares mean heights only";
  EXPECT_FALSE(stake_lethal);
  EXPECT_EQ(lethalCells(true, stake_lethal), 1u);
  EXPECT_TRUE(stake_lethal);
}

TEST(SafetyNet, OffSwitchMaxStepPushableClassesAndValidation) {
  PipelineConfig off;
  off.safety_net.enabled = false;
  CostmapPipeline plain(off, std::make_unique<ConstantMethod>());
  EXPECT_EQ(plain.update(missedObstacleScene(), {0.8, 0.0}).numLethal(), 0u);
  EXPECT_EQ(plain.times().stages.size(), 1u) << "the disabled net adds no stage";

  PipelineConfig low;
  low.safety_net.max_step = 0.05;  // a small robot: the kerb is a wall now
  CostmapPipeline small(low, std::make_unique<ConstantMethod>());
  const TraversabilityGrid& s = small.update(missedObstacleScene(), {0.8, 0.0});
  int ix, iy;
  ASSERT_TRUE(small.grid().cellOf(-1.05, 0.0, ix, iy));
  EXPECT_EQ(s.state(s.index(ix, iy)), CellState::kLethal);

  PipelineConfig grass_too;
  grass_too.safety_net.pushable_classes = ClassMask{};
  CostmapPipeline strict(grass_too, std::make_unique<ConstantMethod>());
  const TraversabilityGrid& g = strict.update(missedObstacleScene(), {0.8, 0.0});
  ASSERT_TRUE(strict.grid().cellOf(0.55, -3.5, ix, iy));
  EXPECT_EQ(g.state(g.index(ix, iy)), CellState::kLethal) << "the grass's edge is a step when grass is not pushable";

  PipelineConfig bad;
  bad.safety_net.max_step = 0.0;
  EXPECT_THROW(CostmapPipeline(bad, std::make_unique<ConstantMethod>()), std::invalid_argument);
  bad.safety_net.max_step = NAN;
  EXPECT_THROW(CostmapPipeline(bad, std::make_unique<ConstantMethod>()), std::invalid_argument);
}
