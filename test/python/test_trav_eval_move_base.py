#!/usr/bin/env python3
"""The trial client of `trav_eval --navigator move_base` without ROS: what its subscribers make of
odometry, IMU and event messages (goal within the tolerance, the first end wins, events only during
a trial, the trajectory every 0.1 s, the IMU's up component), and its refusal of a bad trial list.

usage: test_trav_eval_move_base.py PROJECT_ROOT"""
from __future__ import annotations

import importlib.util
import json
import math
import sys
import tempfile
import unittest
from types import SimpleNamespace as NS

ROOT = sys.argv.pop(1) if len(sys.argv) > 1 else "."
spec = importlib.util.spec_from_file_location("client", f"{ROOT}/tools/trav_eval_move_base.py")
client = importlib.util.module_from_spec(spec)
spec.loader.exec_module(client)


def odom(t, x, y):
    return NS(header=NS(stamp=NS(to_sec=lambda: t)), pose=NS(pose=NS(position=NS(x=x, y=y))))


def imu(a_z, roll):
    q = NS(x=math.sin(roll / 2), y=0.0, z=0.0, w=math.cos(roll / 2))
    return NS(orientation=q, linear_acceleration=NS(z=a_z))


class TrialWatchTest(unittest.TestCase):
    def test_goal_within_tolerance_ends_the_trial_and_the_first_end_wins(self):
        w = client.TrialWatch()
        w.begin((5.0, 0.0), 0.5)
        w.on_odom(odom(1.0, 4.0, 0.0))
        self.assertIsNone(w.end)
        w.on_odom(odom(2.0, 4.6, 0.0))
        self.assertEqual(w.end, "goal")
        self.assertEqual(w.end_stamp, 2.0)
        w.on_event(NS(data="t=2.1 s collision with rock (object 3)"))
        self.assertEqual(w.end, "goal")
        self.assertEqual(w.event, "")

    def test_events_end_a_trial_only_while_it_runs(self):
        w = client.TrialWatch()
        w.on_event(NS(data="t=0.5 s stuck"))  # before any trial
        w.begin((5.0, 0.0), 0.5)
        self.assertIsNone(w.end)
        w.on_odom(odom(3.0, 1.0, 0.0))
        w.on_event(NS(data="t=3.0 s rollover"))
        self.assertEqual((w.end, w.event, w.end_stamp), ("event", "t=3.0 s rollover", 3.0))
        w.begin((1.0, 1.0), 0.5)  # the next trial starts clean
        self.assertEqual((w.end, w.event, w.trajectory, w.imu), (None, "", [], []))

    def test_trajectory_every_tenth_of_a_second_and_imu_up(self):
        w = client.TrialWatch()
        w.begin((50.0, 0.0), 0.5)
        for k in range(10):  # 50 Hz for 0.2 s
            w.on_odom(odom(1.0 + 0.02 * k, 0.01 * k, 0.0))
        self.assertEqual([p[0] for p in w.trajectory], [0.0, 0.05])
        w.on_imu(imu(4.905, math.radians(60)))
        self.assertAlmostEqual(w.imu[0][1], 0.5, places=5)
        self.assertEqual(w.imu[0][0], 4.905)

    def test_the_latest_command_at_each_trajectory_sample(self):
        def twist(v, w):
            return NS(linear=NS(x=v), angular=NS(z=w))
        w = client.TrialWatch()
        w.on_cmd_vel(twist(0.9, 0.0))  # before the trial: not carried into it
        w.begin((50.0, 0.0), 0.5)
        w.on_odom(odom(1.0, 0.0, 0.0))
        w.on_cmd_vel(twist(0.5, -0.25))
        w.on_odom(odom(1.05, 0.0, 0.0))  # between samples: no entry
        w.on_odom(odom(1.1, 0.01, 0.0))
        w.on_cmd_vel(twist(0.0, 1.0))
        w.on_odom(odom(1.25, 0.02, 0.0))
        self.assertEqual(w.commands, [[0.0, 0.0], [0.5, -0.25], [0.0, 1.0]])
        self.assertEqual(len(w.commands), len(w.trajectory))
        w.begin((1.0, 1.0), 0.5)
        self.assertEqual(w.commands, [])

    def test_move_base_warnings_and_errors_during_a_trial_are_kept(self):
        def log(t, level, text, name="/move_base"):
            return NS(header=NS(stamp=NS(to_sec=lambda: t)), level=level, name=name, msg=text)
        w = client.TrialWatch()
        w.on_rosout(log(1.0, 8, "before any trial"))
        w.begin((5.0, 0.0), 0.5, 10.0)
        w.on_rosout(log(10.5, 2, "an info message"))                      # below WARN
        w.on_rosout(log(11.0, 8, "Failed to get a plan.", name="/other"))  # another node
        w.on_rosout(log(12.0, 4, "DWA planner failed to produce path."))
        w.on_rosout(log(12.2, 4, "DWA planner failed to produce path."))  # repeated: counted
        self.assertEqual(w.messages, [[2.0, "warn", "DWA planner failed to produce path.", 2]])
        for k in range(client.MAX_MESSAGES + 2):
            w.on_rosout(log(13.0 + k, 8, f"error {k}"))
        self.assertEqual(len(w.messages), client.MAX_MESSAGES)
        self.assertEqual(w.messages[-1][2], f"error {client.MAX_MESSAGES + 1}")
        self.assertEqual(w.messages[0][2], "error 2")  # the oldest went first
        w.begin((1.0, 1.0), 0.5, 30.0)
        self.assertEqual(w.messages, [])

    def test_bad_trial_list_is_refused_naming_the_key(self):
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump([{"index": 0, "start": [0, 0], "yaw": 0, "goal": [1, 1], "timeout": 60}], f)
        with self.assertRaisesRegex(ValueError, "trial 0 has no 'goal_tolerance'"):
            client.load_trials(f.name)


if __name__ == "__main__":
    unittest.main()
