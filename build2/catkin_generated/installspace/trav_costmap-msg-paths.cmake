# generated from genmsg/cmake/pkg-msg-paths.cmake.installspace.in

_prepend_path("${trav_costmap_DIR}/.." "msg" trav_costmap_MSG_INCLUDE_DIRS UNIQUE)
set(trav_costmap_MSG_DEPENDENCIES std_msgs;nav_msgs)
