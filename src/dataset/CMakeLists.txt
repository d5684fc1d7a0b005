# trav_costmap::dataset — training samples from drives: global map, patches, IMU labels (ROS-free).
add_library(trav_costmap_dataset dataset_builder.cpp dataset_io.cpp)
add_library(trav_costmap::dataset ALIAS trav_costmap_dataset)
set_target_properties(trav_costmap_dataset PROPERTIES EXPORT_NAME dataset)
target_link_libraries(trav_costmap_dataset PUBLIC trav_costmap_costmap PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(trav_costmap_dataset PRIVATE ${TRAV_WARNINGS})
install(TARGETS trav_costmap_dataset EXPORT trav_costmapTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
