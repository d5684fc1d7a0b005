# trav_costmap::core — grid, geometric features, semantic table, global map, labels (ROS-free).
trav_add_part(core
  semantic_classes.cpp
  local_grid.cpp
  grid_features.cpp
  vertical_structure.cpp
  global_map.cpp
  synthetic_scene.cpp
  grid_image.cpp
  labels.cpp
  label_map.cpp
  rollover_risk.cpp
  semantic_octomap.cpp
  cloud_file_check.cpp
  kitti_scan.cpp)
# PCL's include directories are added as system headers (they are not warning-clean).
target_include_directories(trav_costmap_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
find_package(yaml-cpp REQUIRED)
# OctoMap (SemanticOctoMap) stays private: semantic_octomap.hpp names no OctoMap type.
find_package(octomap REQUIRED)
target_include_directories(trav_costmap_core SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(trav_costmap_core PUBLIC Eigen3::Eigen ${PCL_LIBRARIES} ${OpenCV_LIBS}
  PRIVATE yaml-cpp ${OCTOMAP_LIBRARIES})

# The PCL reference of the grid features (testing/grid_features_reference.hpp), for the tests and
# trav_bench's geometry benchmark: not part of the core library, not installed.
add_library(trav_costmap_core_testing STATIC testing/grid_features_reference.cpp)
target_include_directories(trav_costmap_core_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(trav_costmap_core_testing PRIVATE ${TRAV_WARNINGS})
target_link_libraries(trav_costmap_core_testing PUBLIC trav_costmap_core)
