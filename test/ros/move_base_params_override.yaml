# test_launch_params.py: move_base parameters given over the shipped ones (navigation.launch's
# move_base_params, trav_eval --move-base-params). Each must win over launch_docs/config's value.
DWAPlannerROS:
  sim_time: 3.5
GlobalPlanner:
  cost_factor: 0.8
local_costmap:
  width: 12.0
