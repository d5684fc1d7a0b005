#!/usr/bin/env python3
"""rostest client for traversability_node's ~grid_map (grid_map_msgs/GridMap): for the robot facing
+y and turned by 30°, every cell of each layer, read with grid_map's layout (column-major, index 0 at
the maximum x and y corner, cell centre = pose + length / 2 − (index + 0.5) × resolution), has the
traversability and state of the ~grid cell (trav_costmap/TraversabilityMap, row-major, turned by its
origin) under its centre, with the same stamp and frame; with ~publish_grid_map false there is no
~grid_map."""
from __future__ import annotations

import math
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2
from tf2_msgs.msg import TFMessage

from test_traversability_node import cloud_msg, ground_with_trunk


def robot_tf(stamp: rospy.Time, yaw: float) -> TFMessage:
    """odom → base_link: the robot at (1, 2) with heading `yaw`; base_link → camera: identity."""
    a = TransformStamped()
    a.header.stamp, a.header.frame_id, a.child_frame_id = stamp, "odom", "base_link"
    a.transform.translation.x, a.transform.translation.y = 1.0, 2.0
    a.transform.rotation.z, a.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    b = TransformStamped()
    b.header.stamp, b.header.frame_id, b.child_frame_id = stamp, "base_link", "camera"
    b.transform.rotation.w = 1.0
    return TFMessage([a, b])


def layer(msg, name: str) -> np.ndarray:
    """A layer as an array indexed [i, j] (i along x, j along y), read as grid_map_ros reads it."""
    array = msg.data[msg.layers.index(name)]
    dim = array.layout.dim
    assert [d.label for d in dim] == ["column_index", "row_index"], [d.label for d in dim]
    size_y, size_x = dim[0].size, dim[1].size
    data = np.asarray(array.data[array.layout.data_offset:], dtype=np.float32)
    assert data.size == size_x * size_y, (data.size, size_x, size_y)
    return data.reshape(size_y, size_x).T  # column-major: element j * size_x + i


def expected_from_grid(grid, centres_x: np.ndarray, centres_y: np.ndarray) -> tuple[np.ndarray, ...]:
    """The ~grid cell under each point (odom frame): its traversability and state (NaN, 0 outside),
    and whether the point lies on a cell edge (within 1e-6 cells: either neighbour is right)."""
    o = grid.info.origin
    yaw = 2 * math.atan2(o.orientation.z, o.orientation.w)
    dx, dy = centres_x - o.position.x, centres_y - o.position.y
    lx = math.cos(yaw) * dx + math.sin(yaw) * dy
    ly = -math.sin(yaw) * dx + math.cos(yaw) * dy
    ux, uy = lx / grid.info.resolution, ly / grid.info.resolution
    ix, iy = np.floor(ux).astype(int), np.floor(uy).astype(int)
    on_edge = (np.abs(ux - np.round(ux)) < 1e-6) | (np.abs(uy - np.round(uy)) < 1e-6)
    inside = (ix >= 0) & (iy >= 0) & (ix < grid.info.width) & (iy < grid.info.height)
    k = np.where(inside, iy * grid.info.width + ix, 0)
    t = np.asarray(grid.traversability, dtype=np.float32)
    state = np.frombuffer(bytes(grid.state), dtype=np.uint8) if isinstance(grid.state, bytes) else np.array(grid.state)
    return np.where(inside, t[k], np.nan), np.where(inside, state[k], 0).astype(np.float32), on_edge


class GridMapOutputTest(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("traversability_node_grid_map_test", anonymous=True)
        from trav_costmap.msg import TraversabilityMap  # generated into the devel space
        from grid_map_msgs.msg import GridMap  # from the grid_map_msgs workspace this build found
        self.grids: dict = {}
        self.maps: dict = {}
        rospy.Subscriber("/traversability_node/grid", TraversabilityMap,
                         lambda m: self.grids.__setitem__(m.header.stamp, m))
        rospy.Subscriber("/traversability_node/grid_map", GridMap,
                         lambda m: self.maps.__setitem__(m.info.header.stamp, m))
        self.cloud_pub = rospy.Publisher("/camera/points", PointCloud2, queue_size=1)
        self.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=1)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        deadline = time.time() + 30
        while self.cloud_pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        self.assertGreater(self.cloud_pub.get_num_connections(), 0, "traversability_node did not subscribe")

    def predict(self, yaw: float):
        """Sends tf, odometry and a cloud until a ~grid and a ~grid_map with its stamp arrive."""
        pts = ground_with_trunk()
        deadline = time.time() + 20
        while time.time() < deadline:
            stamp = rospy.Time.now()
            self.tf_pub.publish(robot_tf(stamp, yaw))
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id, odom.child_frame_id = stamp, "odom", "base_link"
            self.odom_pub.publish(odom)
            time.sleep(0.05)
            self.cloud_pub.publish(cloud_msg(pts, stamp))
            time.sleep(0.5)
            if stamp in self.grids and stamp in self.maps:
                return self.grids[stamp], self.maps[stamp]
        self.fail(f"no ~grid and ~grid_map with one stamp at yaw {yaw}")

    def check_cells(self, grid, grid_map) -> tuple[np.ndarray, np.ndarray]:
        info = grid_map.info
        self.assertEqual(info.header.frame_id, grid.header.frame_id)
        self.assertEqual(info.header.stamp, grid.header.stamp)
        self.assertAlmostEqual(info.resolution, grid.info.resolution, places=6)
        self.assertEqual(info.pose.orientation.w, 1.0)
        self.assertEqual((grid_map.outer_start_index, grid_map.inner_start_index), (0, 0))
        t, state = layer(grid_map, "traversability"), layer(grid_map, "state")
        size_x, size_y = t.shape
        self.assertAlmostEqual(info.length_x, size_x * info.resolution, places=6)
        self.assertAlmostEqual(info.length_y, size_y * info.resolution, places=6)
        i, j = np.meshgrid(np.arange(size_x), np.arange(size_y), indexing="ij")
        cx = info.pose.position.x + 0.5 * info.length_x - (i + 0.5) * info.resolution
        cy = info.pose.position.y + 0.5 * info.length_y - (j + 0.5) * info.resolution
        want_t, want_state, on_edge = expected_from_grid(grid, cx, cy)
        # Centres on a cell edge (at 30°, some of the middle row and column) are left out.
        self.assertLess(int(np.count_nonzero(on_edge)), t.size // 100)
        t, state, want_t, want_state = t[~on_edge], state[~on_edge], want_t[~on_edge], want_state[~on_edge]
        np.testing.assert_array_equal(state, want_state)
        np.testing.assert_array_equal(np.isnan(t), np.isnan(want_t))
        np.testing.assert_array_equal(t[~np.isnan(t)], want_t[~np.isnan(want_t)])
        t, state = layer(grid_map, "traversability"), layer(grid_map, "state")
        self.assertGreater(int(np.count_nonzero(state == 2)), 0, "no lethal cell (the trunk)")
        self.assertGreater(int(np.count_nonzero(~np.isnan(t))), 2000, "the observed half-window is missing")
        return t, state

    def test_grid_map_matches_grid(self) -> None:
        grid, grid_map = self.predict(math.pi / 2)
        t, _ = self.check_cells(grid, grid_map)
        # A quarter turn keeps every cell: same size, same number of known cells.
        self.assertEqual(t.size, grid.info.width * grid.info.height)
        known = int(np.count_nonzero(~np.isnan(np.asarray(grid.traversability, dtype=np.float32))))
        self.assertEqual(int(np.count_nonzero(~np.isnan(t))), known)
        # The trunk at robot (2.05, 1.05), odom (1 − 1.05, 2 + 2.05), is lethal in the grid map too.
        i = int((grid_map.info.pose.position.x + 0.5 * grid_map.info.length_x - (1.0 - 1.05)) / grid_map.info.resolution)
        j = int((grid_map.info.pose.position.y + 0.5 * grid_map.info.length_y - (2.0 + 2.05)) / grid_map.info.resolution)
        self.assertEqual(layer(grid_map, "state")[i, j], 2.0)
        # Any other heading: the axis-aligned box around the turned grid, resampled.
        grid, grid_map = self.predict(math.radians(30))
        self.check_cells(grid, grid_map)
        self.assertGreater(grid_map.info.length_x, grid.info.width * grid.info.resolution + 1.0)
        # ~publish_grid_map false: that node advertises ~grid but no ~grid_map.
        topics = {name for name, _ in rospy.get_published_topics()}
        self.assertIn("/traversability_node_no_grid_map/grid", topics)
        self.assertNotIn("/traversability_node_no_grid_map/grid_map", topics)
        self.assertIn("/traversability_node/grid_map", topics)


if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "traversability_node_grid_map_test", GridMapOutputTest, sys.argv)
