// sensor_msgs/PointCloud2 → trav_costmap::SemanticCloud, accepting what real drivers and
// segmentation nodes publish: x, y, z as FLOAT32 or FLOAT64; colour as a packed `rgb`/`rgba` field
// (FLOAT32 bit pattern or UINT32); the class as a `label` field of any numeric type. Colour and label
// are optional, and the result says which were present so the caller can warn once: a lidar cloud
// with x, y, z and label but no rgb is complete (the network's colour comes from the label); a cloud
// without a label field has unknown semantics (the caller may recover classes from exact display
// colours, labelFromDisplayColours, and otherwise has geometry only).
// With a LabelMap the label field holds external ids (RELLIS-3D's, RUGD's, ...), mapped onto the
// class table here; unmapped ids become unknown and are counted.
#pragma once

#include <sensor_msgs/PointCloud2.h>

#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/core/point_types.hpp"

namespace trav_costmap::ros_adapter {

struct ConvertedCloud {
  SemanticCloud cloud;
  bool has_rgb = false;
  bool has_label = false;
  std::size_t unmapped_labels = 0;  ///< with a label map: points whose id it does not map (now unknown)
};

/// Converts every point (NaN points included: the grid drops and counts them).
/// @throw std::invalid_argument naming the problem: a missing x/y/z field, an unsupported field
///        type, big-endian data, or a layout whose steps and offsets do not fit the data buffer.
/// `label_map` (optional): applied to the label field when there is one.
ConvertedCloud fromPointCloud2(const sensor_msgs::PointCloud2& msg, const LabelMap* label_map = nullptr);

/// The inverse, with fields x, y, z (FLOAT32), rgb (FLOAT32 bit pattern) and label (UINT32).
void toPointCloud2(const SemanticCloud& cloud, sensor_msgs::PointCloud2& msg);

}  // namespace trav_costmap::ros_adapter
