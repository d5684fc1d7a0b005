# Config file of trav_costmap's ROS-free parts, for plain CMake (and catkin) consumers:
#   find_package(trav_costmap REQUIRED COMPONENTS core)      # only what trav_costmap::core needs
#   target_link_libraries(my_target PRIVATE trav_costmap::core)
# Components are the parts (core, nn, costmap, seg, sim, dataset, eval); a component brings the
# parts it links and finds only the packages they need (core: Eigen, PCL, OpenCV). Without
# COMPONENTS every part is imported whose packages are found.
# trav_costmap_INCLUDE_DIRS and trav_costmap_LIBRARIES are set too, as catkin consumers expect; in
# an install from a ROS build trav_costmap_LIBRARIES also lists the installed ROS libraries.

####### Expanded from @PACKAGE_INIT@ by configure_package_config_file() #######
####### Any changes to this file will be overwritten by the next CMake run ####
####### The input file was trav_costmapConfig.cmake.in                            ########

get_filename_component(PACKAGE_PREFIX_DIR "${CMAKE_CURRENT_LIST_DIR}/../../../" ABSOLUTE)

macro(set_and_check _var _file)
  set(${_var} "${_file}")
  if(NOT EXISTS "${_file}")
    message(FATAL_ERROR "File or directory ${_file} referenced by variable ${_var} does not exist !")
  endif()
endmacro()

macro(check_required_components _NAME)
  foreach(comp ${${_NAME}_FIND_COMPONENTS})
    if(NOT ${_NAME}_${comp}_FOUND)
      if(${_NAME}_FIND_REQUIRED_${comp})
        set(${_NAME}_FOUND FALSE)
      endif()
    endif()
  endforeach()
endmacro()

####################################################################################
# Kept: the configs of the packages found below set PACKAGE_PREFIX_DIR in this scope too.
set(_trav_costmap_prefix "${PACKAGE_PREFIX_DIR}")

include(CMakeFindDependencyMacro)

# Generated from the parts' link interfaces (cmake/TravPackage.cmake): the parts in build order,
# and per part the parts and the packages ("|" between find_package() calls) it needs.
set(_trav_costmap_parts core;nn;costmap;dataset;seg;sim;eval)
set(_trav_costmap_core_parts )
set(_trav_costmap_core_packages "Eigen3 3.3 NO_MODULE|PCL 1.10 COMPONENTS common octree|OpenCV 4 COMPONENTS core imgproc imgcodecs")
set(_trav_costmap_nn_parts )
set(_trav_costmap_nn_packages "Eigen3 3.3 NO_MODULE")
set(_trav_costmap_costmap_parts core;nn)
set(_trav_costmap_costmap_packages "")
set(_trav_costmap_dataset_parts costmap)
set(_trav_costmap_dataset_packages "")
set(_trav_costmap_seg_parts nn;core)
set(_trav_costmap_seg_packages "")
set(_trav_costmap_sim_parts core)
set(_trav_costmap_sim_packages "")
set(_trav_costmap_eval_parts costmap;sim)
set(_trav_costmap_eval_packages "")

foreach(_trav_part IN LISTS trav_costmap_FIND_COMPONENTS)
  if(NOT _trav_part IN_LIST _trav_costmap_parts)
    set(trav_costmap_FOUND FALSE)
    set(trav_costmap_NOT_FOUND_MESSAGE
        "trav_costmap has no component '${_trav_part}'; its components are: ${_trav_costmap_parts}")
    return()
  endif()
endforeach()
# The requested parts and every part they need, in build order.
set(_trav_costmap_wanted ${trav_costmap_FIND_COMPONENTS})
set(_trav_costmap_required TRUE)
if(NOT _trav_costmap_wanted)
  set(_trav_costmap_wanted ${_trav_costmap_parts})
  set(_trav_costmap_required FALSE)
endif()
set(_trav_costmap_closure ${_trav_costmap_wanted})
foreach(_trav_round IN LISTS _trav_costmap_parts)  # at most one round per part
  foreach(_trav_part IN LISTS _trav_costmap_closure)
    list(APPEND _trav_costmap_closure ${_trav_costmap_${_trav_part}_parts})
  endforeach()
  list(REMOVE_DUPLICATES _trav_costmap_closure)
endforeach()

# Finds a part's packages: REQUIRED-ness as asked for requested components (find_dependency
# returns from this file with a message naming the package when one is missing), quietly without
# COMPONENTS (the part is then left out). Sets _trav_costmap_ok.
macro(_trav_costmap_find_packages part)
  set(_trav_costmap_ok TRUE)
  string(REPLACE "|" ";" _trav_packages "${_trav_costmap_${part}_packages}")
  foreach(_trav_package IN LISTS _trav_packages)
    string(REPLACE " " ";" _trav_args "${_trav_package}")
    list(GET _trav_args 0 _trav_name)
    if(_trav_costmap_required)
      find_dependency(${_trav_args})
    else()
      find_package(${_trav_args} QUIET)
      if(NOT ${_trav_name}_FOUND)
        set(_trav_costmap_ok FALSE)
      endif()
    endif()
  endforeach()
  foreach(_trav_dep IN LISTS _trav_costmap_${part}_parts)
    if(NOT trav_costmap_${_trav_dep}_FOUND)
      set(_trav_costmap_ok FALSE)
    endif()
  endforeach()
endmacro()

set(trav_costmap_LIBRARIES "")
foreach(_trav_part IN LISTS _trav_costmap_parts)
  if(NOT _trav_part IN_LIST _trav_costmap_closure)
    continue()
  endif()
  _trav_costmap_find_packages(${_trav_part})
  if(_trav_costmap_ok)
    include("${CMAKE_CURRENT_LIST_DIR}/trav_costmap_${_trav_part}Targets.cmake")
    set(trav_costmap_${_trav_part}_FOUND TRUE)
    list(APPEND trav_costmap_LIBRARIES trav_costmap::${_trav_part})
  endif()
endforeach()

if(TARGET trav_costmap::core)
  get_target_property(trav_costmap_INCLUDE_DIRS trav_costmap::core INTERFACE_INCLUDE_DIRECTORIES)
endif()
# The ROS libraries of a ROS build (not exported targets: catkin installs them beside the parts).
foreach(_trav_ros_lib trav_costmap_ros trav_costmap_sim_bag)
  find_library(_trav_costmap_lib_${_trav_ros_lib} ${_trav_ros_lib}
               PATHS "${_trav_costmap_prefix}/lib" "${_trav_costmap_prefix}/lib" NO_DEFAULT_PATH)
  if(_trav_costmap_lib_${_trav_ros_lib})
    list(APPEND trav_costmap_LIBRARIES ${_trav_costmap_lib_${_trav_ros_lib}})
  endif()
endforeach()
check_required_components(trav_costmap)
