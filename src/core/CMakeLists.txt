# trav_costmap::core — grid, geometric features, semantic table, global map (ROS-free).
add_library(trav_costmap_core
  semantic_classes.cpp
  local_grid.cpp
  grid_features.cpp
  grid_features_reference.cpp
  global_map.cpp
  synthetic_scene.cpp
  grid_image.cpp
  labels.cpp)
add_library(trav_costmap::core ALIAS trav_costmap_core)
set_target_properties(trav_costmap_core PROPERTIES EXPORT_NAME core)
target_include_directories(trav_costmap_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# PCL's include directories are added as system headers (they are not warning-clean).
target_include_directories(trav_costmap_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(trav_costmap_core PUBLIC Eigen3::Eigen ${PCL_LIBRARIES} ${OpenCV_LIBS})
target_compile_options(trav_costmap_core PRIVATE ${TRAV_WARNINGS})

install(TARGETS trav_costmap_core EXPORT trav_costmapTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TRAV_COSTMAP_NATIVE)
  # Consumers of an installed native build must agree on Eigen's vector width (object layout):
  # a consumer compiled for the baseline x86-64 against AVX-512 objects corrupts memory.
  target_compile_options(trav_costmap_core INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()
