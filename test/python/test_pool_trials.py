#!/usr/bin/env python3
"""tools/pool_trials.py: Wilson intervals against known values, trials of several runs pooled per
scene, navigator and method, path length, time relative to ours and stability with their
bootstrap intervals, the refusal of a trial that is in two files (or its replacement with
--replace), of one trial number drawn differently and of runs with different settings.

usage: test_pool_trials.py PROJECT_ROOT"""
from __future__ import annotations

import importlib.util
import json
import os
import sys
import tempfile
import unittest

ROOT = sys.argv.pop(1) if len(sys.argv) > 1 else "."
spec = importlib.util.spec_from_file_location("pool", f"{ROOT}/tools/pool_trials.py")
pool = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pool)


def trial(seed, n, method, outcome, navigator="move_base", scene="hill", length=11.0, straight=10.0, closest=0.8,
          time=20.0, stability=0.5, imu_samples=100, start=(0.0, 0.0), goal=(10.0, 0.0), tilt=None):
    return {"scene": scene, "seed": seed, "trial": n, "navigator": navigator, "method": method,
            "outcome": outcome, "success": outcome == "goal", "length": length, "straight": straight,
            "closest_obstacle": closest, "time": time, "stability": stability, "imu_samples": imu_samples,
            "start": list(start), "goal": list(goal), **({} if tilt is None else {"max_tilt_deg": tilt})}


class PoolTrials(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def write(self, name, trials, guard=True):
        path = os.path.join(self.dir.name, name)
        with open(path, "w") as f:
            json.dump({"footprint_guard": guard, "quick": False, "trials": trials}, f)
        return path

    def test_wilson_matches_known_intervals(self):
        for (k, n), (lo, hi) in {(7, 8): (52.9, 97.8), (0, 10): (0.0, 27.8), (1, 10): (1.8, 40.4),
                                 (28, 30): (78.7, 98.2), (13, 30): (27.4, 60.8)}.items():
            a, b = pool.wilson(k, n)
            self.assertAlmostEqual(100 * a, lo, delta=0.05, msg=f"{k}/{n}")
            self.assertAlmostEqual(100 * b, hi, delta=0.05, msg=f"{k}/{n}")

    def test_runs_are_pooled_per_scene_navigator_and_method(self):
        a = self.write("a.json", [trial(500, 1, "ours", "goal", length=12.0), trial(500, 2, "ours", "collision"),
                                  trial(500, 1, "tns", "timeout")])
        b = self.write("b.json", [trial(501, 1, "ours", "goal", length=10.0, closest=0.4), trial(501, 1, "tns", "goal"),
                                  trial(501, 1, "ours", "goal", navigator="internal")])
        table = {(r["navigator"], r["method"]): r for r in pool.rows(pool.load([a, b])[0])}
        ours = table[("move_base", "ours")]
        self.assertEqual((ours["trials"], ours["goals"], ours["seeds"]), (3, 2, [500, 501]))
        self.assertEqual(dict(ours["outcomes"]), {"goal": 2, "collision": 1})
        self.assertAlmostEqual(ours["length"], (1.2 + 1.0) / 2)
        self.assertAlmostEqual(ours["closest"], (0.8 + 0.4) / 2)
        self.assertEqual((table[("move_base", "tns")]["goals"], table[("internal", "ours")]["trials"]), (1, 1))
        text = pool.markdown(pool.rows(pool.load([a, b])[0]))
        self.assertIn("| hill | move_base | ours | 500,501 | 3 | 2 | 66.7 [20.8, 93.9] | 1.100 [1.000, 1.200] | "
                      "1.000 [1.000, 1.000] | 0.500 [0.500, 0.500] | 0.60 | – | collision 1, goal 2 |", text)

    def test_time_relative_to_ours_and_stability_with_intervals(self):
        # Ours reached trials 1-3 in 10, 20 and 40 s; TNS reached 1 and 2 in 15 and 20 s (t_rel on
        # those two: 35 / 30) and collided on 3, which does not count for time.
        ours = [trial(500, 1, "ours", "goal", time=10.0), trial(500, 2, "ours", "goal", time=20.0),
                trial(500, 3, "ours", "goal", time=40.0)]
        tns = [trial(500, 1, "tns", "goal", time=15.0, stability=0.4, imu_samples=100),
               trial(500, 2, "tns", "goal", time=20.0, stability=0.8, imu_samples=300),
               trial(500, 3, "tns", "collision", time=5.0, stability=0.0, imu_samples=0)]
        table = {r["method"]: r for r in pool.rows(pool.load([self.write("a.json", ours + tns)])[0])}
        self.assertAlmostEqual(table["tns"]["t_rel"], 35.0 / 30.0)
        lo, hi = table["tns"]["t_rel_ci"]
        self.assertTrue(1.0 <= lo < 35.0 / 30.0 < hi <= 1.5, (lo, hi))  # the pairs alone: 1.5 and 1.0
        self.assertEqual(table["ours"]["t_rel_ci"], (1.0, 1.0))
        self.assertAlmostEqual(table["tns"]["stability"], (0.4 * 100 + 0.8 * 300) / 400)  # weighted by samples
        lo, hi = table["tns"]["stability_ci"]
        self.assertTrue(0.4 <= lo < 0.7 < hi <= 0.8, (lo, hi))
        self.assertEqual(pool.bootstrap(0, lambda c: 1.0, 1), None)
        self.assertIsNone(table["tns"]["tilt"])  # not recorded

    def test_largest_tilt_only_where_every_trial_recorded_it(self):
        ts = [trial(500, 1, "ours", "goal", tilt=12.0), trial(500, 2, "ours", "rollover", tilt=50.0),
              trial(500, 3, "ours", "goal", tilt=31.0), trial(500, 1, "tns", "goal", tilt=10.0),
              trial(500, 2, "tns", "goal")]
        table = {r["method"]: r for r in pool.rows(pool.load([self.write("a.json", ts)])[0])}
        self.assertEqual(table["ours"]["tilt"], (31.0, 2))
        self.assertIsNone(table["tns"]["tilt"])
        self.assertIn("| 31.0 (2) |", pool.markdown(pool.rows(pool.load([self.write("b.json", ts)])[0])))
        # The interval is the bootstrap's, not a fixed spread: a constant statistic has none.
        self.assertEqual(pool.bootstrap(5, lambda c: 2.0, 1), (2.0, 2.0))

    def test_a_trial_in_two_files_another_draw_or_different_settings_are_refused(self):
        a = self.write("a.json", [trial(500, 1, "ours", "goal")])
        b = self.write("b.json", [trial(500, 1, "ours", "collision")])
        with self.assertRaisesRegex(ValueError, "also in an earlier file"):
            pool.load([a, b])
        trials, replaced = pool.load([a, b], replace=True)
        self.assertEqual((len(trials), replaced, trials[0]["outcome"]), (1, 1, "collision"))
        moved = self.write("moved.json", [trial(500, 1, "tns", "goal", goal=(10.0, 3.0))])
        with self.assertRaisesRegex(ValueError, "different trial draws"):
            pool.load([a, moved])
        c = self.write("c.json", [trial(501, 1, "ours", "goal")], guard=False)
        with self.assertRaisesRegex(ValueError, "footprint_guard"):
            pool.load([a, c])
        self.assertEqual(pool.main([a, c]), 1)


if __name__ == "__main__":
    unittest.main()
