<!-- The standalone traversability node: semantic cloud + odometry in, OccupancyGrid out.
     roslaunch trav_costmap traversability_node.launch cloud_topic:=/camera/points rviz:=true -->
<launch>
  <arg name="cloud_topic" default="/camera/points"/>
  <arg name="odom_topic" default="/odom"/>
  <arg name="method" default="network" doc="network (learned CostNet, shipped weights) or tns (non-learned baseline)"/>
  <arg name="params" default="$(find trav_costmap)/launch_docs/config/traversability_node.yaml"/>
  <arg name="rviz" default="false"/>

  <node pkg="trav_costmap" type="traversability_node" name="traversability_node" output="screen">
    <rosparam file="$(arg params)" command="load"/>
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
    <param name="odom_topic" value="$(arg odom_topic)"/>
    <param name="method" value="$(arg method)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find trav_costmap)/launch_docs/config/traversability.rviz"/>
</launch>
