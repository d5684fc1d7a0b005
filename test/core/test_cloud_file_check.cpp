// checkCloudFileHeader: the files that crash PCL's readers are refused with a sentence naming the
// file and the fault; whole files pass.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "trav_costmap/core/cloud_file_check.hpp"

using namespace trav_costmap;

namespace {

std::string write(const std::string& name, const std::string& bytes) {
  const auto dir = std::filesystem::temp_directory_path() / ("trav_cloud_check_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

/// The message of the refusal, or "" when the file passes.
std::string refusal(const std::string& path) {
  try {
    checkCloudFileHeader(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const std::string kPcdHeader =
    "# .PCD v0.7 - Point Cloud Data file format\n"
    "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
    "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";

}  // namespace

TEST(CloudFileCheck, WholeFilesPass) {
  const CloudFileHeader ascii = checkCloudFileHeader(write("ascii.pcd", kPcdHeader + "DATA ascii\n1 2 3 4\n5 6 7 8\n9 1 2 3\n"));
  EXPECT_EQ(ascii.points, 3u);
  EXPECT_EQ(ascii.data, "ascii");
  const CloudFileHeader binary = checkCloudFileHeader(write("binary.pcd", kPcdHeader + "DATA binary\n" + std::string(48, '\0')));
  EXPECT_EQ(binary.points, 3u);
  EXPECT_EQ(binary.data, "binary");
  const std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n" + std::string(24, '\0');
  EXPECT_EQ(checkCloudFileHeader(write("cloud.ply", ply)).points, 2u);
  // No points at all is a valid (empty) cloud, not a broken file.
  EXPECT_EQ(refusal(write("none.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nPOINTS 0\n"
                                      "DATA binary\n")), "");
}

TEST(CloudFileCheck, EmptyForeignAndMissingFilesAreNamed) {
  const std::string empty = write("empty.pcd", "");
  EXPECT_NE(refusal(empty).find(empty + ": the file is empty"), std::string::npos) << refusal(empty);
  const std::string junk = write("junk.pcd", "this is not a point cloud\n\x01\x02\x03 garbage");
  EXPECT_NE(refusal(junk).find("not a PCD file"), std::string::npos) << refusal(junk);
  const std::string no_data = write("nodata.pcd", kPcdHeader);
  EXPECT_NE(refusal(no_data).find("no DATA line"), std::string::npos) << refusal(no_data);
  const std::string ply = write("junk.ply", "solid cube\nfacet normal 0 0 1\n");
  EXPECT_NE(refusal(ply).find("not a PLY file"), std::string::npos) << refusal(ply);
  EXPECT_NE(refusal("/nonexistent/cloud.pcd").find("does not exist"), std::string::npos);
  EXPECT_NE(refusal(write("cloud.xyz", "1 2 3\n")).find("not a .pcd or .ply"), std::string::npos);
}

TEST(CloudFileCheck, AHeaderThatDisagreesWithItselfOrTheBodyIsNamed) {
  const std::string truncated = write("truncated.pcd", kPcdHeader + "DATA binary\n" + std::string(47, '\0'));
  EXPECT_NE(refusal(truncated).find("holds only 47 bytes"), std::string::npos) << refusal(truncated);
  const std::string fields = write("fields.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(refusal(fields).find("3 FIELDS but 2 SIZE"), std::string::npos) << refusal(fields);
  const std::string points = write("points.pcd", "FIELDS x\nSIZE 4\nTYPE F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n1\n2\n3\n4\n");
  EXPECT_NE(refusal(points).find("POINTS (3) is not WIDTH x HEIGHT"), std::string::npos) << refusal(points);
  const std::string size = write("size.pcd", "FIELDS x\nSIZE 3\nTYPE F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1\n");
  EXPECT_NE(refusal(size).find("SIZE 3"), std::string::npos) << refusal(size);
  const std::string data = write("data.pcd", "FIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\nHEIGHT 1\nDATA text\n1\n");
  EXPECT_NE(refusal(data).find("DATA must be"), std::string::npos) << refusal(data);
  const std::string ascii = write("short_ascii.pcd", kPcdHeader + "DATA ascii\n1 2\n");
  EXPECT_NE(refusal(ascii).find("ascii data has only"), std::string::npos) << refusal(ascii);
  std::string compressed = kPcdHeader + "DATA binary_compressed\n";
  const std::uint32_t sizes[2] = {100, 48};
  compressed.append(reinterpret_cast<const char*>(sizes), 8);
  compressed.append(10, '\0');
  const std::string packed = write("compressed.pcd", compressed);
  EXPECT_NE(refusal(packed).find("announces 100 bytes"), std::string::npos) << refusal(packed);
  const std::string ply = write("truncated.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 5\n"
                                                 "property float x\nproperty float y\nproperty float z\nend_header\n" +
                                                     std::string(24, '\0'));
  EXPECT_NE(refusal(ply).find("holds only 24 bytes"), std::string::npos) << refusal(ply);
}
