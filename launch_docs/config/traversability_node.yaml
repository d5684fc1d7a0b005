# Parameters of traversability_node, and (under the layer's name) of trav_costmap/TraversabilityLayer.
# Units in brackets; every value shown is the default.
robot_frame: base_link          # robot frame of the cloud's prediction (REP-105)
odom_frame: odom                # gravity-aligned frame (z up) used to level the robot frame
transform_tolerance: 0.2        # [s] how long to wait for tf
map_size: 10.0                  # [m] edge of the square local window, centred on the robot
resolution: 0.1                 # [m] cell edge of the local window
max_height: 2.0                 # [m] points higher above base_link are ignored (no contact)
normal_window: 0.5              # [m] edge of the square used for each cell's normal (slope)
overhang_height: 0.6            # [m] points this far above the ground, apart from what stands on it, are overhangs (0: none)
ground_reach: 0.5               # [m] cells this far along x and y give a cell its ground
ground_slope_deg: 45.0          # [deg] the ground's cone: terrain up to this steep is ground
stack_max_gap: 0.4              # [m] the widest vertical gap inside a cell's stack of points
patch_size: 1.0                 # [m] network patch edge (a whole number of cells)
patch_stride: 0.2               # [m] distance between patch centres (a whole number of cells)
impassable_classes: [rock, bush, trunk, fallen_trunk]   # cells whose class is one of these are lethal
lethal_threshold: 0.0           # traversability below this is lethal; 0 disables
expected_update_rate: 1.0       # [s] a cloud older than this makes the layer not current; 0 disables
cruise_speed: -1.0              # [m/s] >= 0: predict for (cruise_speed, 0) instead of the odometry's v, w (a global costmap); negative: the odometry's
max_points: 3000000             # larger clouds are decimated, with a warning
num_threads: 2                  # network inference threads
use_lstm: true                  # network: the sequence path (false: the last step only)
sparse_patch_traversability: 0.0  # network: t of cells only mostly empty patches cover (-1: the network's own prediction)
# weights_path: <package>/weights/costnet.safetensors   # network weights (default: the shipped ones)
# label_map: <package>/config/label_maps/rellis3d.yaml  # cloud label ids -> class table (default: none, ids are classes)
accumulate: none                # octomap: integrate clouds over time in a semantic OctoMap (rays clear free space)
octomap:                        # only with accumulate: octomap
  resolution: 0.1               # [m] leaf edge
  max_range: 30.0               # [m] rays are cut here (the end point is not inserted)
tns:                            # the non-learned baseline
  critical_slope: 30.0          # [deg] steepest slope the robot climbs
  critical_step: 0.15           # [m] highest step it climbs
  critical_flatness: 0.10       # [m] roughest cell it crosses
safety_net:                     # steps beyond the robot's reach are lethal whatever their class
  enabled: true                 # false: the method's prediction as it is
  max_step: 0.13                # [m] the smaller of wheel radius and ground clearance (Husky-like: 0.13)
  pushable_classes: [high_grass]  # vegetation the robot pushes through: not judged by its height
  min_points: 3                 # cells with fewer points are not judged
  reach: 0.1                    # [m] cells compared up to this far (0.1: the 8 neighbours)
  slope_allowance_deg: 0.0      # [deg] the rise of this slope between two cells is no step
  cell_height_difference: false # also judge the spread of a cell's own points (noisy at range)
  top_reach: 1.0               # [m] follow an obstacle's top this far from its step's foot (0: steps only)
  top_slope_deg: 15.0           # [deg] the rise of this slope from the foot is not the top
  top_min_points: 1             # the top's cells need this many points
  column_height: 0.6            # [m] a stack of points from the ground this high is lethal (0: off)
  column_base: 0.3              # [m] the stack's lowest point at most this far above the ground
  column_min_points: 2          # the column rule's cells need this many points
