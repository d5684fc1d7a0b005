// trav_dataset --semantics segmenter: the cloud of a recorded camera frame with Fast-SCNN's classes
// (seg::FrameSegmenter) gives patches whose semantic layer differs from the true classes' exactly
// where Fast-SCNN (with the obstacle-label spreading) errs, and is the same everywhere else.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "trav_costmap/core/grid_features.hpp"
#include "trav_costmap/core/local_grid.hpp"
#include "trav_costmap/costmap/patches.hpp"
#include "trav_costmap/seg/frame_segmenter.hpp"
#include "trav_costmap/seg/obstacle_spread.hpp"
#include "trav_costmap/seg/segmenter.hpp"
#include "trav_costmap/seg/semantic_cloud.hpp"
#include "trav_costmap/sim/camera.hpp"
#include "trav_costmap/sim/simulator.hpp"

using namespace trav_costmap;

namespace {

const std::string kWeights = std::string(TRAV_SOURCE_DIR) + "/weights/fastscnn.safetensors";

// One frame of the data set's camera (320 x 240) on the hill, seed 12 (the cost network's test
// seed: neither Fast-SCNN's training seeds 1-4 nor the evaluation's), the third frame at 2 Hz.
sim::CameraFrame hillFrame() {
  sim::SimConfig c = sim::loadSimConfig("hill", 12, "", sim::defaultDataDir());
  c.camera.width = 320;
  c.camera.height = 240;
  c.camera.rate = 2;
  c.validate();
  sim::Simulator simulator(c);
  struct Grab : sim::SensorSink {
    sim::CameraFrame frame;
    int frames = 0;
    void onCamera(const sim::CameraFrame& f) override {
      if (++frames == 3) frame = f;
    }
  } grab;
  simulator.setSink(&grab);
  simulator.setCommand(0.8, 0.1);
  simulator.run(1.7);
  if (grab.frames < 3) throw std::runtime_error("the simulator gave " + std::to_string(grab.frames) + " camera frames");
  return grab.frame;
}

// The optical-frame cloud moved into base_link, where the recording's own cloud is.
SemanticCloud inBase(SemanticCloud cloud, const sim::CameraFrame& f) {
  const Eigen::Isometry3f T = (f.base_from_camera * Eigen::Isometry3d(sim::opticalToLink())).cast<float>();
  for (auto& p : cloud) p.getVector3fMap() = T * p.getVector3fMap();
  return cloud;
}

// The semantic layers of the 10 m grid the costmap and the data set's patches are cut from.
constexpr GridLayer kSemanticLayers[] = {GridLayer::kSemantic, GridLayer::kRed, GridLayer::kGreen, GridLayer::kBlue};

}  // namespace

TEST(SegmenterPatches, DifferFromTheTrueClassesExactlyWhereFastScnnErrs) {
  ASSERT_TRUE(std::filesystem::exists(kWeights)) << "missing shipped weights " << kWeights;
  const sim::CameraFrame f = hillFrame();
  const cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
  const cv::Mat depth(f.height, f.width, CV_32FC1, const_cast<float*>(f.depth.data()));
  const cv::Mat truth_labels(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.semantic.data()));
  // The simulator's rays pass through pixel centres: principal point cx - 0.5 in the ROS convention.
  const seg::PinholeIntrinsics k{f.fx, f.fy, f.cx - 0.5, f.cy - 0.5};

  seg::FrameSegmenter frames(kWeights);
  const SemanticCloud seg_optical = frames.cloud(rgb, depth, k);
  const SemanticCloud seg_cloud = inBase(seg_optical, f);
  // The true classes through the same back-projection: the recording's cloud (it equals this to
  // < 0.1 mm, SemanticCloud.ReproducesTheSimulatorsCloudFromItsImages).
  const SemanticCloud truth_cloud = inBase(seg::semanticCloudFromImages(rgb, depth, truth_labels, k), f);
  EXPECT_EQ(frames.frames(), 1u);
  // The pixel each point came from (back through the intrinsics).
  auto pixelOf = [&](const SemanticPoint& p) {
    const int u = int(std::lround(p.x / p.z * k.fx + k.cx)), v = int(std::lround(p.y / p.z * k.fy + k.cy));
    return std::pair<int, int>{u, v};
  };

  // Its labels are the run-time ones: the segmentation node's segment + spreadObstacleLabels with
  // its default parameters.
  seg::Segmenter segmenter(kWeights);
  cv::Mat node_labels = segmenter.segment(rgb);
  const std::size_t spread = seg::spreadObstacleLabels(node_labels, depth, k.fx, seg::ObstacleSpreadConfig{});
  EXPECT_EQ(cv::countNonZero(node_labels != frames.labels()), 0) << "labels differ from the segmentation node's";

  // Same pixels, same points, in the same order; only labels (and their display colours) differ.
  ASSERT_EQ(seg_cloud.size(), truth_cloud.size());
  ASSERT_GT(seg_cloud.size(), 20000u);
  LocalGrid index_grid(GridGeometry::centered(10.0, 10.0, 0.1));
  std::vector<char> erring(index_grid.numCells(), 0);
  std::size_t wrong_points = 0;
  for (std::size_t i = 0; i < seg_cloud.size(); ++i) {
    ASSERT_EQ(seg_cloud[i].getVector3fMap(), truth_cloud[i].getVector3fMap()) << "point " << i;
    // Each point carries its pixel's run-time label; the truth's its pixel's true class.
    const auto [u, v] = pixelOf(seg_optical[i]);
    ASSERT_EQ(seg_cloud[i].label, node_labels.at<std::uint8_t>(v, u)) << "point " << i << ", pixel " << u << ", " << v;
    ASSERT_EQ(truth_cloud[i].label, truth_labels.at<std::uint8_t>(v, u)) << "point " << i;
    if (node_labels.at<std::uint8_t>(v, u) == truth_labels.at<std::uint8_t>(v, u)) continue;
    ++wrong_points;
    int ix, iy;
    if (index_grid.cellOf(seg_cloud[i].x, seg_cloud[i].y, ix, iy)) erring[index_grid.index(ix, iy)] = 1;
  }
  const double wrong_share = double(wrong_points) / double(seg_cloud.size());
  EXPECT_GT(wrong_share, 0.005) << "Fast-SCNN should err on some of the frame's points";
  EXPECT_LT(wrong_share, 0.3) << "Fast-SCNN should label most points right";

  GridFeatureExtractor extractor(index_grid.geometry());
  LocalGrid seg_grid, truth_grid;
  extractor.compute(seg_cloud, seg_grid);
  extractor.compute(truth_cloud, truth_grid);
  std::size_t differing = 0, erring_known = 0, known = 0;
  for (int iy = 0; iy < seg_grid.rows(); ++iy) {
    for (int ix = 0; ix < seg_grid.cols(); ++ix) {
      ASSERT_EQ(seg_grid.known(ix, iy), truth_grid.known(ix, iy));
      if (!seg_grid.known(ix, iy)) continue;
      ++known;
      const bool errs = erring[seg_grid.index(ix, iy)];
      erring_known += errs;
      bool differs = false;
      for (GridLayer l : kSemanticLayers) differs |= seg_grid.at(l, ix, iy) != truth_grid.at(l, ix, iy);
      differing += differs;
      // Elsewhere bit for bit the same: the same points with the same classes.
      if (!errs) EXPECT_FALSE(differs) << "cell " << ix << ", " << iy << " differs without a mislabelled point";
    }
  }
  // A cell with a mislabelled point takes another mean colour unless its changes cancel out (one
  // point ground -> trail, another trail -> ground): nearly every erring cell differs.
  EXPECT_LE(differing, erring_known);
  EXPECT_GE(double(differing), 0.9 * double(erring_known));
  EXPECT_GT(differing, 20u) << "of " << known << " known cells";
  EXPECT_LT(differing, known / 2) << "of " << known << " known cells";

  // The patches the data set stores (1 m, every 0.2 m) carry those layers as their colour channels.
  const PatchLayout layout(seg_grid.geometry(), PatchConfig{});
  std::vector<float> seg_patches, truth_patches;
  extractPatches(seg_grid, layout, seg_patches);
  extractPatches(truth_grid, layout, truth_patches);
  ASSERT_EQ(seg_patches.size(), truth_patches.size());
  std::size_t colour_floats = 0, geometry_floats = 0;
  const std::size_t plane = layout.patchFloats() / kPatchChannels;
  for (std::size_t i = 0; i < seg_patches.size(); ++i) {
    const int channel = int((i % layout.patchFloats()) / plane);
    const bool same = seg_patches[i] == truth_patches[i] || (std::isnan(seg_patches[i]) && std::isnan(truth_patches[i]));
    if (same) continue;
    (channel <= int(PatchChannel::kBlue) ? colour_floats : geometry_floats)++;
  }
  EXPECT_GT(colour_floats, 0u);
  EXPECT_EQ(geometry_floats, 0u) << "the geometry channels must not depend on the classes";
  // What trav_dataset reports of a segmenter drive: the share of pixels with a depth return where
  // the labels agree with the simulator's semantic image.
  seg::LabelAgreement agreement;
  agreement.add(frames.labels(), truth_labels, depth);
  std::size_t with_depth = 0, agreeing = 0;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      if (!(depth.at<float>(v, u) > 0.0f)) continue;
      ++with_depth;
      agreeing += node_labels.at<std::uint8_t>(v, u) == truth_labels.at<std::uint8_t>(v, u);
    }
  }
  EXPECT_EQ(agreement.compared, with_depth);
  EXPECT_EQ(agreement.agreeing, agreeing);
  EXPECT_THROW(agreement.add(frames.labels(), truth_labels(cv::Rect(0, 0, 8, 8)), depth), std::invalid_argument);
  RecordProperty("agreement", std::to_string(agreement.share()));
  RecordProperty("mislabelled_point_share", std::to_string(wrong_share));
  RecordProperty("spread_pixels", std::to_string(spread));
  RecordProperty("differing_cells", std::to_string(differing));
  RecordProperty("known_cells", std::to_string(known));
}
