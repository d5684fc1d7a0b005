// sensor_msgs/PointCloud2 → trav_costmap::SemanticCloud, accepting what real drivers and
// segmentation nodes publish: x, y, z as FLOAT32 or FLOAT64; colour as a packed `rgb`/`rgba` field
// (FLOAT32 bit pattern or UINT32); the class as a `label` field of any numeric type. Colour and label
// are optional, and the result says which were present so the caller can warn once.
#pragma once

#include <sensor_msgs/PointCloud2.h>

#include "trav_costmap/core/point_types.hpp"

namespace trav_costmap::ros_glue {

struct ConvertedCloud {
  SemanticCloud cloud;
  bool has_rgb = false;
  bool has_label = false;
};

/// Converts every point (NaN points included: the grid drops and counts them).
/// @throw std::invalid_argument naming the problem: a missing x/y/z field, an unsupported field
///        type, big-endian data, or a layout whose steps and offsets do not fit the data buffer.
ConvertedCloud fromPointCloud2(const sensor_msgs::PointCloud2& msg);

/// The inverse, with fields x, y, z (FLOAT32), rgb (FLOAT32 bit pattern) and label (UINT32).
void toPointCloud2(const SemanticCloud& cloud, sensor_msgs::PointCloud2& msg);

}  // namespace trav_costmap::ros_glue
