# The gtest suite, plus checks of the Python mirror of the class table, the programs' --help and the
# installed CMake package. Run with ctest (scripts/test.sh does).
find_package(GTest REQUIRED)
include(GoogleTest)

# Fixtures are found through a path fixed at configure time, never the working directory.
set(TRAV_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

function(trav_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE trav_costmap_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE TRAV_TEST_DATA_DIR="${TRAV_TEST_DATA_DIR}")
  target_compile_options(${name} PRIVATE ${TRAV_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

trav_add_gtest(test_core
  core/test_semantic_classes.cpp
  core/test_local_grid.cpp
  core/test_grid_features.cpp
  core/test_global_map.cpp
  core/test_synthetic_scene.cpp)

trav_add_gtest(test_sim sim/test_sim.cpp sim/test_bullet_terrain.cpp)
find_package(Bullet REQUIRED)
target_include_directories(test_sim SYSTEM PRIVATE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_link_libraries(test_sim PRIVATE trav_costmap_sim BulletDynamics BulletCollision LinearMath)

if(TRAV_HAVE_ROS)
  trav_add_gtest(test_ros_conversion ros/test_cloud_conversion.cpp)
  target_link_libraries(test_ros_conversion PRIVATE trav_costmap_ros)
  trav_add_gtest(test_sim_bag ros/test_sim_bag.cpp)
  target_link_libraries(test_sim_bag PRIVATE trav_costmap_sim_bag)
endif()

# The Python mirror of the semantic class table must match the C++ header.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME python_semantic_table
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_semantic_table.py
            ${PROJECT_SOURCE_DIR})
endif()

# Every program answers --help with its usage and exit code 0.
foreach(tool trav_demo trav_bench)
  add_test(NAME ${tool}_help COMMAND ${tool} --help)
  set_tests_properties(${tool}_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: ${tool}")
endforeach()
add_test(NAME trav_demo_bad_option COMMAND trav_demo --resolution -1)
set_tests_properties(trav_demo_bad_option PROPERTIES WILL_FAIL TRUE)
add_test(NAME trav_demo_runs COMMAND trav_demo --points 20000 --out ${CMAKE_CURRENT_BINARY_DIR}/demo_out)
set_tests_properties(trav_demo_runs PROPERTIES PASS_REGULAR_EXPRESSION "picture: .*grid_features.png")
add_test(NAME trav_demo_synthetic COMMAND trav_demo --source synthetic --points 20000
  --out ${CMAKE_CURRENT_BINARY_DIR}/demo_out_synthetic)
set_tests_properties(trav_demo_synthetic PROPERTIES PASS_REGULAR_EXPRESSION "picture: .*grid_features.png")
add_test(NAME trav_demo_sim COMMAND trav_demo --drive 2 --out ${CMAKE_CURRENT_BINARY_DIR}/demo_out_sim)
set_tests_properties(trav_demo_sim PROPERTIES PASS_REGULAR_EXPRESSION "picture: .*camera.png")
if(TRAV_HAVE_ROS)
  add_test(NAME trav_sim_help COMMAND trav_sim --help)
  set_tests_properties(trav_sim_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: trav_sim")
  add_test(NAME trav_sim_bad_preset COMMAND trav_sim --scene desert --out ${CMAKE_CURRENT_BINARY_DIR}/bad.bag)
  set_tests_properties(trav_sim_bad_preset PROPERTIES PASS_REGULAR_EXPRESSION "unknown scene preset 'desert'")
  add_test(NAME trav_sim_records COMMAND trav_sim --scene hill --route climb --duration 2 --width 80 --height 60
    --out ${CMAKE_CURRENT_BINARY_DIR}/trav_sim_test.bag)
  set_tests_properties(trav_sim_records PROPERTIES PASS_REGULAR_EXPRESSION "2.0 s simulated")
  # The benchmark path (short here; the real numbers come from a 20 s run, see simulator.md).
  add_test(NAME trav_sim_benchmark COMMAND trav_sim --benchmark --bench-seconds 0.5)
  set_tests_properties(trav_sim_benchmark PROPERTIES
    PASS_REGULAR_EXPRESSION "\\{\"realtime_factor_640x480\": [0-9.]+, \"realtime_factor_320x240\": [0-9.]+")
endif()

# Install into a scratch prefix and build a small consumer against find_package(trav_costmap).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "consumer: ok")
