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

if(TRAV_HAVE_ROS)
  trav_add_gtest(test_ros_conversion ros/test_cloud_conversion.cpp)
  target_link_libraries(test_ros_conversion PRIVATE trav_costmap_ros)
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

# Install into a scratch prefix and build a small consumer against find_package(trav_costmap).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "consumer: ok")

# --- nn: the inference engine (parity with PyTorch on committed fixtures, bad input, fuzzing) -------
trav_add_gtest(test_nn
  nn/test_safetensors.cpp
  nn/test_layers.cpp
  nn/test_cost_net.cpp
  nn/test_bad_input.cpp)
target_link_libraries(test_nn PRIVATE trav_costmap_nn)
trav_add_gtest(test_nn_fuzz nn/test_fuzz_safetensors.cpp)
target_link_libraries(test_nn_fuzz PRIVATE trav_costmap_nn)
# Own program: it interposes malloc to count allocations.
trav_add_gtest(test_nn_alloc nn/test_no_allocation.cpp)
target_link_libraries(test_nn_alloc PRIVATE trav_costmap_nn)
# Fresh random full-size models exported by training/, through trav_infer, against PyTorch (skipped,
# exit code 77, where PyTorch is missing).
if(Python3_Interpreter_FOUND)
  add_test(NAME python_nn_parity
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_nn_parity.py
            --trav-infer $<TARGET_FILE:trav_infer> --workdir ${CMAKE_CURRENT_BINARY_DIR}/nn_parity)
  set_tests_properties(python_nn_parity PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 PASS_REGULAR_EXPRESSION "parity: ok")
  add_test(NAME python_nn_default_config
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_nn_config.py ${PROJECT_SOURCE_DIR})
endif()
foreach(tool trav_infer)
  add_test(NAME ${tool}_help COMMAND ${tool} --help)
  set_tests_properties(${tool}_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: ${tool}")
endforeach()
add_test(NAME trav_bench_inference_runs COMMAND trav_bench inference --patches 100 --repeats 1 --threads 2)
set_tests_properties(trav_bench_inference_runs PROPERTIES PASS_REGULAR_EXPRESSION "\"ms_per_frame\"")
