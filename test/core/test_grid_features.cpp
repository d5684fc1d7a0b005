// Grid features against geometry with known answers, and the fast implementation against the
// PCL-octree reference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "../common/clouds.hpp"
#include "trav_costmap/core/grid_features.hpp"
#include "testing/grid_features_reference.hpp"
#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/core/synthetic_scene.hpp"

using namespace trav_costmap;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

using test::point;

// Random points on the plane z = tan(slope) · (cos(az) x + sin(az) y) over [-h, h]².
SemanticCloud plane(double slope_deg, double azimuth_deg, double half, std::size_t n, double sigma,
                    std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half, half);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double t = std::tan(slope_deg * kDeg), ca = std::cos(azimuth_deg * kDeg), sa = std::sin(azimuth_deg * kDeg);
  SemanticCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng);
    c.push_back(point(x, y, t * (ca * x + sa * y) + sigma * noise(rng)));
  }
  return c;
}

GridGeometry smallGrid() { return GridGeometry::centered(2.0, 2.0, 0.1); }

struct Both {
  LocalGrid fast, ref;
  GridStats fast_stats, ref_stats;
};

Both computeBoth(const SemanticCloud& cloud, const GridGeometry& g, const GridFeatureConfig& cfg = {}) {
  Both b;
  GridFeatureExtractor ex(g, cfg);
  b.fast_stats = ex.compute(cloud, b.fast);
  b.ref_stats = computeGridFeaturesReference(cloud, g, cfg, b.ref);
  return b;
}

void expectSameGrids(const LocalGrid& a, const LocalGrid& b) {
  ASSERT_EQ(a.numCells(), b.numCells());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < a.numCells(); ++i) {
    const float ca = a.layer(GridLayer::kCount)[i], cb = b.layer(GridLayer::kCount)[i];
    ASSERT_EQ(ca, cb) << "cell " << i;
    if (ca == 0.0f) {
      EXPECT_TRUE(std::isnan(a.layer(GridLayer::kSlope)[i]));
      EXPECT_TRUE(std::isnan(b.layer(GridLayer::kSlope)[i]));
      continue;
    }
    ++compared;
    EXPECT_EQ(a.layer(GridLayer::kSemantic)[i], b.layer(GridLayer::kSemantic)[i]) << "cell " << i;
    EXPECT_NEAR(a.layer(GridLayer::kSlope)[i], b.layer(GridLayer::kSlope)[i], 1e-3) << "cell " << i;
    EXPECT_NEAR(a.layer(GridLayer::kFlatness)[i], b.layer(GridLayer::kFlatness)[i], 1e-6) << "cell " << i;
    EXPECT_NEAR(a.layer(GridLayer::kHeightDiff)[i], b.layer(GridLayer::kHeightDiff)[i], 1e-6) << "cell " << i;
    EXPECT_NEAR(a.layer(GridLayer::kMeanZ)[i], b.layer(GridLayer::kMeanZ)[i], 1e-6) << "cell " << i;
    for (auto l : {GridLayer::kRed, GridLayer::kGreen, GridLayer::kBlue})
      EXPECT_NEAR(a.layer(l)[i], b.layer(l)[i], 1e-3) << "cell " << i;
    for (auto l : {GridLayer::kGroundZ, GridLayer::kMinZ, GridLayer::kStackTopZ})  // the same code in both
      EXPECT_EQ(a.layer(l)[i], b.layer(l)[i]) << gridLayerName(l) << ", cell " << i;
  }
  EXPECT_GT(compared, 0u);
}

}  // namespace

class PlaneSlope : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(PlaneSlope, SlopeWithinATenthOfADegree) {
  const auto [slope, azimuth] = GetParam();
  const SemanticCloud cloud = plane(slope, azimuth, 1.0, 40000, 0.0, 7);
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  const GridStats stats = ex.compute(cloud, grid);
  EXPECT_EQ(stats.used_points, cloud.size());
  int checked = 0;
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      ASSERT_TRUE(grid.known(ix, iy));
      EXPECT_NEAR(grid.at(GridLayer::kSlope, ix, iy), slope, 0.1) << ix << "," << iy;
      EXPECT_GE(grid.at(GridLayer::kNormalZ, ix, iy), 0.0f);
      // A perfect plane is perfectly flat along its normal.
      EXPECT_LT(grid.at(GridLayer::kFlatness, ix, iy), 1e-5);
      EXPECT_LT(grid.at(GridLayer::kHeightDiff, ix, iy), 1e-5);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 400);  // border cells included: their window is clipped, the plane the same
}

INSTANTIATE_TEST_SUITE_P(KnownSlopes, PlaneSlope,
                         ::testing::Values(std::make_tuple(0.0, 0.0), std::make_tuple(10.0, 0.0),
                                           std::make_tuple(25.0, 90.0), std::make_tuple(45.0, 0.0),
                                           std::make_tuple(45.0, 90.0), std::make_tuple(25.0, 33.0),
                                           std::make_tuple(10.0, 200.0)));

TEST(GridFeatures, SlopeOfNoisyPlaneStaysClose) {
  const SemanticCloud cloud = plane(25.0, 60.0, 1.0, 80000, 0.002, 11);
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  ex.compute(cloud, grid);
  double sum = 0;
  for (int iy = 2; iy < grid.rows() - 2; ++iy)
    for (int ix = 2; ix < grid.cols() - 2; ++ix) sum += grid.at(GridLayer::kSlope, ix, iy);
  EXPECT_NEAR(sum / ((grid.rows() - 4) * (grid.cols() - 4)), 25.0, 0.1);
}

TEST(GridFeatures, FlatnessOfNoisyPlaneMatchesSigma) {
  const double sigma = 0.01;
  const SemanticCloud cloud = plane(0.0, 0.0, 0.5, 40000, sigma, 3);  // 400 points per cell
  GridFeatureExtractor ex(GridGeometry::centered(1.0, 1.0, 0.1));
  LocalGrid grid;
  ex.compute(cloud, grid);
  double mean_ratio = 0;
  for (int iy = 0; iy < grid.rows(); ++iy) {
    for (int ix = 0; ix < grid.cols(); ++ix) {
      const double n = grid.at(GridLayer::kCount, ix, iy);
      const double expected = sigma * std::sqrt(n / (n + 1.0));
      const double ratio = grid.at(GridLayer::kFlatness, ix, iy) / expected;
      EXPECT_NEAR(ratio, 1.0, 0.15) << ix << "," << iy;
      mean_ratio += ratio / grid.numCells();
    }
  }
  EXPECT_NEAR(mean_ratio, 1.0, 0.03);
}

TEST(GridFeatures, StepEdgeGivesTheStepHeight) {
  // A 0.2 m step along y at x = 0.05, the middle of the cells with ix = 10, sampled on a lattice.
  const double step = 0.2, edge = 0.05, spacing = 0.005;
  SemanticCloud cloud;
  for (double x = -1.0 + spacing / 2; x < 1.0; x += spacing)
    for (double y = -1.0 + spacing / 2; y < 1.0; y += spacing) cloud.push_back(point(x, y, x >= edge ? step : 0.0));
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  ex.compute(cloud, grid);
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(edge, 0.0, ix, iy));
  // The cell holds both levels. Along its window normal n = (n_x, 0, n_z) the lower half projects to
  // n_x·x and the upper half to n_x·x + n_z·step, for x in the cell: the extremes are analytic.
  const double nx = grid.at(GridLayer::kNormalX, ix, iy), nz = grid.at(GridLayer::kNormalZ, ix, iy);
  EXPECT_NEAR(grid.at(GridLayer::kNormalY, ix, iy), 0.0, 1e-6);
  EXPECT_LT(nx, -0.1);  // the fitted plane rises towards the step
  const double x0 = grid.cellCenter(ix, iy).x() - 0.05 + spacing / 2, x1 = x0 + 0.1 - spacing;
  const double lo[] = {nx * x0, nx * (edge - spacing / 2)};
  const double hi[] = {nx * (edge + spacing / 2) + nz * step, nx * x1 + nz * step};
  const double expected = std::max({lo[0], lo[1], hi[0], hi[1]}) - std::min({lo[0], lo[1], hi[0], hi[1]});
  EXPECT_NEAR(grid.at(GridLayer::kHeightDiff, ix, iy), expected, 1e-5);
  EXPECT_GT(grid.at(GridLayer::kHeightDiff, ix, iy), 0.5 * step);
  // Away from the step the ground is flat again.
  EXPECT_LT(grid.at(GridLayer::kHeightDiff, ix - 4, iy), 1e-5);
  EXPECT_LT(grid.at(GridLayer::kHeightDiff, ix + 4, iy), 1e-5);
  EXPECT_NEAR(grid.at(GridLayer::kSlope, ix - 4, iy), 0.0, 1e-3);
}

TEST(GridFeatures, VerticalPostGivesItsHeight) {
  // A 0.3 m post centred in a cell: by symmetry the window normal stays vertical and the height
  // difference is the post's height.
  SemanticCloud cloud;
  const double spacing = 0.01;
  for (double x = -1.0 + spacing / 2; x < 1.0; x += spacing)
    for (double y = -1.0 + spacing / 2; y < 1.0; y += spacing) cloud.push_back(point(x, y, 0.0));
  for (double z = 0.0; z <= 0.3 + 1e-9; z += 0.01) cloud.push_back(point(0.05, 0.05, z, semantic::kTrunk));
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  ex.compute(cloud, grid);
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(0.05, 0.05, ix, iy));
  EXPECT_NEAR(grid.at(GridLayer::kHeightDiff, ix, iy), 0.3, 1e-5);
  EXPECT_EQ(grid.at(GridLayer::kSemantic, ix, iy), semantic::kGround);  // 100 ground vs 31 trunk points
}

TEST(GridFeatures, DropsAndCountsBadPoints) {
  SemanticCloud cloud = plane(0.0, 0.0, 1.0, 1000, 0.0, 5);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  cloud.push_back(point(0.1, 0.1, nan));
  cloud.push_back(point(nan, 0.1, 0.0));
  cloud.push_back(point(0.1, inf, 0.0));
  cloud.push_back(point(0.1, 0.1, -inf));
  cloud.push_back(point(0.2, 0.2, 2.5));   // above the 2 m limit
  cloud.push_back(point(0.2, 0.2, 2.0));   // at the limit: kept
  cloud.push_back(point(5.0, 0.0, 0.0));   // outside the 2 m grid
  cloud.push_back(point(0.3, 0.3, 0.0));
  cloud.back().label = 200;                // not in the table: counted, used as unknown
  GridFeatureConfig keep_all;
  keep_all.overhang_height = 0.0;  // the point at 2 m would be an overhang
  GridFeatureExtractor ex(smallGrid(), keep_all);
  LocalGrid grid;
  const GridStats s = ex.compute(cloud, grid);
  EXPECT_EQ(s.input_points, cloud.size());
  EXPECT_EQ(s.dropped_nonfinite, 4u);
  EXPECT_EQ(s.dropped_too_high, 1u);
  EXPECT_EQ(s.dropped_outside, 1u);
  EXPECT_EQ(s.unknown_label_points, 1u);
  EXPECT_EQ(s.used_points, 1000u + 2u);
  const GridStats r = computeGridFeaturesReference(cloud, smallGrid(), keep_all, grid);
  EXPECT_EQ(r.dropped_nonfinite, s.dropped_nonfinite);
  EXPECT_EQ(r.dropped_too_high, s.dropped_too_high);
  EXPECT_EQ(r.dropped_outside, s.dropped_outside);
  EXPECT_EQ(r.used_points, s.used_points);
  EXPECT_EQ(r.unknown_label_points, s.unknown_label_points);
  EXPECT_NE(s.toJson().find("\"dropped_nonfinite\": 4"), std::string::npos);
}

TEST(GridFeatures, MaxHeightIsAParameter) {
  SemanticCloud cloud = plane(0.0, 0.0, 1.0, 100, 0.0, 5);
  cloud.push_back(point(0.0, 0.0, 1.0));
  GridFeatureConfig cfg;
  cfg.max_height = 0.5;
  GridFeatureExtractor ex(smallGrid(), cfg);
  LocalGrid grid;
  EXPECT_EQ(ex.compute(cloud, grid).dropped_too_high, 1u);
}

TEST(GridFeatures, EmptyCloudGivesAllUnknown) {
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  const GridStats s = ex.compute(SemanticCloud{}, grid);
  EXPECT_EQ(s.known_cells, 0u);
  EXPECT_EQ(grid.numKnownCells(), 0u);
  for (auto l : {GridLayer::kSlope, GridLayer::kFlatness, GridLayer::kHeightDiff, GridLayer::kSemantic})
    for (std::size_t i = 0; i < grid.numCells(); ++i) EXPECT_TRUE(std::isnan(grid.layer(l)[i]));
  const GridStats r = computeGridFeaturesReference(SemanticCloud{}, smallGrid(), {}, grid);
  EXPECT_EQ(r.known_cells, 0u);
}

TEST(GridFeatures, ReusedExtractorForgetsThePreviousCloud) {
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  ex.compute(plane(30.0, 0.0, 1.0, 20000, 0.0, 1), grid);
  const SemanticCloud second = plane(5.0, 90.0, 0.5, 5000, 0.0, 2);
  ex.compute(second, grid);
  LocalGrid fresh;
  GridFeatureExtractor(smallGrid()).compute(second, fresh);
  for (std::size_t i = 0; i < grid.numCells(); ++i) {
    EXPECT_EQ(grid.layer(GridLayer::kCount)[i], fresh.layer(GridLayer::kCount)[i]);
    if (fresh.layer(GridLayer::kCount)[i] > 0) {
      EXPECT_EQ(grid.layer(GridLayer::kSlope)[i], fresh.layer(GridLayer::kSlope)[i]);
    }
  }
}

TEST(GridFeatures, FewPointsGiveTheDefaultNormal) {
  SemanticCloud cloud;
  cloud.push_back(point(0.05, 0.05, 0.3));
  cloud.push_back(point(0.06, 0.02, 0.0));  // two points in the window: below min_normal_points
  cloud.push_back(point(-0.75, -0.75, 0.0));
  for (int i = 0; i < 5; ++i) cloud.push_back(point(0.85, 0.45 + 0.01 * i, 0.1 * i));  // a line
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  ex.compute(cloud, grid);
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(0.05, 0.05, ix, iy));
  EXPECT_EQ(grid.at(GridLayer::kSlope, ix, iy), 0.0f);
  EXPECT_NEAR(grid.at(GridLayer::kHeightDiff, ix, iy), 0.3, 1e-6);  // along e_z
  ASSERT_TRUE(grid.cellOf(0.85, 0.45, ix, iy));
  EXPECT_EQ(grid.at(GridLayer::kNormalZ, ix, iy), 1.0f);
  ASSERT_TRUE(grid.cellOf(-0.75, -0.75, ix, iy));
  EXPECT_EQ(grid.at(GridLayer::kFlatness, ix, iy), 0.0f);  // one point: flat by definition
  LocalGrid ref;
  computeGridFeaturesReference(cloud, smallGrid(), {}, ref);
  expectSameGrids(grid, ref);
}

TEST(GridFeatures, MajorityClassIgnoresUnknownAndBreaksTiesToSmallerId) {
  SemanticCloud cloud;
  for (int i = 0; i < 5; ++i) cloud.push_back(point(0.01 + 0.01 * i, 0.01, 0.0, semantic::kUnknown));
  for (int i = 0; i < 2; ++i) cloud.push_back(point(0.02, 0.02 + 0.01 * i, 0.0, semantic::kRock));
  for (int i = 0; i < 2; ++i) cloud.push_back(point(0.03, 0.04 + 0.01 * i, 0.0, semantic::kTrail));
  cloud.push_back(point(0.55, 0.55, 0.0, semantic::kUnknown));
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  ex.compute(cloud, grid);
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(0.01, 0.01, ix, iy));
  EXPECT_EQ(grid.at(GridLayer::kSemantic, ix, iy), semantic::kTrail);
  ASSERT_TRUE(grid.cellOf(0.55, 0.55, ix, iy));
  EXPECT_EQ(grid.at(GridLayer::kSemantic, ix, iy), semantic::kUnknown);
}

TEST(GridFeatures, ColourIsTheMeanClassColourNotTheCloudsRgb) {
  SemanticCloud cloud;
  cloud.push_back(point(0.01, 0.01, 0.0, semantic::kRock));
  cloud.back().rgba = 0x00ff0000;  // camera colour: ignored
  cloud.push_back(point(0.02, 0.01, 0.0, semantic::kBush));
  cloud.back().rgba = 0xff0000ff;
  cloud.push_back(point(0.03, 0.01, 0.0, 0));
  cloud.back().label = 99;  // outside the table: unknown, black
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  ex.compute(cloud, grid);
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(0.01, 0.01, ix, iy));
  const SemanticClass &rock = semanticClass(semantic::kRock), &bush = semanticClass(semantic::kBush);
  EXPECT_FLOAT_EQ(grid.at(GridLayer::kRed, ix, iy), (rock.r + bush.r) / 3.0f);
  EXPECT_FLOAT_EQ(grid.at(GridLayer::kGreen, ix, iy), (rock.g + bush.g) / 3.0f);
  EXPECT_FLOAT_EQ(grid.at(GridLayer::kBlue, ix, iy), (rock.b + bush.b) / 3.0f);
  LocalGrid reference;
  computeGridFeaturesReference(cloud, smallGrid(), {}, reference);
  EXPECT_FLOAT_EQ(reference.at(GridLayer::kRed, ix, iy), (rock.r + bush.r) / 3.0f);
  EXPECT_FLOAT_EQ(reference.at(GridLayer::kBlue, ix, iy), (rock.b + bush.b) / 3.0f);
}

TEST(GridFeatures, FastMatchesReferenceOnTheSyntheticScene) {
  SyntheticSceneConfig scene;
  scene.num_points = 60000;
  const Both b = computeBoth(makeSyntheticScene(scene), GridGeometry::centered(10.0, 10.0, 0.1));
  EXPECT_EQ(b.fast_stats.known_cells, b.ref_stats.known_cells);
  EXPECT_EQ(b.fast_stats.used_points, b.ref_stats.used_points);
  expectSameGrids(b.fast, b.ref);
}

TEST(GridFeatures, FastMatchesReferenceOnRandomClouds) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.3, 1.3), z(-0.5, 0.8);
    std::uniform_int_distribution<int> cls(0, 12);
    SemanticCloud cloud;
    for (int i = 0; i < 8000; ++i) {
      cloud.push_back(point(u(rng), u(rng), z(rng)));
      cloud.back().label = static_cast<std::uint32_t>(cls(rng));
      cloud.back().rgba = rng() & 0xffffff;
    }
    GridFeatureConfig cfg;
    cfg.window_size = 0.1 + 0.2 * seed;  // 3×3, 5×5 and 7×7 windows
    SCOPED_TRACE(seed);
    const Both b = computeBoth(cloud, smallGrid(), cfg);
    expectSameGrids(b.fast, b.ref);
  }
}

TEST(GridFeatures, FastMatchesReferenceAtTheBorderAndOffCentre) {
  GridGeometry g;
  g.size_x = 1.5;
  g.size_y = 0.7;
  g.resolution = 0.05;
  g.origin_x = 0.2;
  g.origin_y = -0.45;
  // A rough surface that extends past the grid on every side: border windows are clipped.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.5, 2.5);
  SemanticCloud cloud;
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng), y = u(rng) - 1.0;
    cloud.push_back(point(x, y, 0.2 * std::sin(3 * x) * std::cos(5 * y) + 0.01 * std::sin(40 * x * y)));
  }
  const Both b = computeBoth(cloud, g);
  EXPECT_GT(b.fast_stats.dropped_outside, 0u);
  expectSameGrids(b.fast, b.ref);
}

TEST(GridFeatures, BadParametersNameThemselves) {
  auto message = [](const GridGeometry& g, const GridFeatureConfig& c) {
    try {
      GridFeatureExtractor ex(g, c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  GridFeatureConfig c;
  c.window_size = 0.05;  // smaller than a 0.1 m cell
  EXPECT_NE(message(GridGeometry{}, c).find("window_size"), std::string::npos);
  c = GridFeatureConfig{};
  c.window_size = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(GridGeometry{}, c).find("window_size"), std::string::npos);
  c = GridFeatureConfig{};
  c.min_normal_points = 2;
  EXPECT_NE(message(GridGeometry{}, c).find("min_normal_points"), std::string::npos);
  c = GridFeatureConfig{};
  c.max_height = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(GridGeometry{}, c).find("max_height"), std::string::npos);
  GridGeometry g;
  g.resolution = -0.1;
  EXPECT_NE(message(g, GridFeatureConfig{}).find("resolution"), std::string::npos);
  LocalGrid out;
  EXPECT_THROW(computeGridFeaturesReference(SemanticCloud{}, g, {}, out), std::invalid_argument);
}

TEST(GridFeatures, WindowOfOneCell) {
  GridFeatureConfig cfg;
  cfg.window_size = 0.1;
  EXPECT_EQ(cfg.halfWindowCells(0.1), 0);
  EXPECT_EQ(GridFeatureConfig{}.halfWindowCells(0.1), 2);  // the paper's 0.5 m: 5 × 5 cells
  cfg.window_size = 0.4;
  EXPECT_EQ(cfg.halfWindowCells(0.1), 2);  // even ratios round up to the next odd count
  cfg.window_size = 0.3;
  EXPECT_EQ(cfg.halfWindowCells(0.1), 1);
  cfg.window_size = 0.1;
  const Both b = computeBoth(plane(20.0, 45.0, 1.0, 20000, 0.003, 4), smallGrid(), cfg);
  expectSameGrids(b.fast, b.ref);
}

namespace {
// Flat ground at z = -1 m (4 points per cell) over the 2 m grid, except where `hidden` is true.
template <typename Hidden>
SemanticCloud groundAtMinusOne(Hidden&& hidden) {
  SemanticCloud cloud;
  for (double x = -0.975; x < 1.0; x += 0.05)
    for (double y = -0.975; y < 1.0; y += 0.05)
      if (!hidden(x, y)) cloud.push_back(point(x, y, -1.0));
  return cloud;
}
}  // namespace

TEST(GridVerticalStructure, CanopyOverTheGroundIsDroppedAndHiddenGroundTakenFromTheNeighbours) {
  // Canopy 2.5–3 m above the ground over x > 0; under x in (0.3, 0.5) the ground is hidden.
  auto hidden = [](double x, double) { return x > 0.3 && x < 0.5; };
  SemanticCloud cloud = groundAtMinusOne(hidden);
  std::size_t canopy = 0;
  for (double x = 0.025; x < 1.0; x += 0.05)
    for (double y = -0.975; y < 1.0; y += 0.05)
      for (double h : {2.5, 2.75, 3.0}) {
        cloud.push_back(point(x, y, -1.0 + h, semantic::kCanopy));
        ++canopy;
      }
  const Both b = computeBoth(cloud, smallGrid());
  expectSameGrids(b.fast, b.ref);
  EXPECT_EQ(b.fast_stats.dropped_overhang, canopy);
  EXPECT_EQ(b.ref_stats.dropped_overhang, canopy);
  int ix, iy;
  ASSERT_TRUE(b.fast.cellOf(0.75, 0.05, ix, iy));
  EXPECT_EQ(b.fast.at(GridLayer::kMeanZ, ix, iy), -1.0f) << "the canopy does not raise the ground";
  EXPECT_EQ(b.fast.at(GridLayer::kSemantic, ix, iy), semantic::kGround);
  EXPECT_EQ(b.fast.at(GridLayer::kStackTopZ, ix, iy), -1.0f);
  ASSERT_TRUE(b.fast.cellOf(0.35, 0.05, ix, iy));
  EXPECT_FALSE(b.fast.known(ix, iy)) << "canopy alone, joined to the canopy over the ground: an overhang";
  // The hidden ground's neighbours give its ground: 0.1 m away along x at 45°.
  GridFeatureConfig keep_all;
  keep_all.overhang_height = 0.0;
  GridFeatureExtractor ex(smallGrid(), keep_all);
  LocalGrid all;
  EXPECT_EQ(ex.compute(cloud, all).dropped_overhang, 0u);
  EXPECT_NEAR(all.at(GridLayer::kGroundZ, ix, iy), -1.0 + 0.1, 1e-6);
  EXPECT_NEAR(all.at(GridLayer::kMinZ, ix, iy), -1.0 + 2.5, 1e-6);
  EXPECT_GT(all.at(GridLayer::kMeanZ, ix, iy), 1.0f);
}

TEST(GridVerticalStructure, TheTopOfABlockSeenFromItsSideKeepsItsPoints) {
  // A block 1 m tall over x in (0.2, 0.6): its front face (x = 0.21) from the ground up and its top;
  // the ground behind the face is hidden. The top's cells hold points 1 m above the ground beside
  // them, like canopy, but join no overhang seen over the ground: they are kept.
  SemanticCloud cloud = groundAtMinusOne([](double x, double) { return x > 0.2 && x < 0.6; });
  for (double y = -0.975; y < 1.0; y += 0.05) {
    for (double h = 0.0; h <= 1.0 + 1e-9; h += 0.05) cloud.push_back(point(0.21, y, -1.0 + h));
    for (double x = 0.225; x < 0.6; x += 0.05) cloud.push_back(point(x, y, 0.0));
  }
  const Both b = computeBoth(cloud, smallGrid());
  expectSameGrids(b.fast, b.ref);
  EXPECT_EQ(b.fast_stats.dropped_overhang, 0u);
  int ix, iy;
  ASSERT_TRUE(b.fast.cellOf(0.45, 0.05, ix, iy));
  EXPECT_EQ(b.fast.at(GridLayer::kMeanZ, ix, iy), 0.0f);
  ASSERT_TRUE(b.fast.cellOf(0.21, 0.05, ix, iy));
  EXPECT_EQ(b.fast.at(GridLayer::kMinZ, ix, iy), -1.0f);
  EXPECT_NEAR(b.fast.at(GridLayer::kStackTopZ, ix, iy), 0.0, 1e-6) << "the face is one stack";
}

TEST(GridVerticalStructure, StacksJoinAcrossGapsUpToStackMaxGap) {
  // One cell: ground, then points 0.3 m apart up to 0.9 m, then a gap of 0.6 m and points at 1.5 m.
  SemanticCloud cloud = groundAtMinusOne([](double, double) { return false; });
  for (double h : {0.3, 0.6, 0.9, 1.5}) cloud.push_back(point(0.05, 0.05, -1.0 + h));
  GridFeatureExtractor ex(smallGrid());
  LocalGrid grid;
  EXPECT_EQ(ex.compute(cloud, grid).dropped_overhang, 1u) << "the point above the gap";
  int ix, iy;
  ASSERT_TRUE(grid.cellOf(0.05, 0.05, ix, iy));
  EXPECT_NEAR(grid.at(GridLayer::kStackTopZ, ix, iy), -1.0 + 0.9, 1e-6);
  GridFeatureConfig tight;
  tight.stack_max_gap = 0.1;  // the 0.3 m gaps now separate
  GridFeatureExtractor ex2(smallGrid(), tight);
  EXPECT_EQ(ex2.compute(cloud, grid).dropped_overhang, 2u) << "0.9 and 1.5 m; 0.3 and 0.6 m are below 0.6 m";
  EXPECT_NEAR(grid.at(GridLayer::kStackTopZ, ix, iy), -1.0, 1e-6);
}

TEST(GridVerticalStructure, BadParametersNameThemselves) {
  auto message = [](const GridFeatureConfig& c) {
    try {
      c.validate(0.1);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  GridFeatureConfig c;
  EXPECT_EQ(message(c), "no exception");
  c.overhang_height = 0.05;
  EXPECT_NE(message(c).find("overhang_height"), std::string::npos);
  c = GridFeatureConfig{};
  c.ground_reach = -0.1;
  EXPECT_NE(message(c).find("ground_reach"), std::string::npos);
  c = GridFeatureConfig{};
  c.ground_slope_deg = 90.0;
  EXPECT_NE(message(c).find("ground_slope_deg"), std::string::npos);
  c = GridFeatureConfig{};
  c.stack_max_gap = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(c).find("stack_max_gap"), std::string::npos);
}
