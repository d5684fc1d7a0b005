<!-- The segmentation node: RGB-D camera -> Fast-SCNN -> semantic cloud for the traversability layer
     or node. Standalone process by default; nodelet:=true loads it into a nodelet manager (given with
     manager:=..., or its own one), e.g. beside a camera driver's nodelets.
     roslaunch trav_costmap segmentation.launch cloud_topic:=/camera/points -->
<launch>
  <arg name="rgb_topic" default="/camera/color/image_raw"/>
  <arg name="depth_topic" default="/camera/depth/image_raw" doc="registered to the colour image (32FC1 [m] or 16UC1 [mm])"/>
  <arg name="info_topic" default="/camera/color/camera_info"/>
  <arg name="cloud_topic" default="/camera/points" doc="the semantic cloud (x, y, z, rgb, label; camera optical frame)"/>
  <arg name="weights" default="$(find trav_costmap)/weights/fastscnn.safetensors"/>
  <arg name="threads" default="2"/>
  <arg name="stride" default="1" doc="every stride-th pixel in x and y goes into the cloud"/>
  <arg name="obstacle_spread" default="true" doc="relabel the rims of obstacles by the depth image (launch_docs/segmentation.md)"/>
  <arg name="nodelet" default="false"/>
  <arg name="manager" default="segmentation_manager" doc="nodelet manager to load into (nodelet:=true)"/>
  <arg name="start_manager" default="true" doc="nodelet:=true: start the manager here"/>

  <group unless="$(arg nodelet)">
    <node pkg="trav_costmap" type="segmentation_node" name="segmentation_node" output="screen">
      <param name="weights" value="$(arg weights)"/>
      <param name="threads" value="$(arg threads)"/>
      <param name="stride" value="$(arg stride)"/>
      <param name="obstacle_spread/enabled" value="$(arg obstacle_spread)"/>
      <param name="rgb_topic" value="$(arg rgb_topic)"/>
      <param name="depth_topic" value="$(arg depth_topic)"/>
      <param name="info_topic" value="$(arg info_topic)"/>
      <remap from="~cloud" to="$(arg cloud_topic)"/>
    </node>
  </group>
  <group if="$(arg nodelet)">
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="segmentation_node" output="screen"
          args="load trav_costmap/SegmentationNodelet $(arg manager)">
      <param name="weights" value="$(arg weights)"/>
      <param name="threads" value="$(arg threads)"/>
      <param name="stride" value="$(arg stride)"/>
      <param name="obstacle_spread/enabled" value="$(arg obstacle_spread)"/>
      <param name="rgb_topic" value="$(arg rgb_topic)"/>
      <param name="depth_topic" value="$(arg depth_topic)"/>
      <param name="info_topic" value="$(arg info_topic)"/>
      <remap from="~cloud" to="$(arg cloud_topic)"/>
    </node>
  </group>
</launch>
