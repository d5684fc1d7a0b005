# generated from genmsg/cmake/pkg-genmsg.context.in

messages_str = "/work/main/msg/TraversabilityMap.msg"
services_str = ""
pkg_name = "trav_costmap"
dependencies_str = "std_msgs;nav_msgs"
langs = "gencpp;genlisp;genpy"
dep_include_paths_str = "trav_costmap;/work/main/msg;std_msgs;/usr/share/std_msgs/cmake/../msg;nav_msgs;/usr/share/nav_msgs/msg;geometry_msgs;/usr/share/geometry_msgs/msg;actionlib_msgs;/usr/share/actionlib_msgs/msg"
PYTHON_EXECUTABLE = "/usr/bin/python3"
package_has_static_sources = '' == 'TRUE'
genmsg_check_deps_script = "/usr/lib/genmsg/genmsg_check_deps.py"
