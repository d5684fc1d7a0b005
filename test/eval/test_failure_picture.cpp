// The costmap under a failed trial's path and its picture (experiments.hpp costmapWindow,
// figures.hpp plotFailure / tilePictures).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/costmap/traversability_grid.hpp"
#include "trav_costmap/eval/figures.hpp"

using namespace trav_costmap;
using namespace trav_costmap::eval;

namespace {

// 20 m × 20 m at 0.1 m from (−10, −10): t rises with x from 0 to 1; lethal below y = −8; never
// observed above y = 8; a solid obstacle of the ground truth at x, y ∈ [2, 3) that the costmap
// holds lethal only in its left half.
struct Scene {
  WorldGrid wg{200, 200, 0.1, -10.0, -10.0};
  std::vector<float> t;
  std::vector<std::uint8_t> lethal;
  sim::GroundTruthGrid gt;
  Scene() : t(wg.size()), lethal(wg.size(), 0) {
    gt.cols = gt.rows = 200;
    gt.x0 = gt.y0 = -10.0;
    gt.label.assign(wg.size(), semantic::kGround);
    gt.traversable.assign(wg.size(), 1);
    for (int r = 0; r < wg.rows; ++r)
      for (int c = 0; c < wg.cols; ++c) {
        const std::size_t k = std::size_t(r) * wg.cols + c;
        const Eigen::Vector2d p = wg.centre(c, r);
        t[k] = float(c) / float(wg.cols - 1);
        if (p.y() < -8.0) lethal[k] = 1;
        if (p.y() > 8.0) t[k] = NAN;
        if (p.x() >= 2.0 && p.x() < 3.0 && p.y() >= 2.0 && p.y() < 3.0) {
          gt.traversable[k] = 0;
          if (p.x() < 2.5) lethal[k] = 1;
        }
      }
  }
};

}  // namespace

TEST(CostmapWindow, HoldsThePointsWithTheMarginClippedToTheGrid) {
  const Scene s;
  const CostmapWindow w = costmapWindow(s.wg, s.t, s.lethal, {{-1.0, -1.0}, {3.0, 2.0}}, 2.0);
  EXPECT_NEAR(w.grid.x0, -3.0, 1e-9);
  EXPECT_NEAR(w.grid.y0, -3.0, 1e-9);
  EXPECT_EQ(w.grid.cols, 81);  // x from −3 to 5: the cells of both ends
  EXPECT_EQ(w.grid.rows, 71);
  // Its cells are the grid's: t = c / 199 at grid column c.
  int c, r;
  ASSERT_TRUE(w.grid.cellOf(4.05, 0.05, c, r));
  EXPECT_FLOAT_EQ(w.t[std::size_t(r) * w.grid.cols + c], 140.0f / 199.0f);
  // Clipped: a margin past the grid's edge stops at it.
  const CostmapWindow edge = costmapWindow(s.wg, s.t, s.lethal, {{9.0, 9.0}}, 5.0);
  EXPECT_NEAR(edge.grid.x0 + edge.grid.cols * edge.grid.resolution, 10.0, 1e-9);
  EXPECT_NEAR(edge.grid.y0 + edge.grid.rows * edge.grid.resolution, 10.0, 1e-9);
  EXPECT_THROW(costmapWindow(s.wg, {1.0f}, s.lethal, {{0.0, 0.0}}, 1.0), std::invalid_argument);
  EXPECT_THROW(costmapWindow(s.wg, s.t, s.lethal, {}, 1.0), std::invalid_argument);
}

TEST(FailurePicture, ShowsTheCostmapTheMissedObstacleAndWhereItStopped) {
  const Scene s;
  const Trial trial{{-8.0, -6.0}, {8.0, 6.0}, 0.0};
  const std::vector<Eigen::Vector2d> path{{-8.0, -6.0}, {0.0, 0.0}, {1.5, 2.5}};
  const CostmapWindow w = costmapWindow(s.wg, s.t, s.lethal, {{-10.0, -10.0}, {10.0, 10.0}}, 0.0);
  const cv::Mat img = plotFailure(w, s.gt, path, trial, "ours seed 105 trial 3: collision; navigator following");
  ASSERT_EQ(img.type(), CV_8UC3);
  const int scale = 360 / 200 > 0 ? std::max(1, 360 / 200) : 1;
  const int head = img.rows - 200 * scale;  // the caption's two lines above the map
  ASSERT_GT(head, 30);
  // North up: world (x, y) at pixel (x − x0, rows − (y − y0)) · scale / resolution, below the caption.
  auto at = [&](double x, double y) {
    return img.at<cv::Vec3b>(head + int((10.0 - y) / 0.1 * scale), int((x + 10.0) / 0.1 * scale));
  };
  EXPECT_EQ(at(0.0, -9.0), kLethalBgr);                          // lethal: black
  EXPECT_EQ(at(0.0, 9.0), cv::Vec3b(150, 150, 150));             // never observed: grey
  EXPECT_EQ(at(2.75, 2.55), cv::Vec3b(255, 0, 255));             // the obstacle's half it missed
  EXPECT_EQ(at(2.25, 2.55), kLethalBgr);                         // the half it held lethal
  EXPECT_EQ(at(-6.0, 5.0), rainbowColor(s.t[std::size_t(150) * 200 + 40]));  // t in the rainbow
  const cv::Vec3b stop = at(1.5, 2.5);                            // the red cross where it stopped
  EXPECT_GT(stop[2], 200);
  EXPECT_LT(stop[1], 60);
  const cv::Mat sheet = tilePictures({img, img, img, img}, "failures\nlegend", 3);
  EXPECT_EQ(sheet.cols, 3 * (img.cols + 8));
  EXPECT_EQ(sheet.rows, 12 + 2 * 24 + 2 * (img.rows + 8));  // two title lines, two rows
}
