# Command-line programs. They are always reachable as <build>/bin/<program>, so scripts and docs
# have one path: in a plain build that is where they land; under catkin they land where rosrun finds
# them (<devel>/lib/trav_costmap; the devel space of a build in <source>/build is <source>/devel)
# and <build>/bin is a link to that folder.
if(TRAV_HAVE_ROS)
  set(TRAV_TOOLS_OUTPUT_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  set(TRAV_TOOLS_INSTALL_DIR ${CATKIN_PACKAGE_BIN_DESTINATION})
  file(MAKE_DIRECTORY ${TRAV_TOOLS_OUTPUT_DIR})
  set(_link ${PROJECT_BINARY_DIR}/bin)
  if(IS_SYMLINK ${_link})
    file(READ_SYMLINK ${_link} _target)
    if(NOT _target STREQUAL TRAV_TOOLS_OUTPUT_DIR)  # a build configured with another devel space
      file(REMOVE ${_link})
    endif()
  endif()
  if(NOT EXISTS ${_link})
    file(CREATE_LINK ${TRAV_TOOLS_OUTPUT_DIR} ${_link} SYMBOLIC)
  endif()
else()
  set(TRAV_TOOLS_OUTPUT_DIR ${PROJECT_BINARY_DIR}/bin)
  set(TRAV_TOOLS_INSTALL_DIR ${CMAKE_INSTALL_BINDIR})
endif()
add_executable(trav_demo trav_demo.cpp cloud_file.cpp offline_runner.cpp)
# PCL's io library only here (.pcd / .ply files for --source file); the library does not need it.
# Linked by name: find_package(PCL COMPONENTS io) drags in VTK, whose Debian config fails without C.
find_library(TRAV_PCL_IO_LIBRARY NAMES pcl_io REQUIRED)
find_library(TRAV_PCL_IO_PLY_LIBRARY NAMES pcl_io_ply REQUIRED)
target_link_libraries(trav_demo PRIVATE trav_costmap_core trav_costmap_costmap trav_costmap_sim trav_costmap_nn
  ${TRAV_PCL_IO_LIBRARY} ${TRAV_PCL_IO_PLY_LIBRARY})
target_compile_definitions(trav_demo PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# trav_costmap: the offline runner (`file`; `bag` where ROS is found: rosbag, tf2 and the node's
# CloudPredictor, so a bag gives what traversability_node would publish).
add_executable(trav_costmap trav_costmap.cpp cloud_file.cpp offline_runner.cpp)
target_link_libraries(trav_costmap PRIVATE trav_costmap_core trav_costmap_costmap trav_costmap_nn
  ${TRAV_PCL_IO_LIBRARY} ${TRAV_PCL_IO_PLY_LIBRARY})
target_compile_definitions(trav_costmap PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TRAV_HAVE_ROS)
  target_sources(trav_costmap PRIVATE costmap_bag.cpp)
  target_link_libraries(trav_costmap PRIVATE trav_costmap_ros)
  target_compile_definitions(trav_costmap PRIVATE TRAV_COSTMAP_HAVE_BAG)
endif()

# trav_bench: one program, one bench_<part>.cpp per part (see bench/bench_registry.hpp).
add_executable(trav_bench
  bench/bench_main.cpp
  bench/bench_geometry.cpp
  bench/bench_costmap.cpp
  bench/bench_inference.cpp
  bench/bench_segmentation.cpp
  bench/bench_octomap.cpp
  bench/bench_accumulation.cpp)
target_link_libraries(trav_bench PRIVATE trav_costmap_core trav_costmap_costmap trav_costmap_eval trav_costmap_nn
  trav_costmap_nn_testing trav_costmap_core_testing)
# Default config of `trav_bench inference` (generated from the Python defaults by make_golden.py).
target_compile_definitions(trav_bench PRIVATE
  TRAV_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/test/data/costnet_default_config.json"
  TRAV_FASTSCNN_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/test/data/fastscnn_default_config.json"
  TRAV_FASTSCNN_WEIGHTS="${PROJECT_SOURCE_DIR}/weights/fastscnn.safetensors")
# The shipped CostNet weights, default of `trav_bench accumulation --method network`.
set_source_files_properties(bench/bench_accumulation.cpp PROPERTIES
  COMPILE_DEFINITIONS TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(trav_infer trav_infer.cpp)
target_link_libraries(trav_infer PRIVATE trav_costmap_nn)

# trav_eval: the paper's experiments with one command (launch_docs/evaluation.md).
add_executable(trav_eval trav_eval.cpp)
target_link_libraries(trav_eval PRIVATE trav_costmap_eval trav_costmap_nn nlohmann_json::nlohmann_json)
target_compile_definitions(trav_eval PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(trav_segment trav_segment.cpp)
target_link_libraries(trav_segment PRIVATE trav_costmap_seg)

set(TRAV_TOOLS trav_demo trav_costmap trav_bench trav_infer trav_eval trav_segment)
# trav_sim writes rosbags, so it needs the ROS message libraries (not a running ROS).
if(TRAV_HAVE_ROS)
  add_executable(trav_sim trav_sim.cpp)
  target_link_libraries(trav_sim PRIVATE trav_costmap_sim_bag)
  list(APPEND TRAV_TOOLS trav_sim)
  add_executable(trav_dataset trav_dataset.cpp)
  target_link_libraries(trav_dataset PRIVATE trav_costmap_ros_bag trav_costmap_sim)
  list(APPEND TRAV_TOOLS trav_dataset)
  # The oracle's costmap for move_base's layers (trav_eval --navigator move_base --methods oracle).
  add_executable(oracle_grid_node oracle_grid_node.cpp)
  target_link_libraries(oracle_grid_node PRIVATE trav_costmap_eval trav_costmap_ros)
  list(APPEND TRAV_TOOLS oracle_grid_node)
endif()
foreach(tool ${TRAV_TOOLS})
  target_compile_options(${tool} PRIVATE ${TRAV_WARNINGS})
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${TRAV_TOOLS_OUTPUT_DIR})
endforeach()
install(TARGETS ${TRAV_TOOLS} RUNTIME DESTINATION ${TRAV_TOOLS_INSTALL_DIR})
