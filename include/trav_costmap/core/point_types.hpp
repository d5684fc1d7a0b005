// The point type of every cloud trav_costmap consumes: pcl::PointXYZRGBL.
//   x, y, z  [m]  in the robot frame (REP-103: x forward, y left, z up, gravity aligned)
//   rgb           packed 0x00RRGGBB colour (the semantic display colour when the cloud is segmented)
//   label         semantic class id from semantic_classes.hpp (ids outside the table count as unknown)
#pragma once

#define PCL_NO_PRECOMPILE
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "trav_costmap/core/semantic_classes.hpp"

namespace trav_costmap {

using SemanticPoint = pcl::PointXYZRGBL;
using SemanticCloud = pcl::PointCloud<SemanticPoint>;

/// For a segmented cloud that lost its label field: gives every point whose colour is exactly a
/// class's display colour that class (the others keep their label). Returns how many got one.
inline std::size_t labelFromDisplayColours(SemanticCloud& cloud) {
  std::size_t recovered = 0;
  for (auto& p : cloud) {
    if (const auto id = classFromDisplayColor(p.rgba)) {
      p.label = *id;
      ++recovered;
    }
  }
  return recovered;
}

}  // namespace trav_costmap
