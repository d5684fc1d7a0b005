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
  cloud_topic: /camera/points
  odom_topic: /odom
  method: network                # the learned CostNet with the shipped weights; tns: the baseline
  combination_method: overwrite  # or max
  decay_time: 0.0                # [s] forget unobserved cells after this long; 0 never
  expected_update_rate: 1.0      # [s]
inflation:
  inflation_radius: 0.6          # [m]
  cost_scaling_factor: 5.0
