// costmapByLabel (costmap/label_report.hpp): each cell goes to the label with most of its points,
// and per label the cells, the known ones, the lethal ones and their mean t are counted.
#include <gtest/gtest.h>

#include <cmath>

#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/costmap/label_report.hpp"

using namespace trav_costmap;

namespace {

SemanticPoint at(float x, float y, std::uint32_t label) {
  SemanticPoint p;
  p.x = x, p.y = y, p.z = 0.0f;
  p.label = label;
  return p;
}

}  // namespace

TEST(LabelReport, CellsGoToTheirMajorityLabel) {
  GridGeometry g;
  g.size_x = g.size_y = 1.0;
  g.resolution = 0.5;
  g.origin_x = g.origin_y = 0.0;  // 2 × 2 cells: (0,0) (1,0) (0,1) (1,1)
  TraversabilityGrid grid(g);
  grid.setLethal(grid.index(0, 0));
  grid.set(grid.index(1, 0), 0.8f);
  grid.set(grid.index(0, 1), 0.4f);  // (1,1) stays unknown
  SemanticCloud cloud;
  // (0,0): tree 2 points against grass 1; (1,0): grass; (0,1): grass and tree tied: the lower id
  // (grass 3 < tree 4); (1,1): tree, unknown in the costmap.
  for (const SemanticPoint& p : {at(0.1f, 0.1f, 4), at(0.2f, 0.2f, 4), at(0.3f, 0.1f, 3), at(0.7f, 0.2f, 3),
                                 at(0.2f, 0.7f, 3), at(0.3f, 0.8f, 4), at(0.8f, 0.8f, 4),
                                 at(1.6f, 0.2f, 4), at(NAN, 0.2f, 4)})  // outside, not finite: ignored
    cloud.push_back(p);
  const std::vector<LabelCells> r = costmapByLabel(cloud, grid);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].label, 3u);
  EXPECT_EQ(std::make_tuple(r[0].cells, r[0].known, r[0].lethal), std::make_tuple(2u, 2u, 0u));
  EXPECT_NEAR(r[0].mean_t, (0.8 + 0.4) / 2, 1e-6);
  EXPECT_EQ(r[1].label, 4u);
  EXPECT_EQ(std::make_tuple(r[1].cells, r[1].known, r[1].lethal), std::make_tuple(2u, 1u, 1u));
  EXPECT_DOUBLE_EQ(r[1].mean_t, 0.0);
  EXPECT_DOUBLE_EQ(r[1].lethalShare(), 1.0);
  // With two points needed, the one-point cells (1,0) and (1,1) drop out.
  const std::vector<LabelCells> dense = costmapByLabel(cloud, grid, 2);
  ASSERT_EQ(dense.size(), 2u);
  EXPECT_EQ(dense[0].cells + dense[1].cells, 2u);
  // Points above max_z are what the pipeline dropped: the raised tree point no longer outvotes grass.
  cloud[0].z = 3.0f;
  EXPECT_EQ(costmapByLabel(cloud, grid, 1).at(1).cells, 2u);
  const std::vector<LabelCells> low = costmapByLabel(cloud, grid, 1, 2.0);
  EXPECT_EQ(low.at(0).cells, 3u);  // (0,0) is now a grass/tree tie: grass
  EXPECT_EQ(low.at(0).lethal, 1u);
}

TEST(LabelReport, LabelMapsKeepTheNamesOfTheirLabels) {
  const LabelMap m = LabelMap::fromYamlText("labels: {4: tree, 3: grass}\nmap: {tree: trunk, grass: low_grass, 9: rock}\n");
  EXPECT_EQ(m.labelName(4), "tree");
  EXPECT_EQ(m.labelName(3), "grass");
  EXPECT_EQ(m.labelName(9), "");
}
