// Semantic clouds from .pcd / .ply files for the offline runner (trav_costmap file, trav_demo
// --source file): the
// same field rules as the ROS conversion (x, y, z required as any float or integer type; an
// optional `label` of any numeric type; an optional packed `rgb`/`rgba`), without ROS.
#pragma once

#include <string>

#include "trav_costmap/core/label_map.hpp"
#include "trav_costmap/core/point_types.hpp"

namespace trav_costmap::tools {

struct LoadedCloud {
  SemanticCloud cloud;
  bool has_label = false;
  bool has_rgb = false;
};

/// Reads `path` by its extension: .pcd, .ply, or .bin (a KITTI-layout scan, core/kitti_scan.hpp,
/// with the labels file kittiLabelPathFor finds as its label field). @throw std::invalid_argument
/// naming the file and the problem: unreadable, unknown extension, no x/y/z field, a field that
/// does not fit the point, a scan or labels file of the wrong size.
LoadedCloud loadCloudFile(const std::string& path);

/// The file's cloud with its classes: the label field mapped by `label_map` (null: the ids are the
/// table's), or without a label field the classes of exact display colours, else unknown. Prints
/// what it found, prefixed by `program`. @throw std::invalid_argument as loadCloudFile, and for a
/// label map given for a file without a label field.
LoadedCloud loadLabelledCloud(const std::string& path, const LabelMap* label_map, const std::string& program);

/// Writes x, y, z, rgb, label as a binary .pcd (or .ply, by extension). @throw std::invalid_argument.
void saveCloudFile(const std::string& path, const SemanticCloud& cloud);

}  // namespace trav_costmap::tools
