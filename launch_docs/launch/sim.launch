<!-- The simulator on the ROS graph (a Gazebo stand-in) with the robot model and rviz.
       roslaunch trav_costmap sim.launch                      # forest, seed 1, rviz
       roslaunch trav_costmap sim.launch scene:=hill seed:=3 rviz:=false
       roslaunch trav_costmap sim.launch traversability:=true # + traversability_node on the camera cloud
     Every other node runs on the simulation clock (/use_sim_time). Topics, parameters and the event
     format: launch_docs/navigation.md. navigation.launch includes this file and adds move_base. -->
<launch>
  <arg name="scene" default="forest" doc="scene preset: forest or hill"/>
  <arg name="seed" default="1" doc="scene seed"/>
  <arg name="override" default="" doc="YAML override file applied over the preset (launch_docs/simulator.md)"/>
  <arg name="urdf" default="$(find trav_costmap)/urdf/husky_like.urdf" doc="robot URDF (simulated and shown)"/>
  <arg name="real_time_factor" default="1.0" doc="simulated seconds per wall second; 0: as fast as possible"/>
  <arg name="camera_width" default="320" doc="[px]"/>
  <arg name="camera_height" default="240" doc="[px]"/>
  <arg name="camera_rate" default="10.0" doc="[Hz]"/>
  <arg name="cmd_timeout" default="0.5" doc="[s] stop when no cmd_vel arrives for this long"/>
  <arg name="rviz" default="true" doc="false: headless"/>
  <arg name="rviz_config" default="$(find trav_costmap)/launch_docs/config/navigation.rviz"/>
  <arg name="traversability" default="false" doc="also run traversability_node on the camera cloud"/>
  <arg name="method" default="network" doc="traversability_node's method: network or tns"/>

  <param name="use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg urdf)"/>

  <node pkg="trav_costmap" type="trav_sim_node" name="trav_sim_node" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="override" value="$(arg override)"/>
    <param name="urdf" value="$(arg urdf)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="camera_width" value="$(arg camera_width)"/>
    <param name="camera_height" value="$(arg camera_height)"/>
    <param name="camera_rate" value="$(arg camera_rate)"/>
    <param name="cmd_timeout" value="$(arg cmd_timeout)"/>
  </node>

  <!-- Wheels (from trav_sim_node's joint_states) and the fixed sensor mounts, for rviz's RobotModel. -->
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <include if="$(arg traversability)" file="$(find trav_costmap)/launch_docs/launch/traversability_node.launch">
    <arg name="cloud_topic" value="/camera/depth/points"/>
    <arg name="method" value="$(arg method)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
