<!-- One ROS graph of trav_eval's move_base navigator (launch_docs/evaluation.md): navigation.launch
     headless (trav_sim_node, traversability_node with the method under test, move_base with the
     traversability layer in both costmaps), the camera at the internal navigator's 5 Hz; with
     segmenter_weights also segmentation_node, whose cloud (labels from Fast-SCNN on the RGB image)
     the traversability node then reads instead of the simulator's (ours_seg); with method:=oracle
     oracle_grid_node instead of traversability_node, publishing the oracle's costmap of the whole
     world on the topic the layers read (/traversability_node/grid). trav_eval
     starts it once per scene, seed and method, on a ROS master port of its own, and runs
     tools/trav_eval_move_base.py against it, which places the robot at each trial's start.
       roslaunch -p 11411 trav_costmap eval_move_base.launch scene:=forest seed:=104 method:=tns
     The scene's own start pose stays the launch's: the world keeps its objects clear of it, as the
     internal navigator's world (sim::World::generate of the preset) does. -->
<launch>
  <arg name="scene" default="forest"/>
  <arg name="seed" default="104"/>
  <arg name="method" default="network" doc="network, tns or oracle (the ground truth's costmap)"/>
  <arg name="weights_path" default="" doc="network weights (empty: the shipped costnet.safetensors)"/>
  <arg name="node_params" default="$(find trav_costmap)/launch_docs/config/traversability_node.yaml"
       doc="the pipeline's YAML (trav_eval --config)"/>
  <arg name="impassable_classes" default="" doc="YAML list of lethal classes, [] for none (empty: the default)"/>
  <arg name="safety_net" default="true"/>
  <arg name="sparse_patch_traversability" default="" doc="-1: the network's own prediction (empty: the default)"/>
  <arg name="move_base_params" default="" doc="move_base parameters over the shipped ones (trav_eval --move-base-params)"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="camera_rate" default="5.0" doc="[Hz] the internal navigator's costmap rate"/>
  <arg name="prediction_threads" default="1"/>
  <arg name="segmenter_weights" default=""
       doc="Fast-SCNN weights: the layer then sees segmentation_node's cloud (ours_seg), labelled from the RGB image instead of the simulator's labels (empty: the simulator's cloud)"/>
  <arg name="segmented_cloud" value="/camera/segmented/points"/>

  <include if="$(eval segmenter_weights != '')" file="$(find trav_costmap)/launch_docs/launch/segmentation.launch">
    <arg name="rgb_topic" value="/camera/color/image_raw"/>
    <arg name="depth_topic" value="/camera/depth/image_raw"/>
    <arg name="info_topic" value="/camera/color/camera_info"/>
    <arg name="cloud_topic" value="$(arg segmented_cloud)"/>
    <arg name="weights" value="$(arg segmenter_weights)"/>
    <arg name="threads" value="$(arg prediction_threads)"/>
  </include>

  <node if="$(eval method == 'oracle')" pkg="trav_costmap" type="oracle_grid_node" name="oracle_grid" output="screen">
    <param name="scene" value="$(arg scene)"/>
    <param name="seed" value="$(arg seed)"/>
    <remap from="~grid" to="/traversability_node/grid"/>
  </node>

  <include file="$(find trav_costmap)/launch_docs/launch/navigation.launch">
    <arg name="start_traversability_node" value="$(eval method != 'oracle')"/>
    <arg if="$(eval segmenter_weights != '')" name="cloud_topic" value="$(arg segmented_cloud)"/>
    <arg name="rviz" value="false"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="method" value="$(arg method)"/>
    <arg name="weights_path" value="$(arg weights_path)"/>
    <arg name="node_params" value="$(arg node_params)"/>
    <arg name="impassable_classes" value="$(arg impassable_classes)"/>
    <arg name="safety_net" value="$(arg safety_net)"/>
    <arg name="sparse_patch_traversability" value="$(arg sparse_patch_traversability)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="move_base_params" value="$(arg move_base_params)"/>
    <arg name="camera_rate" value="$(arg camera_rate)"/>
    <arg name="prediction_threads" value="$(arg prediction_threads)"/>
  </include>
</launch>
