# generated from genmsg/cmake/pkg-genmsg.cmake.em

message(STATUS "trav_costmap: 1 messages, 0 services")

set(MSG_I_FLAGS "-Itrav_costmap:/work/main/msg;-Istd_msgs:/usr/share/std_msgs/cmake/../msg;-Inav_msgs:/usr/share/nav_msgs/msg;-Igeometry_msgs:/usr/share/geometry_msgs/msg;-Iactionlib_msgs:/usr/share/actionlib_msgs/msg")

# Find all generators
find_package(gencpp REQUIRED)
find_package(genlisp REQUIRED)
find_package(genpy REQUIRED)

add_custom_target(trav_costmap_generate_messages ALL)

# verify that message/service dependencies have not changed since configure



get_filename_component(_filename "/work/main/msg/TraversabilityMap.msg" NAME_WE)
add_custom_target(_trav_costmap_generate_messages_check_deps_${_filename}
  COMMAND ${CATKIN_ENV} ${PYTHON_EXECUTABLE} ${GENMSG_CHECK_DEPS_SCRIPT} "trav_costmap" "/work/main/msg/TraversabilityMap.msg" "std_msgs/Header:geometry_msgs/Quaternion:geometry_msgs/Pose:geometry_msgs/Point:nav_msgs/MapMetaData"
)

#
#  langs = gencpp;genlisp;genpy
#

### Section generating for lang: gencpp
### Generating Messages
_generate_msg_cpp(trav_costmap
  "/work/main/msg/TraversabilityMap.msg"
  "${MSG_I_FLAGS}"
  "/usr/share/std_msgs/cmake/../msg/Header.msg;/usr/share/geometry_msgs/msg/Quaternion.msg;/usr/share/geometry_msgs/msg/Pose.msg;/usr/share/geometry_msgs/msg/Point.msg;/usr/share/nav_msgs/msg/MapMetaData.msg"
  ${CATKIN_DEVEL_PREFIX}/${gencpp_INSTALL_DIR}/trav_costmap
)

### Generating Services

### Generating Module File
_generate_module_cpp(trav_costmap
  ${CATKIN_DEVEL_PREFIX}/${gencpp_INSTALL_DIR}/trav_costmap
  "${ALL_GEN_OUTPUT_FILES_cpp}"
)

add_custom_target(trav_costmap_generate_messages_cpp
  DEPENDS ${ALL_GEN_OUTPUT_FILES_cpp}
)
add_dependencies(trav_costmap_generate_messages trav_costmap_generate_messages_cpp)

# add dependencies to all check dependencies targets
get_filename_component(_filename "/work/main/msg/TraversabilityMap.msg" NAME_WE)
add_dependencies(trav_costmap_generate_messages_cpp _trav_costmap_generate_messages_check_deps_${_filename})

# target for backward compatibility
add_custom_target(trav_costmap_gencpp)
add_dependencies(trav_costmap_gencpp trav_costmap_generate_messages_cpp)

# register target for catkin_package(EXPORTED_TARGETS)
list(APPEND ${PROJECT_NAME}_EXPORTED_TARGETS trav_costmap_generate_messages_cpp)

### Section generating for lang: genlisp
### Generating Messages
_generate_msg_lisp(trav_costmap
  "/work/main/msg/TraversabilityMap.msg"
  "${MSG_I_FLAGS}"
  "/usr/share/std_msgs/cmake/../msg/Header.msg;/usr/share/geometry_msgs/msg/Quaternion.msg;/usr/share/geometry_msgs/msg/Pose.msg;/usr/share/geometry_msgs/msg/Point.msg;/usr/share/nav_msgs/msg/MapMetaData.msg"
  ${CATKIN_DEVEL_PREFIX}/${genlisp_INSTALL_DIR}/trav_costmap
)

### Generating Services

### Generating Module File
_generate_module_lisp(trav_costmap
  ${CATKIN_DEVEL_PREFIX}/${genlisp_INSTALL_DIR}/trav_costmap
  "${ALL_GEN_OUTPUT_FILES_lisp}"
)

add_custom_target(trav_costmap_generate_messages_lisp
  DEPENDS ${ALL_GEN_OUTPUT_FILES_lisp}
)
add_dependencies(trav_costmap_generate_messages trav_costmap_generate_messages_lisp)

# add dependencies to all check dependencies targets
get_filename_component(_filename "/work/main/msg/TraversabilityMap.msg" NAME_WE)
add_dependencies(trav_costmap_generate_messages_lisp _trav_costmap_generate_messages_check_deps_${_filename})

# target for backward compatibility
add_custom_target(trav_costmap_genlisp)
add_dependencies(trav_costmap_genlisp trav_costmap_generate_messages_lisp)

# register target for catkin_package(EXPORTED_TARGETS)
list(APPEND ${PROJECT_NAME}_EXPORTED_TARGETS trav_costmap_generate_messages_lisp)

### Section generating for lang: genpy
### Generating Messages
_generate_msg_py(trav_costmap
  "/work/main/msg/TraversabilityMap.msg"
  "${MSG_I_FLAGS}"
  "/usr/share/std_msgs/cmake/../msg/Header.msg;/usr/share/geometry_msgs/msg/Quaternion.msg;/usr/share/geometry_msgs/msg/Pose.msg;/usr/share/geometry_msgs/msg/Point.msg;/usr/share/nav_msgs/msg/MapMetaData.msg"
  ${CATKIN_DEVEL_PREFIX}/${genpy_INSTALL_DIR}/trav_costmap
)

### Generating Services

### Generating Module File
_generate_module_py(trav_costmap
  ${CATKIN_DEVEL_PREFIX}/${genpy_INSTALL_DIR}/trav_costmap
  "${ALL_GEN_OUTPUT_FILES_py}"
)

add_custom_target(trav_costmap_generate_messages_py
  DEPENDS ${ALL_GEN_OUTPUT_FILES_py}
)
add_dependencies(trav_costmap_generate_messages trav_costmap_generate_messages_py)

# add dependencies to all check dependencies targets
get_filename_component(_filename "/work/main/msg/TraversabilityMap.msg" NAME_WE)
add_dependencies(trav_costmap_generate_messages_py _trav_costmap_generate_messages_check_deps_${_filename})

# target for backward compatibility
add_custom_target(trav_costmap_genpy)
add_dependencies(trav_costmap_genpy trav_costmap_generate_messages_py)

# register target for catkin_package(EXPORTED_TARGETS)
list(APPEND ${PROJECT_NAME}_EXPORTED_TARGETS trav_costmap_generate_messages_py)



if(gencpp_INSTALL_DIR AND EXISTS ${CATKIN_DEVEL_PREFIX}/${gencpp_INSTALL_DIR}/trav_costmap)
  # install generated code
  install(
    DIRECTORY ${CATKIN_DEVEL_PREFIX}/${gencpp_INSTALL_DIR}/trav_costmap
    DESTINATION ${gencpp_INSTALL_DIR}
  )
endif()
if(TARGET std_msgs_generate_messages_cpp)
  add_dependencies(trav_costmap_generate_messages_cpp std_msgs_generate_messages_cpp)
endif()
if(TARGET nav_msgs_generate_messages_cpp)
  add_dependencies(trav_costmap_generate_messages_cpp nav_msgs_generate_messages_cpp)
endif()

if(genlisp_INSTALL_DIR AND EXISTS ${CATKIN_DEVEL_PREFIX}/${genlisp_INSTALL_DIR}/trav_costmap)
  # install generated code
  install(
    DIRECTORY ${CATKIN_DEVEL_PREFIX}/${genlisp_INSTALL_DIR}/trav_costmap
    DESTINATION ${genlisp_INSTALL_DIR}
  )
endif()
if(TARGET std_msgs_generate_messages_lisp)
  add_dependencies(trav_costmap_generate_messages_lisp std_msgs_generate_messages_lisp)
endif()
if(TARGET nav_msgs_generate_messages_lisp)
  add_dependencies(trav_costmap_generate_messages_lisp nav_msgs_generate_messages_lisp)
endif()

if(genpy_INSTALL_DIR AND EXISTS ${CATKIN_DEVEL_PREFIX}/${genpy_INSTALL_DIR}/trav_costmap)
  install(CODE "execute_process(COMMAND \"/usr/bin/python3\" -m compileall \"${CATKIN_DEVEL_PREFIX}/${genpy_INSTALL_DIR}/trav_costmap\")")
  # install generated code
  install(
    DIRECTORY ${CATKIN_DEVEL_PREFIX}/${genpy_INSTALL_DIR}/trav_costmap
    DESTINATION ${genpy_INSTALL_DIR}
  )
endif()
if(TARGET std_msgs_generate_messages_py)
  add_dependencies(trav_costmap_generate_messages_py std_msgs_generate_messages_py)
endif()
if(TARGET nav_msgs_generate_messages_py)
  add_dependencies(trav_costmap_generate_messages_py nav_msgs_generate_messages_py)
endif()
