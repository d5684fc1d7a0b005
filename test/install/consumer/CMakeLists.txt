# A downstream project that uses only the core: it must configure on a machine without the
# simulator's packages (run_consumer.cmake disables yaml-cpp and urdfdom for it), and it gets only
# the parts it asked for.
cmake_minimum_required(VERSION 3.16)
project(trav_costmap_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(trav_costmap 0.1 REQUIRED COMPONENTS core)
foreach(part nn costmap seg sim dataset eval)
  if(TARGET trav_costmap::${part})
    message(FATAL_ERROR "find_package(trav_costmap COMPONENTS core) imported trav_costmap::${part} too")
  endif()
endforeach()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE trav_costmap::core)
