#!/usr/bin/env python3
"""Runs `trav_eval --navigator move_base` end to end on one scene, one development seed and one trial
each of ours, ours_seg and the oracle (needs the ROS navigation stack and the layer plugin: run it
through test/ros/ros_env.sh) and checks that a trial record with a valid outcome came back into
results.json and Table 2 for each, that ours_seg's graph ran segmentation_node and fed the
traversability node its cloud while ours's read the simulator's, and that the oracle's graph ran
oracle_grid_node and no traversability node.
Usage: check_move_base_eval.py TRAV_EVAL OUT_DIR"""
import json
import math
import os
import shutil
import subprocess
import sys

OUTCOMES = {"goal", "collision", "rollover", "stuck", "left_map", "timeout", "aborted"}


def fail(msg):
    print(f"check_move_base_eval: FAIL: {msg}")
    sys.exit(1)


METHODS = ("ours", "ours_seg", "oracle")
CLOUD_TOPIC = {"ours": "/camera/depth/points", "ours_seg": "/camera/segmented/points", "oracle": None}


def check_trial(t):
    if t.get("navigator") != "move_base" or t.get("method") not in METHODS:
        fail(f"trial from {t.get('navigator')}/{t.get('method')}, expected move_base and one of {METHODS}")
    if t["outcome"] not in OUTCOMES:
        fail(f"outcome {t['outcome']!r} is not one of {sorted(OUTCOMES)}")
    if t["success"] != (t["outcome"] == "goal"):
        fail(f"success {t['success']} disagrees with outcome {t['outcome']}")
    for key in ("time", "wall_s", "straight"):
        if not (math.isfinite(t[key]) and t[key] > 0):
            fail(f"{key} = {t[key]!r}")
    if t["imu_samples"] < 100 * t["time"]:  # 200 Hz of simulated time
        fail(f"{t['imu_samples']} IMU samples in {t['time']} s")
    if not 0.0 < t["stability"] <= 1.0:
        fail(f"stability {t['stability']!r}")
    if t["outcome"] == "goal" and t["length"] < 0.9 * t["straight"]:
        fail(f"reached the goal driving {t['length']} m of a {t['straight']} m straight line")


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    tool, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    cmd = [tool, "--navigator", "move_base", "--quick", "--scenes", "forest", "--methods", ",".join(METHODS),
           "--trials", "1", "--no-costmap", "--out", out]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    print(proc.stderr[-3000:])
    if proc.returncode != 0:
        fail(f"trav_eval exited {proc.returncode}")
    res = json.load(open(os.path.join(out, "results.json")))
    trials = res.get("trials", [])
    if sorted(t.get("method") for t in trials) != sorted(METHODS):
        fail(f"expected one trial of each of {METHODS}, got {[t.get('method') for t in trials]}")
    for t in trials:
        check_trial(t)
    rows = res.get("navigation", [])
    if len(rows) != len(METHODS) or any(r["navigator"] != "move_base" or r["trials"] != 1 for r in rows):
        fail(f"navigation rows {rows}")
    table = open(os.path.join(out, "table2.md")).read()
    for m in METHODS:
        if f"| forest | move_base | {m} | 1 |" not in table:
            fail(f"table2.md has no move_base row for {m}")
        log = open(os.path.join(out, "move_base", f"forest_104_{m}", "roslaunch.log"), errors="replace").read()
        # roslaunch's parameter summary cuts values after 20 characters ("/camera/segmented...").
        if CLOUD_TOPIC[m] is None:
            if "process[traversability_node" in log or "process[oracle_grid" not in log:
                fail(f"{m}: oracle_grid_node should run instead of traversability_node (roslaunch.log)")
        elif f"/traversability_node/cloud_topic: {CLOUD_TOPIC[m][:17]}" not in log:
            fail(f"{m}: the traversability node did not read {CLOUD_TOPIC[m]} (roslaunch.log)")
        records = [json.loads(line) for line in open(os.path.join(out, "move_base", f"forest_104_{m}", "records.jsonl"))]
        if not records or any(not isinstance(r.get("messages"), list) for r in records):
            fail(f"{m}: a client record without move_base's 'messages' list")
        if ("process[segmentation_node" in log) != (m == "ours_seg"):
            fail(f"{m}: segmentation_node {'did not run' if m == 'ours_seg' else 'ran'} (roslaunch.log)")
    summary = ", ".join(f"{t['method']}: {t['outcome']} after {t['time']:.1f} s simulated, {t['wall_s']:.0f} s wall"
                        for t in trials)
    print(f"check_move_base_eval: ok (forest seed 104 trial 1: {summary})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
