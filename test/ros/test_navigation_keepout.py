#!/usr/bin/env python3
"""rostest client for navigation_lidar_map.test: a static map with a keep-out box, an obstacle layer
and the traversability layer in move_base's global costmap. Checks that the keep-out cells stay
lethal in the master costmap while the traversability layer observes them as free ground (maximum
combination keeps the static map's cost), that move_base reaches the goal, and that the robot never
enters the box."""
from __future__ import annotations

import math
import sys
import threading
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from nav_msgs.msg import OccupancyGrid, Odometry
from std_msgs.msg import String

from test_navigation import send_goal

ROBOT_HALF_WIDTH = 0.3  # the footprint is 1.0 x 0.66 m: its centre stays this far out of the box


def keepout_map(box: list[float], resolution: float = 0.1, half_size: float = 20.0) -> OccupancyGrid:
    """A 40 m x 40 m map in odom, free everywhere but the box (100)."""
    grid = OccupancyGrid()
    grid.header.frame_id = "odom"
    grid.info.resolution = resolution
    n = int(round(2 * half_size / resolution))
    grid.info.width = grid.info.height = n
    grid.info.origin.position.x = grid.info.origin.position.y = -half_size
    grid.info.origin.orientation.w = 1.0
    data = [0] * (n * n)
    for r in range(n):
        y = -half_size + (r + 0.5) * resolution
        if not box[1] <= y <= box[3]:
            continue
        for c in range(n):
            x = -half_size + (c + 0.5) * resolution
            if box[0] <= x <= box[2]:
                data[r * n + c] = 100
    grid.data = data
    return grid


def cells_in(grid: OccupancyGrid, box: list[float]) -> list[int]:
    """The values of grid's cells whose centres lie in the box."""
    info = grid.info
    values = []
    for r in range(info.height):
        y = info.origin.position.y + (r + 0.5) * info.resolution
        if not box[1] <= y <= box[3]:
            continue
        for c in range(info.width):
            x = info.origin.position.x + (c + 0.5) * info.resolution
            if box[0] <= x <= box[2]:
                values.append(grid.data[r * info.width + c])
    return values


class KeepoutNavigationTest(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("navigation_lidar_map_test", anonymous=True)
        self.box = [float(v) for v in rospy.get_param("~keepout")]
        self.map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        self.map_pub.publish(keepout_map(self.box))
        self.events: list[str] = []
        self.odom: list[Odometry] = []
        self.lock = threading.Lock()
        self.costmap: OccupancyGrid | None = None
        self.trav_seen_box = False
        rospy.Subscriber("/sim/events", String, lambda m: self.events.append(m.data))
        rospy.Subscriber("/odom", Odometry, self.odom.append)
        rospy.Subscriber("/move_base/global_costmap/costmap", OccupancyGrid, self.on_costmap)
        rospy.Subscriber("/traversability_node/traversability", OccupancyGrid, self.on_traversability)

    def on_costmap(self, msg: OccupancyGrid) -> None:
        with self.lock:
            self.costmap = msg

    def on_traversability(self, msg: OccupancyGrid) -> None:
        # The node's grid is in the levelled robot frame, rotated; it is enough to know that it
        # reported observed, non-lethal cells inside the box at some point (checked by position).
        info = msg.info
        q = info.origin.orientation
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        cy, sy = math.cos(yaw), math.sin(yaw)
        for r in range(0, info.height, 2):
            for c in range(0, info.width, 2):
                v = msg.data[r * info.width + c]
                if v < 0 or v >= 99:
                    continue
                lx, ly = (c + 0.5) * info.resolution, (r + 0.5) * info.resolution
                x = info.origin.position.x + cy * lx - sy * ly
                y = info.origin.position.y + sy * lx + cy * ly
                if self.box[0] <= x <= self.box[2] and self.box[1] <= y <= self.box[3]:
                    self.trav_seen_box = True
                    return

    def test_keepout_survives_and_is_avoided(self) -> None:
        gx, gy = rospy.get_param("~goal_x"), rospy.get_param("~goal_y")
        client = send_goal(self, gx, gy)
        finished = client.wait_for_result(rospy.Duration(rospy.get_param("~timeout")))
        state = client.get_state()
        with self.lock:
            costmap = self.costmap
        end = self.odom[-1].pose.pose.position
        inside = [o.pose.pose.position for o in self.odom
                  if self.box[0] - ROBOT_HALF_WIDTH < o.pose.pose.position.x < self.box[2] + ROBOT_HALF_WIDTH
                  and self.box[1] - ROBOT_HALF_WIDTH < o.pose.pose.position.y < self.box[3] + ROBOT_HALF_WIDTH]
        rospy.loginfo("navigation_lidar_map_test: state %d, at (%.2f, %.2f), %d odometry samples in the box, "
                      "traversability saw the box: %s, events %s", state, end.x, end.y, len(inside),
                      self.trav_seen_box, self.events)
        path = " ".join(f"({o.pose.pose.position.x:.1f},{o.pose.pose.position.y:.1f})" for o in self.odom[::50])
        rospy.loginfo("navigation_lidar_map_test: path %s", path)
        self.assertIsNotNone(costmap, "no global costmap was published")
        box_costs = cells_in(costmap, self.box)
        self.assertTrue(box_costs, "the keep-out box lies outside the global costmap")
        # OccupancyGrid values of costmap_2d's publisher: 100 = lethal (254).
        self.assertTrue(self.trav_seen_box, "the camera never saw the box: the test checks nothing")
        self.assertEqual(min(box_costs), 100, "a keep-out cell of the static map lost its lethal cost")
        self.assertTrue(finished, "move_base did not finish in time")
        self.assertEqual(state, GoalStatus.SUCCEEDED, f"move_base ended in state {state}")
        self.assertLess(math.hypot(end.x - gx, end.y - gy), 0.6)
        self.assertEqual(inside, [], "the robot drove into the keep-out box")
        self.assertEqual([e for e in self.events if "collision" in e or "rollover" in e], [], "events on the way")


if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "navigation_lidar_map_test", KeepoutNavigationTest, sys.argv)
