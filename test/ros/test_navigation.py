#!/usr/bin/env python3
"""rostest client for navigation.launch: the straight line from the start to the goal crosses the
rock field (checked on the simulator's ground truth), move_base with the traversability layer
reaches the goal, and the simulator reports no collision on the way."""
from __future__ import annotations

import math
import sys
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Odometry
from std_msgs.msg import String


def send_goal(test: unittest.TestCase, x: float, y: float) -> actionlib.SimpleActionClient:
    """Waits for move_base's action server and sends it the goal (x, y) in odom."""
    client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
    test.assertTrue(client.wait_for_server(rospy.Duration(120)), "move_base did not come up")
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = "odom"
    goal.target_pose.header.stamp = rospy.Time.now()
    goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
    goal.target_pose.pose.orientation.w = 1.0
    client.send_goal(goal)
    return client


class NavigationTest(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("navigation_test", anonymous=True)
        self.events: list[str] = []
        self.odom: list[Odometry] = []
        rospy.Subscriber("/sim/events", String, lambda m: self.events.append(m.data))
        rospy.Subscriber("/odom", Odometry, self.odom.append)

    def test_goal_behind_rock_field(self) -> None:
        gx, gy = rospy.get_param("~goal_x"), rospy.get_param("~goal_y")
        truth: OccupancyGrid = rospy.wait_for_message("/sim/ground_truth", OccupancyGrid, timeout=120)
        start = rospy.wait_for_message("/odom", Odometry, timeout=120).pose.pose.position
        # The scenario is what it claims: impassable cells on the straight segment start → goal.
        blocked = 0
        steps = 400
        for k in range(steps + 1):
            x = start.x + (gx - start.x) * k / steps
            y = start.y + (gy - start.y) * k / steps
            c = int((x - truth.info.origin.position.x) / truth.info.resolution)
            r = int((y - truth.info.origin.position.y) / truth.info.resolution)
            blocked += truth.data[r * truth.info.width + c] == 100
        self.assertGreater(blocked, 0, "no rock between the start and the goal: the scenario tests nothing")

        client = send_goal(self, gx, gy)
        t0 = rospy.Time.now()
        finished = client.wait_for_result(rospy.Duration(rospy.get_param("~timeout")))
        state = client.get_state()
        end = self.odom[-1].pose.pose.position
        path = sum(math.hypot(b.pose.pose.position.x - a.pose.pose.position.x,
                              b.pose.pose.position.y - a.pose.pose.position.y)
                   for a, b in zip(self.odom, self.odom[1:]))
        rospy.loginfo("navigation_test: state %d after %.1f s simulated, at (%.2f, %.2f), driven %.1f m, events %s",
                      state, (rospy.Time.now() - t0).to_sec(), end.x, end.y, path, self.events)
        self.assertTrue(finished, "move_base did not finish in time")
        self.assertEqual(state, GoalStatus.SUCCEEDED, f"move_base ended in state {state}")
        self.assertLess(math.hypot(end.x - gx, end.y - gy), 0.6)
        collisions = [e for e in self.events if "collision" in e or "rollover" in e or "stuck" in e]
        self.assertEqual(collisions, [], "events on the way")


if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "navigation_test", NavigationTest, sys.argv)
