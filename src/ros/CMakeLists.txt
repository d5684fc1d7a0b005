# ROS glue: the only part that includes ROS headers. Built when catkin and the ROS packages are found.
add_library(trav_costmap_ros
  cloud_conversion.cpp
  image_conversion.cpp
  pipeline_params.cpp
  frames.cpp
  grid_message.cpp
  cloud_predictor.cpp
  diagnostics.cpp)
target_include_directories(trav_costmap_ros PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
# The generated headers: dynamic_reconfigure's config and trav_costmap/TraversabilityMap.h.
target_include_directories(trav_costmap_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS}
  $<BUILD_INTERFACE:${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}>)
find_package(yaml-cpp REQUIRED)
target_link_libraries(trav_costmap_ros PUBLIC trav_costmap_costmap ${catkin_LIBRARIES} PRIVATE yaml-cpp)
target_compile_options(trav_costmap_ros PRIVATE ${TRAV_WARNINGS})
add_dependencies(trav_costmap_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

# traversability_node: the logic in a library shared with the nodelet.
add_library(trav_costmap_node traversability_node.cpp)
target_link_libraries(trav_costmap_node PUBLIC trav_costmap_ros)
target_compile_options(trav_costmap_node PRIVATE ${TRAV_WARNINGS})

add_executable(traversability_node traversability_node_main.cpp)
target_link_libraries(traversability_node PRIVATE trav_costmap_node)
target_compile_options(traversability_node PRIVATE ${TRAV_WARNINGS})
set_target_properties(traversability_node PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS trav_costmap_ros trav_costmap_node
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS traversability_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The segmentation node and nodelet (RGB-D -> Fast-SCNN -> semantic cloud), built where
# message_filters, cv_bridge and nodelet are found (scripts/setup.sh installs them).
if(TRAV_HAVE_SEG_NODE)
  # trav_costmap/TraversabilityNodelet (nodelet is found together with the segmentation node's packages).
  add_library(trav_costmap_traversability_nodelet traversability_nodelet.cpp)
  target_include_directories(trav_costmap_traversability_nodelet SYSTEM PRIVATE ${nodelet_INCLUDE_DIRS})
  target_link_libraries(trav_costmap_traversability_nodelet PRIVATE trav_costmap_node ${nodelet_LIBRARIES})
  target_compile_options(trav_costmap_traversability_nodelet PRIVATE ${TRAV_WARNINGS})
  install(TARGETS trav_costmap_traversability_nodelet
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

  add_library(trav_costmap_segmentation segmentation_node.cpp)
  target_include_directories(trav_costmap_segmentation SYSTEM PUBLIC
    ${cv_bridge_INCLUDE_DIRS} ${message_filters_INCLUDE_DIRS} ${nodelet_INCLUDE_DIRS})
  target_link_libraries(trav_costmap_segmentation PUBLIC trav_costmap_ros trav_costmap_seg
    ${cv_bridge_LIBRARIES} ${message_filters_LIBRARIES})
  target_compile_options(trav_costmap_segmentation PRIVATE ${TRAV_WARNINGS})

  add_executable(segmentation_node segmentation_node_main.cpp)
  target_link_libraries(segmentation_node PRIVATE trav_costmap_segmentation)
  target_compile_options(segmentation_node PRIVATE ${TRAV_WARNINGS})
  set_target_properties(segmentation_node PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

  # Registration alone in its library (the one nodelet_plugins.xml names).
  add_library(trav_costmap_segmentation_nodelet segmentation_nodelet.cpp)
  target_link_libraries(trav_costmap_segmentation_nodelet PRIVATE trav_costmap_segmentation ${nodelet_LIBRARIES})
  target_compile_options(trav_costmap_segmentation_nodelet PRIVATE ${TRAV_WARNINGS})
  install(TARGETS trav_costmap_segmentation trav_costmap_segmentation_nodelet
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(TARGETS segmentation_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# The costmap_2d layer: its logic in one library, the pluginlib registration in another (the one
# plugins.xml names), so tests can link the layer without pluginlib.
if(TRAV_HAVE_COSTMAP_2D)
  add_library(trav_costmap_layer_impl traversability_layer.cpp)
  target_include_directories(trav_costmap_layer_impl SYSTEM PUBLIC
    ${costmap_2d_INCLUDE_DIRS} ${pluginlib_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  target_link_libraries(trav_costmap_layer_impl PUBLIC trav_costmap_ros ${costmap_2d_LIBRARIES})
  target_compile_options(trav_costmap_layer_impl PRIVATE ${TRAV_WARNINGS})

  add_library(trav_costmap_layer plugins.cpp)
  target_link_libraries(trav_costmap_layer PRIVATE trav_costmap_layer_impl ${pluginlib_LIBRARIES})
  install(TARGETS trav_costmap_layer_impl trav_costmap_layer
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()

# The simulator's samples as ROS messages (sim_messages, shared by the bag writer and trav_sim_node)
# and recording them into rosbags (rosbag_storage: no ROS master). Its own target, so the ROS glue
# above does not pull in the simulator.
add_library(trav_costmap_sim_bag sim_messages.cpp sim_bag_writer.cpp)
target_include_directories(trav_costmap_sim_bag PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(trav_costmap_sim_bag SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(trav_costmap_sim_bag PUBLIC trav_costmap_ros trav_costmap_sim ${catkin_LIBRARIES})
target_compile_options(trav_costmap_sim_bag PRIVATE ${TRAV_WARNINGS})
install(TARGETS trav_costmap_sim_bag
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# Rosbags of drives into the data set builder (trav_dataset; rosbag_storage and tf2 from the catkin
# libraries). Its own target, so the ROS glue above does not pull in the data set and the segmenter.
add_library(trav_costmap_ros_bag bag_drives.cpp bag_summary.cpp)
target_include_directories(trav_costmap_ros_bag PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(trav_costmap_ros_bag SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(trav_costmap_ros_bag PUBLIC trav_costmap_ros trav_costmap_dataset trav_costmap_seg
  ${catkin_LIBRARIES})
target_compile_options(trav_costmap_ros_bag PRIVATE ${TRAV_WARNINGS})
install(TARGETS trav_costmap_ros_bag
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# The simulator as a ROS node (a Gazebo stand-in): clock, sensors, tf, ground truth, cmd_vel.
add_executable(trav_sim_node trav_sim_node.cpp)
target_link_libraries(trav_sim_node PRIVATE trav_costmap_sim_bag)
target_compile_options(trav_sim_node PRIVATE ${TRAV_WARNINGS})
set_target_properties(trav_sim_node PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS trav_sim_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# navigation.launch's check for the navigation stack, the real-time-factor measurement, and the trial
# client of trav_eval --navigator move_base.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/check_navigation_stack.py ${PROJECT_SOURCE_DIR}/tools/measure_sim_rtf.py
  ${PROJECT_SOURCE_DIR}/tools/trav_eval_move_base.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
