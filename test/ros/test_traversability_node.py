#!/usr/bin/env python3
"""rostest client for traversability_node: a known cloud gives the expected OccupancyGrid cells and
the lossless ~grid (trav_costmap/TraversabilityMap); each malformed cloud (missing field, all NaN,
empty, unlabelled) is rejected and counted on /diagnostics, publishes nothing, and never stops the
node; a 5-million-point cloud still gives a grid."""
from __future__ import annotations

import math
import struct
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import PointCloud2, PointField
from diagnostic_msgs.msg import DiagnosticArray
from tf2_msgs.msg import TFMessage

GROUND, TRUNK = 1, 8
GROUND_RGB, TRUNK_RGB = (139 << 16) | (90 << 8) | 43, (200 << 16) | (30 << 8) | 30


def cloud_msg(points: np.ndarray, stamp: rospy.Time, fields: tuple[str, ...] = ("x", "y", "z", "rgb", "label"),
              frame: str = "camera") -> PointCloud2:
    """points: (N, 5) float array x, y, z, packed rgb, label."""
    offsets = {"x": 0, "y": 4, "z": 8, "rgb": 12, "label": 16}
    n = points.shape[0]
    buf = np.zeros((n, 20), dtype=np.uint8)
    buf[:, 0:12] = points[:, 0:3].astype(np.float32).view(np.uint8).reshape(n, 12)
    buf[:, 12:16] = points[:, 3].astype(np.uint32).view(np.uint8).reshape(n, 4)
    buf[:, 16:20] = points[:, 4].astype(np.uint32).view(np.uint8).reshape(n, 4)
    msg = PointCloud2()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.height, msg.width = 1, n
    types = {"x": PointField.FLOAT32, "y": PointField.FLOAT32, "z": PointField.FLOAT32,
             "rgb": PointField.FLOAT32, "label": PointField.UINT32}
    msg.fields = [PointField(name=f, offset=offsets[f], datatype=types[f], count=1) for f in fields]
    msg.point_step, msg.row_step = 20, 20 * n
    msg.is_dense = False
    msg.data = buf.tobytes()
    return msg


def ground_with_trunk() -> np.ndarray:
    """Ground over x in [0, 5], y in [-2.5, 2.5] (camera frame = robot frame), a trunk at (2, 1)."""
    xs, ys = np.meshgrid(np.arange(0.025, 5.0, 0.05), np.arange(-2.475, 2.5, 0.05))
    ground = np.stack([xs.ravel(), ys.ravel(), np.full(xs.size, -0.13), np.full(xs.size, GROUND_RGB),
                       np.full(xs.size, GROUND)], axis=1)
    z = np.arange(-0.13, 1.5, 0.02)
    trunk = np.stack([np.full(z.size, 2.05), np.full(z.size, 1.05), z, np.full(z.size, TRUNK_RGB),
                      np.full(z.size, TRUNK)], axis=1)
    return np.concatenate([ground, trunk])


def robot_tf(stamp: rospy.Time) -> TFMessage:
    """odom → base_link: the robot at (1, 2) facing +y; base_link → camera: identity."""
    a = TransformStamped()
    a.header.stamp, a.header.frame_id, a.child_frame_id = stamp, "odom", "base_link"
    a.transform.translation.x, a.transform.translation.y = 1.0, 2.0
    a.transform.rotation.z, a.transform.rotation.w = math.sin(math.pi / 4), math.cos(math.pi / 4)
    b = TransformStamped()
    b.header.stamp, b.header.frame_id, b.child_frame_id = stamp, "base_link", "camera"
    b.transform.rotation.w = 1.0
    return TFMessage([a, b])


class TraversabilityNodeTest(unittest.TestCase):
    def setUp(self) -> None:
        if not rospy.core.is_initialized():  # once per process: each test's setUp comes here
            rospy.init_node("traversability_node_test", anonymous=True)
        from trav_costmap.msg import TraversabilityMap  # generated into the devel space
        self.grids: list[OccupancyGrid] = []
        self.float_grids: list = []
        self.counts: dict[str, int] = {}
        self.diagnostics_seen = 0
        rospy.Subscriber("/traversability_node/traversability", OccupancyGrid, self.grids.append)
        rospy.Subscriber("/traversability_node/grid", TraversabilityMap, self.float_grids.append)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics)
        self.cloud_pub = rospy.Publisher("/camera/points", PointCloud2, queue_size=1)
        self.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=1)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        deadline = time.time() + 30
        while self.cloud_pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        self.assertGreater(self.cloud_pub.get_num_connections(), 0, "traversability_node did not subscribe")

    def on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name.startswith("/traversability_node"):
                self.counts = {kv.key: int(kv.value) for kv in status.values if kv.value.isdigit()}
                self.diagnostics_seen += 1

    def wait_until_idle(self) -> None:
        """Waits for two diagnostics (1 Hz) in a row with the same counts and every received cloud
        accounted for, so that no cloud of an earlier send() is still queued or being predicted
        (its prediction would be taken for the next cloud's)."""
        deadline = time.time() + 90  # a ThreadSanitizer build is ~10x slower
        last, seq = None, self.diagnostics_seen
        while time.time() < deadline:
            if self.diagnostics_seen != seq:
                seq, counts = self.diagnostics_seen, dict(self.counts)
                outcomes = sum(n for key, n in counts.items() if key != "received")
                if counts and counts.get("received") == outcomes and counts == last:
                    return
                last = counts
            time.sleep(0.05)
        self.fail(f"the node did not become idle within 90 s: {self.counts}")

    def reject(self, msg: PointCloud2, reason: str) -> None:
        """Sends one bad cloud and waits until the node counts it under `reason`, publishing nothing."""
        self.wait_until_idle()
        before, grids = dict(self.counts), len(self.float_grids)
        self.publish_tf(msg.header.stamp)
        self.cloud_pub.publish(msg)
        deadline = time.time() + 10
        while self.counts.get(reason, 0) <= before.get(reason, 0) and time.time() < deadline:
            time.sleep(0.1)
        self.assertEqual(self.counts.get(reason, 0), before.get(reason, 0) + 1, f"not counted as {reason}: {self.counts}")
        self.assertEqual(self.counts.get("predicted"), before.get("predicted"), f"{reason} cloud was predicted")
        self.assertEqual(len(self.float_grids), grids, f"a grid was published for a {reason} cloud")

    def publish_tf(self, stamp: rospy.Time) -> None:
        self.tf_pub.publish(robot_tf(stamp))

    def publish_pose(self, stamp: rospy.Time) -> None:
        """tf and odometry (0.5 m/s ahead) at `stamp`, as a robot publishes them beside its cloud."""
        self.publish_tf(stamp)
        odom = Odometry()
        odom.header.stamp, odom.header.frame_id, odom.child_frame_id = stamp, "odom", "base_link"
        odom.twist.twist.linear.x = 0.5
        self.odom_pub.publish(odom)

    def send(self, make_msg, settle: float = 0.3, timeout: float = 10.0) -> OccupancyGrid | None:
        """Publishes tf + odom + a cloud until a new grid arrives (or `timeout` seconds pass)."""
        before = len(self.grids)
        deadline = time.time() + timeout
        while time.time() < deadline:
            stamp = rospy.Time.now()
            self.publish_pose(stamp)
            time.sleep(0.05)
            self.cloud_pub.publish(make_msg(stamp))
            time.sleep(settle)
            if len(self.grids) > before:
                return self.grids[-1]
        return None

    def send_once(self, msg_of_stamp, timeout: float) -> OccupancyGrid | None:
        """Publishes tf + odom + one cloud and waits up to `timeout` seconds for its grid. For a cloud
        that takes the node long (a 5-million-point one under ThreadSanitizer on a busy machine: more
        than tf's 10 s cache): publishing again would supersede it, and the newer tf would push the
        cloud's own transform out of the node's buffer before the worker gets to it."""
        self.wait_until_idle()
        before = len(self.grids)
        stamp = rospy.Time.now()
        self.publish_pose(stamp)
        time.sleep(0.05)
        self.cloud_pub.publish(msg_of_stamp(stamp))
        deadline = time.time() + timeout
        while time.time() < deadline and len(self.grids) == before:
            time.sleep(0.1)
        return self.grids[-1] if len(self.grids) > before else None

    def cell_at(self, grid: OccupancyGrid, x: float, y: float) -> int:
        """Value of the grid cell containing odom point (x, y); the grid is rotated by its origin."""
        o = grid.info.origin
        yaw = 2 * math.atan2(o.orientation.z, o.orientation.w)
        dx, dy = x - o.position.x, y - o.position.y
        lx = math.cos(yaw) * dx + math.sin(yaw) * dy
        ly = -math.sin(yaw) * dx + math.cos(yaw) * dy
        ix, iy = int(lx // grid.info.resolution), int(ly // grid.info.resolution)
        return grid.data[iy * grid.info.width + ix]

    def test_grid_then_malformed_clouds(self) -> None:
        pts = ground_with_trunk()
        grid = self.send(lambda s: cloud_msg(pts, s))
        self.assertIsNotNone(grid, "no OccupancyGrid published")
        self.assertEqual(grid.header.frame_id, "odom")
        self.assertEqual((grid.info.width, grid.info.height), (100, 100))
        self.assertAlmostEqual(grid.info.resolution, 0.1, places=5)
        data = np.array(grid.data)
        self.assertGreater(np.count_nonzero(data >= 0), 2000)  # the observed half-window
        self.assertGreater(np.count_nonzero(data == -1), 4000)  # behind the robot: never seen
        # Robot at (1, 2) facing +y: robot-frame (x, y) is odom (1 − y, 2 + x).
        ahead = self.cell_at(grid, 1.0 - 0.0, 2.0 + 3.5)                 # flat ground ahead
        if rospy.get_param("/traversability_node/method") == "tns":
            self.assertLessEqual(ahead, 5)                                 # TNS: free
        else:
            self.assertTrue(0 <= ahead < 100, ahead)                       # network: known, not lethal
        self.assertEqual(self.cell_at(grid, 1.0 - 1.05, 2.0 + 2.05), 100)    # the trunk: lethal
        self.assertEqual(self.cell_at(grid, 1.0 + 0.0, 2.0 - 2.0), -1)       # behind: unknown

        # The lossless grid: the same cells as floats, lethal cells as LETHAL.
        self.assertTrue(self.float_grids, "no trav_costmap/TraversabilityMap published")
        g = self.float_grids[-1]
        self.assertEqual(g.header.frame_id, "odom")
        self.assertEqual(len(g.traversability), g.info.width * g.info.height)
        t = np.array(g.traversability, dtype=np.float32)
        state = np.frombuffer(bytes(g.state), dtype=np.uint8) if isinstance(g.state, bytes) else np.array(g.state)
        self.assertEqual(int(np.count_nonzero(state == g.UNKNOWN)), int(np.count_nonzero(data == -1)))
        self.assertTrue(np.all(np.isnan(t[state == g.UNKNOWN])))
        self.assertGreater(int(np.count_nonzero(state == g.LETHAL)), 0)
        known = state == g.TRAVERSABLE
        self.assertTrue(np.all((t[known] >= 0) & (t[known] <= 1)))

        # Malformed input, one cloud at a time: each is rejected and counted, and nothing is published.
        self.reject(cloud_msg(pts, rospy.Time.now(), fields=("x", "z", "rgb", "label")), "malformed")
        nan = pts.copy()
        nan[:, 0:3] = np.nan
        self.reject(cloud_msg(nan, rospy.Time.now()), "no_finite_points")
        self.reject(cloud_msg(pts[:0], rospy.Time.now()), "no_finite_points")
        unlabelled = pts.copy()
        unlabelled[:, 4] = 0
        self.reject(cloud_msg(unlabelled, rospy.Time.now()), "unlabelled")
        # A cloud with some NaN points is fine: the finite ones are used.
        partly = pts.copy()
        partly[::3, 0:3] = np.nan
        self.assertIsNotNone(self.send(lambda s: cloud_msg(partly, s)), "no grid for a partly-NaN cloud")
        huge = np.tile(pts, (5_000_000 // len(pts) + 1, 1))[:5_000_000]
        # (A ThreadSanitizer build takes tens of seconds over it.)
        grid = self.send_once(lambda s: cloud_msg(huge, s), timeout=150.0)
        self.assertIsNotNone(grid, f"no grid after a 5-million-point cloud: {self.counts}")
        # Without the label field the classes come from the display colours: the trunk stays lethal.
        grid = self.send(lambda s: cloud_msg(pts, s, fields=("x", "y", "z", "rgb")), timeout=30.0)
        self.assertIsNotNone(grid, "no grid for a cloud without labels")
        self.assertEqual(self.cell_at(grid, 1.0 - 1.05, 2.0 + 2.05), 100)
        grid = self.send(lambda s: cloud_msg(pts, s), timeout=30.0)
        self.assertIsNotNone(grid, "the node stopped working after malformed clouds")

    def test_superseded_clouds_are_counted(self) -> None:
        """Clouds arriving faster than the node predicts supersede the one waiting: each cloud the
        node receives is counted once (received = predicted + superseded + rejected). A burst sent
        back to back arrives faster than any prediction; roscpp's transport may drop some of it
        before the node sees them (its queue is 10 clouds), so not every cloud sent is received."""
        burst = rospy.Publisher("/camera/points", PointCloud2, queue_size=50)
        deadline = time.time() + 30
        while burst.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        big = np.tile(ground_with_trunk(), (400_000 // len(ground_with_trunk()) + 1, 1))[:400_000]
        stamp = rospy.Time.now()
        self.publish_tf(stamp)
        msg = cloud_msg(big, stamp)
        self.wait_until_idle()
        before = dict(self.counts)
        sent = 12
        for _ in range(sent):
            burst.publish(msg)
        self.wait_until_idle()
        delta = {k: self.counts.get(k, 0) - before.get(k, 0) for k in self.counts}
        self.assertGreaterEqual(delta.get("received", 0), 3, f"the burst never reached the node: {delta}")
        self.assertGreater(delta.get("superseded", 0), 0, f"{sent} clouds back to back superseded none: {delta}")
        self.assertGreater(delta.get("predicted", 0), 0, delta)
        self.assertEqual(sum(n for k, n in delta.items() if k != "received"), delta["received"], delta)

if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "traversability_node_test", TraversabilityNodeTest, sys.argv)
