# One frame's predicted traversability, as traversability_node publishes it on ~grid and the
# trav_costmap/TraversabilityLayer consumes it (observation source data_type: TraversabilityMap).
# Lossless: the float traversability is kept, so a consumer can apply its own lethal threshold.
std_msgs/Header header          # stamp of the cloud it was predicted from; frame_id: the odom frame
nav_msgs/MapMetaData info       # resolution [m/cell], width, height [cells]; origin: pose of the outer
                                # corner of cell (0, 0) in header.frame_id (turned by the robot's heading)
uint8 UNKNOWN=0
uint8 TRAVERSABLE=1
uint8 LETHAL=2
uint8[] state                   # per cell, row-major (x fastest): UNKNOWN, TRAVERSABLE or LETHAL
float32[] traversability        # per cell t in [0, 1] (1 = easy); NaN where UNKNOWN, 0 where LETHAL
float32 linear_velocity         # [m/s] the speed v the prediction was conditioned on
float32 angular_velocity        # [rad/s] the yaw rate
string method                   # the costmap method that predicted it (network, tns, ...)
