#!/usr/bin/env python3
"""Runs `trav_eval --quick` into a scratch folder and checks its outputs: every table, figure and the
README exist, the PNGs are real pictures, every metric in results.json is finite and in range, the
default methods include the oracle and each navigation row's success_vs_oracle is its success rate
over the oracle's, and the progress on stderr (a pipe) is whole lines up to [100%].
Usage: check_quick_eval.py TRAV_EVAL OUT_DIR"""
import json
import math
import os
import shutil
import subprocess
import sys


def fail(msg):
    print(f"check_quick_eval: FAIL: {msg}")
    sys.exit(1)


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    tool, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    # Bytes, not text: text mode would turn the carriage returns looked for below into newlines.
    proc = subprocess.run([tool, "--quick", "--out", out], capture_output=True)
    stderr = proc.stderr.decode("utf-8", errors="replace")
    if proc.returncode != 0:
        fail(f"trav_eval exited {proc.returncode}: {stderr[-2000:]}")
    # stderr is a pipe here, as in a log file: progress comes as whole lines, never rewritten in place.
    if "\r" in stderr:
        fail("progress written with carriage returns into a pipe")
    progress = [line for line in stderr.split("\n") if line.startswith("[")]
    if not progress or not progress[-1].startswith("[100%]"):
        fail(f"no progress lines ending at [100%] on stderr: {progress[-3:]}")
    for scene in ("forest", "hill"):
        for name in (f"roc_{scene}.png", f"costmaps_{scene}.png", f"trajectories_{scene}.png"):
            path = os.path.join(out, name)
            if not os.path.isfile(path):
                fail(f"missing {name}")
            with open(path, "rb") as f:
                if f.read(8) != b"\x89PNG\r\n\x1a\n":
                    fail(f"{name} is not a PNG")
            if os.path.getsize(path) < 2000:
                fail(f"{name} is suspiciously small")
    for name in ("table1.md", "obstacle_causes.md", "table2.md", "results.json", "README.md"):
        if not os.path.isfile(os.path.join(out, name)):
            fail(f"missing {name}")
    res = json.load(open(os.path.join(out, "results.json")))
    rows = res.get("costmap", [])
    methods = res["methods"]
    # The default methods with the internal navigator include the oracle, which has no costmap.
    if "oracle" not in methods:
        fail(f"the default methods {methods} have no oracle")
    scored = [m for m in methods if m != "oracle"]
    with_net = [m for m in methods if m in ("ours", "ours_seg")]
    expected = 2 * (len(scored) + len(with_net))
    if len(rows) != expected:
        fail(f"expected {expected} costmap rows (2 scenes x {len(scored)} methods and {len(with_net)} before the safety net), got {len(rows)}")
    names = {r["method"] for r in rows}
    for m in with_net:
        if m + "_no_safety_net" not in names:
            fail(f"no row for {m} before the safety net")
    for r in rows:
        for k in ("trav_accuracy", "all_accuracy", "auc", "mse"):
            v = r[k]
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0.0 <= v <= 1.0):
                fail(f"costmap {r['scene']}/{r['method']}: {k} = {v!r} not in [0, 1]")
            lo, hi = r[k + "_ci"]
            if not (0.0 <= lo <= hi <= 1.0):
                fail(f"costmap {r['scene']}/{r['method']}: {k} interval [{lo}, {hi}] is not inside [0, 1]")
        if r["cells"] < 1000:
            fail(f"costmap {r['scene']}/{r['method']}: only {r['cells']} cells observed")
        # The obstacle cells' mean t split by cause: for the methods with the net, the parts add up
        # to the row's mean (an exact decomposition); for every other row, none.
        causes = r.get("obstacle_causes")
        if (r["method"] in with_net) != (causes is not None):
            fail(f"costmap {r['scene']}/{r['method']}: obstacle_causes is {causes!r}")
        if causes is not None:
            parts = sum(c["part"] for k, c in causes.items() if k != "cells")
            if len(causes) != 6 or causes["cells"] != r["cells"] - r["traversable_cells"]:
                fail(f"costmap {r['scene']}/{r['method']}: obstacle_causes {causes!r}")
            # Both are sums of the same float32 t values, in different orders and groupings (per
            # cause, per cell): they agree to float32's ~7 significant digits, not to double's.
            if abs(parts - r["mean_obstacle"]) > 1e-6 * max(1.0, abs(r["mean_obstacle"])) + 1e-7:
                fail(f"costmap {r['scene']}/{r['method']}: the causes add up to {parts}, not the mean {r['mean_obstacle']}")
    nav = res.get("navigation", [])
    if len(nav) != 2 * len(methods):
        fail(f"expected {2 * len(methods)} navigation rows, got {len(nav)}")
    for r in nav:
        if r["trials"] != 2 or not 0.0 <= r["success_rate"] <= 1.0:
            fail(f"navigation {r['scene']}/{r['method']}: {r['trials']} trials, success rate {r['success_rate']}")
        lo, hi = r["success_rate_ci"]
        if not (0.0 <= lo <= r["success_rate"] <= hi <= 1.0) or hi - lo < 0.3:
            fail(f"navigation {r['scene']}/{r['method']}: Wilson interval [{lo}, {hi}] of {r['success_rate']} over 2 trials")
        s = r["stability"]
        if s is None or not (math.isfinite(s) and 0.0 < s <= 1.0):
            fail(f"navigation {r['scene']}/{r['method']}: stability {s!r} not in (0, 1]")
        for k in ("norm_length", "rel_time"):
            v = r[k]
            if v is not None and not (math.isfinite(v) and v > 0.0):
                fail(f"navigation {r['scene']}/{r['method']}: {k} = {v!r}")
        if r["norm_length"] is not None and r["norm_length"] < 0.9:
            fail(f"navigation {r['scene']}/{r['method']}: trajectory shorter than the straight line ({r['norm_length']})")
    # Each row's success beside the oracle's on the same scene and navigator (null when the oracle
    # reached no goal there). Both are quotients of small integers, computed the same way.
    oracle = {(r["scene"], r["navigator"]): r for r in nav if r["method"] == "oracle"}
    for r in nav:
        o = oracle.get((r["scene"], r["navigator"]))
        if o is None:
            fail(f"navigation {r['scene']}/{r['navigator']}: no oracle row")
        want = r["success_rate"] / o["success_rate"] if o["success_rate"] > 0 else None
        got = r.get("success_vs_oracle", "absent")
        if (want is None) != (got is None) or (want is not None and abs(got - want) > 1e-12):
            fail(f"navigation {r['scene']}/{r['method']}: success_vs_oracle {got!r}, expected {want!r}")
    if "| vs oracle |" not in open(os.path.join(out, "table2.md")).read():
        fail("table2.md has no column with the success beside the oracle's")
    trials = res.get("trials", [])
    if len(trials) != 2 * 2 * len(methods):
        fail(f"expected {4 * len(methods)} trials, got {len(trials)}")
    for t in trials:
        if t["success"] != (t["outcome"] == "goal"):
            fail(f"trial {t}: success and outcome disagree")
        # Every failed trial has a cause, and a success none.
        cause = t.get("cause")
        if t["success"] != (cause is None) or (cause is not None and not cause.get("summary", "").startswith(t["outcome"])):
            fail(f"trial {t['scene']} seed {t['seed']} #{t['trial']} {t['method']}: outcome {t['outcome']}, cause {cause!r}")
    # A scene with a failed trial has its picture of the worst ones, a scene without none.
    for scene in ("forest", "hill"):
        failed = any(not t["success"] and t["scene"] == scene for t in trials)
        if os.path.exists(os.path.join(out, f"failures_{scene}.png")) != failed:
            fail(f"failures_{scene}.png {'missing' if failed else 'written'} with {'a' if failed else 'no'} failed trial")
    draws = res.get("trial_draw", [])
    if len(draws) != 2 or any(d["trials"] != 2 or d["candidates"] < 2 for d in draws):
        fail(f"trial_draw: {draws!r}")
    readme = open(os.path.join(out, "README.md")).read()
    if "## Orderings the intervals support" not in readme:
        fail("README.md has no section on the orderings the intervals support")
    print(f"check_quick_eval: ok ({res['minutes']:.1f} min)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
