// KITTI-layout scans (core/kitti_scan.hpp): points and semantic ids read back, the instance bits
// dropped, the labels file found beside the scan or in ../labels, and bad files refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "trav_costmap/core/kitti_scan.hpp"

using namespace trav_costmap;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

template <typename T>
void writeRaw(const fs::path& path, const std::vector<T>& values) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

std::string what(const std::string& bin, const std::string& label) {
  try {
    readKittiScan(bin, label);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(KittiScan, PointsAndSemanticIdsReadBackWithoutTheInstance) {
  const fs::path d = freshDir("kitti_scan_read");
  writeRaw<float>(d / "000104.bin", {1.5f, -2.0f, 0.25f, 0.9f, -3.0f, 4.0f, -1.2f, 0.1f});
  writeRaw<std::uint32_t>(d / "000104.label", {4u | (7u << 16), 3u});  // tree of instance 7, grass
  ASSERT_EQ(kittiLabelPathFor((d / "000104.bin").string()), (d / "000104.label").string());
  const KittiScan s = readKittiScan((d / "000104.bin").string(), kittiLabelPathFor((d / "000104.bin").string()));
  ASSERT_EQ(s.cloud.size(), 2u);
  EXPECT_TRUE(s.has_label);
  EXPECT_EQ(std::make_tuple(s.cloud[0].x, s.cloud[0].y, s.cloud[0].z, s.cloud[0].label),
            std::make_tuple(1.5f, -2.0f, 0.25f, std::uint32_t(4)));
  EXPECT_EQ(std::make_tuple(s.cloud[1].x, s.cloud[1].y, s.cloud[1].z, s.cloud[1].label),
            std::make_tuple(-3.0f, 4.0f, -1.2f, std::uint32_t(3)));
  EXPECT_EQ(s.cloud.width, 2u);
  const KittiScan bare = readKittiScan((d / "000104.bin").string(), "");
  EXPECT_FALSE(bare.has_label);
  EXPECT_EQ(bare.cloud[0].label, 0u);
}

TEST(KittiScan, LabelsBesideTheScanOrInTheSequencesLabelsFolder) {
  const fs::path seq = freshDir("kitti_scan_layout");
  fs::create_directories(seq / "velodyne");
  fs::create_directories(seq / "labels");
  writeRaw<float>(seq / "velodyne" / "000007.bin", {0.f, 0.f, 0.f, 0.f});
  EXPECT_EQ(kittiLabelPathFor((seq / "velodyne" / "000007.bin").string()), "");
  writeRaw<std::uint32_t>(seq / "labels" / "000007.label", {1u});
  EXPECT_EQ(kittiLabelPathFor((seq / "velodyne" / "000007.bin").string()), (seq / "labels" / "000007.label").string());
  writeRaw<std::uint32_t>(seq / "velodyne" / "000007.label", {3u});  // beside it wins
  EXPECT_EQ(kittiLabelPathFor((seq / "velodyne" / "000007.bin").string()), (seq / "velodyne" / "000007.label").string());
}

TEST(KittiScan, BadFilesAreRefusedNamingTheFile) {
  const fs::path d = freshDir("kitti_scan_bad");
  const std::string bin = (d / "a.bin").string(), label = (d / "a.label").string();
  EXPECT_EQ(what(bin, ""), bin + ": no such scan file");
  writeRaw<float>(d / "a.bin", {1.f, 2.f, 3.f, 0.f, 4.f, 5.f});  // a point and a half
  EXPECT_EQ(what(bin, ""), bin + ": 24 bytes is not a whole number of 16-byte scan entries");
  writeRaw<float>(d / "a.bin", {1.f, 2.f, 3.f, 0.f, 4.f, 5.f, 6.f, 0.f});
  writeRaw<std::uint32_t>(d / "a.label", {1u, 2u, 3u});
  EXPECT_EQ(what(bin, label), label + ": 3 labels for the 2 points of " + bin);
  writeRaw<std::uint8_t>(d / "a.label", {1, 2, 3, 4, 5});
  EXPECT_EQ(what(bin, label), label + ": 5 bytes is not a whole number of 4-byte label entries");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  writeRaw<float>(d / "a.bin", {nan, 2.f, 3.f, 0.f, 4.f, nan, 6.f, 0.f, 1.f, 1.f, 1.f, 0.f});
  EXPECT_EQ(what(bin, ""), bin + ": 2 of 3 points are not finite: not a KITTI scan of float32 x, y, z, intensity");
}
