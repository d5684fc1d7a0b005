# Example: a robot with a static map, a lidar and a semantic camera. Load into global_costmap/ (and,
# without the static layer and with rolling_window: true, into local_costmap/). Layers combine in
# the order listed; each writes over the master costmap as its combination_method says.
global_frame: map
robot_base_frame: base_link
transform_tolerance: 0.5
track_unknown_space: true
footprint: [[0.5, 0.33], [0.5, -0.33], [-0.5, -0.33], [-0.5, 0.33]]
plugins:
  - {name: static_map, type: "costmap_2d::StaticLayer"}
  - {name: lidar, type: "costmap_2d::ObstacleLayer"}
  - {name: traversability, type: "trav_costmap/TraversabilityLayer"}
  - {name: inflation, type: "costmap_2d::InflationLayer"}
static_map:
  map_topic: /map
  subscribe_to_updates: true
lidar:
  observation_sources: scan
  scan: {sensor_frame: lidar, data_type: LaserScan, topic: /scan, marking: true, clearing: true}
  combination_method: 1
traversability:
  # Maximum (1): a cell keeps the higher of the lidar's, the map's and the traversability's costs,
  # so a wall in the map or an obstacle the lidar sees is never erased by a smooth-looking cell.
  # Overwrite (0) would let every observed cell replace them; 99 writes nothing (e.g. to compare).
  combination_method: 1
  observation_sources: traversability_node
  traversability_node: {topic: /traversability_node/grid, data_type: TraversabilityMap, expected_update_rate: 1.0}
  footprint_clearing_enabled: true
inflation:
  inflation_radius: 0.6
  cost_scaling_factor: 5.0
