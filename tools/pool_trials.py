#!/usr/bin/env python3
"""usage: pool_trials.py [--out TABLE.md] [--replace] RESULTS.json [RESULTS.json ...]

Pools the navigation trials of several trav_eval runs (for example one run per evaluation seed, or
the move_base navigator run seed by seed) into one table per scene, navigator and method: trials,
goals, success rate with its 95 % Wilson interval, the outcome counts, the mean normalised path
length of the successful trials and the median closest approach of the robot's centre to a true
obstacle. The same trial (scene, seed, trial number, navigator, method) must not appear in two
files, unless --replace is given: then a later file's trial replaces the earlier one (a part of
an experiment run again) and the replacements are counted on stderr. Runs whose settings differ
(footprint guard, quick) are refused, since their trials are not the same experiment. Prints the
table (Markdown) or writes it to --out.

The success rate and its interval are computed as trav_eval computes them (launch_docs/evaluation.md);
the other columns of trav_eval's Table 2 (t_rel, stability, bootstrap intervals) are not recomputed.
"""
import argparse
import json
import math
import statistics
import sys
from collections import Counter, defaultdict

Z95 = 1.959963984540054


def wilson(successes, n, z=Z95):
    """95 % Wilson score interval of successes / n, as fractions."""
    if n <= 0:
        return (0.0, 1.0)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


def load(paths, replace=False):
    """The trials of every file; with `replace` a trial seen again replaces the earlier one.
    Returns (trials, replaced)."""
    trials, settings, index, replaced = [], {}, {}, 0
    for path in paths:
        with open(path) as f:
            res = json.load(f)
        this = {k: res.get(k) for k in ("footprint_guard", "quick")}
        for k, v in this.items():
            if k in settings and settings[k] != v:
                raise ValueError(f"{path}: {k} = {v}, but an earlier file has {settings[k]}: not the same experiment")
            settings[k] = v
        for t in res.get("trials", []):
            key = (t["scene"], t["seed"], t["trial"], t["navigator"], t["method"])
            if key in index:
                if not replace:
                    raise ValueError(f"{path}: trial {key} is also in an earlier file (--replace to let the later one win)")
                trials[index[key]] = t
                replaced += 1
                continue
            index[key] = len(trials)
            trials.append(t)
    return trials, replaced


def rows(trials):
    groups = defaultdict(list)
    for t in trials:
        groups[(t["scene"], t["navigator"], t["method"])].append(t)
    out = []
    for (scene, navigator, method), ts in sorted(groups.items()):
        goals = sum(1 for t in ts if t["success"])
        lo, hi = wilson(goals, len(ts))
        lengths = [t["length"] / t["straight"] for t in ts if t["success"] and t["straight"] > 0]
        approach = [t["closest_obstacle"] for t in ts if t["success"]]
        out.append({
            "scene": scene, "navigator": navigator, "method": method, "trials": len(ts), "goals": goals,
            "success": goals / len(ts), "wilson": (lo, hi),
            "seeds": sorted({t["seed"] for t in ts}),
            "outcomes": Counter(t["outcome"] for t in ts),
            "length": statistics.mean(lengths) if lengths else None,
            "closest": statistics.median(approach) if approach else None,
        })
    return out


def markdown(table):
    lines = ["| Scene | Navigator | Method | seeds | trials | goal | R_success (%) [95 % Wilson] | L̄ (goal trials) | "
             "closest approach, median (m) | outcomes |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        lo, hi = r["wilson"]
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(r["outcomes"].items()))
        length = "–" if r["length"] is None else f"{r['length']:.3f}"
        closest = "–" if r["closest"] is None else f"{r['closest']:.2f}"
        seeds = ",".join(str(s) for s in r["seeds"])
        lines.append(f"| {r['scene']} | {r['navigator']} | {r['method']} | {seeds} | {r['trials']} | {r['goals']} | "
                     f"{100 * r['success']:.1f} [{100 * lo:.1f}, {100 * hi:.1f}] | {length} | {closest} | {outcomes} |")
    return "\n".join(lines) + "\n"


def main(argv):
    ap = argparse.ArgumentParser(prog="pool_trials.py", usage=__doc__.splitlines()[0][len("usage: "):],
                                 description=__doc__.split("\n", 2)[2])
    ap.add_argument("results", nargs="+", help="trav_eval results.json files")
    ap.add_argument("--out", help="write the Markdown table here instead of printing it")
    ap.add_argument("--replace", action="store_true", help="a trial found again in a later file replaces the earlier one")
    args = ap.parse_args(argv)
    try:
        trials, replaced = load(args.results, args.replace)
        if replaced:
            print(f"pool_trials.py: {replaced} trials replaced by later files", file=sys.stderr)
        table = rows(trials)
    except (OSError, ValueError, KeyError, json.JSONDecodeError) as e:
        print(f"pool_trials.py: {e}", file=sys.stderr)
        return 1
    text = markdown(table)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
