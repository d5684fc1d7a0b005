#!/usr/bin/env python3
"""`trav_eval --pool` end to end on hand-made results folders: the trials of two runs in one table
per scene, navigator and method (pooled.md and stdout), a trial in two runs refused unless
--replace (then counted on stderr), and runs of another trial draw or other settings refused, each
with a non-zero exit status and the reason. The numbers themselves are test_eval's (Report.*).
Usage: check_pool_eval.py TRAV_EVAL OUT_DIR"""
import json
import os
import shutil
import subprocess
import sys


def fail(msg):
    print(f"check_pool_eval: FAIL: {msg}")
    sys.exit(1)


def trial(seed, n, method, outcome, length=11.0, closest=0.8, goal=(10.0, 0.0)):
    return {"scene": "hill", "seed": seed, "trial": n, "navigator": "move_base", "method": method,
            "outcome": outcome, "success": outcome == "goal", "length": length, "straight": 10.0,
            "closest_obstacle": closest, "time": 20.0, "stability": 0.5, "imu_samples": 100,
            "max_tilt_deg": 10.0, "start": [0.0, 0.0], "goal": list(goal), "cause": None}


def write(out, name, trials, guard=True):
    folder = os.path.join(out, name)
    os.makedirs(folder)
    with open(os.path.join(folder, "results.json"), "w") as f:
        json.dump({"footprint_guard": guard, "quick": False, "trials": trials}, f)
    return folder


def pool(tool, out, *args):
    return subprocess.run([tool, "--pool", ",".join(args[0]), "--out", os.path.join(out, "pooled"), *args[1:]],
                          capture_output=True, text=True)


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    tool, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    a = write(out, "a", [trial(500, 1, "ours", "goal", length=12.0), trial(500, 2, "ours", "collision"),
                         trial(500, 1, "tns", "timeout")])
    b = write(out, "b", [trial(501, 1, "ours", "goal", length=10.0, closest=0.4), trial(501, 1, "tns", "goal")])
    proc = pool(tool, out, [a, os.path.join(b, "results.json")])
    if proc.returncode != 0:
        fail(f"--pool exited {proc.returncode}: {proc.stderr}")
    row = ("| hill | move_base | ours | 500,501 | 3 | 2 | 66.7 [20.8, 93.9] | – | 1.100 [1.000, 1.200] | "
           "1.000 [1.000, 1.000] | 0.500 [0.500, 0.500] | 0.60 | 10.0 (0) | collision 1, goal 2 |")
    table = open(os.path.join(out, "pooled", "pooled.md")).read()
    if row not in table or row not in proc.stdout:
        fail(f"no pooled row {row!r} in pooled.md and stdout:\n{table}")
    if "| hill | move_base | tns | 500,501 | 2 | 1 | 50.0 " not in table:
        fail(f"no pooled TNS row:\n{table}")
    again = write(out, "again", [trial(500, 1, "ours", "collision")])
    refusals = {
        "a trial in two runs": ([a, again], [], "is also in an earlier run"),
        "another trial draw": ([a, write(out, "moved", [trial(500, 1, "hdif", "goal", goal=(10.0, 3.0))])], [],
                               "different trial draws"),
        "other settings": ([a, write(out, "unguarded", [trial(502, 1, "ours", "goal")], guard=False)], [],
                           "footprint_guard"),
    }
    for what, (runs, extra, reason) in refusals.items():
        proc = pool(tool, out, runs, *extra)
        if proc.returncode == 0 or reason not in proc.stderr:
            fail(f"{what}: exit {proc.returncode}, stderr {proc.stderr!r} (expected a refusal naming {reason!r})")
    proc = pool(tool, out, [a, again], "--replace")
    if proc.returncode != 0 or "1 trials replaced" not in proc.stderr:
        fail(f"--replace: exit {proc.returncode}, stderr {proc.stderr!r}")
    if "| hill | move_base | ours | 500 | 2 | 0 | 0.0 " not in proc.stdout:
        fail(f"--replace did not let the later trial win:\n{proc.stdout}")
    print("check_pool_eval: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
