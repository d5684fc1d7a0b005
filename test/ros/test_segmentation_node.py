#!/usr/bin/env python3
"""rostest client for segmentation_node: a synthetic RGB-D frame gives the expected cloud (one point
per valid depth pixel at the back-projected position, labels from the table, display colours);
bad frames (sizes that differ, camera_info without focal lengths, unsupported encodings) give no
cloud and the node keeps working."""
from __future__ import annotations

import sys
import time
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import CameraInfo, Image, PointCloud2

sys.path.insert(0, __file__.rsplit("/test/", 1)[0] + "/training")
from trav_costmap.semantic_classes import SEMANTIC_CLASSES  # noqa: E402

W, H = 64, 48
FX, FY, CX, CY = 50.0, 55.0, 31.5, 23.5


def image_msg(array: np.ndarray, encoding: str, stamp: rospy.Time, frame: str = "camera_optical") -> Image:
    m = Image()
    m.header.stamp, m.header.frame_id = stamp, frame
    m.height, m.width = array.shape[:2]
    m.encoding = encoding
    m.is_bigendian = 0
    m.step = array.strides[0]
    m.data = array.tobytes()
    return m


def info_msg(stamp: rospy.Time, k: tuple = (FX, FY, CX, CY), size: tuple = (W, H)) -> CameraInfo:
    m = CameraInfo()
    m.header.stamp, m.header.frame_id = stamp, "camera_optical"
    m.width, m.height = size
    fx, fy, cx, cy = k
    m.K = [fx, 0, cx, 0, fy, cy, 0, 0, 1]
    return m


def test_image() -> np.ndarray:
    """Blocks of colour (sky-blue top, brown bottom, a green patch) so the network sees structure."""
    img = np.zeros((H, W, 3), np.uint8)
    img[: H // 3] = (150, 190, 240)
    img[H // 3:] = (120, 95, 65)
    img[20:40, 10:30] = (90, 125, 55)
    rng = np.random.default_rng(1)
    return np.clip(img.astype(int) + rng.integers(-10, 10, img.shape), 0, 255).astype(np.uint8)


def decode(msg: PointCloud2) -> dict:
    names = {f.name: f for f in msg.fields}
    raw = np.frombuffer(msg.data, np.uint8).reshape(-1, msg.point_step)
    out = {}
    for name in ("x", "y", "z"):
        o = names[name].offset
        out[name] = raw[:, o:o + 4].copy().view(np.float32).ravel()
    o = names["rgb"].offset
    out["rgb"] = raw[:, o:o + 4].copy().view(np.uint32).ravel() & 0xFFFFFF
    o = names["label"].offset
    out["label"] = raw[:, o:o + 4].copy().view(np.uint32).ravel()
    return out


class SegmentationNodeTest(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("segmentation_node_test", anonymous=True)
        self.rgb_pub = rospy.Publisher("/camera/color/image_raw", Image, queue_size=5)
        self.depth_pub = rospy.Publisher("/camera/depth/image_raw", Image, queue_size=5)
        self.info_pub = rospy.Publisher("/camera/color/camera_info", CameraInfo, queue_size=5)
        self.clouds: list[PointCloud2] = []
        rospy.Subscriber("/segmentation_node/cloud", PointCloud2, self.clouds.append)
        deadline = time.time() + 30
        while time.time() < deadline and (self.rgb_pub.get_num_connections() == 0 or
                                          self.info_pub.get_num_connections() == 0 or
                                          self.depth_pub.get_num_connections() == 0):
            time.sleep(0.1)

    def send(self, rgb: Image, depth: Image, info: CameraInfo, wait: float) -> PointCloud2 | None:
        before = len(self.clouds)
        self.info_pub.publish(info)
        self.depth_pub.publish(depth)
        self.rgb_pub.publish(rgb)
        deadline = time.time() + wait
        while time.time() < deadline and len(self.clouds) == before:
            time.sleep(0.05)
        return self.clouds[-1] if len(self.clouds) > before else None

    def good_frame(self, stamp: rospy.Time) -> tuple:
        depth = np.full((H, W), 2.0, np.float32)
        depth[0:5, 0:2] = np.nan   # 10 invalid
        depth[47, 60:63] = 0.0     # 3 without return
        depth[10, 10] = 20.0       # 1 beyond max_depth
        return (image_msg(test_image(), "rgb8", stamp), image_msg(depth, "32FC1", stamp), info_msg(stamp))

    def test_cloud_then_bad_frames(self) -> None:
        stamp = rospy.Time.now()
        cloud = self.send(*self.good_frame(stamp), wait=20.0)
        self.assertIsNotNone(cloud, "no cloud for a good frame")
        self.assertEqual(cloud.header.frame_id, "camera_optical")
        self.assertEqual(cloud.header.stamp, stamp)
        self.assertTrue({"x", "y", "z", "rgb", "label"} <= {f.name for f in cloud.fields})
        p = decode(cloud)
        self.assertEqual(cloud.width * cloud.height, W * H - 14)
        np.testing.assert_allclose(p["z"], 2.0, atol=1e-6)
        # pixel (u, v) = (63, 0) is the first point after the 2 NaN pixels of row 0
        self.assertTrue(np.all(p["label"] < len(SEMANTIC_CLASSES)))
        self.assertAlmostEqual(float(p["x"].max()), (63 - CX) / FX * 2.0, places=4)
        self.assertAlmostEqual(float(p["y"].min()), (0 - CY) / FY * 2.0, places=4)
        for label, rgb in zip(p["label"][:200], p["rgb"][:200]):
            r, g, b = SEMANTIC_CLASSES[int(label)].rgb
            self.assertEqual(int(rgb), (r << 16) | (g << 8) | b)

        # Depth of another size than the colour image: no cloud.
        s = rospy.Time.now()
        rgb, _, info = self.good_frame(s)
        small = image_msg(np.full((H // 2, W // 2), 2.0, np.float32), "32FC1", s)
        self.assertIsNone(self.send(rgb, small, info, wait=2.0), "a cloud from depth and colour of different sizes")
        # camera_info without focal lengths (all zero, as from an uncalibrated driver): no cloud.
        s = rospy.Time.now()
        rgb, depth, _ = self.good_frame(s)
        self.assertIsNone(self.send(rgb, depth, info_msg(s, (0, 0, 0, 0)), wait=2.0))
        # An unsupported encoding: no cloud.
        s = rospy.Time.now()
        _, depth, info = self.good_frame(s)
        mono = image_msg(np.zeros((H, W), np.uint8), "mono8", s)
        self.assertIsNone(self.send(mono, depth, info, wait=2.0))

        # The node still works: millimetre depth and BGR colour.
        s = rospy.Time.now()
        bgr = image_msg(np.ascontiguousarray(test_image()[:, :, ::-1]), "bgr8", s)
        mm = image_msg(np.full((H, W), 1500, np.uint16), "16UC1", s)
        cloud = self.send(bgr, mm, info_msg(s), wait=20.0)
        self.assertIsNotNone(cloud, "no cloud after the bad frames")
        q = decode(cloud)
        self.assertEqual(cloud.width * cloud.height, W * H)
        np.testing.assert_allclose(q["z"], 1.5, atol=1e-6)
        # The same image as rgb8 and as bgr8 gives the same labels.
        s = rospy.Time.now()
        rgb8 = image_msg(test_image(), "rgb8", s)
        again = self.send(rgb8, image_msg(np.full((H, W), 1500, np.uint16), "16UC1", s), info_msg(s), wait=20.0)
        self.assertIsNotNone(again)
        np.testing.assert_array_equal(decode(again)["label"], q["label"])


if __name__ == "__main__":
    rostest.rosrun("trav_costmap", "segmentation_node_test", SegmentationNodeTest)
