# global_costmap/ of move_base: a fixed 80 m × 80 m map in the odom frame (no localisation needed in
# simulation); the layer keeps what it has observed.
global_frame: odom
rolling_window: false
width: 80.0
height: 80.0
origin_x: -40.0
origin_y: -40.0
resolution: 0.1
update_frequency: 2.0
publish_frequency: 1.0
