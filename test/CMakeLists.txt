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

# A gtest node that rostest starts beside a master (test/ros/<launch>.test), in the devel space's
# program folder where rostest finds it: target `name` from test/ros/<name>.cpp, linked to ARGN.
function(trav_add_rostest_gtest name launch timeout)
  add_executable(${name} ros/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest)
  target_compile_options(${name} PRIVATE ${TRAV_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  add_test(NAME rostest_${launch}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/${launch}.test)
  set_tests_properties(rostest_${launch} PROPERTIES RUN_SERIAL TRUE TIMEOUT ${timeout})
endfunction()

trav_add_gtest(test_core
  core/test_semantic_classes.cpp
  core/test_local_grid.cpp
  core/test_grid_features.cpp
  core/test_global_map.cpp
  core/test_synthetic_scene.cpp
  core/test_labels.cpp
  core/test_label_map.cpp
  core/test_rollover_risk.cpp
  core/test_semantic_octomap.cpp
  core/test_cloud_file_check.cpp
  core/test_kitti_scan.cpp)
target_compile_definitions(test_core PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_core PRIVATE trav_costmap_core_testing)

trav_add_gtest(test_eval eval/test_metrics.cpp eval/test_fused_costmap.cpp eval/test_obstacle_causes.cpp
  eval/test_move_base_trials.cpp eval/test_report.cpp)
target_link_libraries(test_eval PRIVATE trav_costmap_eval nlohmann_json::nlohmann_json)
target_compile_definitions(test_eval PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The end-to-end navigation test drives the simulator with the shipped weights (tens of seconds).
trav_add_gtest(test_navigation eval/test_navigation.cpp eval/test_oracle.cpp eval/test_failure_picture.cpp)
target_link_libraries(test_navigation PRIVATE trav_costmap_eval)
target_compile_definitions(test_navigation PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

trav_add_gtest(test_sim sim/test_sim.cpp sim/test_bullet_terrain.cpp sim/test_climb.cpp sim/test_route_drive.cpp
  sim/test_image_files.cpp)
find_package(Bullet REQUIRED)
target_include_directories(test_sim SYSTEM PRIVATE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_link_libraries(test_sim PRIVATE trav_costmap_sim trav_costmap_costmap BulletDynamics BulletCollision LinearMath)

if(TRAV_HAVE_ROS)
  trav_add_gtest(test_ros_conversion ros/test_cloud_conversion.cpp ros/test_grid_message.cpp ros/test_log_throttle.cpp)
  target_link_libraries(test_ros_conversion PRIVATE trav_costmap_ros)
  trav_add_gtest(test_sim_bag ros/test_sim_bag.cpp)
  target_link_libraries(test_sim_bag PRIVATE trav_costmap_sim_bag)
  # trav_dataset's summary of what reading the bags found (no bag is read).
  trav_add_gtest(test_bag_summary ros/test_bag_summary.cpp)
  target_link_libraries(test_bag_summary PRIVATE trav_costmap_ros_bag)
endif()

# The Python mirror of the semantic class table must match the C++ header.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME python_semantic_table
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_semantic_table.py
            ${PROJECT_SOURCE_DIR})
  # User-facing text states the present: no file but CHANGELOG.md speaks of a numbered work session.
  add_test(NAME test_no_session_history
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_no_session_history.py
            ${PROJECT_SOURCE_DIR})
  add_test(NAME test_no_session_history_self_test
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_no_session_history.py --self-test)
  # Every parameter the docs' tables name is read by the code; every key of the example YAML is documented.
  add_test(NAME doc_parameters
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_doc_params.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(doc_parameters PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED"
                                                 PASS_REGULAR_EXPRESSION ", 0 problems")
  # trav_eval --navigator move_base's trial client, its message handling without ROS.
  add_test(NAME python_trav_eval_move_base
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_trav_eval_move_base.py ${PROJECT_SOURCE_DIR})
  # launch_docs/architecture.md's rule, read from the CMake links: every part links only lower parts.
  add_test(NAME architecture_dependencies
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/plot_dependencies.py --check --root ${PROJECT_SOURCE_DIR})
  add_test(NAME plot_dependencies_help COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/plot_dependencies.py --help)
  set_tests_properties(plot_dependencies_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: plot_dependencies.py")
endif()

# The programs' shared option helpers (tools/cli.hpp, header-only).
trav_add_gtest(test_tools_cli tools/test_cli.cpp)
target_include_directories(test_tools_cli PRIVATE ${PROJECT_SOURCE_DIR}/tools)

# Every program answers --help with its usage and exit code 0.
foreach(tool trav_demo trav_costmap trav_bench trav_eval)
  add_test(NAME ${tool}_help COMMAND ${tool} --help)
  set_tests_properties(${tool}_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: ${tool}")
endforeach()
# The experiments' quick mode end to end: every output exists and every metric is finite and in range.
add_test(NAME trav_eval_quick
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/eval/check_quick_eval.py $<TARGET_FILE:trav_eval>
          ${CMAKE_CURRENT_BINARY_DIR}/trav_eval_quick)
set_tests_properties(trav_eval_quick PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "check_quick_eval: ok")
# trav_eval --pool: the trials of several runs in one table, and its refusals.
add_test(NAME trav_eval_pool
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/eval/check_pool_eval.py $<TARGET_FILE:trav_eval>
          ${CMAKE_CURRENT_BINARY_DIR}/trav_eval_pool)
set_tests_properties(trav_eval_pool PROPERTIES PASS_REGULAR_EXPRESSION "check_pool_eval: ok")
add_test(NAME trav_eval_bad_method COMMAND trav_eval --methods ours,magic --out ${CMAKE_CURRENT_BINARY_DIR}/trav_eval_bad)
set_tests_properties(trav_eval_bad_method PROPERTIES PASS_REGULAR_EXPRESSION "unknown evaluation method 'magic'")
add_test(NAME trav_eval_octomap_needs_internal_navigator
         COMMAND trav_eval --navigator move_base --methods ours_seg_octomap --out ${CMAKE_CURRENT_BINARY_DIR}/trav_eval_bad)
set_tests_properties(trav_eval_octomap_needs_internal_navigator PROPERTIES
                     PASS_REGULAR_EXPRESSION "--navigator move_base does not run 'ours_seg_octomap'")
add_test(NAME trav_demo_bad_option COMMAND trav_demo --resolution -1)
set_tests_properties(trav_demo_bad_option PROPERTIES WILL_FAIL TRUE)
add_test(NAME trav_demo_runs COMMAND trav_demo --points 20000 --out ${CMAKE_CURRENT_BINARY_DIR}/demo_out)
set_tests_properties(trav_demo_runs PROPERTIES PASS_REGULAR_EXPRESSION "picture: .*grid_features.png")
add_test(NAME trav_demo_synthetic COMMAND trav_demo --source synthetic --points 20000
  --out ${CMAKE_CURRENT_BINARY_DIR}/demo_out_synthetic)
set_tests_properties(trav_demo_synthetic PROPERTIES PASS_REGULAR_EXPRESSION "picture: .*grid_features.png")
# The offline runner: the synthetic cloud written as .pcd and as .ply, read back with --source file,
# gives the same costmap file.
add_test(NAME trav_demo_save_cloud COMMAND trav_demo --source synthetic --points 20000
  --out ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file_src --save-cloud ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file_src/cloud.pcd)
set_tests_properties(trav_demo_save_cloud PROPERTIES FIXTURES_SETUP demo_cloud PASS_REGULAR_EXPRESSION "cloud written to")
add_test(NAME trav_demo_file COMMAND trav_demo --source file --cloud ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file_src/cloud.pcd
  --out ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file)
set_tests_properties(trav_demo_file PROPERTIES FIXTURES_REQUIRED demo_cloud FIXTURES_SETUP demo_file
  PASS_REGULAR_EXPRESSION "grid: .*costmap.safetensors")
add_test(NAME trav_demo_file_same_costmap
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_same_costmap.py
          ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file_src/costmap.safetensors ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file/costmap.safetensors)
set_tests_properties(trav_demo_file_same_costmap PROPERTIES FIXTURES_REQUIRED "demo_cloud;demo_file"
  PASS_REGULAR_EXPRESSION "check_same_costmap: ok")
# trav_costmap file on the same cloud gives trav_demo --source file's costmap.
add_test(NAME trav_costmap_file COMMAND trav_costmap file ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file_src/cloud.pcd
  --out ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_file)
set_tests_properties(trav_costmap_file PROPERTIES FIXTURES_REQUIRED demo_cloud FIXTURES_SETUP costmap_file
  PASS_REGULAR_EXPRESSION "grid: .*costmap.safetensors")
add_test(NAME trav_costmap_file_same_as_demo
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_same_costmap.py
          ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file_src/costmap.safetensors ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_file/costmap.safetensors)
set_tests_properties(trav_costmap_file_same_as_demo PROPERTIES FIXTURES_REQUIRED "demo_cloud;costmap_file"
  PASS_REGULAR_EXPRESSION "check_same_costmap: ok")
# The same cloud through a SemanticOctoMap file (.ot): written by --save-map, read back with --pose.
# Compared without the safety net: the cloud has about 2.4 points per cell, too few for the net's
# min_points, while a map's leaves are judged from one point on.
add_test(NAME trav_costmap_save_map COMMAND trav_costmap file ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file_src/cloud.pcd
  --save-map ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_map/scene.ot --no-safety-net
  --out ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_map/cloud)
set_tests_properties(trav_costmap_save_map PROPERTIES FIXTURES_REQUIRED demo_cloud FIXTURES_SETUP costmap_map
  PASS_REGULAR_EXPRESSION "map .*scene.ot: [0-9]+ points inserted")
add_test(NAME trav_costmap_map_file COMMAND trav_costmap file ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_map/scene.ot
  --pose 0,0,0 --no-safety-net --out ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_map/map)
set_tests_properties(trav_costmap_map_file PROPERTIES FIXTURES_REQUIRED costmap_map FIXTURES_SETUP costmap_map_read
  PASS_REGULAR_EXPRESSION "grid: .*costmap.safetensors")
add_test(NAME trav_costmap_map_file_like_cloud
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_same_costmap.py --similar
          ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_map/cloud/costmap.safetensors
          ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_map/map/costmap.safetensors)
set_tests_properties(trav_costmap_map_file_like_cloud PROPERTIES FIXTURES_REQUIRED costmap_map_read
  PASS_REGULAR_EXPRESSION "check_same_costmap: similar")
# --config: the node's shipped YAML gives the same costmap as the defaults; a typo is refused by name.
add_test(NAME trav_costmap_config_file COMMAND trav_costmap file ${CMAKE_CURRENT_BINARY_DIR}/demo_out_file_src/cloud.pcd
  --config ${PROJECT_SOURCE_DIR}/launch_docs/config/traversability_node.yaml
  --out ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_config)
set_tests_properties(trav_costmap_config_file PROPERTIES FIXTURES_REQUIRED demo_cloud FIXTURES_SETUP costmap_config
  PASS_REGULAR_EXPRESSION "grid: .*costmap.safetensors")
add_test(NAME trav_costmap_config_same_as_defaults
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_same_costmap.py
          ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_file/costmap.safetensors
          ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_config/costmap.safetensors)
set_tests_properties(trav_costmap_config_same_as_defaults PROPERTIES FIXTURES_REQUIRED "costmap_file;costmap_config"
  PASS_REGULAR_EXPRESSION "check_same_costmap: ok")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/typo_config.yaml "method: tns\nsafety_net:\n  max_stp: 0.2\n")
add_test(NAME trav_costmap_config_typo COMMAND trav_costmap file x.pcd --config ${CMAKE_CURRENT_BINARY_DIR}/typo_config.yaml)
set_tests_properties(trav_costmap_config_typo PROPERTIES
  PASS_REGULAR_EXPRESSION "typo_config.yaml: unknown parameter safety_net/max_stp: not a key of the pipeline \\(did you mean safety_net/max_step\\?\\)")
add_test(NAME trav_costmap_map_needs_pose COMMAND trav_costmap file x.ot)
set_tests_properties(trav_costmap_map_needs_pose PROPERTIES PASS_REGULAR_EXPRESSION "give the robot's place with --pose")
add_test(NAME trav_costmap_bad_subcommand COMMAND trav_costmap play x.bag)
set_tests_properties(trav_costmap_bad_subcommand PROPERTIES PASS_REGULAR_EXPRESSION "unknown subcommand 'play'")
add_test(NAME trav_costmap_bad_velocity COMMAND trav_costmap file x.pcd --velocity fast)
set_tests_properties(trav_costmap_bad_velocity PROPERTIES PASS_REGULAR_EXPRESSION "--velocity: 'fast' is not V,OMEGA")
add_test(NAME trav_costmap_bad_max_step COMMAND trav_costmap file x.pcd --max-step 0)
set_tests_properties(trav_costmap_bad_max_step PROPERTIES PASS_REGULAR_EXPRESSION "max_step must be finite and > 0")
# Files that crashed PCL's reader (an empty .pcd, a foreign file), and a cloud of NaN points: each is
# refused with a sentence, never a crash (a signal would fail these tests, whatever they print).
set(TRAV_BAD_CLOUDS ${CMAKE_CURRENT_BINARY_DIR}/bad_clouds)
file(MAKE_DIRECTORY ${TRAV_BAD_CLOUDS})
file(WRITE ${TRAV_BAD_CLOUDS}/empty.pcd "")
file(WRITE ${TRAV_BAD_CLOUDS}/junk.pcd "<html><body>not a point cloud</body></html>\n")
file(WRITE ${TRAV_BAD_CLOUDS}/nan.pcd "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\nnan nan nan\nnan nan nan\n")
add_test(NAME trav_costmap_empty_pcd COMMAND trav_costmap file ${TRAV_BAD_CLOUDS}/empty.pcd --out ${TRAV_BAD_CLOUDS}/out)
set_tests_properties(trav_costmap_empty_pcd PROPERTIES PASS_REGULAR_EXPRESSION "empty.pcd: the file is empty")
add_test(NAME trav_costmap_junk_pcd COMMAND trav_costmap file ${TRAV_BAD_CLOUDS}/junk.pcd --out ${TRAV_BAD_CLOUDS}/out)
set_tests_properties(trav_costmap_junk_pcd PROPERTIES PASS_REGULAR_EXPRESSION "junk.pcd: not a PCD file")
add_test(NAME trav_demo_empty_pcd COMMAND trav_demo --source file --cloud ${TRAV_BAD_CLOUDS}/empty.pcd
  --out ${TRAV_BAD_CLOUDS}/demo_out)
set_tests_properties(trav_demo_empty_pcd PROPERTIES PASS_REGULAR_EXPRESSION "empty.pcd: the file is empty")
add_test(NAME trav_demo_junk_pcd COMMAND trav_demo --source file --cloud ${TRAV_BAD_CLOUDS}/junk.pcd
  --out ${TRAV_BAD_CLOUDS}/demo_out)
set_tests_properties(trav_demo_junk_pcd PROPERTIES PASS_REGULAR_EXPRESSION "junk.pcd: not a PCD file")
# Exit status 1 with the reason, and no picture: test/eval/exit_status.sh checks the status.
add_test(NAME trav_costmap_nan_pcd COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eval/exit_status.sh
  $<TARGET_FILE:trav_costmap> file ${TRAV_BAD_CLOUDS}/nan.pcd --out ${TRAV_BAD_CLOUDS}/nan_out)
set_tests_properties(trav_costmap_nan_pcd PROPERTIES
  PASS_REGULAR_EXPRESSION "none of its 2 points has finite x, y and z \\(all NaN or infinite\\)\nexit status 1")
add_test(NAME trav_demo_file_missing COMMAND trav_demo --source file --cloud /nonexistent/cloud.pcd
  --out ${CMAKE_CURRENT_BINARY_DIR}/demo_out_missing)
set_tests_properties(trav_demo_file_missing PROPERTIES PASS_REGULAR_EXPRESSION "/nonexistent/cloud.pcd: cannot read")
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
  add_test(NAME trav_sim_climb COMMAND trav_sim --scene hill --climb --climb-speeds 0.8 --climb-slopes 10)
  set_tests_properties(trav_sim_climb PROPERTIES PASS_REGULAR_EXPRESSION
    "\"condition\": \"bare\", \"speed\": 0.800, \"limit_deg\": 3[0-9][.].*\"condition\": \"high_grass\"")
  add_test(NAME trav_sim_climb_bad_condition COMMAND trav_sim --climb --climb-conditions mud)
  set_tests_properties(trav_sim_climb_bad_condition PROPERTIES PASS_REGULAR_EXPRESSION "unknown ground condition 'mud'")
  # The offline runner on a bag written by the test: one grid per cloud, the occupancy bag, the same
  # grid as the file mode, and wrong-type / missing topics and a missing transform named.
  add_test(NAME trav_costmap_bag
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_costmap_bag.py
            $<TARGET_FILE:trav_costmap> ${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_bag)
  set_tests_properties(trav_costmap_bag PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "test_costmap_bag: ok"
    FIXTURES_SETUP costmap_bag)
  # The same bag played with --clock into traversability_node: the node publishes the same grids.
  add_test(NAME rostest_costmap_bag_vs_node
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            rostest ${CMAKE_CURRENT_SOURCE_DIR}/tools/costmap_bag_vs_node.test workdir:=${CMAKE_CURRENT_BINARY_DIR}/trav_costmap_bag)
  set_tests_properties(rostest_costmap_bag_vs_node PROPERTIES FIXTURES_REQUIRED costmap_bag RUN_SERIAL TRUE TIMEOUT 300)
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
    -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/plain_cpp
    -DWEIGHTS=${TRAV_TEST_DATA_DIR}/costnet_w8.safetensors
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "consumer: ok.*example: ok")

trav_add_gtest(test_costmap costmap/test_costmap.cpp costmap/test_network_method.cpp costmap/test_world_costmap.cpp
               costmap/test_vertical_structure.cpp costmap/test_costmap_config.cpp costmap/test_cloud_front_end.cpp
               costmap/test_label_report.cpp)
find_package(yaml-cpp REQUIRED)
target_link_libraries(test_costmap PRIVATE trav_costmap_costmap yaml-cpp)
target_include_directories(test_costmap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_costmap PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# rostest: the standalone node with a real roscore (rostest starts it).
if(TRAV_HAVE_ROS)
  # Every launch file parses and names nodes that exist in their packages' metadata.
  file(GLOB TRAV_LAUNCH_FILES ${PROJECT_SOURCE_DIR}/launch_docs/launch/*.launch)
  foreach(launch ${TRAV_LAUNCH_FILES})
    get_filename_component(launch_name ${launch} NAME_WE)
    add_test(NAME launch_${launch_name}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX} roslaunch --nodes ${launch})
  endforeach()
  # Every shipped launch file's parameters for its supported argument combinations (roslaunch
  # --dump-params: nothing runs, so the navigation stack need not be installed).
  add_test(NAME launch_params
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/ros/test_launch_params.py)
  set_tests_properties(launch_params PROPERTIES PASS_REGULAR_EXPRESSION "test_launch_params: 0 of [0-9]+ cases failed")
  # The parameter reader against a real parameter server: wrong types are errors naming the key.
  trav_add_rostest_gtest(test_pipeline_params pipeline_params 120 trav_costmap_ros)
  add_test(NAME rostest_traversability_node
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/traversability_node.test)
  set_tests_properties(rostest_traversability_node PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
  # accumulate: octomap keeps what earlier clouds saw and clears what rays cross; none forgets it.
  add_test(NAME rostest_traversability_node_octomap
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/traversability_node_octomap.test)
  add_test(NAME rostest_traversability_node_no_accumulation
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/traversability_node_octomap.test accumulate:=none)
  set_tests_properties(rostest_traversability_node_octomap rostest_traversability_node_no_accumulation
    PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
  # label_map: RELLIS-3D ids through config/label_maps/rellis3d.yaml, and the same ids without it.
  add_test(NAME rostest_traversability_node_label_map
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/traversability_node_label_map.test)
  add_test(NAME rostest_traversability_node_without_label_map
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/traversability_node_label_map.test label_map:=)
  set_tests_properties(rostest_traversability_node_label_map rostest_traversability_node_without_label_map
    PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
  # The segmentation node on synthetic RGB-D frames (small random Fast-SCNN fixture).
  if(TRAV_HAVE_SEG_NODE)
    # The launch options that start it parse as well.
    add_test(NAME launch_traversability_node_with_segmentation
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
              roslaunch --nodes ${PROJECT_SOURCE_DIR}/launch_docs/launch/traversability_node.launch segmentation:=true)
    set_tests_properties(launch_traversability_node_with_segmentation PROPERTIES PASS_REGULAR_EXPRESSION "/segmentation_node")
    add_test(NAME launch_segmentation_nodelet
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
              roslaunch --nodes ${PROJECT_SOURCE_DIR}/launch_docs/launch/segmentation.launch nodelet:=true)
    set_tests_properties(launch_segmentation_nodelet PROPERTIES PASS_REGULAR_EXPRESSION "/segmentation_manager")
    add_test(NAME rostest_segmentation_node
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
              rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/segmentation_node.test)
    set_tests_properties(rostest_segmentation_node PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
    add_test(NAME rostest_segmentation_nodelet
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
              rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/segmentation_node.test nodelet:=true)
    set_tests_properties(rostest_segmentation_nodelet PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
    add_test(NAME segmentation_node_help COMMAND segmentation_node --help)
    set_tests_properties(segmentation_node_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: segmentation_node")
  endif()
  # The same with the learned network and the shipped weights (the node's defaults).
  add_test(NAME rostest_traversability_node_network
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/traversability_node.test method:=network)
  set_tests_properties(rostest_traversability_node_network PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
  # The simulator node: topics, rates, stamps, tf, cmd_vel, command timeout, bad input, resets.
  add_test(NAME rostest_trav_sim_node
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
            rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/sim_node.test)
  set_tests_properties(rostest_trav_sim_node PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
  add_test(NAME trav_sim_node_help COMMAND trav_sim_node --help)
  set_tests_properties(trav_sim_node_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: rosrun trav_costmap trav_sim_node")
  # rosrun finds each node once, as the docs run them. rosrun searches the whole source tree
  # (skipping build/), so it is checked for the build in build/ (devel space devel/) and for a build
  # outside the source tree while no devel/ is there; other build folders would show it a copy.
  string(FIND "${PROJECT_BINARY_DIR}/" "${PROJECT_SOURCE_DIR}/" _in_source)
  if(CATKIN_DEVEL_PREFIX STREQUAL "${PROJECT_SOURCE_DIR}/devel" OR
     (NOT _in_source EQUAL 0 AND NOT EXISTS "${PROJECT_SOURCE_DIR}/devel"))
    foreach(node trav_sim_node traversability_node oracle_grid_node)
      add_test(NAME rosrun_${node} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
                                           rosrun trav_costmap ${node} --help)
      set_tests_properties(rosrun_${node} PROPERTIES PASS_REGULAR_EXPRESSION "usage: rosrun trav_costmap ${node}"
                                                     FAIL_REGULAR_EXPRESSION "non-unique|Couldn't find")
    endforeach()
  endif()
  foreach(script check_navigation_stack measure_sim_rtf trav_eval_move_base)
    add_test(NAME ${script}_help COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/${script}.py --help)
    set_tests_properties(${script}_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: ${script}.py")
  endforeach()
  # The layer inside a real costmap_2d_node, where the navigation stack is installed; reported as
  # skipped (not passed) elsewhere.
  if(TRAV_HAVE_COSTMAP_2D)
    add_test(NAME rostest_costmap_layer
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
              rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/costmap_layer.test)
    set_tests_properties(rostest_costmap_layer PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
    # The layer's life cycle driven directly: current, stale, reset.
    trav_add_rostest_gtest(test_layer_lifecycle layer_lifecycle 400 trav_costmap_layer_impl)
    # The whole loop: navigation.launch (simulator + move_base with the layer) on a fixed seed.
    find_package(move_base QUIET)
    find_package(global_planner QUIET)
    find_package(dwa_local_planner QUIET)
    if(move_base_FOUND AND global_planner_FOUND AND dwa_local_planner_FOUND)
      add_test(NAME rostest_navigation
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
                rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/navigation.test)
      set_tests_properties(rostest_navigation PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
      # The global costmap of costmap_with_lidar_and_map.yaml: a static map's keep-out box survives
      # the traversability layer (maximum) and move_base drives around it.
      add_test(NAME rostest_navigation_lidar_map
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
                rostest ${CMAKE_CURRENT_SOURCE_DIR}/ros/navigation_lidar_map.test)
      set_tests_properties(rostest_navigation_lidar_map PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
      add_test(NAME check_navigation_stack_finds COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX}
        /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_navigation_stack.py)
      set_tests_properties(check_navigation_stack_finds PROPERTIES PASS_REGULAR_EXPRESSION "check_navigation_stack: found move_base")
    else()
      foreach(skipped rostest_navigation rostest_navigation_lidar_map)
        add_test(NAME ${skipped} COMMAND ${CMAKE_COMMAND} -E echo
          "SKIPPED: move_base, global_planner or dwa_local_planner (ROS navigation stack) is not installed")
        set_tests_properties(${skipped} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
      endforeach()
    endif()
  else()
    # navigation.launch's check names what is missing (here: the navigation stack and the layer plugin).
    add_test(NAME check_navigation_stack_reports_missing COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh
      ${CATKIN_DEVEL_PREFIX} /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_navigation_stack.py)
    set_tests_properties(check_navigation_stack_reports_missing PROPERTIES
      PASS_REGULAR_EXPRESSION "missing ROS packages: move_base, costmap_2d.*layer plugin \\(libtrav_costmap_layer\\) was not built")
    foreach(skipped rostest_costmap_layer rostest_layer_lifecycle rostest_navigation rostest_navigation_lidar_map)
      add_test(NAME ${skipped} COMMAND ${CMAKE_COMMAND} -E echo
        "SKIPPED: costmap_2d (ROS navigation stack) is not installed; the layer plugin was not built")
      set_tests_properties(${skipped} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
    endforeach()
  endif()
endif()

# trav_eval --navigator move_base: one trial end to end where the navigation stack and the layer
# plugin are built (reported as skipped elsewhere), and elsewhere its refusal naming what is missing.
# exit_status.sh makes the exit code part of the output the expressions check.
set(TRAV_EXIT_STATUS ${CMAKE_CURRENT_SOURCE_DIR}/eval/exit_status.sh)
if(TRAV_HAVE_ROS AND TRAV_HAVE_COSTMAP_2D AND move_base_FOUND AND global_planner_FOUND AND dwa_local_planner_FOUND)
  add_test(NAME trav_eval_move_base
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_env.sh ${CATKIN_DEVEL_PREFIX} /usr/bin/python3
            ${CMAKE_CURRENT_SOURCE_DIR}/eval/check_move_base_eval.py $<TARGET_FILE:trav_eval>
            ${CMAKE_CURRENT_BINARY_DIR}/trav_eval_move_base)
  set_tests_properties(trav_eval_move_base PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE
    PASS_REGULAR_EXPRESSION "check_move_base_eval: ok")
else()
  add_test(NAME trav_eval_move_base COMMAND ${CMAKE_COMMAND} -E echo
    "SKIPPED: the ROS navigation stack (move_base, costmap_2d, global_planner, dwa_local_planner) or the layer plugin is missing")
  set_tests_properties(trav_eval_move_base PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
  add_test(NAME trav_eval_move_base_reports_missing
    COMMAND ${TRAV_EXIT_STATUS} $<TARGET_FILE:trav_eval> --navigator move_base --quick --no-costmap
            --out ${CMAKE_CURRENT_BINARY_DIR}/trav_eval_move_base_missing)
  set_tests_properties(trav_eval_move_base_reports_missing PROPERTIES
    PASS_REGULAR_EXPRESSION "--navigator move_base cannot run:.*missing ROS packages: move_base.*ros-noetic-navigation.*exit status [1-9]"
    FAIL_REGULAR_EXPRESSION "\\[navigation\\]|\\[move_base\\]|exit status 0")
endif()
add_test(NAME trav_eval_bad_navigator
  COMMAND ${TRAV_EXIT_STATUS} $<TARGET_FILE:trav_eval> --navigator bogus --quick --no-costmap --trials 0
          --out ${CMAKE_CURRENT_BINARY_DIR}/trav_eval_bad_navigator)
set_tests_properties(trav_eval_bad_navigator PROPERTIES
  PASS_REGULAR_EXPRESSION "unknown --navigator 'bogus' \\(expected internal, move_base.*exit status [1-9]"
  FAIL_REGULAR_EXPRESSION "exit status 0")

# --- seg: camera segmentation and RGB-D -> semantic cloud --------------------------------------------
trav_add_gtest(test_seg seg/test_segmenter.cpp seg/test_semantic_cloud.cpp seg/test_shipped_segmenter.cpp
  seg/test_obstacle_spread.cpp)
target_link_libraries(test_seg PRIVATE trav_costmap_seg trav_costmap_sim)
target_compile_definitions(test_seg PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

trav_add_gtest(test_dataset dataset/test_dataset_builder.cpp dataset/test_dataset_semantics.cpp
  dataset/test_dataset_summary.cpp)
target_link_libraries(test_dataset PRIVATE trav_costmap_dataset)
# The label's traction term on drives of the simulator (a stalled climb, level driving).
trav_add_gtest(test_dataset_traction dataset/test_traction_label.cpp)
target_link_libraries(test_dataset_traction PRIVATE trav_costmap_dataset trav_costmap_sim)

# trav_dataset --semantics segmenter: Fast-SCNN's clouds against the true classes' (shipped weights).
trav_add_gtest(test_dataset_segmenter dataset/test_segmenter_patches.cpp)
target_link_libraries(test_dataset_segmenter PRIVATE trav_costmap_dataset trav_costmap_seg trav_costmap_sim)
target_compile_definitions(test_dataset_segmenter PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# --- nn: the inference engine (parity with PyTorch on committed fixtures, bad input, fuzzing) -------
trav_add_gtest(test_nn
  nn/test_safetensors.cpp
  nn/test_layers.cpp
  nn/test_layer_chain.cpp
  nn/test_cost_net.cpp
  nn/test_bad_input.cpp
  nn/test_fast_scnn.cpp
  nn/test_thread_pool.cpp)
target_link_libraries(test_nn PRIVATE trav_costmap_nn trav_costmap_nn_testing nlohmann_json::nlohmann_json)
target_compile_definitions(test_nn PRIVATE
  TRAV_FASTSCNN_DEFAULT_CONFIG="${TRAV_TEST_DATA_DIR}/fastscnn_default_config.json")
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
foreach(tool trav_infer trav_segment)
  add_test(NAME ${tool}_help COMMAND ${tool} --help)
  set_tests_properties(${tool}_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: ${tool}")
endforeach()
add_test(NAME trav_bench_inference_runs COMMAND trav_bench inference --patches 100 --repeats 1 --threads 2)
set_tests_properties(trav_bench_inference_runs PROPERTIES PASS_REGULAR_EXPRESSION "\"ms_per_frame\"")
add_test(NAME trav_bench_segmentation_runs COMMAND trav_bench segmentation --width 160 --height 120 --repeats 1 --threads 2 --random)
set_tests_properties(trav_bench_segmentation_runs PROPERTIES PASS_REGULAR_EXPRESSION "\"ms_per_image\": [0-9.]+")

# trav_segment on a few simulator frames (small random fixture network: the numbers are meaningless,
# the chain image pairs -> labels -> IoU JSON is what is checked).
if(TRAV_HAVE_ROS)
  add_test(NAME trav_segment_images COMMAND trav_sim --scene forest --route trail --duration 1 --width 96 --height 64
    --camera-rate 4 --no-bag --image-dir ${CMAKE_CURRENT_BINARY_DIR}/trav_segment_images)
  set_tests_properties(trav_segment_images PROPERTIES FIXTURES_SETUP segment_images PASS_REGULAR_EXPRESSION " 4 image pairs")
  add_test(NAME trav_segment_eval COMMAND trav_segment --weights ${TRAV_TEST_DATA_DIR}/fastscnn_small.safetensors
    --eval-dir ${CMAKE_CURRENT_BINARY_DIR}/trav_segment_images)
  set_tests_properties(trav_segment_eval PROPERTIES FIXTURES_REQUIRED segment_images
    PASS_REGULAR_EXPRESSION "\"images\": 4, \"miou\": [0-9.]+")
  add_test(NAME trav_segment_bad_dir COMMAND trav_segment --weights ${TRAV_TEST_DATA_DIR}/fastscnn_small.safetensors
    --eval-dir ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(trav_segment_bad_dir PROPERTIES PASS_REGULAR_EXPRESSION "no \\*_rgb.png images")
endif()

# trav_dataset on a short simulated drive (and on a bag without the asked topic).
if(TRAV_HAVE_ROS)
  add_test(NAME trav_dataset_bag COMMAND trav_sim --scene forest --route trail --duration 8 --width 160 --height 120
    --no-images --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_bag PROPERTIES FIXTURES_SETUP dataset_bag PASS_REGULAR_EXPRESSION "8.0 s simulated")
  add_test(NAME trav_dataset_runs COMMAND trav_dataset --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.safetensors
    ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_runs PROPERTIES FIXTURES_REQUIRED dataset_bag FIXTURES_SETUP dataset_truth_file
    PASS_REGULAR_EXPRESSION "trav_dataset: [1-9][0-9]+ samples, [1-9][0-9]+ sequences of 5 from 1 drives")
  # A flag takes no value: an option and the bag may follow it.
  add_test(NAME trav_dataset_flag_first COMMAND trav_dataset --no-traction
    --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_flag.safetensors --no-rollover ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_flag_first PROPERTIES FIXTURES_REQUIRED dataset_bag
    PASS_REGULAR_EXPRESSION "trav_dataset: [1-9][0-9]+ samples, [1-9][0-9]+ sequences of 5 from 1 drives")
  add_test(NAME trav_dataset_missing_topic COMMAND trav_dataset --imu-topic /no_imu
    --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_none.safetensors ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_missing_topic PROPERTIES FIXTURES_REQUIRED dataset_bag
    PASS_REGULAR_EXPRESSION "no messages on /no_imu; skipping this bag")
  # A recording with an IMU gap, an out-of-order stamp and clouds without labels: each is named and
  # counted, and the rest of the data is used.
  add_test(NAME trav_dataset_faulty_bag
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/ros/test_dataset_bad_bag.py
            $<TARGET_FILE:trav_dataset> ${CMAKE_CURRENT_BINARY_DIR}/dataset_faulty)
  # Recordings shaped like real robots': a rotated IMU (with and without its tf), a z-down IMU, a
  # 50 Hz IMU under HDIF's band, a topic of the wrong type, clouds without a transform.
  add_test(NAME trav_dataset_real_bags
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/ros/test_dataset_real_bag.py
            $<TARGET_FILE:trav_dataset> ${CMAKE_CURRENT_BINARY_DIR}/dataset_real)
  set_tests_properties(trav_dataset_real_bags PROPERTIES TIMEOUT 600)
  # The patch-view options are accepted, and a bad one is named.
  add_test(NAME trav_dataset_map_view COMMAND trav_dataset --patch-view map --view-seed 3
    --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_map.safetensors ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_map_view PROPERTIES FIXTURES_REQUIRED dataset_bag
    PASS_REGULAR_EXPRESSION "trav_dataset: [1-9][0-9]+ samples, [1-9][0-9]+ sequences of 5 from 1 drives")
  add_test(NAME trav_dataset_view_distance COMMAND trav_dataset --view-distance 0.5,4
    --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_near.safetensors ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_view_distance PROPERTIES FIXTURES_REQUIRED dataset_bag
    PASS_REGULAR_EXPRESSION "patch views: one frame each, from [0-3][.][0-9] / [0-3][.][0-9] / [0-4][.][0-9] m away")
  add_test(NAME trav_dataset_bad_view COMMAND trav_dataset --patch-view grid ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_bad_view PROPERTIES FIXTURES_REQUIRED dataset_bag
    PASS_REGULAR_EXPRESSION "patch view 'grid' is not one of: frame, map")
  # --jobs 2 writes the same file as --jobs 1 (two drives, each one's views seeded by its place).
  add_test(NAME trav_dataset_second_bag COMMAND trav_sim --scene hill --route climb --seed 2 --duration 8 --width 160
    --height 120 --no-images --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test2.bag)
  set_tests_properties(trav_dataset_second_bag PROPERTIES FIXTURES_SETUP dataset_bag2 PASS_REGULAR_EXPRESSION "8.0 s simulated")
  foreach(jobs 1 2)
    add_test(NAME trav_dataset_jobs${jobs} COMMAND trav_dataset --jobs ${jobs}
      --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_jobs${jobs}.safetensors
      ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test2.bag)
    set_tests_properties(trav_dataset_jobs${jobs} PROPERTIES FIXTURES_REQUIRED "dataset_bag;dataset_bag2"
      FIXTURES_SETUP dataset_jobs${jobs} PASS_REGULAR_EXPRESSION "sequences of 5 from 2 drives")
  endforeach()
  set_tests_properties(trav_dataset_jobs2 PROPERTIES PASS_REGULAR_EXPRESSION "\\[2/2 done\\].*from 2 drives")
  add_test(NAME trav_dataset_jobs_same_file COMMAND ${CMAKE_COMMAND} -E compare_files
    ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_jobs1.safetensors ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_jobs2.safetensors)
  set_tests_properties(trav_dataset_jobs_same_file PROPERTIES FIXTURES_REQUIRED "dataset_jobs1;dataset_jobs2")
  add_test(NAME trav_dataset_bad_jobs COMMAND trav_dataset --jobs 0 ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_bad_jobs PROPERTIES PASS_REGULAR_EXPRESSION "--jobs must be at least 1, got 0")
  add_test(NAME trav_dataset_help COMMAND trav_dataset --help)
  set_tests_properties(trav_dataset_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: trav_dataset")
  # --semantics mix: a drive recorded with its camera images gives a drive with the true classes and
  # one with Fast-SCNN's; the same file again with --jobs 2 (reproducible); the file through the
  # training side's reader; the needed topics and a bad name are named.
  add_test(NAME trav_dataset_camera_bag COMMAND trav_sim --scene forest --route trail --duration 8 --width 320
    --height 240 --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_camera.bag)
  set_tests_properties(trav_dataset_camera_bag PROPERTIES FIXTURES_SETUP dataset_camera_bag PASS_REGULAR_EXPRESSION "8.0 s simulated")
  foreach(jobs 1 2)
    add_test(NAME trav_dataset_mix${jobs} COMMAND trav_dataset --semantics mix --principal-point-offset -0.5 --jobs ${jobs}
      --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_mix${jobs}.safetensors ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_camera.bag)
    set_tests_properties(trav_dataset_mix${jobs} PROPERTIES FIXTURES_REQUIRED dataset_camera_bag FIXTURES_SETUP dataset_mix${jobs}
      PASS_REGULAR_EXPRESSION "semantics mix: [1-9][0-9]+ samples of 1 drives with the recording's classes, [1-9][0-9]+ of 1 with the segmenter's.*segmenter .*fastscnn.safetensors: [1-9][0-9]+ camera frames .* ms per frame.*agree with the recording's semantic images on [1-9][0-9.]+ %")
  endforeach()
  add_test(NAME trav_dataset_mix_same_file COMMAND ${CMAKE_COMMAND} -E compare_files
    ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_mix1.safetensors ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_mix2.safetensors)
  set_tests_properties(trav_dataset_mix_same_file PROPERTIES FIXTURES_REQUIRED "dataset_mix1;dataset_mix2")
  add_test(NAME trav_dataset_semantics_file
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_dataset_semantics.py
            ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_mix1.safetensors ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.safetensors)
  set_tests_properties(trav_dataset_semantics_file PROPERTIES FIXTURES_REQUIRED "dataset_mix1;dataset_truth_file"
    SKIP_RETURN_CODE 77)
  add_test(NAME trav_dataset_segmenter_needs_images COMMAND trav_dataset --semantics segmenter
    --out ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_none.safetensors ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_segmenter_needs_images PROPERTIES FIXTURES_REQUIRED dataset_bag
    PASS_REGULAR_EXPRESSION "has no messages on /camera/color/image_raw \\(--semantics segmenter reads the camera's images")
  add_test(NAME trav_dataset_bad_semantics COMMAND trav_dataset --semantics lidar ${CMAKE_CURRENT_BINARY_DIR}/trav_dataset_test.bag)
  set_tests_properties(trav_dataset_bad_semantics PROPERTIES
    PASS_REGULAR_EXPRESSION "semantics 'lidar' is not one of: truth, segmenter, mix")
endif()

# The training side's own pytest suite (data reader, model shapes, export round trip, a tiny
# training run); reported as skipped where PyTorch or pytest is missing.
if(Python3_Interpreter_FOUND)
  add_test(NAME python_training
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.py ${PROJECT_SOURCE_DIR}/training/tests)
  set_tests_properties(python_training PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
  # Two data-parallel CPU processes (gloo) end with the weights of one process on the same batches.
  add_test(NAME python_training_ddp
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.py
            ${CMAKE_CURRENT_SOURCE_DIR}/python/test_ddp_training.py)
  set_tests_properties(python_training_ddp PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

# The shipped weights reproduce PyTorch on the committed test split (skipped until weights ship).
trav_add_gtest(test_shipped_weights nn/test_shipped_weights.cpp)
target_link_libraries(test_shipped_weights PRIVATE trav_costmap_nn trav_costmap_dataset)
target_compile_definitions(test_shipped_weights PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
