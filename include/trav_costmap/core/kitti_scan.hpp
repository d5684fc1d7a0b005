// Lidar scans in the KITTI layout, which SemanticKITTI, RELLIS-3D and others publish their labelled
// scans in: SCAN.bin holds float32 x, y, z, intensity per point (little-endian, 16 bytes a point),
// in the sensor's frame; its labels, SCAN.label, one uint32 per point in the same order, the
// semantic id in the lower 16 bits and an instance id in the upper 16. ROS-free and PCL-free to read.
#pragma once

#include <string>

#include "trav_costmap/core/point_types.hpp"

namespace trav_costmap {

/// The labels file that belongs to `bin_path` (…/NAME.bin): NAME.label beside it (RELLIS-3D's
/// example), else ../labels/NAME.label (SemanticKITTI's sequences/XX/velodyne and /labels); ""
/// when neither exists.
std::string kittiLabelPathFor(const std::string& bin_path);

struct KittiScan {
  SemanticCloud cloud;     ///< x, y, z; label: the semantic id (0 without labels); rgba 0
  bool has_label = false;  ///< a labels file was read
};

/// Reads `bin_path` and, when `label_path` is not empty, its labels.
/// @throw std::invalid_argument naming the file: missing or unreadable, a size that is not a whole
///        number of points (16 bytes; labels 4), labels for another number of points than the scan,
///        or a coordinate that is not finite in more than half the points (not a KITTI scan).
KittiScan readKittiScan(const std::string& bin_path, const std::string& label_path);

}  // namespace trav_costmap
