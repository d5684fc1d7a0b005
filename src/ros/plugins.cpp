// Registration of the costmap_2d layer, alone in its own library so the layer's logic links
// without pluginlib.
#include <pluginlib/class_list_macros.hpp>

#include "trav_costmap/ros/traversability_layer.hpp"

PLUGINLIB_EXPORT_CLASS(trav_costmap::TraversabilityLayer, costmap_2d::Layer)
