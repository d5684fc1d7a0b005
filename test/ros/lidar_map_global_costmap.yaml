# navigation_lidar_map.test: the global costmap of launch_docs/config/costmap_with_lidar_and_map.yaml
# in the simulator: a static map (a keep-out box the camera cannot see, published on /map by the
# test), an obstacle layer on the camera cloud in the role of a lidar, the traversability layer
# (maximum, the default) and inflation. Loaded over navigation.launch's global_costmap/.
# The test reads the master costmap from the costmap topic: send it whole every time.
always_send_full_costmap: true
plugins:
  - {name: static_map, type: "costmap_2d::StaticLayer"}
  - {name: lidar, type: "costmap_2d::ObstacleLayer"}
  - {name: traversability, type: "trav_costmap/TraversabilityLayer"}
  - {name: inflation, type: "costmap_2d::InflationLayer"}
static_map:
  map_topic: /map
  subscribe_to_updates: false
  track_unknown_space: false     # the map's free cells are free, not unknown
lidar:
  observation_sources: cloud
  cloud: {data_type: PointCloud2, topic: /camera/depth/points, marking: true, clearing: false,
          min_obstacle_height: 1.2, max_obstacle_height: 2.5, obstacle_range: 6.0}
  combination_method: 1
