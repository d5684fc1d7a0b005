<?xml version="1.0"?>
<package format="3">
  <name>trav_costmap</name>
  <version>0.1.0</version>
  <description>
    Learning-based off-road traversability costmaps: a semantic/geometric grid from a semantic point
    cloud, a CNN-LSTM traversability network run by an Eigen inference engine, and a costmap_2d layer.
  </description>
  <maintainer email="maintainers@trav-costmap.dev">trav_costmap maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>diagnostic_msgs</depend>

  <depend>eigen</depend>
  <depend>libpcl-all-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>dynamic_reconfigure</depend>
  <!-- The layer plugin builds where the ROS navigation stack is installed (not packaged by Debian). -->
  <depend>costmap_2d</depend>
  <depend>pluginlib</depend>
  <depend>tf2_msgs</depend>
  <depend>rosbag_storage</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_srvs</depend>
  <depend>bullet</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json-dev</depend>
  <!-- The segmentation node and nodelet (built where these are found). -->
  <depend>cv_bridge</depend>
  <depend>message_filters</depend>
  <depend>nodelet</depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>actionlib</test_depend>
  <test_depend>move_base_msgs</test_depend>
  <exec_depend>move_base</exec_depend>
  <exec_depend>global_planner</exec_depend>
  <exec_depend>dwa_local_planner</exec_depend>

  <export>
    <costmap_2d plugin="${prefix}/plugins.xml"/>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
