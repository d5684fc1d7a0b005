# trav_costmap::costmap — patches, patch-averaged costmaps, cost conversion, TNS baseline,
# costmap pictures (ROS-free).
trav_add_part(costmap
  traversability_grid.cpp
  patches.cpp
  tns.cpp
  pipeline.cpp
  safety_net.cpp
  methods.cpp
  network_method.cpp
  output_calibration.cpp
  world_costmap.cpp
  costmap_config.cpp
  input_health.cpp
  cloud_front_end.cpp
  label_report.cpp)
target_link_libraries(trav_costmap_costmap PUBLIC trav_costmap_core trav_costmap_nn)
# costmap_config_yaml.hpp (the reader on a YAML tree) is for the ROS adapter, which links yaml-cpp
# itself; the part's other headers name no yaml-cpp type.
find_package(yaml-cpp REQUIRED)
target_link_libraries(trav_costmap_costmap PRIVATE yaml-cpp)
