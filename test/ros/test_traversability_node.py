#!/usr/bin/env python3
"""rostest client for traversability_node: a known cloud gives the expected OccupancyGrid cells;
malformed clouds (missing fields, NaN, empty, 5 million points) give warnings, never a crash."""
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
        rospy.init_node("traversability_node_test", anonymous=True)
        self.grids: list[OccupancyGrid] = []
        rospy.Subscriber("/traversability_node/traversability", OccupancyGrid, self.grids.append)
        self.cloud_pub = rospy.Publisher("/camera/points", PointCloud2, queue_size=1)
        self.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=1)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        deadline = time.time() + 30
        while self.cloud_pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        self.assertGreater(self.cloud_pub.get_num_connections(), 0, "traversability_node did not subscribe")

    def publish_tf(self, stamp: rospy.Time) -> None:
        self.tf_pub.publish(robot_tf(stamp))

    def send(self, make_msg, settle: float = 0.3) -> OccupancyGrid | None:
        """Publishes tf + odom + a cloud until a new grid arrives (or 10 s pass)."""
        before = len(self.grids)
        deadline = time.time() + 10
        while time.time() < deadline:
            stamp = rospy.Time.now()
            self.publish_tf(stamp)
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id, odom.child_frame_id = stamp, "odom", "base_link"
            odom.twist.twist.linear.x = 0.5
            self.odom_pub.publish(odom)
            time.sleep(0.05)
            self.cloud_pub.publish(make_msg(stamp))
            time.sleep(settle)
            if len(self.grids) > before:
                return self.grids[-1]
        return None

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

        # Malformed input: the node warns and keeps working.
        no_y = cloud_msg(pts, rospy.Time.now(), fields=("x", "z", "rgb", "label"))
        self.cloud_pub.publish(no_y)
        nan = pts.copy()
        nan[::3, 0:3] = np.nan
        self.cloud_pub.publish(cloud_msg(nan, rospy.Time.now()))
        self.cloud_pub.publish(cloud_msg(pts[:0], rospy.Time.now()))
        time.sleep(0.5)
        huge = np.tile(pts, (5_000_000 // len(pts) + 1, 1))[:5_000_000]
        grid = self.send(lambda s: cloud_msg(huge, s), settle=2.0)
        self.assertIsNotNone(grid, "no grid after a 5-million-point cloud")
        # Without the label field the classes come from the display colours: the trunk stays lethal.
        grid = self.send(lambda s: cloud_msg(pts, s, fields=("x", "y", "z", "rgb")))
        self.assertIsNotNone(grid, "no grid for a cloud without labels")
        self.assertEqual(self.cell_at(grid, 1.0 - 1.05, 2.0 + 2.05), 100)
        grid = self.send(lambda s: cloud_msg(pts, s))
        self.assertIsNotNone(grid, "the node stopped working after malformed clouds")


if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "traversability_node_test", TraversabilityNodeTest, sys.argv)
