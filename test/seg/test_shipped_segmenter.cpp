// The shipped segmentation weights (weights/fastscnn.safetensors): the Eigen engine reproduces
// PyTorch's logits on a committed image within 1e-4 (fixture written by make_golden_fastscnn.py), and
// segments frames the simulator renders at the evaluation seeds (never used in training) about as
// well as the model card says. Skipped, saying so, where the weights are absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "trav_costmap/seg/segmenter.hpp"
#include "trav_costmap/sim/simulator.hpp"

using namespace trav_costmap;

namespace {
const std::string kWeights = std::string(TRAV_SOURCE_DIR) + "/weights/fastscnn.safetensors";
const std::string kGolden = std::string(TRAV_TEST_DATA_DIR) + "/fastscnn_shipped_golden.safetensors";
/// Pixel accuracy the test requires of a held-out frame: below the model card's pixel accuracy on
/// the 360 evaluation images (see weights/MODEL_CARD.md), with a margin for one frame's variation.
constexpr double kMinPixelAccuracy = 0.80;
}  // namespace

TEST(ShippedSegmenter, ReproducesPyTorch) {
  // The weights ship with the repository: their absence is a failure, not a reason to skip.
  ASSERT_TRUE(std::filesystem::exists(kWeights)) << "missing shipped weights " << kWeights;
  ASSERT_TRUE(std::filesystem::exists(kGolden)) << "missing golden file " << kGolden;
  const auto g = nn::SafetensorsFile::load(kGolden);
  nn::FastScnn net = nn::FastScnn::fromFile(kWeights, 2);
  const auto& s = g.info("case0.image").shape;
  const auto img = g.ints("case0.image");
  const std::vector<std::uint8_t> rgb(img.begin(), img.end());
  const int h = static_cast<int>(s[0]), w = static_cast<int>(s[1]);
  const auto logits = net.logits(rgb.data(), w, h, 3 * static_cast<std::size_t>(w));
  const auto expect = g.floats("case0.expected");
  ASSERT_EQ(logits.size(), expect.size());
  double err = 0;
  for (std::size_t i = 0; i < logits.size(); ++i) err = std::max(err, static_cast<double>(std::fabs(logits[i] - expect[i])));
  EXPECT_LE(err, 1e-4);  // float32 logits up to 18 (ulp 1.9e-6) through the network: 6.7e-6 (AVX-512)
  RecordProperty("max_abs_err", std::to_string(err));
}

TEST(ShippedSegmenter, SegmentsHeldOutSimulatorFrames) {
  ASSERT_TRUE(std::filesystem::exists(kWeights)) << "missing shipped weights " << kWeights;
  seg::Segmenter segmenter(kWeights, 2);
  for (const auto& [scene, seed] : {std::pair<const char*, int>{"forest", 100}, {"hill", 101}}) {
    sim::SimConfig c = sim::loadSimConfig(scene, static_cast<std::uint64_t>(seed), "", sim::defaultDataDir());
    c.camera.rate = 2;
    c.validate();
    sim::Simulator simulator(c);
    struct Grab : sim::SensorSink {
      sim::CameraFrame frame;
      int frames = 0;
      void onCamera(const sim::CameraFrame& f) override {
        if (++frames == 2) frame = f;
      }
    } grab;
    simulator.setSink(&grab);
    simulator.setCommand(0.8, 0.1);
    simulator.run(1.2);
    ASSERT_GE(grab.frames, 2) << scene;
    const sim::CameraFrame& f = grab.frame;
    const cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
    const cv::Mat labels = segmenter.segment(rgb);
    std::size_t right = 0;
    std::set<int> classes;
    for (std::size_t i = 0; i < f.semantic.size(); ++i) {
      right += labels.data[i] == f.semantic[i];
      classes.insert(f.semantic[i]);
    }
    const double acc = static_cast<double>(right) / static_cast<double>(f.semantic.size());
    EXPECT_GE(acc, kMinPixelAccuracy) << scene << " seed " << seed;
    EXPECT_GE(classes.size(), 3u) << scene << ": the frame should show several classes";
    RecordProperty(std::string(scene) + "_pixel_accuracy", std::to_string(acc));
  }
}
