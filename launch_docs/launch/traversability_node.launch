<!-- The standalone traversability node: semantic cloud + odometry in, OccupancyGrid out.
     roslaunch trav_costmap traversability_node.launch cloud_topic:=/camera/points rviz:=true
     With segmentation:=true the semantic cloud comes from the camera's RGB-D images through the
     segmentation node (Fast-SCNN; segmentation.launch), published on cloud_topic. -->
<launch>
  <arg name="cloud_topic" default="/camera/points"/>
  <arg name="odom_topic" default="/odom"/>
  <arg name="method" default="network" doc="network (learned CostNet, shipped weights) or tns (non-learned baseline)"/>
  <arg name="params" default="$(find trav_costmap)/launch_docs/config/traversability_node.yaml"/>
  <arg name="rviz" default="false"/>
  <arg name="segmentation" default="false" doc="run segmentation.launch: RGB-D images -> semantic cloud on cloud_topic"/>

  <include if="$(arg segmentation)" file="$(find trav_costmap)/launch_docs/launch/segmentation.launch">
    <arg name="cloud_topic" value="$(arg cloud_topic)"/>
  </include>

  <node pkg="trav_costmap" type="traversability_node" name="traversability_node" output="screen">
    <rosparam file="$(arg params)" command="load"/>
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
    <param name="odom_topic" value="$(arg odom_topic)"/>
    <param name="method" value="$(arg method)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find trav_costmap)/launch_docs/config/traversability.rviz"/>
</launch>
