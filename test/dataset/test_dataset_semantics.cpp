// The data set's semantics per drive (trav_dataset --semantics truth|segmenter|mix): the mix rule,
// what the builder records, and the round trip through the file.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "trav_costmap/core/semantic_classes.hpp"
#include "trav_costmap/dataset/dataset_builder.hpp"
#include "trav_costmap/dataset/dataset_io.hpp"
#include "trav_costmap/dataset/semantics.hpp"
#include "trav_costmap/nn/safetensors.hpp"

using namespace trav_costmap;

namespace {

// A 12 s straight drive at 0.8 m/s over flat ground seen ahead, with a rough stretch at 4-6 m;
// `cls` is the ground's class in its clouds (what the drive's semantics would change).
void drive(DatasetBuilder& b, const std::string& name, Semantics semantics, std::uint8_t cls) {
  b.beginTrajectory(name, semantics);
  for (int i = 0; i <= 12 * 50; ++i) {
    const double t = i * 0.02;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.8 * t, 0.0, 0.132);
    b.addOdometry({t, pose, 0.8, 0.0});
    if (i % 25 == 0) {
      SemanticCloud cloud;
      for (double x = pose.translation().x() - 0.5; x < pose.translation().x() + 5.0; x += 0.05) {
        for (double y = -2.0; y < 2.0; y += 0.05) {
          SemanticPoint p;
          p.x = float(x);
          p.y = float(y);
          p.z = 0.0f;
          p.rgba = packedColor(cls);
          p.label = cls;
          cloud.push_back(p);
        }
      }
      b.addCloud(cloud, Eigen::Isometry3d::Identity(), t);
    }
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i <= 12 * 200; ++i) {
    const double t = i * 0.005, x = 0.8 * t;
    b.addImu({t, 9.81 + ((x > 4.0 && x < 6.0) ? 0.8 : 0.05) * n(rng)});
  }
}

// The mix of one recording: its drive as truth, then as segmenter (driveCopies), the segmenter's
// copy seeing trail where the truth has ground.
Dataset mixOfOneDrive(std::uint64_t view_seed) {
  DatasetConfig config;
  config.view_seed = view_seed;
  DatasetBuilder b(config);
  for (Semantics s : driveCopies(SemanticsChoice::kMix))
    drive(b, "hill_s1_trail", s, s == Semantics::kSegmenter ? semantic::kTrail : semantic::kGround);
  return b.finish();
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("segdata_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

}  // namespace

TEST(DatasetSemantics, NamesAndTheMixRule) {
  EXPECT_EQ(parseSemanticsChoice("truth"), SemanticsChoice::kTruth);
  EXPECT_EQ(parseSemanticsChoice("segmenter"), SemanticsChoice::kSegmenter);
  EXPECT_EQ(parseSemanticsChoice("mix"), SemanticsChoice::kMix);
  for (auto c : {SemanticsChoice::kTruth, SemanticsChoice::kSegmenter, SemanticsChoice::kMix})
    EXPECT_EQ(parseSemanticsChoice(semanticsChoiceName(c)), c);
  for (auto s : {Semantics::kTruth, Semantics::kSegmenter}) EXPECT_EQ(parseSemantics(semanticsName(s)), s);
  try {
    parseSemanticsChoice("lidar");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "semantics 'lidar' is not one of: truth, segmenter, mix");
  }
  EXPECT_EQ(driveCopies(SemanticsChoice::kTruth), std::vector<Semantics>{Semantics::kTruth});
  EXPECT_EQ(driveCopies(SemanticsChoice::kSegmenter), std::vector<Semantics>{Semantics::kSegmenter});
  EXPECT_EQ(driveCopies(SemanticsChoice::kMix), (std::vector<Semantics>{Semantics::kTruth, Semantics::kSegmenter}));
  EXPECT_FALSE(needsSegmenter(SemanticsChoice::kTruth));
  EXPECT_TRUE(needsSegmenter(SemanticsChoice::kMix));
}

// Both copies of a drive carry the same labels (they come from the IMU); only the classes differ.
// The mix is the same data set for the same view seed, and another seed draws other views.
TEST(DatasetSemantics, MixHasBothHalvesWithTheSameLabelsAndIsReproducibleFromItsSeed) {
  const Dataset d = mixOfOneDrive(1);
  ASSERT_EQ(d.trajectory_semantics, (std::vector<Semantics>{Semantics::kTruth, Semantics::kSegmenter}));
  ASSERT_EQ(d.trajectory_names.size(), 2u);
  EXPECT_EQ(d.trajectory_names[0], d.trajectory_names[1]);
  std::size_t n[2] = {0, 0}, compared = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    ++n[d.trajectory[i]];
    // Every known cell of the patch has the class of its drive's clouds (red channel: its colour).
    const float red = float((packedColor(d.trajectory[i] == 0 ? semantic::kGround : semantic::kTrail) >> 16) & 0xFF) / 255.0f;
    for (int c = 0; c < 100; ++c)
      if (d.patches[i * 700 + 6 * 100 + c] > 0.5f) ASSERT_NEAR(d.patches[i * 700 + c], red, 1e-5) << i;
    // The same time in the other copy has the same label.
    for (std::size_t j = 0; j < d.size(); ++j) {
      if (d.trajectory[j] != 1 - d.trajectory[i] || d.time[j] != d.time[i]) continue;
      EXPECT_EQ(d.label[j], d.label[i]) << "t = " << d.time[i];
      ++compared;
    }
  }
  EXPECT_GT(n[0], 50u);
  EXPECT_GT(n[1], 50u);
  EXPECT_GT(compared, 100u);
  const Dataset again = mixOfOneDrive(1), other = mixOfOneDrive(2);
  EXPECT_EQ(again.patches, d.patches);
  EXPECT_EQ(again.label, d.label);
  EXPECT_EQ(again.view_distance, d.view_distance);
  EXPECT_EQ(again.trajectory_semantics, d.trajectory_semantics);
  EXPECT_NE(other.view_distance, d.view_distance) << "another view seed draws other views";
}

TEST(DatasetSemantics, RoundTripsThroughTheFileAndTheBalance) {
  Dataset d = mixOfOneDrive(1);
  d.segmenter = "weights/fastscnn.safetensors";
  const std::string path = tempPath("mix.safetensors");
  writeDataset(d, DatasetConfig{}, path);
  const Dataset r = readDataset(path);
  EXPECT_EQ(r.trajectory_semantics, d.trajectory_semantics);
  EXPECT_EQ(r.segmenter, d.segmenter);
  EXPECT_EQ(nn::SafetensorsFile::load(path).metadata("trajectory_semantics"), "[\"truth\",\"segmenter\"]");
  // Balancing keeps every drive's semantics.
  std::vector<BalanceReport> reports = balanceDataset(d, {{"hill", 1.0}}, 0.5, 5);
  EXPECT_GT(d.counts.dropped_balance, 0u);
  EXPECT_EQ(d.trajectory_semantics, (std::vector<Semantics>{Semantics::kTruth, Semantics::kSegmenter}));
  EXPECT_EQ(d.segmenter, "weights/fastscnn.safetensors");
  // A data set assembled without semantics is written as all truth, and no segmenter entry.
  Dataset plain = r;
  plain.trajectory_semantics.clear();
  plain.segmenter.clear();
  writeDataset(plain, DatasetConfig{}, path);
  const nn::SafetensorsFile f = nn::SafetensorsFile::load(path);
  EXPECT_EQ(f.metadata("trajectory_semantics"), "[\"truth\",\"truth\"]");
  EXPECT_EQ(f.metadata().count("segmenter"), 0u);
  EXPECT_EQ(readDataset(path).trajectory_semantics, (std::vector<Semantics>{Semantics::kTruth, Semantics::kTruth}));
  // A count that does not match the drives is refused.
  plain.trajectory_semantics = {Semantics::kSegmenter};
  EXPECT_THROW(writeDataset(plain, DatasetConfig{}, path), std::invalid_argument);
  std::remove(path.c_str());
}
