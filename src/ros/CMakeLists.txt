# ROS glue: the only part that includes ROS headers. Built when catkin and the ROS packages are found.
add_library(trav_costmap_ros
  cloud_conversion.cpp
  pipeline_params.cpp
  frames.cpp
  cloud_predictor.cpp)
target_include_directories(trav_costmap_ros PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(trav_costmap_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(trav_costmap_ros PUBLIC trav_costmap_costmap ${catkin_LIBRARIES})
target_compile_options(trav_costmap_ros PRIVATE ${TRAV_WARNINGS})

add_executable(traversability_node traversability_node.cpp)
target_link_libraries(traversability_node PRIVATE trav_costmap_ros)
target_compile_options(traversability_node PRIVATE ${TRAV_WARNINGS})
set_target_properties(traversability_node PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS trav_costmap_ros
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS traversability_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
