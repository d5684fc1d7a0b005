#!/usr/bin/env python3
"""rostest client: costmap_2d_node with trav_costmap/TraversabilityLayer publishes the costs the
layer predicts (trunk lethal, flat ground free, unseen cells unknown); a malformed or all-NaN cloud
is counted as rejected on /diagnostics and the layer keeps working."""
from __future__ import annotations

import sys
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid, Odometry
from diagnostic_msgs.msg import DiagnosticArray
from tf2_msgs.msg import TFMessage

from test_traversability_node import cloud_msg, ground_with_trunk, robot_tf


class CostmapLayerTest(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("costmap_layer_test", anonymous=True)
        self.maps: list[OccupancyGrid] = []
        self.global_maps: list[OccupancyGrid] = []
        self.broken_maps: list[OccupancyGrid] = []
        rospy.Subscriber("/broken_costmap_node/costmap/costmap", OccupancyGrid, self.broken_maps.append)
        rospy.Subscriber("/costmap_node/costmap/costmap", OccupancyGrid, self.maps.append)
        rospy.Subscriber("/global_costmap_node/costmap/costmap", OccupancyGrid, self.global_maps.append)
        self.diagnostics: dict[str, dict[str, str]] = {}
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        self.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=1)
        from sensor_msgs.msg import PointCloud2
        self.cloud_pub = rospy.Publisher("/camera/points", PointCloud2, queue_size=1)
        self.running = True
        self.tf_thread = threading.Thread(target=self.publish_tf_loop, daemon=True)
        self.tf_thread.start()

    def tearDown(self) -> None:
        self.running = False

    def on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            self.diagnostics[status.name] = {kv.key: kv.value for kv in status.values}

    def layer_count(self, key: str) -> int:
        """A count of the rolling costmap's layer from /diagnostics (-1 before the first report)."""
        for name, values in self.diagnostics.items():
            if name.startswith("/costmap_node/costmap/traversability"):
                return int(values.get(key, -1))
        return -1

    def publish_tf_loop(self) -> None:
        # tf and odometry at 20 Hz.
        while self.running and not rospy.is_shutdown():
            stamp = rospy.Time.now()
            self.tf_pub.publish(robot_tf(stamp))
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id, odom.child_frame_id = stamp, "odom", "base_link"
            self.odom_pub.publish(odom)
            time.sleep(0.05)

    def cell(self, m: OccupancyGrid, x: float, y: float) -> int:
        ix = int((x - m.info.origin.position.x) / m.info.resolution)
        iy = int((y - m.info.origin.position.y) / m.info.resolution)
        return m.data[iy * m.info.width + ix]

    def wait_for(self, predicate, timeout: float = 30.0, maps: list | None = None) -> OccupancyGrid | None:
        maps = self.maps if maps is None else maps
        deadline = time.time() + timeout
        pts = ground_with_trunk()
        while time.time() < deadline:
            self.cloud_pub.publish(cloud_msg(pts, rospy.Time.now()))
            time.sleep(0.4)
            if maps and predicate(maps[-1]):
                return maps[-1]
        return None

    def test_layer_costs(self) -> None:
        # Robot-frame (x, y) is odom (1 − y, 2 + x).
        m = self.wait_for(lambda m: self.cell(m, 1.0 - 1.05, 2.0 + 2.05) == 100)
        self.assertIsNotNone(m, "the trunk never became lethal in the published costmap")
        self.assertEqual(m.header.frame_id, "odom")
        self.assertEqual(self.cell(m, 1.0 - 0.0, 2.0 + 3.5), 0)    # flat ground ahead: free
        self.assertEqual(self.cell(m, 1.0 + 0.0, 2.0 - 2.5), -1)   # behind the robot: never observed
        data = np.array(m.data)
        self.assertGreater(np.count_nonzero(data == 0), 1000)
        # The static global costmap holds the same frame at the same place.
        g = self.wait_for(lambda m: self.cell(m, 1.0 - 1.05, 2.0 + 2.05) == 100, maps=self.global_maps)
        self.assertIsNotNone(g, "the trunk never became lethal in the static global costmap")
        self.assertEqual((g.info.width, g.info.height), (200, 200))
        self.assertEqual(self.cell(g, 1.0 - 0.0, 2.0 + 3.5), 0)
        self.assertEqual(self.cell(g, 8.0, -8.0), -1)
        # combination_method given as the string "max" survives dynamic_reconfigure's start-up, and
        # the default is maximum (1), as for costmap_2d's own layers.
        self.assertEqual(rospy.get_param("/global_costmap_node/costmap/traversability/combination_method"), 1)
        self.assertEqual(rospy.get_param("/costmap_node/costmap/traversability/combination_method"), 1)
        # The layer with a missing weights file contributes nothing, and its costmap keeps publishing.
        n = len(self.broken_maps)
        self.wait_for(lambda m: len(self.broken_maps) > n + 2, timeout=10)
        self.assertGreater(len(self.broken_maps), n + 2, "the costmap with a broken layer stopped publishing")
        self.assertTrue(all(v == -1 for v in self.broken_maps[-1].data))
        # A malformed cloud and an all-NaN cloud are rejected and counted; the layer keeps working.
        deadline = time.time() + 10
        while self.layer_count("malformed") < 0 and time.time() < deadline:
            time.sleep(0.2)
        malformed, nan = self.layer_count("malformed"), self.layer_count("no_finite_points")
        self.assertGreaterEqual(malformed, 0, "the layer published no diagnostics")
        self.cloud_pub.publish(cloud_msg(ground_with_trunk(), rospy.Time.now(), fields=("x", "z", "rgb", "label")))
        time.sleep(0.5)
        all_nan = ground_with_trunk()
        all_nan[:, 0:3] = np.nan
        self.cloud_pub.publish(cloud_msg(all_nan, rospy.Time.now()))
        deadline = time.time() + 10
        while (self.layer_count("malformed") <= malformed or self.layer_count("no_finite_points") <= nan) \
                and time.time() < deadline:
            time.sleep(0.2)
        self.assertEqual(self.layer_count("malformed"), malformed + 1, "the malformed cloud was not rejected")
        self.assertEqual(self.layer_count("no_finite_points"), nan + 1, "the all-NaN cloud was not rejected")
        m = self.wait_for(lambda m: self.cell(m, 1.0 - 1.05, 2.0 + 2.05) == 100, timeout=10)
        self.assertIsNotNone(m, "costmap_2d_node stopped publishing after bad clouds")

if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "costmap_layer_test", CostmapLayerTest, sys.argv)
