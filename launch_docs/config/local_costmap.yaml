# local_costmap/ of move_base: a rolling window around the robot in the odom frame.
global_frame: odom
rolling_window: true
width: 10.0
height: 10.0
resolution: 0.1
update_frequency: 5.0
publish_frequency: 2.0
