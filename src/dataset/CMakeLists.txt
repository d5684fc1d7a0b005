# trav_costmap::dataset — training samples from drives: global map, patches, IMU labels (ROS-free).
trav_add_part(dataset dataset_builder.cpp dataset_io.cpp semantics.cpp summary.cpp)
target_link_libraries(trav_costmap_dataset PUBLIC trav_costmap_costmap PRIVATE nlohmann_json::nlohmann_json)
