#include "trav_costmap/core/kitti_scan.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace trav_costmap {
namespace {

std::vector<char> readAll(const std::string& path, std::size_t unit, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::invalid_argument(path + ": no such " + what + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot read the " + what + " file");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() % unit != 0)
    throw std::invalid_argument(path + ": " + std::to_string(bytes.size()) + " bytes is not a whole number of " +
                                std::to_string(unit) + "-byte " + what + " entries");
  return bytes;
}

}  // namespace

std::string kittiLabelPathFor(const std::string& bin_path) {
  namespace fs = std::filesystem;
  const fs::path bin(bin_path);
  const fs::path name = fs::path(bin.stem()).concat(".label");
  std::error_code ec;
  for (const fs::path& candidate : {bin.parent_path() / name, bin.parent_path().parent_path() / "labels" / name})
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  return "";
}

KittiScan readKittiScan(const std::string& bin_path, const std::string& label_path) {
  static_assert(sizeof(float) == 4, "KITTI scans hold 4-byte floats");
  const std::vector<char> points = readAll(bin_path, 16, "scan");
  const std::size_t n = points.size() / 16;
  KittiScan out;
  out.cloud.resize(n);
  std::size_t not_finite = 0;
  for (std::size_t i = 0; i < n; ++i) {
    float xyz[3];
    std::memcpy(xyz, points.data() + 16 * i, sizeof xyz);
    SemanticPoint& p = out.cloud[i];
    p.x = xyz[0], p.y = xyz[1], p.z = xyz[2];
    p.rgba = 0;
    p.label = 0;
    if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) ++not_finite;
  }
  if (n > 0 && 2 * not_finite > n)
    throw std::invalid_argument(bin_path + ": " + std::to_string(not_finite) + " of " + std::to_string(n) +
                                " points are not finite: not a KITTI scan of float32 x, y, z, intensity");
  if (!label_path.empty()) {
    const std::vector<char> labels = readAll(label_path, 4, "label");
    if (labels.size() / 4 != n)
      throw std::invalid_argument(label_path + ": " + std::to_string(labels.size() / 4) + " labels for the " +
                                  std::to_string(n) + " points of " + bin_path);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t l;
      std::memcpy(&l, labels.data() + 4 * i, sizeof l);
      out.cloud[i].label = l & 0xffffu;  // the upper 16 bits are the instance
    }
    out.has_label = true;
  }
  out.cloud.width = static_cast<std::uint32_t>(n);
  out.cloud.height = 1;
  return out;
}

}  // namespace trav_costmap
