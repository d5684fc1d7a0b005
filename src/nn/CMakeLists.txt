# trav_costmap::nn — the Eigen inference engine: safetensors reader, layers, CostNet (ROS-free).
find_package(Threads REQUIRED)
add_library(trav_costmap_nn
  safetensors.cpp
  layers.cpp
  thread_pool.cpp
  cost_net.cpp)
add_library(trav_costmap::nn ALIAS trav_costmap_nn)
set_target_properties(trav_costmap_nn PROPERTIES EXPORT_NAME nn)
target_include_directories(trav_costmap_nn PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trav_costmap_nn PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(trav_costmap_nn PRIVATE ${TRAV_WARNINGS})
# Eigen's GEMM packs its operands in a buffer on the stack when it is below this size and on the heap
# otherwise; with the largest layer (512 x 512) the default 128 KiB limit would mean a malloc per
# GEMM. 4 MiB keeps the hot path allocation-free (thread stacks are 8 MiB). Private to this library.
target_compile_definitions(trav_costmap_nn PRIVATE EIGEN_STACK_ALLOCATION_LIMIT=4194304)

install(TARGETS trav_costmap_nn EXPORT trav_costmapTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TRAV_COSTMAP_NATIVE)
  # GCC 12 reports false "maybe uninitialized" warnings inside its own AVX-512 intrinsics headers.
  target_compile_options(trav_costmap_nn PRIVATE -Wno-maybe-uninitialized)
  # Consumers of an installed native build must agree on Eigen's vector width (object layout).
  target_compile_options(trav_costmap_nn INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()
