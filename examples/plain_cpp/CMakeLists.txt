# The plain C++ use of trav_costmap (no ROS): find the installed package, load the weights, feed a
# cloud and a velocity, read the traversability grid. Built and run by the test suite
# (test/install/run_consumer.cmake) against an installed copy.
cmake_minimum_required(VERSION 3.16)
project(trav_costmap_plain_cpp LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(trav_costmap 0.1 REQUIRED)
add_executable(predict_costmap predict_costmap.cpp)
target_link_libraries(predict_costmap PRIVATE trav_costmap::costmap)
