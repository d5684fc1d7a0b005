# trav_costmap::costmap — patches, patch-averaged costmaps, cost conversion, TNS baseline,
# costmap pictures (ROS-free).
add_library(trav_costmap_costmap
  traversability_grid.cpp
  patches.cpp
  tns.cpp
  pipeline.cpp
  methods.cpp
  network_method.cpp)
add_library(trav_costmap::costmap ALIAS trav_costmap_costmap)
set_target_properties(trav_costmap_costmap PROPERTIES EXPORT_NAME costmap)
target_link_libraries(trav_costmap_costmap PUBLIC trav_costmap_core trav_costmap_nn)
target_compile_options(trav_costmap_costmap PRIVATE ${TRAV_WARNINGS})
install(TARGETS trav_costmap_costmap EXPORT trav_costmapTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
