# Command-line programs. Binaries land in <build>/bin in every build (also under catkin, where
# catkin would otherwise put them in devel/lib/trav_costmap), so scripts and docs have one path.
add_executable(trav_demo trav_demo.cpp)
target_link_libraries(trav_demo PRIVATE trav_costmap_core)

# trav_bench: one program, one bench_<part>.cpp per part (see bench/bench_registry.hpp).
add_executable(trav_bench
  bench/bench_main.cpp
  bench/bench_geometry.cpp
  bench/bench_inference.cpp)
target_link_libraries(trav_bench PRIVATE trav_costmap_core trav_costmap_nn)
# Default config of `trav_bench inference` (generated from the Python defaults by make_golden.py).
target_compile_definitions(trav_bench PRIVATE
  TRAV_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/test/data/costnet_default_config.json")

add_executable(trav_infer trav_infer.cpp)
target_link_libraries(trav_infer PRIVATE trav_costmap_nn)

set(TRAV_TOOLS trav_demo trav_bench trav_infer)
foreach(tool ${TRAV_TOOLS})
  target_compile_options(${tool} PRIVATE ${TRAV_WARNINGS})
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
install(TARGETS ${TRAV_TOOLS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
