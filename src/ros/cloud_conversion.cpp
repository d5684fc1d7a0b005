#include "trav_costmap/ros/cloud_conversion.hpp"

#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

namespace trav_costmap::ros_adapter {
namespace {

using sensor_msgs::PointField;

int fieldSize(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8: case PointField::UINT8: return 1;
    case PointField::INT16: case PointField::UINT16: return 2;
    case PointField::INT32: case PointField::UINT32: case PointField::FLOAT32: return 4;
    case PointField::FLOAT64: return 8;
    default: return 0;
  }
}

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

double readNumber(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8: return load<std::int8_t>(p);
    case PointField::UINT8: return load<std::uint8_t>(p);
    case PointField::INT16: return load<std::int16_t>(p);
    case PointField::UINT16: return load<std::uint16_t>(p);
    case PointField::INT32: return load<std::int32_t>(p);
    case PointField::UINT32: return load<std::uint32_t>(p);
    case PointField::FLOAT32: return load<float>(p);
    case PointField::FLOAT64: return load<double>(p);
    default: return 0.0;
  }
}

std::optional<PointField> findField(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const auto& f : msg.fields) {
    if (f.name == name) return f;
  }
  return std::nullopt;
}

void checkField(const sensor_msgs::PointCloud2& msg, const PointField& f) {
  const int size = fieldSize(f.datatype);
  if (size == 0) {
    throw std::invalid_argument("PointCloud2 field '" + f.name + "' has unsupported datatype " +
                                std::to_string(f.datatype));
  }
  if (static_cast<std::uint64_t>(f.offset) + size > msg.point_step) {
    throw std::invalid_argument("PointCloud2 field '" + f.name + "' at offset " +
                                std::to_string(f.offset) + " does not fit point_step " +
                                std::to_string(msg.point_step));
  }
}

}  // namespace

ConvertedCloud fromPointCloud2(const sensor_msgs::PointCloud2& msg, const LabelMap* label_map) {
  if (msg.is_bigendian) throw std::invalid_argument("PointCloud2: big-endian data is not supported");
  const std::uint64_t points = static_cast<std::uint64_t>(msg.width) * msg.height;
  if (points > 0) {
    if (static_cast<std::uint64_t>(msg.point_step) * msg.width > msg.row_step) {
      throw std::invalid_argument("PointCloud2: point_step x width (" +
                                  std::to_string(static_cast<std::uint64_t>(msg.point_step) * msg.width) +
                                  ") exceeds row_step " + std::to_string(msg.row_step));
    }
    if (static_cast<std::uint64_t>(msg.row_step) * msg.height > msg.data.size()) {
      throw std::invalid_argument("PointCloud2: row_step x height (" +
                                  std::to_string(static_cast<std::uint64_t>(msg.row_step) * msg.height) +
                                  " bytes) exceeds the data size " + std::to_string(msg.data.size()));
    }
  }
  PointField xyz[3];
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const auto f = findField(msg, names[i]);
    if (!f) throw std::invalid_argument(std::string("PointCloud2: no '") + names[i] + "' field");
    checkField(msg, *f);
    xyz[i] = *f;
  }
  auto rgb = findField(msg, "rgb");
  if (!rgb) rgb = findField(msg, "rgba");
  if (rgb) {
    checkField(msg, *rgb);
    if (fieldSize(rgb->datatype) != 4) {
      throw std::invalid_argument("PointCloud2: field '" + rgb->name + "' must be 4 bytes (packed colour)");
    }
  }
  const auto label = findField(msg, "label");
  if (label) checkField(msg, *label);

  ConvertedCloud out;
  out.has_rgb = rgb.has_value();
  out.has_label = label.has_value();
  out.cloud.resize(points);
  out.cloud.width = msg.width;
  out.cloud.height = msg.height;
  out.cloud.is_dense = false;
  std::size_t k = 0;
  for (std::uint32_t r = 0; r < msg.height; ++r) {
    const std::uint8_t* row = msg.data.data() + static_cast<std::size_t>(r) * msg.row_step;
    for (std::uint32_t c = 0; c < msg.width; ++c, ++k) {
      const std::uint8_t* pt = row + static_cast<std::size_t>(c) * msg.point_step;
      SemanticPoint& p = out.cloud[k];
      p.x = static_cast<float>(readNumber(pt + xyz[0].offset, xyz[0].datatype));
      p.y = static_cast<float>(readNumber(pt + xyz[1].offset, xyz[1].datatype));
      p.z = static_cast<float>(readNumber(pt + xyz[2].offset, xyz[2].datatype));
      p.rgba = rgb ? load<std::uint32_t>(pt + rgb->offset) & 0x00ffffffu : 0u;
      if (label) {
        const double l = readNumber(pt + label->offset, label->datatype);
        p.label = (l >= 0.0 && l < 4294967295.0) ? static_cast<std::uint32_t>(l) : 0u;
      } else {
        p.label = 0;
      }
    }
  }
  if (label && label_map) out.unmapped_labels = label_map->apply(out.cloud).unmapped;
  return out;
}

void toPointCloud2(const SemanticCloud& cloud, sensor_msgs::PointCloud2& msg) {
  msg.height = cloud.height > 0 && cloud.width * cloud.height == cloud.size() ? cloud.height : 1;
  msg.width = static_cast<std::uint32_t>(cloud.size() / msg.height);
  msg.fields.clear();
  auto add = [&](const char* name, std::uint32_t offset, std::uint8_t type) {
    PointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    msg.fields.push_back(f);
  };
  add("x", 0, PointField::FLOAT32);
  add("y", 4, PointField::FLOAT32);
  add("z", 8, PointField::FLOAT32);
  add("rgb", 12, PointField::FLOAT32);
  add("label", 16, PointField::UINT32);
  msg.is_bigendian = false;
  msg.point_step = 20;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = cloud.is_dense;
  msg.data.resize(static_cast<std::size_t>(msg.row_step) * msg.height);
  std::uint8_t* out = msg.data.data();
  for (const auto& p : cloud) {
    const std::uint32_t rgb = p.rgba & 0x00ffffffu;
    std::memcpy(out, &p.x, 4);
    std::memcpy(out + 4, &p.y, 4);
    std::memcpy(out + 8, &p.z, 4);
    std::memcpy(out + 12, &rgb, 4);
    std::memcpy(out + 16, &p.label, 4);
    out += msg.point_step;
  }
}

}  // namespace trav_costmap::ros_adapter
