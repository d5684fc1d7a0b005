// An input's health (costmap/input_health.hpp) as a diagnostic_msgs/DiagnosticStatus: the one form
// traversability_node and the layer plugin publish on /diagnostics.
#pragma once

#include <string>

#include <diagnostic_msgs/DiagnosticStatus.h>

#include "trav_costmap/costmap/input_health.hpp"

namespace trav_costmap::ros_adapter {

/// WARN while stale, else OK; the message and key-values of InputHealth (ASCII, for rqt and logs).
diagnostic_msgs::DiagnosticStatus inputStatus(const InputHealth& health, double now, const std::string& name,
                                              const std::string& hardware_id);

}  // namespace trav_costmap::ros_adapter
