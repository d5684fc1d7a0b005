#!/usr/bin/env python3
"""rostest client for trav_sim_node: every topic at its rate with consistent stamps, frames and tf;
cmd_vel forward moves the robot by the expected distance and the command timeout stops it; bad
commands are refused or clamped; resets into an obstacle or off the map are refused with the reason."""
from __future__ import annotations

import math
import sys
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, Imu, JointState, PointCloud2
from std_srvs.srv import Trigger

# topic → (type, expected rate [Hz of simulated time], frame id or None)
TOPICS = {
    "/camera/color/image_raw": (Image, 10, "camera_color_optical_frame"),
    "/camera/depth/image_raw": (Image, 10, "camera_color_optical_frame"),
    "/camera/semantic/image_raw": (Image, 10, "camera_color_optical_frame"),
    "/camera/color/camera_info": (CameraInfo, 10, "camera_color_optical_frame"),
    "/camera/depth/camera_info": (CameraInfo, 10, "camera_color_optical_frame"),
    "/camera/semantic/camera_info": (CameraInfo, 10, "camera_color_optical_frame"),
    "/camera/depth/points": (PointCloud2, 10, "base_link"),
    "/imu/data": (Imu, 200, "imu_link"),
    "/odom": (Odometry, 50, "odom"),
    "/joint_states": (JointState, 50, ""),
}
WINDOW = 3.0  # [s] simulated
SPEED = 0.5   # [m/s] commanded in the drive test


def yaw_of(q) -> float:
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class SimNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("sim_node_test", anonymous=True)
        cls.lock = threading.Lock()
        cls.msgs: dict[str, list] = {t: [] for t in TOPICS}
        cls.clocks: list[float] = []
        cls.truth: list[OccupancyGrid] = []
        cls.odom: list[Odometry] = []
        cls.recording = False
        for topic, (kind, _, _) in TOPICS.items():
            rospy.Subscriber(topic, kind, cls.record, callback_args=topic, queue_size=100)
        rospy.Subscriber("/clock", Clock, lambda m: cls.clocks.append(m.clock.to_sec()), queue_size=1000)
        rospy.Subscriber("/sim/ground_truth", OccupancyGrid, cls.truth.append)
        rospy.Subscriber("/odom", Odometry, cls.odom.append, queue_size=100)
        cls.cmd_pub = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        cls.pose_pub = rospy.Publisher("/sim/set_pose", PoseStamped, queue_size=1, latch=False)
        cls.tf = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf)
        rospy.wait_for_service("/sim/reset", timeout=60)
        cls.reset = rospy.ServiceProxy("/sim/reset", Trigger)

    @classmethod
    def record(cls, msg, topic: str) -> None:
        if cls.recording:
            with cls.lock:
                cls.msgs[topic].append(msg)

    # --- helpers -------------------------------------------------------------------------------
    def sim_sleep(self, seconds: float) -> None:
        """Sleeps `seconds` of simulated time (fails when the clock stops)."""
        start = rospy.Time.now().to_sec()
        deadline = time.time() + 10 * seconds + 10
        while rospy.Time.now().to_sec() - start < seconds:
            self.assertLess(time.time(), deadline, "the simulation clock stopped")
            time.sleep(0.01)

    def last_odom(self) -> Odometry:
        self.assertTrue(self.odom, "no odometry")
        return self.odom[-1]

    def drive(self, v: float, w: float, seconds: float) -> None:
        """Publishes (v, w) at 20 Hz of simulated time for `seconds`."""
        start = rospy.Time.now().to_sec()
        while rospy.Time.now().to_sec() - start < seconds:
            t = Twist()
            t.linear.x, t.angular.z = v, w
            self.cmd_pub.publish(t)
            self.sim_sleep(0.05)

    def place_at_start(self) -> None:
        for p in ("start_x", "start_y", "start_yaw"):
            if rospy.has_param("/trav_sim_node/" + p):
                rospy.delete_param("/trav_sim_node/" + p)
        r = self.reset()
        self.assertTrue(r.success, r.message)
        self.sim_sleep(1.0)  # settle on the suspension

    # --- tests (unittest runs them in name order) ------------------------------------------------
    def test_1_topics_rates_stamps_tf(self) -> None:
        deadline = time.time() + 60
        while not self.clocks and time.time() < deadline:
            time.sleep(0.1)
        self.assertTrue(self.clocks, "no /clock")
        self.sim_sleep(1.0)  # subscriptions connected
        with self.lock:
            for v in self.msgs.values():
                v.clear()
        t0 = rospy.Time.now().to_sec()
        type(self).recording = True
        self.sim_sleep(WINDOW)
        type(self).recording = False
        t1 = rospy.Time.now().to_sec()
        with self.lock:
            msgs = {k: list(v) for k, v in self.msgs.items()}
        for topic, (_, rate, frame) in TOPICS.items():
            got = msgs[topic]
            expected = rate * (t1 - t0)
            self.assertGreaterEqual(len(got), 0.85 * expected, f"{topic}: {len(got)} messages in {t1 - t0:.2f} s")
            self.assertLessEqual(len(got), 1.15 * expected + 2, f"{topic}: {len(got)} messages in {t1 - t0:.2f} s")
            stamps = [m.header.stamp.to_sec() for m in got]
            self.assertEqual(stamps, sorted(stamps), f"{topic}: stamps out of order")
            self.assertGreater(stamps[0], t0 - 0.5, topic)
            self.assertLess(stamps[-1], t1 + 0.5, topic)
            gaps = [b - a for a, b in zip(stamps, stamps[1:])]
            self.assertAlmostEqual(sum(gaps) / len(gaps), 1.0 / rate, delta=0.2 / rate, msg=topic)
            if frame:
                self.assertEqual({m.header.frame_id for m in got}, {frame}, topic)
        # One camera frame: images, camera_info and cloud share the stamp.
        camera = [t for t in TOPICS if t.startswith("/camera/")]
        common = set.intersection(*[{m.header.stamp for m in msgs[t]} for t in camera])
        self.assertGreaterEqual(len(common), 0.85 * 10 * (t1 - t0) - 2, "camera messages do not share stamps")
        info = msgs["/camera/color/camera_info"][-1]
        rgb = msgs["/camera/color/image_raw"][-1]
        self.assertEqual((info.width, info.height), (rgb.width, rgb.height))
        self.assertEqual((rgb.width, rgb.height, rgb.encoding), (160, 120, "rgb8"))
        self.assertEqual(msgs["/camera/depth/image_raw"][-1].encoding, "32FC1")
        self.assertEqual(msgs["/camera/semantic/image_raw"][-1].encoding, "mono8")
        cloud = msgs["/camera/depth/points"][-1]
        self.assertEqual([f.name for f in cloud.fields], ["x", "y", "z", "rgb", "label"])
        self.assertGreater(cloud.width * cloud.height, 1000)
        self.assertGreater(len(self.clocks), 100)
        # tf: odom → base_link matches odometry; camera and IMU frames hang off base_link.
        odom = msgs["/odom"][-5]
        tr = self.tf.lookup_transform("odom", "base_link", odom.header.stamp, rospy.Duration(2.0))
        self.assertAlmostEqual(tr.transform.translation.x, odom.pose.pose.position.x, places=4)
        self.assertAlmostEqual(tr.transform.translation.y, odom.pose.pose.position.y, places=4)
        for child in ("camera_link", "camera_color_optical_frame", "imu_link"):
            self.tf.lookup_transform("base_link", child, rospy.Time(0), rospy.Duration(2.0))
        cam = self.tf.lookup_transform("base_link", "camera_link", rospy.Time(0))
        self.assertAlmostEqual(cam.transform.translation.x, 0.38, places=3)  # the URDF's camera_joint
        self.assertAlmostEqual(cam.transform.translation.z, 0.42, places=3)
        # Ground truth (latched): the 60 m forest at 0.1 m, with impassable cells.
        deadline = time.time() + 10
        while not self.truth and time.time() < deadline:
            time.sleep(0.1)
        self.assertTrue(self.truth, "no latched /sim/ground_truth")
        g = self.truth[-1]
        self.assertEqual((g.info.width, g.info.height, g.header.frame_id), (600, 600, "odom"))
        self.assertAlmostEqual(g.info.resolution, 0.1, places=5)
        self.assertGreater(g.data.count(100), 1000)
        self.assertEqual(g.data.count(100) + g.data.count(0), len(g.data))
        self.assertIn("husky_like", rospy.get_param("/robot_description"))

    def test_2_forward_then_timeout(self) -> None:
        self.place_at_start()
        start = self.last_odom()
        yaw = yaw_of(start.pose.pose.orientation)
        t_first = rospy.Time.now().to_sec()
        self.drive(SPEED, 0.0, 4.0)
        t_last = rospy.Time.now().to_sec()
        # Steady speed while commanded.
        moving = [o for o in self.odom if t_first + 1.0 <= o.header.stamp.to_sec() <= t_last]
        self.assertGreater(len(moving), 50)
        v = sum(o.twist.twist.linear.x for o in moving) / len(moving)
        self.assertAlmostEqual(v, SPEED, delta=0.1 * SPEED)
        # The command timeout (0.5 s) stops the robot once commands stop.
        self.sim_sleep(1.5)
        stopped = self.last_odom()
        self.assertLess(abs(stopped.twist.twist.linear.x), 0.05, "the robot did not stop after the command timeout")
        self.sim_sleep(1.0)
        later = self.last_odom()
        drift = math.hypot(later.pose.pose.position.x - stopped.pose.pose.position.x,
                           later.pose.pose.position.y - stopped.pose.pose.position.y)
        self.assertLess(drift, 0.05)
        # Distance along the start heading: SPEED over the command time plus the timeout (accelerating
        # and braking at 3 m/s² cancel out to within v²/(2a) ≈ 0.04 m).
        dx = later.pose.pose.position.x - start.pose.pose.position.x
        dy = later.pose.pose.position.y - start.pose.pose.position.y
        forward = math.cos(yaw) * dx + math.sin(yaw) * dy
        lateral = -math.sin(yaw) * dx + math.cos(yaw) * dy
        expected = SPEED * (t_last - t_first + 0.5)
        self.assertAlmostEqual(forward, expected, delta=0.15 * expected)
        self.assertLess(abs(lateral), 0.3)

    def test_3_bad_commands(self) -> None:
        self.place_at_start()
        before = self.last_odom()
        bad = Twist()
        bad.linear.x, bad.angular.z = float("nan"), 0.5
        for _ in range(20):
            self.cmd_pub.publish(bad)
            self.sim_sleep(0.05)
        after = self.last_odom()
        moved = math.hypot(after.pose.pose.position.x - before.pose.pose.position.x,
                           after.pose.pose.position.y - before.pose.pose.position.y)
        self.assertLess(moved, 0.05, "a NaN command moved the robot")
        # Beyond the limits: clamped to 1.0 m/s.
        t_first = rospy.Time.now().to_sec()
        self.drive(5.0, 0.0, 2.5)
        fast = [o for o in self.odom if o.header.stamp.to_sec() >= t_first + 1.5]
        v = sum(o.twist.twist.linear.x for o in fast) / max(1, len(fast))
        self.assertAlmostEqual(v, 1.0, delta=0.12)
        self.sim_sleep(1.0)
        self.assertGreater(self.clocks[-1], t_first + 3.0, "the simulator stopped")

    def test_4_reset_refusals(self) -> None:
        g = self.truth[-1]
        k = g.data.index(100)  # an impassable cell
        x = g.info.origin.position.x + (k % g.info.width + 0.5) * g.info.resolution
        y = g.info.origin.position.y + (k // g.info.width + 0.5) * g.info.resolution
        self.place_at_start()
        home = self.last_odom().pose.pose.position
        rospy.set_param("/trav_sim_node/start_x", x)
        rospy.set_param("/trav_sim_node/start_y", y)
        r = self.reset()
        self.assertFalse(r.success)
        self.assertIn("inside an obstacle", r.message)
        rospy.set_param("/trav_sim_node/start_x", 500.0)
        r = self.reset()
        self.assertFalse(r.success)
        self.assertIn("off the map", r.message)
        # The same through the pose topic: refused, the robot stays.
        p = PoseStamped()
        p.header.frame_id = "odom"
        p.pose.position.x, p.pose.position.y = x, y
        p.pose.orientation.w = 1.0
        self.pose_pub.publish(p)
        self.sim_sleep(0.5)
        here = self.last_odom().pose.pose.position
        self.assertLess(math.hypot(here.x - home.x, here.y - home.y), 0.05)
        # A free pose is accepted.
        p.pose.position.x, p.pose.position.y = home.x + 1.0, home.y
        self.pose_pub.publish(p)
        self.sim_sleep(1.0)
        here = self.last_odom().pose.pose.position
        self.assertLess(math.hypot(here.x - home.x - 1.0, here.y - home.y), 0.1)
        self.place_at_start()
        here = self.last_odom().pose.pose.position
        self.assertLess(math.hypot(here.x - home.x, here.y - home.y), 0.1)


if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "sim_node_test", SimNodeTest, sys.argv)
