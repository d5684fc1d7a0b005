#!/usr/bin/env python3
"""usage: pool_trials.py [--out TABLE.md] [--replace] RESULTS.json [RESULTS.json ...]

Pools the navigation trials of several trav_eval runs (for example one run per evaluation seed, or
the move_base navigator run seed by seed) into one table per scene, navigator and method: trials,
goals, success rate with its 95 % Wilson interval, the mean normalised path length L̄ of the
successful trials, the time relative to ours t_rel on the trials both reached, the mean stability
S̄ (each with a 95 % percentile bootstrap interval over the trials), the median closest approach
of the robot's centre to a true obstacle on successful trials, the median over all trials of each
trial's largest tilt with the number of trials whose tilt passed 30° (shown only when every
trial of the row recorded it: runs of trav_eval before max_tilt_deg did not), and the outcome
counts.

The same trial (scene, seed, trial number, navigator, method) must not appear in two files, unless
--replace is given: then a later file's trial replaces the earlier one (a part of an experiment
run again) and the replacements are counted on stderr. A trial number whose start or goal differs
between records (runs of two different trial draws) and runs whose settings differ (footprint
guard, quick) are refused, since their trials are not the same experiment. Prints the table
(Markdown) or writes it to --out.

Every column is defined as in trav_eval's Table 2 (launch_docs/evaluation.md). The bootstrap uses
Python's random generator, so its intervals are not digit for digit those trav_eval prints for
the same trials.
"""
import argparse
import json
import math
import random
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
    check_same_draw(trials)
    return trials, replaced


def check_same_draw(trials):
    """Every record of one trial number (scene, seed, trial) has the same start and goal."""
    drawn = {}
    for t in trials:
        if "start" not in t or "goal" not in t:
            continue
        key = (t["scene"], t["seed"], t["trial"])
        where = (tuple(t["start"]), tuple(t["goal"]))
        if key not in drawn:
            drawn[key] = where
        elif any(abs(a - b) > 1e-6 for p, q in zip(drawn[key], where) for a, b in zip(p, q)):
            raise ValueError(f"trial {key} has start/goal {drawn[key]} in one record and {where} in another: "
                             "runs of different trial draws are not the same trial")


def bootstrap(units, statistic, seed, resamples=2000, level=0.95):
    """Percentile bootstrap interval of statistic(counts) over `units` resampled with replacement
    (counts[i]: how often unit i was drawn), as trav_eval's; None where no resample is defined."""
    if units == 0:
        return None
    rng = random.Random(seed)
    stats = []
    for _ in range(resamples):
        counts = [0] * units
        for _ in range(units):
            counts[rng.randrange(units)] += 1
        v = statistic(counts)
        if v is not None and math.isfinite(v):
            stats.append(v)
    if not stats:
        return None
    stats.sort()

    def quantile(q):
        pos = q * (len(stats) - 1)
        i = int(pos)
        f = pos - i
        return stats[i] * (1 - f) + stats[i + 1] * f if i + 1 < len(stats) else stats[i]
    return (quantile((1 - level) / 2), quantile((1 + level) / 2))


def ratio_of_sums(num, den):
    """The statistic sum(c·num) / sum(c·den) of a resample's counts c (None when the sum is 0)."""
    def statistic(counts):
        d = sum(c * x for c, x in zip(counts, den))
        return sum(c * x for c, x in zip(counts, num)) / d if d > 0 else None
    return statistic


def rows(trials, seed=1):
    groups = defaultdict(list)
    for t in trials:
        groups[(t["scene"], t["navigator"], t["method"])].append(t)
    for ts in groups.values():
        ts.sort(key=lambda t: (t["seed"], t["trial"]))
    ours_time = {(t["scene"], t["navigator"], t["seed"], t["trial"]): t["time"]
                 for t in trials if t["method"] == "ours" and t["success"]}
    out = []
    for (scene, navigator, method), ts in sorted(groups.items()):
        goals = sum(1 for t in ts if t["success"])
        ratio = [t["length"] / t["straight"] if t["success"] and t["straight"] > 0 else None for t in ts]
        lengths = [r for r in ratio if r is not None]
        approach = [t["closest_obstacle"] for t in ts if t["success"]]
        # t_rel: this method's time over ours' on the trials both reached (ours: 1).
        paired = [(t["time"], ours_time[(scene, navigator, t["seed"], t["trial"])])
                  if t["success"] and (scene, navigator, t["seed"], t["trial"]) in ours_time else (0.0, 0.0)
                  for t in ts]
        time_m, time_o = [p[0] for p in paired], [p[1] for p in paired]
        stab_sum = [t.get("stability", 0.0) * t.get("imu_samples", 0) for t in ts]
        stab_n = [t.get("imu_samples", 0) for t in ts]
        every = [1] * len(ts)
        out.append({
            "scene": scene, "navigator": navigator, "method": method, "trials": len(ts), "goals": goals,
            "success": goals / len(ts), "wilson": wilson(goals, len(ts)),
            "seeds": sorted({t["seed"] for t in ts}),
            "outcomes": Counter(t["outcome"] for t in ts),
            "length": statistics.mean(lengths) if lengths else None,
            "length_ci": bootstrap(len(ts), ratio_of_sums([r or 0.0 for r in ratio], [r is not None for r in ratio]),
                                   seed + 1),
            "t_rel": ratio_of_sums(time_m, time_o)(every) if ours_time else None,
            "t_rel_ci": bootstrap(len(ts), ratio_of_sums(time_m, time_o), seed + 3) if ours_time else None,
            "stability": ratio_of_sums(stab_sum, stab_n)(every),
            "stability_ci": bootstrap(len(ts), ratio_of_sums(stab_sum, stab_n), seed + 2),
            "closest": statistics.median(approach) if approach else None,
            "tilt": tilt_summary(ts),
        })
    return out


TILT_MARK = 30.0  # [deg] two thirds of the simulator's 45-degree rollover limit


def tilt_summary(ts):
    """(median of the trials' largest tilt, trials whose tilt passed TILT_MARK), or None unless every
    trial recorded its tilt."""
    tilts = [t.get("max_tilt_deg") for t in ts]
    if not tilts or any(v is None for v in tilts):
        return None
    return statistics.median(tilts), sum(1 for v in tilts if v > TILT_MARK)


def with_interval(value, interval, digits=3):
    if value is None:
        return "–"
    text = f"{value:.{digits}f}"
    return text if interval is None else f"{text} [{interval[0]:.{digits}f}, {interval[1]:.{digits}f}]"


def markdown(table):
    lines = ["| Scene | Navigator | Method | seeds | trials | goal | R_success (%) [95 % Wilson] | L̄ (→1) | t_rel ↓ | "
             "S̄ ↑ | closest approach, median (m) | max tilt, median (°) (trials > 30°) | outcomes |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        lo, hi = r["wilson"]
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(r["outcomes"].items()))
        closest = "–" if r["closest"] is None else f"{r['closest']:.2f}"
        seeds = ",".join(str(s) for s in r["seeds"])
        tilt = "–" if r["tilt"] is None else f"{r['tilt'][0]:.1f} ({r['tilt'][1]})"
        lines.append(f"| {r['scene']} | {r['navigator']} | {r['method']} | {seeds} | {r['trials']} | {r['goals']} | "
                     f"{100 * r['success']:.1f} [{100 * lo:.1f}, {100 * hi:.1f}] | "
                     f"{with_interval(r['length'], r['length_ci'])} | {with_interval(r['t_rel'], r['t_rel_ci'])} | "
                     f"{with_interval(r['stability'], r['stability_ci'])} | {closest} | {tilt} | {outcomes} |")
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
