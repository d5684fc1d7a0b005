#include "trav_costmap/ros/diagnostics.hpp"

#include "trav_costmap/ros/log_text.hpp"

namespace trav_costmap::ros_adapter {

diagnostic_msgs::DiagnosticStatus inputStatus(const InputHealth& health, double now, const std::string& name,
                                              const std::string& hardware_id) {
  diagnostic_msgs::DiagnosticStatus status;
  status.name = name;
  status.hardware_id = hardware_id;
  status.level = health.stale(now) ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  status.message = asciiLog(health.message(now));
  for (const auto& [key, value] : health.values(now)) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key;
    kv.value = asciiLog(value);
    status.values.push_back(kv);
  }
  return status;
}

}  // namespace trav_costmap::ros_adapter
