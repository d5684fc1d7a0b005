# Command-line programs. Binaries land in <build>/bin in every build (also under catkin, where
# catkin would otherwise put them in devel/lib/trav_costmap), so scripts and docs have one path.
add_executable(trav_demo trav_demo.cpp)
target_link_libraries(trav_demo PRIVATE trav_costmap_core trav_costmap_sim)

# trav_bench: one program, one bench_<part>.cpp per part (see bench/bench_registry.hpp).
add_executable(trav_bench
  bench/bench_main.cpp
  bench/bench_geometry.cpp)
target_link_libraries(trav_bench PRIVATE trav_costmap_core)

set(TRAV_TOOLS trav_demo trav_bench)
# trav_sim writes rosbags, so it needs the ROS message libraries (not a running ROS).
if(TRAV_HAVE_ROS)
  add_executable(trav_sim trav_sim.cpp)
  target_link_libraries(trav_sim PRIVATE trav_costmap_sim_bag)
  list(APPEND TRAV_TOOLS trav_sim)
endif()
foreach(tool ${TRAV_TOOLS})
  target_compile_options(${tool} PRIVATE ${TRAV_WARNINGS})
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
install(TARGETS ${TRAV_TOOLS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
