#!/usr/bin/env bash
# Installs every system dependency of trav_costmap from Debian's packages (Debian 12).
# Idempotent: packages already installed are skipped, so the quick-start scripts call it each time.
#   scripts/setup.sh            core + ROS + Python training dependencies
#   scripts/setup.sh --core     only what the ROS-free core, tools and tests need
#   scripts/setup.sh --viz      also rviz (sim.launch and navigation.launch show it by default)
set -euo pipefail

core_pkgs=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libpcl-dev liboctomap-dev libopencv-dev libbullet-dev
  liburdfdom-dev liburdfdom-headers-dev nlohmann-json3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev
)
# ROS 1 from Debian (under /usr; there is no /opt/ros). costmap_2d / move_base are not packaged by
# Debian: the layer plugin builds only where they are installed (see README).
ros_pkgs=(
  catkin python3-catkin-pkg ros-base-dev libroscpp-dev librosconsole-dev
  libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-sensor-msgs-dev libtf2-eigen-dev
  libpcl-ros-dev libpcl-conversions-dev pluginlib-dev
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  librosbag-dev librosbag-storage-dev python3-rosbag
  libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libstd-msgs-dev libtf2-msgs-dev ros-nav-msgs ros-sensor-msgs
  libmessage-filters-dev libimage-transport-dev libcv-bridge-dev libnodelet-dev libnodeletlib-tools liburdf-dev
  librostest-dev python3-rostest python3-roslaunch ros-robot-state-publisher
  python3-rospy python3-std-msgs python3-geometry-msgs python3-sensor-msgs python3-nav-msgs
  python3-tf2-msgs python3-tf2-ros
  libstd-srvs-dev python3-std-srvs libros-rosgraph-msgs-dev python3-rosgraph-msgs
  python3-actionlib python3-actionlib-msgs python3-move-base-msgs python3-rostopic python3-rospkg
  ros-message-generation ros-message-runtime python3-genmsg python3-gencpp python3-genpy
  libdiagnostic-msgs-dev python3-diagnostic-msgs rosbash
)
# rviz for sim.launch / navigation.launch (rviz:=true, the default); no test needs it.
viz_pkgs=(rviz)
py_pkgs=(python3-numpy python3-matplotlib python3-tqdm python3-torch python3-pytest python3-pil)

want=("${core_pkgs[@]}")
if [[ "${1:-}" != "--core" ]]; then
  want+=("${ros_pkgs[@]}" "${py_pkgs[@]}")
fi
if [[ "${1:-}" == "--viz" ]]; then
  want+=("${viz_pkgs[@]}")
fi

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#want[@]} Debian packages already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# A stale or missing package list makes apt-get install fail; refresh it once per run that installs.
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
