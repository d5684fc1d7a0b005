#!/usr/bin/env bash
# Runs one rostest launch file against this build's devel space (rostest starts its own roscore).
#   run_rostest.sh DEVEL_DIR TEST_FILE
set -eo pipefail
devel=$1
test_file=$2
export PATH=/usr/bin:$PATH
# shellcheck disable=SC1091
source "$devel/setup.bash"
export ROS_HOME=${ROS_HOME:-$(dirname "$devel")/ros_home}
exec rostest --text "$test_file"
