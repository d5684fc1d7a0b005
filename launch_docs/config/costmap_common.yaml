# Example move_base costmap configuration with the traversability layer, for a Husky-like robot.
# Load it into both local_costmap/ and global_costmap/ (see launch_docs/ros.md).
footprint: [[0.5, 0.33], [0.5, -0.33], [-0.5, -0.33], [-0.5, 0.33]]
robot_base_frame: base_link
transform_tolerance: 0.5
track_unknown_space: true
plugins:
  - {name: traversability, type: "trav_costmap/TraversabilityLayer"}
  - {name: inflation, type: "costmap_2d::InflationLayer"}
traversability:
  enabled: true
  # One prediction for both costmaps: traversability_node publishes its ~grid, the layers place it.
  # (A layer can also run the network itself: a source with data_type PointCloud2, or no
  # observation_sources and cloud_topic; navigation.launch per_layer_prediction:=true.)
  observation_sources: traversability_node
  traversability_node:
    topic: /traversability_node/grid
    data_type: TraversabilityMap
    expected_update_rate: 1.0    # [s] of receipt time; without a usable frame for longer: not current
  cloud_topic: /camera/points    # only for PointCloud2 sources and per-layer prediction
  odom_topic: /odom
  method: network                # per-layer prediction: the learned CostNet; tns: the baseline
  combination_method: 1          # 0 overwrite, 1 maximum (costmap_2d's default), 99 nothing
  footprint_clearing_enabled: true  # unknown or lethal cells under the robot become free
  decay_time: 0.0                # [s] forget unobserved cells after this long; 0 never
inflation:
  inflation_radius: 0.6          # [m]
  cost_scaling_factor: 5.0
