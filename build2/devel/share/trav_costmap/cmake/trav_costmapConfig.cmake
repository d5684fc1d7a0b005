# generated from catkin/cmake/template/pkgConfig.cmake.in

# append elements to a list and remove existing duplicates from the list
# copied from catkin/cmake/list_append_deduplicate.cmake to keep pkgConfig
# self contained
macro(_list_append_deduplicate listname)
  if(NOT "${ARGN}" STREQUAL "")
    if(${listname})
      list(REMOVE_ITEM ${listname} ${ARGN})
    endif()
    list(APPEND ${listname} ${ARGN})
  endif()
endmacro()

# append elements to a list if they are not already in the list
# copied from catkin/cmake/list_append_unique.cmake to keep pkgConfig
# self contained
macro(_list_append_unique listname)
  foreach(_item ${ARGN})
    list(FIND ${listname} ${_item} _index)
    if(_index EQUAL -1)
      list(APPEND ${listname} ${_item})
    endif()
  endforeach()
endmacro()

# pack a list of libraries with optional build configuration keywords
# copied from catkin/cmake/catkin_libraries.cmake to keep pkgConfig
# self contained
macro(_pack_libraries_with_build_configuration VAR)
  set(${VAR} "")
  set(_argn ${ARGN})
  list(LENGTH _argn _count)
  set(_index 0)
  while(${_index} LESS ${_count})
    list(GET _argn ${_index} lib)
    if("${lib}" MATCHES "^(debug|optimized|general)$")
      math(EXPR _index "${_index} + 1")
      if(${_index} EQUAL ${_count})
        message(FATAL_ERROR "_pack_libraries_with_build_configuration() the list of libraries '${ARGN}' ends with '${lib}' which is a build configuration keyword and must be followed by a library")
      endif()
      list(GET _argn ${_index} library)
      list(APPEND ${VAR} "${lib}${CATKIN_BUILD_CONFIGURATION_KEYWORD_SEPARATOR}${library}")
    else()
      list(APPEND ${VAR} "${lib}")
    endif()
    math(EXPR _index "${_index} + 1")
  endwhile()
endmacro()

# unpack a list of libraries with optional build configuration keyword prefixes
# copied from catkin/cmake/catkin_libraries.cmake to keep pkgConfig
# self contained
macro(_unpack_libraries_with_build_configuration VAR)
  set(${VAR} "")
  foreach(lib ${ARGN})
    string(REGEX REPLACE "^(debug|optimized|general)${CATKIN_BUILD_CONFIGURATION_KEYWORD_SEPARATOR}(.+)$" "\\1;\\2" lib "${lib}")
    list(APPEND ${VAR} "${lib}")
  endforeach()
endmacro()


if(trav_costmap_CONFIG_INCLUDED)
  return()
endif()
set(trav_costmap_CONFIG_INCLUDED TRUE)

# set variables for source/devel/install prefixes
set(trav_costmap_SOURCE_PREFIX /work/main)
set(trav_costmap_DEVEL_PREFIX /work/main/build2/devel)
set(trav_costmap_INSTALL_PREFIX )
set(trav_costmap_PREFIX ${trav_costmap_DEVEL_PREFIX})

# warn when using a deprecated package
if(NOT "" STREQUAL "")
  set(_msg "WARNING: package 'trav_costmap' is deprecated")
  # append custom deprecation text if available
  if(NOT "" STREQUAL "TRUE")
    set(_msg "${_msg} ()")
  endif()
  message("${_msg}")
endif()

# flag project as catkin-based to distinguish if a find_package()-ed project is a catkin project
set(trav_costmap_FOUND_CATKIN_PROJECT TRUE)

if(NOT "/work/main/build2/devel/include;/work/main/include;/usr/include/eigen3;/usr/include/pcl-1.13;/usr/include/opencv4 " STREQUAL " ")
  set(trav_costmap_INCLUDE_DIRS "")
  set(_include_dirs "/work/main/build2/devel/include;/work/main/include;/usr/include/eigen3;/usr/include/pcl-1.13;/usr/include/opencv4")
  if(NOT " " STREQUAL " ")
    set(_report "Check the issue tracker '' and consider creating a ticket if the problem has not been reported yet.")
  elseif(NOT " " STREQUAL " ")
    set(_report "Check the website '' for information and consider reporting the problem.")
  else()
    set(_report "Report the problem to the maintainer 'trav_costmap maintainers <maintainers@trav-costmap.dev>' and request to fix the problem.")
  endif()
  foreach(idir ${_include_dirs})
    if(IS_ABSOLUTE ${idir} AND IS_DIRECTORY ${idir})
      set(include ${idir})
    # don't try to guess include dir if we installed into the default
    elseif("" STREQUAL "/usr")
      continue()
    elseif("${idir} " STREQUAL "include ")
      get_filename_component(include "${trav_costmap_DIR}/../../../include" ABSOLUTE)
      if(NOT IS_DIRECTORY ${include})
        message(FATAL_ERROR "Project 'trav_costmap' specifies '${idir}' as an include dir, which is not found.  It does not exist in '${include}'.  ${_report}")
      endif()
    else()
      message(FATAL_ERROR "Project 'trav_costmap' specifies '${idir}' as an include dir, which is not found.  It does neither exist as an absolute directory nor in '/work/main/${idir}'.  ${_report}")
    endif()
    if(NOT "${include}" STREQUAL "/usr/include")
    _list_append_unique(trav_costmap_INCLUDE_DIRS ${include})
    endif()
  endforeach()
endif()

set(libraries "trav_costmap_core;trav_costmap_nn;trav_costmap_costmap;trav_costmap_dataset;trav_costmap_seg;trav_costmap_sim;trav_costmap_ros;trav_costmap_sim_bag;-lpcl_common;-lpcl_octree;-lboost_system;-lboost_filesystem;-lboost_date_time;-lboost_iostreams;-lboost_serialization;-lopencv_core;-lopencv_imgproc;-lopencv_imgcodecs")
foreach(library ${libraries})
  # keep build configuration keywords, target names and absolute libraries as-is
  if("${library}" MATCHES "^(debug|optimized|general)$")
    list(APPEND trav_costmap_LIBRARIES ${library})
  elseif(${library} MATCHES "^-l")
    list(APPEND trav_costmap_LIBRARIES ${library})
  elseif(${library} MATCHES "^-")
    # This is a linker flag/option (like -pthread)
    # There's no standard variable for these, so create an interface library to hold it
    if(NOT trav_costmap_NUM_DUMMY_TARGETS)
      set(trav_costmap_NUM_DUMMY_TARGETS 0)
    endif()
    # Make sure the target name is unique
    set(interface_target_name "catkin::trav_costmap::wrapped-linker-option${trav_costmap_NUM_DUMMY_TARGETS}")
    while(TARGET "${interface_target_name}")
      math(EXPR trav_costmap_NUM_DUMMY_TARGETS "${trav_costmap_NUM_DUMMY_TARGETS}+1")
      set(interface_target_name "catkin::trav_costmap::wrapped-linker-option${trav_costmap_NUM_DUMMY_TARGETS}")
    endwhile()
    add_library("${interface_target_name}" INTERFACE IMPORTED)
    if("${CMAKE_VERSION}" VERSION_LESS "3.13.0")
      set_property(
        TARGET
        "${interface_target_name}"
        APPEND PROPERTY
        INTERFACE_LINK_LIBRARIES "${library}")
    else()
      target_link_options("${interface_target_name}" INTERFACE "${library}")
    endif()
    list(APPEND trav_costmap_LIBRARIES "${interface_target_name}")
  elseif(TARGET ${library})
    list(APPEND trav_costmap_LIBRARIES ${library})
  elseif(IS_ABSOLUTE ${library})
    list(APPEND trav_costmap_LIBRARIES ${library})
  else()
    set(lib_path "")
    set(lib "${library}-NOTFOUND")
    # since the path where the library is found is returned we have to iterate over the paths manually
    foreach(path /work/main/build2/devel/lib)
      find_library(lib ${library}
        PATHS ${path}
        NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
      if(lib)
        set(lib_path ${path})
        break()
      endif()
    endforeach()
    if(lib)
      _list_append_unique(trav_costmap_LIBRARY_DIRS ${lib_path})
      list(APPEND trav_costmap_LIBRARIES ${lib})
    else()
      # as a fall back for non-catkin libraries try to search globally
      find_library(lib ${library})
      if(NOT lib)
        message(FATAL_ERROR "Project '${PROJECT_NAME}' tried to find library '${library}'.  The library is neither a target nor built/installed properly.  Did you compile project 'trav_costmap'?  Did you find_package() it before the subdirectory containing its code is included?")
      endif()
      list(APPEND trav_costmap_LIBRARIES ${lib})
    endif()
  endif()
endforeach()

set(trav_costmap_EXPORTED_TARGETS "trav_costmap_generate_messages_cpp;trav_costmap_generate_messages_lisp;trav_costmap_generate_messages_py;trav_costmap_gencfg")
# create dummy targets for exported code generation targets to make life of users easier
foreach(t ${trav_costmap_EXPORTED_TARGETS})
  if(NOT TARGET ${t})
    add_custom_target(${t})
  endif()
endforeach()

set(depends "roscpp;roslib;sensor_msgs;nav_msgs;std_msgs;geometry_msgs;tf2;tf2_ros;tf2_eigen;tf2_msgs;rosbag_storage;dynamic_reconfigure;rosgraph_msgs;std_srvs;diagnostic_msgs;message_runtime")
foreach(depend ${depends})
  string(REPLACE " " ";" depend_list ${depend})
  # the package name of the dependency must be kept in a unique variable so that it is not overwritten in recursive calls
  list(GET depend_list 0 trav_costmap_dep)
  list(LENGTH depend_list count)
  if(${count} EQUAL 1)
    # simple dependencies must only be find_package()-ed once
    if(NOT ${trav_costmap_dep}_FOUND)
      find_package(${trav_costmap_dep} REQUIRED NO_MODULE)
    endif()
  else()
    # dependencies with components must be find_package()-ed again
    list(REMOVE_AT depend_list 0)
    find_package(${trav_costmap_dep} REQUIRED NO_MODULE ${depend_list})
  endif()
  _list_append_unique(trav_costmap_INCLUDE_DIRS ${${trav_costmap_dep}_INCLUDE_DIRS})

  # merge build configuration keywords with library names to correctly deduplicate
  _pack_libraries_with_build_configuration(trav_costmap_LIBRARIES ${trav_costmap_LIBRARIES})
  _pack_libraries_with_build_configuration(_libraries ${${trav_costmap_dep}_LIBRARIES})
  _list_append_deduplicate(trav_costmap_LIBRARIES ${_libraries})
  # undo build configuration keyword merging after deduplication
  _unpack_libraries_with_build_configuration(trav_costmap_LIBRARIES ${trav_costmap_LIBRARIES})

  _list_append_unique(trav_costmap_LIBRARY_DIRS ${${trav_costmap_dep}_LIBRARY_DIRS})
  _list_append_deduplicate(trav_costmap_EXPORTED_TARGETS ${${trav_costmap_dep}_EXPORTED_TARGETS})
endforeach()

set(pkg_cfg_extras "trav_costmap-msg-extras.cmake")
foreach(extra ${pkg_cfg_extras})
  if(NOT IS_ABSOLUTE ${extra})
    set(extra ${trav_costmap_DIR}/${extra})
  endif()
  include(${extra})
endforeach()
