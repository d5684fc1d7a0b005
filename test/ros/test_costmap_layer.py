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
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from tf2_msgs.msg import TFMessage

from test_traversability_node import cloud_msg, ground_with_trunk, robot_tf


MAP_FROM_ODOM = (5.0, -3.0)  # the map frame's odom, offset (no rotation)
TRAIL_CELL = (0.55, 5.05)    # odom: robot-frame (3.05, 0.45), flat ground the layer sees free


def static_map() -> OccupancyGrid:
    """The global costmap's static layer: 200 x 200 cells at (-10, -10), unknown but one occupied
    cell on the trail."""
    m = OccupancyGrid()
    m.header.frame_id = "odom"
    m.info.resolution, m.info.width, m.info.height = 0.1, 200, 200
    m.info.origin.position.x, m.info.origin.position.y = -10.0, -10.0
    m.info.origin.orientation.w = 1.0
    data = [-1] * (200 * 200)
    ix, iy = int((TRAIL_CELL[0] + 10.0) / 0.1), int((TRAIL_CELL[1] + 10.0) / 0.1)
    data[iy * 200 + ix] = 100
    m.data = data
    return m


class CostmapLayerTest(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("costmap_layer_test", anonymous=True)
        self.maps: list[OccupancyGrid] = []
        self.global_maps: list[OccupancyGrid] = []
        self.broken_maps: list[OccupancyGrid] = []
        rospy.Subscriber("/broken_costmap_node/costmap/costmap", OccupancyGrid, self.broken_maps.append)
        rospy.Subscriber("/costmap_node/costmap/costmap", OccupancyGrid, self.maps.append)
        rospy.Subscriber("/global_costmap_node/costmap/costmap", OccupancyGrid, self.global_maps.append)
        self.map_frame_maps: list[OccupancyGrid] = []
        rospy.Subscriber("/map_costmap_node/costmap/costmap", OccupancyGrid, self.map_frame_maps.append)
        self.map_pub = rospy.Publisher("/test_map", OccupancyGrid, queue_size=1, latch=True)
        self.map_pub.publish(static_map())
        self.diagnostics: dict[str, dict[str, str]] = {}
        self.levels: dict[str, tuple[int, str]] = {}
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
            self.levels[status.name] = (status.level, status.message)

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
            tf = robot_tf(stamp)
            m = TransformStamped()
            m.header.stamp, m.header.frame_id, m.child_frame_id = stamp, "map", "odom"
            m.transform.translation.x, m.transform.translation.y = MAP_FROM_ODOM
            m.transform.rotation.w = 1.0
            tf.transforms.append(m)
            self.tf_pub.publish(tf)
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
        # combination_method given as the string "max": the static layer's lethal cell under the
        # layer's free trail stays lethal (overwrite would free it), and the trail around it is free.
        self.assertEqual(self.cell(g, *TRAIL_CELL), 100, "the layer overwrote the static layer's lethal cell")
        self.assertEqual(self.cell(g, TRAIL_CELL[0] + 0.3, TRAIL_CELL[1]), 0)
        # In the map frame (map -> odom offset by MAP_FROM_ODOM) the trunk lies where tf puts it.
        mx, my = MAP_FROM_ODOM
        mm = self.wait_for(lambda m: self.cell(m, mx + 1.0 - 1.05, my + 2.0 + 2.05) == 100, maps=self.map_frame_maps)
        self.assertIsNotNone(mm, "the trunk never became lethal in the map-frame costmap")
        self.assertEqual(mm.header.frame_id, "map")
        self.assertEqual(self.cell(mm, mx + 1.0, my + 2.0 + 3.5), 0)            # the trail ahead: free
        self.assertEqual(self.cell(mm, 1.0 - 1.05, 2.0 + 2.05), -1)              # the odom place: nothing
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
        # Staleness through costmap_2d_node (expected_update_rate 1 s): no cloud for 2.5 s is a WARN,
        # and the next usable cloud makes the layer's source OK again.
        name = next(n for n in self.levels if n.startswith("/costmap_node/costmap/traversability"))
        self.wait_for(lambda m: self.levels[name][0] == DiagnosticStatus.OK, timeout=10)
        self.assertEqual(self.levels[name][0], DiagnosticStatus.OK, self.levels[name])
        time.sleep(2.5)
        level, message = self.levels[name]
        self.assertEqual(level, DiagnosticStatus.WARN, f"no cloud for 2.5 s but {message!r}")
        self.assertTrue(message.startswith("stale"), message)
        self.wait_for(lambda m: self.levels[name][0] == DiagnosticStatus.OK, timeout=10)
        self.assertEqual(self.levels[name][0], DiagnosticStatus.OK, self.levels[name])

if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "costmap_layer_test", CostmapLayerTest, sys.argv)
