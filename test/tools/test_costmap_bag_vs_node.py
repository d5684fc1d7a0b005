#!/usr/bin/env python3
"""rostest client: every ~grid that traversability_node publishes while the bag plays equals the
TraversabilityMap that `trav_costmap bag --occupancy-bag` wrote for the same cloud (stamp, frame,
origin, velocity, states; traversability within 1e-5).

usage (from costmap_bag_vs_node.test): test_costmap_bag_vs_node.py OFFLINE_GRIDS.bag
"""
from __future__ import annotations

import sys
import time
import unittest

import numpy as np
import rosbag
import rospy
import rostest

TOPIC = "/traversability_node/grid"


def pose(msg) -> tuple[float, ...]:
    """info.origin as numbers (a message read from a bag is of another class than a received one)."""
    p, q = msg.info.origin.position, msg.info.origin.orientation
    return p.x, p.y, p.z, q.x, q.y, q.z, q.w


class NodeEqualsOffline(unittest.TestCase):
    def test_same_grids(self) -> None:
        from trav_costmap.msg import TraversabilityMap  # generated into the devel space

        expected = [m for _, m, _ in rosbag.Bag(OFFLINE_BAG).read_messages(topics=[TOPIC])]
        self.assertGreater(len(expected), 0, f"{OFFLINE_BAG} has no {TOPIC}")
        got: list = []
        rospy.Subscriber(TOPIC, TraversabilityMap, got.append)
        deadline = time.time() + 90.0
        while len(got) < len(expected) and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.1)
        self.assertEqual(len(got), len(expected), "the node published another number of grids")
        for node, offline in zip(got, expected):
            t = offline.header.stamp.to_sec()
            self.assertEqual(node.header.stamp, offline.header.stamp)
            self.assertEqual(node.header.frame_id, offline.header.frame_id)
            self.assertEqual(pose(node), pose(offline), f"origin at t = {t}")
            self.assertEqual((node.linear_velocity, node.angular_velocity),
                             (offline.linear_velocity, offline.angular_velocity))
            a, b = np.frombuffer(bytes(node.state), np.uint8), np.frombuffer(bytes(offline.state), np.uint8)
            self.assertTrue((a == b).all(), f"states differ at t = {t}")
            known = a == 1
            diff = np.abs(np.array(node.traversability)[known] - np.array(offline.traversability)[known])
            self.assertLessEqual(float(diff.max(initial=0.0)), 1e-5, f"traversability at t = {t}")


if __name__ == "__main__":
    OFFLINE_BAG = [a for a in sys.argv[1:] if not a.startswith("__") and not a.startswith("--")][0]
    rospy.init_node("costmap_bag_vs_node")
    rostest.rosrun("trav_costmap", "costmap_bag_vs_node", NodeEqualsOffline)
