#!/usr/bin/env python3
"""Runs `trav_eval --navigator move_base` end to end on one scene, one development seed and one trial
of ours (needs the ROS navigation stack and the layer plugin: run it through test/ros/ros_env.sh)
and checks that a trial record with a valid outcome came back into results.json and Table 2.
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


def check_trial(t):
    if t.get("navigator") != "move_base" or t.get("method") != "ours":
        fail(f"trial from {t.get('navigator')}/{t.get('method')}, expected move_base/ours")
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
    cmd = [tool, "--navigator", "move_base", "--quick", "--scenes", "forest", "--methods", "ours", "--trials", "1",
           "--no-costmap", "--out", out]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    print(proc.stderr[-3000:])
    if proc.returncode != 0:
        fail(f"trav_eval exited {proc.returncode}")
    res = json.load(open(os.path.join(out, "results.json")))
    trials = res.get("trials", [])
    if len(trials) != 1:
        fail(f"expected 1 trial, got {len(trials)}")
    check_trial(trials[0])
    rows = res.get("navigation", [])
    if len(rows) != 1 or rows[0]["navigator"] != "move_base" or rows[0]["trials"] != 1:
        fail(f"navigation rows {rows}")
    if "| forest | move_base | ours | 1 |" not in open(os.path.join(out, "table2.md")).read():
        fail("table2.md has no move_base row for ours")
    t = trials[0]
    print(f"check_move_base_eval: ok (forest seed 104 trial 1: {t['outcome']} after {t['time']:.1f} s simulated, "
          f"{t['wall_s']:.0f} s wall)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
