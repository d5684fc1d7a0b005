<!-- sim.launch + move_base with the traversability layer in the local (rolling) and global costmaps,
     global_planner/GlobalPlanner (or navfn) and dwa_local_planner (or base_local_planner).
     The network runs once per cloud in traversability_node, and both layers consume its ~grid
     (trav_costmap/TraversabilityMap); per_layer_prediction:=true makes each layer run it instead.
       roslaunch trav_costmap navigation.launch               # then "2D Nav Goal" in rviz
       roslaunch trav_costmap navigation.launch rviz:=false scene:=hill seed:=2
     move_base, costmap_2d and the planners come from the ROS navigation stack, which Debian does not
     package (Ubuntu + ROS Noetic: ros-noetic-navigation). check_navigation_stack.py names whatever
     is missing and stops the launch. Parameters: launch_docs/config/*.yaml; guide:
     launch_docs/navigation.md. -->
<launch>
  <arg name="scene" default="forest"/>
  <arg name="seed" default="1"/>
  <arg name="override" default=""/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="camera_width" default="320"/>
  <arg name="camera_height" default="240"/>
  <arg name="camera_rate" default="10.0"/>
  <arg name="rviz" default="true"/>
  <arg name="method" default="network" doc="the layer's method: network (learned, shipped weights) or tns"/>
  <arg name="weights_path" default="" doc="network weights (empty: the shipped weights/costnet.safetensors)"/>
  <arg name="impassable_classes" default="" doc="YAML list of classes made lethal, e.g. [] (empty: traversability_node.yaml's)"/>
  <arg name="safety_net" default="true" doc="the geometric safety net after the method (false: the method's prediction as it is)"/>
  <arg name="sparse_patch_traversability" default=""
       doc="t of cells only mostly empty patches cover, -1 for the network's own prediction (empty: traversability_node.yaml's)"/>
  <arg name="cloud_topic" default="/camera/depth/points"/>
  <arg name="global_planner" default="global_planner/GlobalPlanner" doc="or navfn/NavfnROS"/>
  <arg name="local_planner" default="dwa_local_planner/DWAPlannerROS" doc="or base_local_planner/TrajectoryPlannerROS"/>
  <arg name="config" default="$(find trav_costmap)/launch_docs/config"/>
  <arg name="node_params" default="$(arg config)/traversability_node.yaml"
       doc="the pipeline's YAML for traversability_node (and each layer with per_layer_prediction)"/>
  <arg name="per_layer_prediction" default="false"
       doc="true: each of the two layers runs the network on every cloud (twice the CPU); false: traversability_node predicts once for both"/>
  <arg name="global_cruise_speed" default="-1"
       doc="with per_layer_prediction: the speed [m/s] the global costmap's layer predicts for (launch_docs/ros.md, 'The speed the costmap is predicted for'); negative: the odometry's"/>
  <arg name="prediction_threads" default="2" doc="inference threads of traversability_node (or of each layer with per_layer_prediction)"/>
  <arg name="start_traversability_node" default="true"
       doc="false: another node publishes /traversability_node/grid (trav_eval's oracle_grid_node); no effect with per_layer_prediction"/>
  <arg name="move_base_params" default=""
       doc="a YAML of move_base parameters loaded last into move_base's namespace, over launch_docs/config's (e.g. DWAPlannerROS: {sim_time: 3.0}); empty: none"/>
  <arg name="move_base_prefix" default="nice -n 5"
       doc="launch-prefix of move_base: by default a lower CPU priority than the simulator, so the simulated world keeps real time and the layers take the CPU that is left (empty: same priority)"/>

  <!-- Fails the launch (required) with a message naming each missing package or plugin. -->
  <node pkg="trav_costmap" type="check_navigation_stack.py" name="check_navigation_stack" output="screen"
        required="true" args="--global-planner $(arg global_planner) --local-planner $(arg local_planner) --wait"/>

  <include file="$(find trav_costmap)/launch_docs/launch/sim.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="override" value="$(arg override)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="camera_width" value="$(arg camera_width)"/>
    <arg name="camera_height" value="$(arg camera_height)"/>
    <arg name="camera_rate" value="$(arg camera_rate)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <node if="$(eval not per_layer_prediction and start_traversability_node)" pkg="trav_costmap" type="traversability_node" name="traversability_node"
        output="screen" launch-prefix="$(arg move_base_prefix)">
    <rosparam file="$(arg node_params)" command="load"/>
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
    <param name="odom_topic" value="/odom"/>
    <param name="method" value="$(arg method)"/>
    <param name="num_threads" value="$(arg prediction_threads)"/>
    <param if="$(eval weights_path != '')" name="weights_path" value="$(arg weights_path)"/>
    <rosparam if="$(eval impassable_classes != '')" param="impassable_classes" subst_value="true">$(arg impassable_classes)</rosparam>
    <param name="safety_net/enabled" value="$(arg safety_net)"/>
    <param if="$(eval sparse_patch_traversability != '')" name="sparse_patch_traversability" value="$(arg sparse_patch_traversability)"/>
  </node>

  <node pkg="move_base" type="move_base" name="move_base" output="screen" launch-prefix="$(arg move_base_prefix)">
    <rosparam file="$(arg config)/move_base.yaml" command="load"/>
    <param name="base_global_planner" value="$(arg global_planner)"/>
    <param name="base_local_planner" value="$(arg local_planner)"/>
    <rosparam file="$(arg config)/costmap_common.yaml" command="load" ns="local_costmap"/>
    <rosparam file="$(arg config)/local_costmap.yaml" command="load" ns="local_costmap"/>
    <rosparam file="$(arg config)/costmap_common.yaml" command="load" ns="global_costmap"/>
    <rosparam file="$(arg config)/global_costmap.yaml" command="load" ns="global_costmap"/>
    <!-- per_layer_prediction: each layer runs the pipeline itself, with the node's configuration
         (traversability_node.yaml, then the same overrides as the node), and no observation_sources,
         so that it predicts from cloud_topic. roslaunch allows no <group> inside a <node>: each
         parameter carries the condition itself. -->
    <rosparam if="$(arg per_layer_prediction)" file="$(arg node_params)" command="load"
              ns="local_costmap/traversability"/>
    <rosparam if="$(arg per_layer_prediction)" file="$(arg node_params)" command="load"
              ns="global_costmap/traversability"/>
    <param if="$(arg per_layer_prediction)" name="local_costmap/traversability/observation_sources" value=""/>
    <param if="$(arg per_layer_prediction)" name="global_costmap/traversability/observation_sources" value=""/>
    <param if="$(arg per_layer_prediction)" name="local_costmap/traversability/cloud_topic" value="$(arg cloud_topic)"/>
    <param if="$(arg per_layer_prediction)" name="global_costmap/traversability/cloud_topic" value="$(arg cloud_topic)"/>
    <param if="$(arg per_layer_prediction)" name="local_costmap/traversability/method" value="$(arg method)"/>
    <param if="$(arg per_layer_prediction)" name="global_costmap/traversability/method" value="$(arg method)"/>
    <param if="$(arg per_layer_prediction)" name="global_costmap/traversability/cruise_speed" value="$(arg global_cruise_speed)"/>
    <param if="$(arg per_layer_prediction)" name="local_costmap/traversability/num_threads" value="$(arg prediction_threads)"/>
    <param if="$(arg per_layer_prediction)" name="global_costmap/traversability/num_threads" value="$(arg prediction_threads)"/>
    <param if="$(eval per_layer_prediction and weights_path != '')" name="local_costmap/traversability/weights_path"
           value="$(arg weights_path)"/>
    <param if="$(eval per_layer_prediction and weights_path != '')" name="global_costmap/traversability/weights_path"
           value="$(arg weights_path)"/>
    <rosparam if="$(eval per_layer_prediction and impassable_classes != '')"
              param="local_costmap/traversability/impassable_classes" subst_value="true">$(arg impassable_classes)</rosparam>
    <rosparam if="$(eval per_layer_prediction and impassable_classes != '')"
              param="global_costmap/traversability/impassable_classes" subst_value="true">$(arg impassable_classes)</rosparam>
    <param if="$(arg per_layer_prediction)" name="local_costmap/traversability/safety_net/enabled" value="$(arg safety_net)"/>
    <param if="$(arg per_layer_prediction)" name="global_costmap/traversability/safety_net/enabled" value="$(arg safety_net)"/>
    <param if="$(eval per_layer_prediction and sparse_patch_traversability != '')"
           name="local_costmap/traversability/sparse_patch_traversability" value="$(arg sparse_patch_traversability)"/>
    <param if="$(eval per_layer_prediction and sparse_patch_traversability != '')"
           name="global_costmap/traversability/sparse_patch_traversability" value="$(arg sparse_patch_traversability)"/>
    <!-- Last, so that it overrides everything above (the move_base_params argument, which trav_eval sets). -->
    <rosparam if="$(eval move_base_params != '')" file="$(arg move_base_params)" command="load"/>
  </node>
</launch>
