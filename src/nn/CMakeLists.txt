# trav_costmap::nn — the Eigen inference engine: safetensors reader, layers, CostNet, FastScnn (ROS-free).
find_package(Threads REQUIRED)
trav_add_part(nn
  safetensors.cpp
  layers.cpp
  layer_chain.cpp
  thread_pool.cpp
  cost_net.cpp
  image_layers.cpp
  fast_scnn.cpp)
target_link_libraries(trav_costmap_nn PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
# Eigen's GEMM packs its operands in a buffer on the stack when it is below this size and on the heap
# otherwise; with the largest layer (512 x 512) the default 128 KiB limit would mean a malloc per
# GEMM. 4 MiB keeps the hot path allocation-free (thread stacks are 8 MiB). Private to this library.
target_compile_definitions(trav_costmap_nn PRIVATE EIGEN_STACK_ALLOCATION_LIMIT=4194304)
if(TRAV_COSTMAP_NATIVE)
  # GCC 12 reports false "maybe uninitialized" warnings inside its own AVX-512 intrinsics headers.
  target_compile_options(trav_costmap_nn PRIVATE -Wno-maybe-uninitialized)
endif()

# Random weights files for tests and tools (testing/random_weights.hpp): not part of the engine, not
# installed; the engine's loaders only load.
add_library(trav_costmap_nn_testing STATIC testing/random_weights.cpp)
target_include_directories(trav_costmap_nn_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(trav_costmap_nn_testing PRIVATE ${TRAV_WARNINGS})
set_target_properties(trav_costmap_nn_testing PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(trav_costmap_nn_testing PUBLIC trav_costmap_nn)
