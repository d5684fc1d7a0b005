# local_costmap/ of move_base: a rolling window around the robot in the odom frame.
global_frame: odom
rolling_window: true
width: 10.0
height: 10.0
resolution: 0.1
update_frequency: 5.0
publish_frequency: 2.0
# Cells the camera has not seen count as free here: the camera's view starts about 0.9 m ahead of
# base_link, so the cells under and beside the robot are never observed, and the local planners
# (dwa, base_local_planner) reject every trajectory whose footprint touches NO_INFORMATION. The
# global costmap keeps unknown space (its planner plans through it with allow_unknown).
track_unknown_space: false
