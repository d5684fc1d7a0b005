// The point type of every cloud trav_costmap consumes: pcl::PointXYZRGBL.
//   x, y, z  [m]  in the robot frame (REP-103: x forward, y left, z up, gravity aligned)
//   rgb           packed 0x00RRGGBB colour (the semantic display colour when the cloud is segmented)
//   label         semantic class id from semantic_classes.hpp (ids outside the table count as unknown)
#pragma once

#define PCL_NO_PRECOMPILE
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace trav_costmap {

using SemanticPoint = pcl::PointXYZRGBL;
using SemanticCloud = pcl::PointCloud<SemanticPoint>;

}  // namespace trav_costmap
