# generated from genmsg/cmake/pkg-msg-paths.cmake.develspace.in

set(trav_costmap_MSG_INCLUDE_DIRS "/work/main/msg")
set(trav_costmap_MSG_DEPENDENCIES std_msgs;nav_msgs)
