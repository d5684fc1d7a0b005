# trav_costmap::eval — the paper's experiments in the simulator (ROS-free): costmap metrics against
# ground truth, world-frame fusion, a grid planner, navigation trials, the figures, trav_eval's
# experiments (evaluation.cpp) and its results folder (report.cpp).
trav_add_part(eval
  metrics.cpp
  fused_costmap.cpp
  obstacle_causes.cpp
  footprint_guard.cpp
  clearance.cpp
  experiments.cpp
  oracle.cpp
  oracle_grid.cpp
  move_base_trials.cpp
  move_base_navigator.cpp
  report.cpp
  evaluation.cpp
  figures.cpp)
target_link_libraries(trav_costmap_eval PUBLIC trav_costmap_costmap trav_costmap_sim
  PRIVATE trav_costmap_seg nlohmann_json::nlohmann_json)
