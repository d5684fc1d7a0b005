#!/usr/bin/env python3
"""tools/pool_trials.py: Wilson intervals against known values, trials of several runs pooled per
scene, navigator and method, the refusal of a trial that is in two files (or its replacement with
--replace) and of runs with different settings.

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


def trial(seed, n, method, outcome, navigator="move_base", scene="hill", length=11.0, straight=10.0, closest=0.8):
    return {"scene": scene, "seed": seed, "trial": n, "navigator": navigator, "method": method,
            "outcome": outcome, "success": outcome == "goal", "length": length, "straight": straight,
            "closest_obstacle": closest}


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
        self.assertIn("| hill | move_base | ours | 500,501 | 3 | 2 | 66.7 [20.8, 93.9] | 1.100 | 0.60 | collision 1, goal 2 |",
                      text)

    def test_a_trial_in_two_files_or_different_settings_are_refused(self):
        a = self.write("a.json", [trial(500, 1, "ours", "goal")])
        b = self.write("b.json", [trial(500, 1, "ours", "collision")])
        with self.assertRaisesRegex(ValueError, "also in an earlier file"):
            pool.load([a, b])
        trials, replaced = pool.load([a, b], replace=True)
        self.assertEqual((len(trials), replaced, trials[0]["outcome"]), (1, 1, "collision"))
        c = self.write("c.json", [trial(501, 1, "ours", "goal")], guard=False)
        with self.assertRaisesRegex(ValueError, "footprint_guard"):
            pool.load([a, c])
        self.assertEqual(pool.main([a, c]), 1)


if __name__ == "__main__":
    unittest.main()
