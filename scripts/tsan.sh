#!/usr/bin/env bash
# Quick start, command 3: the threaded parts under ThreadSanitizer. Builds them in build/tsan (or
# $TRAV_TSAN_DIR; inside build/ so that rosrun, which skips build/, never sees a second copy of the
# nodes) and runs, with every report fatal:
#   - the inference thread pool and the multi-threaded network (test_nn: ThreadPool, CostNet),
#   - the log throttles the layer's threads share (LogThrottle),
#   - traversability_node's worker thread (rostest_traversability_node),
#   - the costmap_2d layer's life cycle, where costmap_2d is installed (rostest_layer_lifecycle;
#     its ConcurrentInputResetsAndReconfiguration drives clouds, grids, resets, reconfiguration and
#     costmap updates at once).
# Debian's ROS libraries are not instrumented: test/ros/tsan_ros.supp names their frames only, so
# a race in trav_costmap's own code still fails the run.
#   scripts/tsan.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TRAV_TSAN_DIR:-$root/build/tsan}
export PATH=/usr/bin:$PATH
"$root/scripts/setup.sh" >/dev/null
generator=()
command -v ninja >/dev/null 2>&1 && [[ ! -f "$build/CMakeCache.txt" || -f "$build/build.ninja" ]] && generator=(-G Ninja)
cmake -S "$root" -B "$build" "${generator[@]}" -DTRAV_COSTMAP_SANITIZE=thread -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTRAV_COSTMAP_NATIVE=ON -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
targets=(test_nn test_ros_conversion traversability_node trav_costmap_generate_messages)  # the messages: the Python tests import them
tests="^ThreadPool\\.|CostNetParity\\.ThreadCount|^LogThrottle\\.|^rostest_traversability_node$"
if grep -q "^costmap_2d_DIR:PATH=.*cmake$" "$build/CMakeCache.txt"; then  # found: the layer is built
  targets+=(test_layer_lifecycle trav_costmap_layer)
  tests="^ThreadPool\\.|CostNetParity\\.ThreadCount|^LogThrottle\\.|^rostest_traversability_node$|^rostest_layer_lifecycle$"
fi
echo "tsan: building ${targets[*]} in $build"
cmake --build "$build" -j "${TRAV_JOBS:-$(nproc)}" --target "${targets[@]}"
export TSAN_OPTIONS="suppressions=$root/test/ros/tsan_ros.supp halt_on_error=1 exitcode=66 second_deadlock_stack=1"
cd "$build"
ctest --output-on-failure -R "$tests"
