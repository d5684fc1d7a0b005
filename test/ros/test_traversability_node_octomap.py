#!/usr/bin/env python3
"""rostest client for traversability_node with `accumulate: octomap` (traversability_node_octomap.test):
two clouds of one standing robot that see two different strips of ground. Accumulated, the second
grid knows both strips (the first cloud's strip stays in the map); with `accumulate: none` (the same
client, param ~accumulate false) it knows only the second strip. A trunk seen in the first cloud and
seen through (its place crossed by rays to ground behind it) in a third cloud is cleared."""
from __future__ import annotations

import sys
import unittest

import numpy as np
import rospy
import rostest

from test_traversability_node import GROUND, GROUND_RGB, TRUNK, TRUNK_RGB, TraversabilityNodeTest, cloud_msg


def strip(y0: float, y1: float) -> np.ndarray:
    """Ground (z = -0.13 in the camera frame) over x in [0.5, 4.5], y in [y0, y1]."""
    xs, ys = np.meshgrid(np.arange(0.525, 4.5, 0.05), np.arange(y0 + 0.025, y1, 0.05))
    return np.stack([xs.ravel(), ys.ravel(), np.full(xs.size, -0.13), np.full(xs.size, GROUND_RGB),
                     np.full(xs.size, GROUND)], axis=1)


def wall(x: float, y0: float, y1: float, top: float) -> np.ndarray:
    """A vertical face at x over y in [y0, y1], z from the ground to `top` (seen through the trunk's place)."""
    ys, zs = np.meshgrid(np.arange(y0 + 0.025, y1, 0.05), np.arange(-0.13, top, 0.05))
    return np.stack([np.full(ys.size, x), ys.ravel(), zs.ravel(), np.full(ys.size, GROUND_RGB),
                     np.full(ys.size, GROUND)], axis=1)


def trunk(x: float, y: float) -> np.ndarray:
    z = np.arange(-0.13, 1.5, 0.02)
    return np.stack([np.full(z.size, x), np.full(z.size, y), z, np.full(z.size, TRUNK_RGB),
                     np.full(z.size, TRUNK)], axis=1)


class AccumulationTest(TraversabilityNodeTest):
    def known(self, grid, x_robot: float, y_robot: float) -> bool:
        # Robot at (1, 2) facing +y: robot-frame (x, y) is odom (1 - y, 2 + x).
        return self.cell_at(grid, 1.0 - y_robot, 2.0 + x_robot) >= 0

    def test_accumulates_and_clears(self) -> None:
        accumulate = rospy.get_param("~accumulate")
        left = np.concatenate([strip(1.0, 2.0), trunk(3.05, 1.55)])
        first = self.send(lambda s: cloud_msg(left, s))
        self.assertIsNotNone(first, "no grid for the first cloud")
        self.assertTrue(self.known(first, 2.0, 1.5))
        self.assertEqual(self.cell_at(first, 1.0 - 1.55, 2.0 + 3.05), 100, "the trunk is lethal")
        self.wait_until_idle()
        right = strip(-2.0, -1.0)
        second = self.send(lambda s: cloud_msg(right, s))
        self.assertIsNotNone(second, "no grid for the second cloud")
        self.assertTrue(self.known(second, 2.0, -1.5), "the second strip is known")
        if accumulate:
            self.assertTrue(self.known(second, 2.0, 1.5), "accumulated: the first strip stays known")
            self.assertEqual(self.cell_at(second, 1.0 - 1.55, 2.0 + 3.05), 100, "accumulated: the trunk stays")
        else:
            self.assertFalse(self.known(second, 2.0, 1.5), "each cloud alone: the first strip is gone")
            return
        # The trunk leaves: the ground where it stood and a face behind it (rays to the face cross its
        # whole height), seen a few times (one hit is undone by about three misses).
        behind = np.concatenate([strip(1.0, 2.0), wall(4.6, 1.0, 2.6, 3.0)])
        for _ in range(5):
            self.wait_until_idle()
            third = self.send(lambda s: cloud_msg(behind, s))
            self.assertIsNotNone(third)
        self.assertLess(self.cell_at(third, 1.0 - 1.55, 2.0 + 3.05), 100, "the trunk was not cleared by the rays")


# Only this file's test: the base class brings setUp and the helpers, not its own tests.
for _name in dir(TraversabilityNodeTest):
    if _name.startswith("test"):
        setattr(AccumulationTest, _name, None)


if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "traversability_node_octomap_test", AccumulationTest, sys.argv)
