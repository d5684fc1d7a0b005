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
  world_costmap.cpp)
target_link_libraries(trav_costmap_costmap PUBLIC trav_costmap_core trav_costmap_nn)
