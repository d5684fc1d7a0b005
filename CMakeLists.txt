# trav_costmap: learning-based off-road traversability costmaps.
#
# One CMakeLists for two worlds:
#  - plain CMake builds the ROS-free core (library, tools, gtest suite) and installs it with exported
#    targets, so another project can `find_package(trav_costmap)` and link `trav_costmap::core`;
#  - where catkin and the ROS packages are found (and TRAV_COSTMAP_WITH_ROS is ON) it is also a
#    catkin package, and the ROS glue under src/ros is built. The core targets never see ROS include
#    paths: only targets under src/ros link ROS.
cmake_minimum_required(VERSION 3.16)
project(trav_costmap VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed libraries and programs find the package's other libraries beside them, so a consumer needs
# no LD_LIBRARY_PATH (the linker's RUNPATH does not reach a library's own dependencies).
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../lib;$ORIGIN/../../lib")

option(TRAV_COSTMAP_WITH_ROS "Build the ROS targets when catkin and the ROS packages are found" ON)
option(TRAV_COSTMAP_BUILD_TESTS "Build the gtest suite" ON)
# OFF: a portable binary (the compiler's default x86-64 baseline). ON: every target is compiled for
# this machine's instruction set (Eigen then vectorises with AVX2/AVX-512; see launch_docs/inference.md).
option(TRAV_COSTMAP_NATIVE "Compile for this machine's CPU (-march=native); the binaries will not run on older CPUs" OFF)
if(TRAV_COSTMAP_NATIVE)
  # Project-wide, so every translation unit agrees on Eigen's alignment and packet size.
  add_compile_options(-march=native)
endif()

# Sanitizer builds for checking threads and memory, e.g. a separate build directory with
#   cmake -S . -B build-tsan -DTRAV_COSTMAP_SANITIZE=thread -DCMAKE_BUILD_TYPE=RelWithDebInfo
# (thread, address or undefined; empty: none). launch_docs/ros.md says what was checked this way.
set(TRAV_COSTMAP_SANITIZE "" CACHE STRING "Build with -fsanitize=<value>: thread, address or undefined (empty: none)")
if(TRAV_COSTMAP_SANITIZE)
  if(NOT TRAV_COSTMAP_SANITIZE MATCHES "^(thread|address|undefined)$")
    message(FATAL_ERROR "TRAV_COSTMAP_SANITIZE must be thread, address or undefined, got '${TRAV_COSTMAP_SANITIZE}'")
  endif()
  add_compile_options(-fsanitize=${TRAV_COSTMAP_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${TRAV_COSTMAP_SANITIZE})
endif()

include(GNUInstallDirs)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/TravPart.cmake)

# Warnings for our own targets only (never leaked to consumers).
set(TRAV_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# --- Dependencies of the ROS-free core -------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PCL 1.10 REQUIRED COMPONENTS common octree)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# --- ROS (optional) --------------------------------------------------------------------------------
set(TRAV_ROS_COMPONENTS roscpp roslib sensor_msgs nav_msgs std_msgs geometry_msgs tf2 tf2_ros tf2_eigen
  tf2_msgs rosbag_storage dynamic_reconfigure rosgraph_msgs std_srvs diagnostic_msgs)
set(TRAV_HAVE_ROS OFF)
if(TRAV_COSTMAP_WITH_ROS)
  # rosrun looks for a package's programs in catkin's libexec folder and anywhere in the package's
  # source tree, and ignores every path below <source>/build/. A build in <source>/build (the
  # scripts' default) therefore keeps its devel space beside it, in <source>/devel, where rosrun
  # finds each node exactly once. A build elsewhere keeps catkin's default, <build>/devel.
  if(NOT CATKIN_DEVEL_PREFIX AND PROJECT_BINARY_DIR STREQUAL "${PROJECT_SOURCE_DIR}/build")
    set(CATKIN_DEVEL_PREFIX "${PROJECT_SOURCE_DIR}/devel")
  endif()
  find_package(catkin QUIET COMPONENTS ${TRAV_ROS_COMPONENTS} message_generation)
  if(catkin_FOUND)
    set(TRAV_HAVE_ROS ON)
    # The layer plugin needs costmap_2d (ROS navigation stack; not packaged by Debian).
    find_package(costmap_2d QUIET)
    find_package(pluginlib QUIET)
    set(TRAV_HAVE_COSTMAP_2D OFF)
    if(costmap_2d_FOUND AND pluginlib_FOUND)
      set(TRAV_HAVE_COSTMAP_2D ON)
    endif()
    # The segmentation node (optional: without these packages the rest still builds).
    find_package(cv_bridge QUIET)
    find_package(message_filters QUIET)
    find_package(nodelet QUIET)
    set(TRAV_HAVE_SEG_NODE OFF)
    if(cv_bridge_FOUND AND message_filters_FOUND AND nodelet_FOUND)
      set(TRAV_HAVE_SEG_NODE ON)
    endif()
    # trav_costmap/TraversabilityMap: traversability_node's lossless output, the layer's grid input.
    add_message_files(DIRECTORY msg FILES TraversabilityMap.msg)
    generate_messages(DEPENDENCIES std_msgs nav_msgs)
    generate_dynamic_reconfigure_options(cfg/TraversabilityLayer.cfg)
    catkin_package(
      INCLUDE_DIRS include
      LIBRARIES trav_costmap_core trav_costmap_nn trav_costmap_costmap trav_costmap_dataset trav_costmap_seg trav_costmap_sim
                trav_costmap_ros trav_costmap_sim_bag trav_costmap_ros_bag
      CATKIN_DEPENDS ${TRAV_ROS_COMPONENTS} message_runtime
      DEPENDS EIGEN3 PCL OpenCV)
  else()
    message(STATUS "trav_costmap: catkin/ROS not found, building the ROS-free core only")
  endif()
endif()
message(STATUS "trav_costmap: ROS targets ${TRAV_HAVE_ROS}, costmap_2d layer ${TRAV_HAVE_COSTMAP_2D}, segmentation node ${TRAV_HAVE_SEG_NODE}")

# --- Where the package config goes ------------------------------------------------------------------
# The installed tree has one trav_costmapConfig.cmake. A plain build installs it in lib/cmake; a ROS
# build in the folder where catkin_package() installs its own (share/trav_costmap/cmake, or
# lib/<arch>/cmake/trav_costmap for a /usr prefix), and writes it over catkin's installspace copy
# (cmake/TravPackage.cmake), so catkin and plain consumers find the same file.
if(TRAV_HAVE_ROS)
  set(TRAV_CMAKE_DIR share/${PROJECT_NAME}/cmake)
  if(CMAKE_INSTALL_PREFIX STREQUAL "/usr" AND CMAKE_LIBRARY_ARCHITECTURE)  # catkin_package()'s rule
    set(TRAV_CMAKE_DIR ${CATKIN_GLOBAL_LIB_DESTINATION}/cmake/${PROJECT_NAME})
  endif()
else()
  set(TRAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/trav_costmap)
endif()

# --- Parts: one CMakeLists per part under src/, then the programs ------------------------------------
add_subdirectory(src/core)
add_subdirectory(src/nn)
add_subdirectory(src/costmap)
add_subdirectory(src/dataset)
add_subdirectory(src/seg)
add_subdirectory(src/sim)
add_subdirectory(src/eval)
if(TRAV_HAVE_ROS)
  add_subdirectory(src/ros)
endif()
add_subdirectory(tools)

# --- Tests -----------------------------------------------------------------------------------------
if(TRAV_COSTMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# --- Install and export ----------------------------------------------------------------------------
# Each part installs its library and its own export set (cmake/TravPart.cmake); the config imports
# only the parts a consumer asks for (cmake/TravPackage.cmake).
install(DIRECTORY include/trav_costmap DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES package.xml plugins.xml nodelet_plugins.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/trav_costmap)
install(DIRECTORY launch_docs weights cfg DESTINATION ${CMAKE_INSTALL_DATADIR}/trav_costmap)
install(DIRECTORY config/label_maps DESTINATION ${CMAKE_INSTALL_DATADIR}/trav_costmap/config)
include(CMakePackageConfigHelpers)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/TravPackage.cmake)
if(TRAV_HAVE_ROS)
  set(TRAV_CONFIG_OUT ${PROJECT_BINARY_DIR}/catkin_generated/installspace)  # over catkin_package()'s
  trav_install_package_config(${TRAV_CMAKE_DIR} ${TRAV_CONFIG_OUT}/trav_costmapConfig.cmake
    ${TRAV_CONFIG_OUT}/trav_costmapConfig-version.cmake)
else()
  trav_install_package_config(${TRAV_CMAKE_DIR} ${PROJECT_BINARY_DIR}/trav_costmapConfig.cmake
    ${PROJECT_BINARY_DIR}/trav_costmapConfigVersion.cmake)
endif()
