# ROS glue: the only part that includes ROS headers. Built when catkin and the ROS packages are found.
add_library(trav_costmap_ros cloud_conversion.cpp)
target_include_directories(trav_costmap_ros PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(trav_costmap_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(trav_costmap_ros PUBLIC trav_costmap_core ${catkin_LIBRARIES})
target_compile_options(trav_costmap_ros PRIVATE ${TRAV_WARNINGS})
install(TARGETS trav_costmap_ros
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# Recording the simulator into rosbags (rosbag_storage: no ROS master). Its own target, so the ROS
# glue above does not pull in the simulator.
add_library(trav_costmap_sim_bag sim_bag_writer.cpp)
target_include_directories(trav_costmap_sim_bag PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(trav_costmap_sim_bag SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(trav_costmap_sim_bag PUBLIC trav_costmap_ros trav_costmap_sim ${catkin_LIBRARIES})
target_compile_options(trav_costmap_sim_bag PRIVATE ${TRAV_WARNINGS})
install(TARGETS trav_costmap_sim_bag
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
