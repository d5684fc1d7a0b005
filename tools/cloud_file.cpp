#include "cloud_file.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "trav_costmap/core/cloud_file_check.hpp"
#include "trav_costmap/core/kitti_scan.hpp"

namespace trav_costmap::tools {
namespace {

int fieldBytes(std::uint8_t type) {
  switch (type) {
    case pcl::PCLPointField::INT8: case pcl::PCLPointField::UINT8: return 1;
    case pcl::PCLPointField::INT16: case pcl::PCLPointField::UINT16: return 2;
    case pcl::PCLPointField::INT32: case pcl::PCLPointField::UINT32: case pcl::PCLPointField::FLOAT32: return 4;
    case pcl::PCLPointField::FLOAT64: return 8;
    default: return 0;
  }
}

template <typename T>
double as(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<double>(v);
}

double readNumber(const std::uint8_t* p, std::uint8_t type) {
  switch (type) {
    case pcl::PCLPointField::INT8: return as<std::int8_t>(p);
    case pcl::PCLPointField::UINT8: return as<std::uint8_t>(p);
    case pcl::PCLPointField::INT16: return as<std::int16_t>(p);
    case pcl::PCLPointField::UINT16: return as<std::uint16_t>(p);
    case pcl::PCLPointField::INT32: return as<std::int32_t>(p);
    case pcl::PCLPointField::UINT32: return as<std::uint32_t>(p);
    case pcl::PCLPointField::FLOAT32: return as<float>(p);
    default: return as<double>(p);
  }
}

std::optional<pcl::PCLPointField> field(const pcl::PCLPointCloud2& blob, const std::string& name,
                                        const std::string& path) {
  for (const auto& f : blob.fields) {
    if (f.name != name) continue;
    if (fieldBytes(f.datatype) == 0 || f.offset + fieldBytes(f.datatype) > blob.point_step) {
      throw std::invalid_argument(path + ": field '" + name + "' has an unsupported type or lies past the point");
    }
    return f;
  }
  return std::nullopt;
}

bool hasExtension(const std::string& path, const char* ext) {
  return std::filesystem::path(path).extension() == ext;
}

}  // namespace

LoadedCloud loadCloudFile(const std::string& path) {
  if (hasExtension(path, ".bin")) {  // a KITTI-layout scan, with its labels file where there is one
    KittiScan scan = readKittiScan(path, kittiLabelPathFor(path));
    return {std::move(scan.cloud), scan.has_label, false};
  }
  checkCloudFileHeader(path);  // its extension, and what crashes PCL's readers: empty, foreign or truncated files
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  pcl::PCLPointCloud2 blob;
  const int rc = hasExtension(path, ".pcd") ? pcl::io::loadPCDFile(path, blob) : pcl::io::loadPLYFile(path, blob);
  if (rc < 0) throw std::invalid_argument(path + ": cannot read the point cloud file");
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.data.size() < n * blob.point_step) throw std::invalid_argument(path + ": the data is shorter than its points");
  pcl::PCLPointField xyz[3];
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const auto f = field(blob, names[k], path);
    if (!f) throw std::invalid_argument(path + ": no '" + names[k] + "' field");
    xyz[k] = *f;
  }
  const auto label = field(blob, "label", path);
  auto rgb = field(blob, "rgb", path);
  if (!rgb) rgb = field(blob, "rgba", path);
  if (rgb && fieldBytes(rgb->datatype) != 4) throw std::invalid_argument(path + ": field 'rgb' must be 4 bytes");
  LoadedCloud out{SemanticCloud(), label.has_value(), rgb.has_value()};
  out.cloud.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* pt = blob.data.data() + i * blob.point_step;
    SemanticPoint& p = out.cloud[i];
    p.x = static_cast<float>(readNumber(pt + xyz[0].offset, xyz[0].datatype));
    p.y = static_cast<float>(readNumber(pt + xyz[1].offset, xyz[1].datatype));
    p.z = static_cast<float>(readNumber(pt + xyz[2].offset, xyz[2].datatype));
    std::uint32_t c = 0;
    if (rgb) std::memcpy(&c, pt + rgb->offset, 4);
    p.rgba = c & 0x00ffffffu;
    const double l = label ? readNumber(pt + label->offset, label->datatype) : 0.0;
    p.label = (l >= 0.0 && l < 4294967295.0) ? static_cast<std::uint32_t>(l) : 0u;
  }
  return out;
}

LoadedCloud loadLabelledCloud(const std::string& path, const LabelMap* label_map, const std::string& program) {
  LoadedCloud loaded = loadCloudFile(path);
  std::printf("%s: %s: %zu points, fields: x y z%s%s\n", program.c_str(), path.c_str(), loaded.cloud.size(),
              loaded.has_label ? " label" : "", loaded.has_rgb ? " rgb" : "");
  if (hasExtension(path, ".bin"))
    std::printf("  KITTI-layout scan; labels: %s\n",
                loaded.has_label ? kittiLabelPathFor(path).c_str() : "none (no NAME.label beside it or in ../labels)");
  if (label_map) {
    if (!loaded.has_label) throw std::invalid_argument(path + " has no 'label' field for --label-map to map");
    const LabelMapStats s = label_map->apply(loaded.cloud);
    std::printf("  label map '%s': %zu of %zu points carried an id it does not map (taken as unknown)\n",
                label_map->name().c_str(), s.unmapped, s.points);
  } else if (!loaded.has_label) {
    const std::size_t recovered = loaded.has_rgb ? labelFromDisplayColours(loaded.cloud) : 0;
    std::printf("  no 'label' field: %s\n", loaded.has_rgb ? (std::to_string(recovered) +
                " points got the class of their exact display colour, the others are unknown").c_str()
                                                            : "unknown semantics, geometry only");
  }
  return loaded;
}

void saveCloudFile(const std::string& path, const SemanticCloud& cloud) {
  SemanticCloud copy = cloud;
  copy.width = static_cast<std::uint32_t>(copy.size());
  copy.height = 1;
  int rc = -1;
  if (hasExtension(path, ".pcd")) {
    rc = pcl::io::savePCDFileBinary(path, copy);
  } else if (hasExtension(path, ".ply")) {
    rc = pcl::io::savePLYFileBinary(path, copy);
  } else {
    throw std::invalid_argument(path + ": not a .pcd or .ply file");
  }
  if (rc < 0) throw std::invalid_argument(path + ": cannot write the point cloud file");
}

}  // namespace trav_costmap::tools
