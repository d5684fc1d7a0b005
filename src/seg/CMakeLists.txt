# trav_costmap::seg — camera segmentation (Fast-SCNN on cv::Mat) and RGB-D + labels -> semantic
# cloud (ROS-free; the segmentation node in src/ros wraps it).
trav_add_part(seg segmenter.cpp semantic_cloud.cpp obstacle_spread.cpp frame_segmenter.cpp)
target_link_libraries(trav_costmap_seg PUBLIC trav_costmap_nn trav_costmap_core)
