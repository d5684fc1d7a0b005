#!/usr/bin/env bash
# Runs a command in this build's ROS environment (devel space). Workspaces already sourced by the
# caller (for example one with the ROS navigation stack) stay visible after the devel setup.
#   ros_env.sh DEVEL_DIR COMMAND [ARGS...]
# rostest runs without --text: in that mode it reports success whatever its test node found.
set -eo pipefail
devel=$1
shift
# `source` hands the script our own arguments when it is given none: keep the command apart, so that
# setup.bash does not read, say, a final --help as its own option.
command=("$@")
set --
export PATH=/usr/bin:$PATH
caller_prefix=${CMAKE_PREFIX_PATH:-}
caller_packages=${ROS_PACKAGE_PATH:-}
caller_ld=${LD_LIBRARY_PATH:-}
caller_python=${PYTHONPATH:-}
# shellcheck disable=SC1091
source "$devel/setup.bash"
export CMAKE_PREFIX_PATH=${CMAKE_PREFIX_PATH}${caller_prefix:+:$caller_prefix}
export ROS_PACKAGE_PATH=${ROS_PACKAGE_PATH}${caller_packages:+:$caller_packages}
export LD_LIBRARY_PATH=${LD_LIBRARY_PATH:-}${caller_ld:+:$caller_ld}
export PYTHONPATH=${PYTHONPATH:-}${caller_python:+:$caller_python}
export ROS_HOME=${ROS_HOME:-$devel/ros_home}
export ROS_TEST_RESULTS_DIR=${ROS_TEST_RESULTS_DIR:-$devel/test_results}
exec "${command[@]}"
