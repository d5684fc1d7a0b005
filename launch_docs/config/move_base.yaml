# move_base for the Husky-like robot in trav_costmap's simulator (navigation.launch). The costmaps are
# costmap_common.yaml + local_costmap.yaml / global_costmap.yaml. Units in brackets.
controller_frequency: 5.0        # [Hz] local planner rate
planner_frequency: 1.0           # [Hz] re-plan while driving: the global costmap grows as the camera sees
planner_patience: 5.0            # [s] without a valid plan before recovery
controller_patience: 10.0        # [s] without valid velocity commands before recovery
oscillation_timeout: 20.0        # [s]
oscillation_distance: 0.3        # [m]
shutdown_costmaps: false
clearing_rotation_allowed: true  # the in-place rotation recovery also looks around with the camera
recovery_behaviors:
  - {name: conservative_reset, type: clear_costmap_recovery/ClearCostmapRecovery}
  - {name: rotate_recovery, type: rotate_recovery/RotateRecovery}
conservative_reset:
  reset_distance: 3.0            # [m] cells farther than this are cleared
  layer_names: [traversability]

# global_planner/GlobalPlanner (the default; navigation.launch global_planner:=navfn/NavfnROS for navfn)
GlobalPlanner:
  allow_unknown: true            # unseen cells are NO_INFORMATION: plan through them, the camera will look
  use_dijkstra: true
  use_grid_path: false
  default_tolerance: 0.3         # [m]
  cost_factor: 0.55              # weight of the traversability cost against path length
  neutral_cost: 66
  lethal_cost: 253
NavfnROS:
  allow_unknown: true
  default_tolerance: 0.3         # [m]

# dwa_local_planner/DWAPlannerROS: the Husky's limits (1.0 m/s, 2.0 rad/s, 3 m/s²) with a margin
DWAPlannerROS:
  max_vel_x: 0.8                 # [m/s]
  min_vel_x: -0.2                # [m/s] a little reverse to get out of tight spots
  max_vel_y: 0.0                 # skid steer
  min_vel_y: 0.0
  max_vel_trans: 0.8             # [m/s]
  min_vel_trans: 0.05            # [m/s]
  max_vel_theta: 1.5             # [rad/s]
  min_vel_theta: 0.3             # [rad/s] slowest in-place turn that overcomes skid friction
  acc_lim_x: 2.5                 # [m/s²]
  acc_lim_y: 0.0
  acc_lim_theta: 3.0             # [rad/s²]
  acc_lim_trans: 2.5             # [m/s²]
  xy_goal_tolerance: 0.4         # [m]
  yaw_goal_tolerance: 3.2        # [rad] any heading at the goal
  latch_xy_goal_tolerance: true
  sim_time: 2.0                  # [s] forward simulation of each trajectory
  vx_samples: 8
  vth_samples: 16
  path_distance_bias: 32.0
  goal_distance_bias: 20.0
  occdist_scale: 0.05            # weight of the traversability cost along a trajectory
  forward_point_distance: 0.4    # [m]
  oscillation_reset_dist: 0.1    # [m]
  prune_plan: true
# base_local_planner/TrajectoryPlannerROS (local_planner:=base_local_planner/TrajectoryPlannerROS)
TrajectoryPlannerROS:
  max_vel_x: 0.8
  min_vel_x: 0.1
  max_vel_theta: 1.5
  min_in_place_vel_theta: 0.4
  acc_lim_x: 2.5
  acc_lim_theta: 3.0
  holonomic_robot: false
  xy_goal_tolerance: 0.4
  yaw_goal_tolerance: 3.2
  sim_time: 2.0
  meter_scoring: true
  pdist_scale: 0.8
  gdist_scale: 0.6
  occdist_scale: 0.05
