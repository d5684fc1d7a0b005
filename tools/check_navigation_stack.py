#!/usr/bin/env python3
"""Checks that what navigation.launch needs from the ROS navigation stack is installed, and says
clearly what is missing: move_base, costmap_2d, the chosen global and local planners, the recovery
behaviours, and trav_costmap's own layer plugin (built only where costmap_2d was found when
trav_costmap was configured).

navigation.launch runs it as a required node with --wait: on success it stays up (a required node
that exits takes the launch down), on failure it exits 1 and roslaunch stops everything."""
from __future__ import annotations

import argparse
import os
import signal
import sys
import xml.etree.ElementTree as ET

HINT_STACK = (
    "They come with the ROS navigation stack, which Debian does not package. On Ubuntu with ROS Noetic:\n"
    "  sudo apt install ros-noetic-navigation\n"
    "Where it is installed in a catkin workspace of its own, source that workspace's setup.bash before\n"
    "building and launching trav_costmap.")
HINT_LAYER = (
    "trav_costmap's layer plugin (libtrav_costmap_layer) was not built: trav_costmap was configured\n"
    "without costmap_2d. Source the navigation stack's setup.bash, then rebuild trav_costmap\n"
    "(scripts/build.sh configures build/ again) and source its devel space (devel/setup.bash).")


def package_of(plugin: str) -> str:
    """'global_planner/GlobalPlanner' → 'global_planner'."""
    return plugin.split("/", 1)[0] if "/" in plugin else plugin.split("::", 1)[0]


def find_packages(names: list[str]) -> dict[str, str | None]:
    import rospkg  # Debian's python3-rospkg (a roslaunch dependency)
    pack = rospkg.RosPack()
    found: dict[str, str | None] = {}
    for n in names:
        try:
            found[n] = pack.get_path(n)
        except rospkg.ResourceNotFound:
            found[n] = None
    return found


def layer_library(trav_costmap_path: str) -> str | None:
    """The file behind plugins.xml's <library path=...>, searched like pluginlib does (the lib/
    folders of the catkin workspaces on CMAKE_PREFIX_PATH and LD_LIBRARY_PATH)."""
    tree = ET.parse(os.path.join(trav_costmap_path, "plugins.xml"))
    rel = tree.getroot().get("path") if tree.getroot().tag == "library" else tree.find(".//library").get("path")
    name = os.path.basename(rel) + ".so"
    dirs = [os.path.join(p, "lib") for p in os.environ.get("CMAKE_PREFIX_PATH", "").split(":") if p]
    dirs += [p for p in os.environ.get("LD_LIBRARY_PATH", "").split(":") if p]
    for d in dirs:
        if os.path.isfile(os.path.join(d, name)):
            return os.path.join(d, name)
    return None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--global-planner", default="global_planner/GlobalPlanner", help="move_base's base_global_planner")
    parser.add_argument("--local-planner", default="dwa_local_planner/DWAPlannerROS", help="move_base's base_local_planner")
    parser.add_argument("--wait", action="store_true", help="on success, stay up until interrupted (for roslaunch)")
    args, _ = parser.parse_known_args()  # roslaunch appends __name:= and __log:=

    needed = ["move_base", "costmap_2d", package_of(args.global_planner), package_of(args.local_planner),
              "clear_costmap_recovery", "rotate_recovery", "trav_costmap"]
    try:
        found = find_packages(list(dict.fromkeys(needed)))
    except ImportError:
        print("check_navigation_stack: navigation.launch cannot run:\n"
              "python3 cannot import rospkg: ROS 1 is not installed (or its setup.bash is not sourced).\n"
              "missing ROS packages: " + ", ".join(dict.fromkeys(needed[:-1])) + "\n" + HINT_STACK,
              file=sys.stderr, flush=True)
        return 1
    missing = [n for n, p in found.items() if p is None and n != "trav_costmap"]
    problems = []
    if found["trav_costmap"] is None:
        problems.append("trav_costmap itself is not on ROS_PACKAGE_PATH: source its devel space (devel/setup.bash for the build in build/)")
    if missing:
        problems.append("missing ROS packages: " + ", ".join(missing) + "\n" + HINT_STACK)
    if found.get("trav_costmap") and layer_library(found["trav_costmap"]) is None:
        problems.append(HINT_LAYER)
    if problems:
        print("check_navigation_stack: navigation.launch cannot run:\n" + "\n".join(problems), file=sys.stderr, flush=True)
        return 1
    print("check_navigation_stack: found " + ", ".join(found), flush=True)
    if args.wait:
        signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
        try:
            while True:
                signal.pause()
        except KeyboardInterrupt:
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
