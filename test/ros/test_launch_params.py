#!/usr/bin/env python3
"""The parameters each shipped launch file sets, for its supported argument combinations, read with
`roslaunch --dump-params` (nothing is started, so the navigation stack need not be installed).
Each case names what must be set, to what, and what must not be set; roslaunch must not warn about
the file (an unknown tag, such as a <group> inside a <node>, is dropped with only a warning).

usage: test_launch_params.py   (in the build's ROS environment: test/ros/ros_env.sh)
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import yaml

LAUNCH = Path(__file__).resolve().parents[2] / "launch_docs" / "launch"
ABSENT = object()
OVERRIDE = Path(__file__).resolve().parent / "move_base_params_override.yaml"

# The keys traversability_node.yaml gives and the overrides navigation.launch applies on top.
NODE_YAML_KEYS = {"safety_net/top_reach": 1.0, "safety_net/max_step": 0.13, "patch_size": 1.0,
                  "impassable_classes": ["rock", "bush", "trunk", "fallen_trunk"], "sparse_patch_traversability": 0.0}


def dump(launch: str, args: list[str]) -> tuple[dict, str]:
    r = subprocess.run(["roslaunch", "--dump-params", str(LAUNCH / launch), *args], capture_output=True, text=True,
                       timeout=120)
    if r.returncode != 0:
        raise RuntimeError(f"roslaunch --dump-params {launch} {' '.join(args)} exited {r.returncode}:\n{r.stderr}")
    return yaml.safe_load(r.stdout) or {}, r.stderr


def layer(ns: str, key: str) -> str:
    return f"/move_base/{ns}/traversability/{key}"


def navigation_cases() -> list[tuple[str, list[str], dict]]:
    cases = []
    # Default: traversability_node predicts once; both layers read its ~grid.
    expect = {f"/traversability_node/{k}": v for k, v in NODE_YAML_KEYS.items()}
    expect.update({"/traversability_node/safety_net/enabled": True, "/traversability_node/weights_path": ABSENT,
                   "/traversability_node/method": "network", "/traversability_node/cloud_topic": "/camera/depth/points"})
    for ns in ("local_costmap", "global_costmap"):
        expect[layer(ns, "observation_sources")] = "traversability_node"
        expect[layer(ns, "traversability_node/data_type")] = "TraversabilityMap"
        expect[layer(ns, "weights_path")] = ABSENT
        expect[layer(ns, "safety_net/enabled")] = ABSENT
    cases.append(("navigation.launch", [], expect))
    # The node with every override.
    overrides = ["weights_path:=/tmp/w.safetensors", "impassable_classes:=[rock]", "safety_net:=false",
                 "sparse_patch_traversability:=-1", "method:=tns"]
    cases.append(("navigation.launch", overrides, {
        "/traversability_node/weights_path": "/tmp/w.safetensors", "/traversability_node/impassable_classes": ["rock"],
        "/traversability_node/safety_net/enabled": False, "/traversability_node/sparse_patch_traversability": -1,
        "/traversability_node/method": "tns", layer("local_costmap", "weights_path"): ABSENT}))
    # Each layer predicts, with the node's configuration and the same overrides.
    for args, given in (([], {}), (overrides, {"weights_path": "/tmp/w.safetensors", "impassable_classes": ["rock"],
                                               "safety_net/enabled": False, "sparse_patch_traversability": -1,
                                               "method": "tns"})):
        expect = {"/traversability_node/method": ABSENT, "/traversability_node/cloud_topic": ABSENT}
        for ns in ("local_costmap", "global_costmap"):
            for k, v in NODE_YAML_KEYS.items():
                expect[layer(ns, k)] = v
            expect.update({layer(ns, "observation_sources"): "", layer(ns, "cloud_topic"): "/camera/depth/points",
                           layer(ns, "num_threads"): 2, layer(ns, "safety_net/enabled"): True,
                           layer(ns, "weights_path"): ABSENT, layer(ns, "method"): "network"})
            expect.update({layer(ns, k): v for k, v in given.items()})
        cases.append(("navigation.launch", ["per_layer_prediction:=true", *args], expect))
    return cases


def other_cases() -> list[tuple[str, list[str], dict]]:
    node = {f"/traversability_node/{k}": v for k, v in NODE_YAML_KEYS.items()}
    return [
        ("traversability_node.launch", [], {**node, "/traversability_node/cloud_topic": "/camera/points",
                                            "/traversability_node/method": "network",
                                            "/segmentation_node/weights": ABSENT}),
        ("traversability_node.launch", ["segmentation:=true", "cloud_topic:=/seg/points", "method:=tns"],
         {"/traversability_node/cloud_topic": "/seg/points", "/traversability_node/method": "tns",
          "/segmentation_node/weights": lambda w: isinstance(w, str) and w.endswith("weights/fastscnn.safetensors"),
          "/segmentation_node/obstacle_spread/enabled": True}),
        ("sim.launch", ["scene:=hill", "seed:=7", "rviz:=false"],
         {"/trav_sim_node/scene": "hill", "/trav_sim_node/seed": 7}),
        ("eval_move_base.launch", ["scene:=hill", "seed:=500", "safety_net:=false"],
         {"/trav_sim_node/scene": "hill", "/trav_sim_node/seed": 500,
          "/traversability_node/safety_net/enabled": False}),
        # move_base's parameters from launch_docs/config, and a file given over them wins.
        ("eval_move_base.launch", ["scene:=hill"],
         {"/move_base/DWAPlannerROS/sim_time": 2.0, "/move_base/GlobalPlanner/cost_factor": 0.55,
          "/move_base/local_costmap/width": 10.0}),
        ("eval_move_base.launch", ["scene:=hill", f"move_base_params:={OVERRIDE}"],
         {"/move_base/DWAPlannerROS/sim_time": 3.5, "/move_base/GlobalPlanner/cost_factor": 0.8,
          "/move_base/local_costmap/width": 12.0, "/move_base/DWAPlannerROS/max_vel_x": 0.8}),
        # The oracle: oracle_grid_node on the same world instead of traversability_node.
        ("eval_move_base.launch", ["scene:=hill", "seed:=501", "method:=oracle"],
         {"/oracle_grid/scene": "hill", "/oracle_grid/seed": 501, "/trav_sim_node/seed": 501,
          "/traversability_node/method": ABSENT, "/traversability_node/cloud_topic": ABSENT,
          layer("local_costmap", "traversability_node/topic"): "/traversability_node/grid"}),
    ]


def check(launch: str, args: list[str], expect: dict) -> list[str]:
    params, stderr = dump(launch, args)
    problems = []
    for line in stderr.splitlines():
        if "unrecognized" in line or "warning" in line.lower():
            problems.append(f"roslaunch warns: {line.strip()}")
    for key, want in expect.items():
        got = params.get(key, ABSENT)
        if want is ABSENT:
            if got is not ABSENT:
                problems.append(f"{key} is set ({got!r}) but should not be")
        elif got is ABSENT:
            problems.append(f"{key} is not set (want {want!r})")
        elif callable(want):
            if not want(got):
                problems.append(f"{key} = {got!r} is not what the case expects")
        elif got != want:
            problems.append(f"{key} = {got!r}, want {want!r}")
    return problems


def main() -> int:
    failures = 0
    for launch, args, expect in navigation_cases() + other_cases():
        problems = check(launch, args, expect)
        name = f"{launch} {' '.join(args)}".strip()
        print(("ok   " if not problems else "FAIL ") + f"{name} ({len(expect)} parameters)")
        for p in problems:
            print(f"       {p}")
        failures += bool(problems)
    print(f"test_launch_params: {failures} of {len(navigation_cases()) + len(other_cases())} cases failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
