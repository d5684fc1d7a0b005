#!/usr/bin/env python3
"""trav_dataset on a recording with the faults of real bags: an IMU gap, out-of-order stamps,
clouds without the label field. It must name each (topic and time), count them, and still use the
rest of the data.

usage: test_dataset_bad_bag.py TRAV_DATASET WORKDIR
"""
from __future__ import annotations

import argparse
import math
import struct
import subprocess
import sys
from pathlib import Path

import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, PointCloud2, PointField
from tf2_msgs.msg import TFMessage

# Stamps are Unix times, as in a real robot's bag: messages must print them to the millisecond
# (a stream's six significant digits would print 1.43224e+09 for every one of them).
T0 = 1432240000.0
TRAIL_RGB = (230 << 16) | (200 << 8) | 140  # the trail's display colour (semantic_classes.hpp)


def cloud(stamp: rospy.Time, x0: float, labelled: bool) -> PointCloud2:
    """Ground from 0.5 m behind to 4 m ahead of x0 (base_link frame: z = -0.132), trail class."""
    pts = []
    x = -0.5
    while x < 4.0:
        y = -1.5
        while y < 1.5:
            pts.append((x, y))
            y += 0.05
        x += 0.05
    fields = [PointField("x", 0, PointField.FLOAT32, 1), PointField("y", 4, PointField.FLOAT32, 1),
              PointField("z", 8, PointField.FLOAT32, 1), PointField("rgb", 12, PointField.UINT32, 1)]
    step = 16
    if labelled:
        fields.append(PointField("label", 16, PointField.UINT32, 1))
        step = 20
    data = bytearray()
    for px, py in pts:
        data += struct.pack("<fffI", px, py, -0.132, TRAIL_RGB)
        if labelled:
            data += struct.pack("<I", 2)
    m = PointCloud2()
    m.header.stamp, m.header.frame_id = stamp, "base_link"
    m.height, m.width, m.fields, m.point_step = 1, len(pts), fields, step
    m.row_step, m.is_dense, m.data = step * len(pts), True, bytes(data)
    return m


def write_bag(path: Path) -> None:
    t0, speed = T0, 0.8
    with rosbag.Bag(str(path), "w") as bag:
        for i in range(0, 15 * 50 + 1):  # odometry and tf at 50 Hz for 15 s, straight along +x
            t = t0 + i * 0.02
            stamp = rospy.Time.from_sec(t)
            o = Odometry()
            o.header.stamp, o.header.frame_id, o.child_frame_id = stamp, "odom", "base_link"
            o.pose.pose.position.x, o.pose.pose.position.z = speed * (t - t0), 0.132
            o.pose.pose.orientation.w = 1.0
            o.twist.twist.linear.x = speed
            bag.write("/odom", o, stamp)
            tf = TransformStamped()
            tf.header, tf.child_frame_id = o.header, "base_link"
            tf.transform.translation.x, tf.transform.translation.z = o.pose.pose.position.x, 0.132
            tf.transform.rotation.w = 1.0
            bag.write("/tf", TFMessage([tf]), stamp)
            if i % 25 == 0:  # clouds at 2 Hz; every second one without a label field
                bag.write("/camera/depth/points", cloud(stamp, o.pose.pose.position.x, labelled=(i // 25) % 2 == 0), stamp)
        for i in range(0, 15 * 200 + 1):  # IMU at 200 Hz with a gap from 6 s to 7.5 s
            t = t0 + i * 0.005
            if 6.0 <= t - t0 < 7.5:
                continue
            if i == 2200:
                t -= 0.5  # an out-of-order stamp
            imu = Imu()
            imu.header.stamp, imu.header.frame_id = rospy.Time.from_sec(t), "base_link"
            imu.linear_acceleration.z = 9.81 + 0.05 * math.sin(1234.567 * i)  # pseudo-noise
            bag.write("/imu/data", imu, rospy.Time.from_sec(t0 + i * 0.005))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trav_dataset")
    ap.add_argument("workdir", type=Path)
    args = ap.parse_args()
    args.workdir.mkdir(parents=True, exist_ok=True)
    bag = args.workdir / "faulty.bag"
    write_bag(bag)
    r = subprocess.run([args.trav_dataset, "--out", str(args.workdir / "faulty.safetensors"), str(bag)],
                       capture_output=True, text=True, timeout=300)
    out = r.stdout + r.stderr
    print(out)
    checks = {
        "exit code 0": r.returncode == 0,
        "the IMU gap is named with its topic and time": "gap of 1.5" in out and "on /imu/data at t = 1432240005.995" in out,
        "the out-of-order stamp is named": "out-of-order stamp on /imu/data at t = 1432240010.500" in out,
        "unlabelled clouds are named": "has no 'label' field" in out and "/camera/depth/points" in out,
        "samples without a label (the gap) are counted": "dropped: " in out and " 0 without a risk label" not in out,
        "the rest of the data is used": "samples, " in out and not out.startswith("trav_dataset: 0 samples"),
        "unlabelled clouds are counted": "15 without labels" in out,  # 31 clouds, every second one
    }
    # The same bag read for a topic it lacks: the message says that no bag was usable, not what
    # the empty data set then fails on.
    r = subprocess.run([args.trav_dataset, "--cloud-topic", "/velodyne_points", "--out",
                        str(args.workdir / "none.safetensors"), str(bag)], capture_output=True, text=True, timeout=300)
    none = r.stdout + r.stderr
    print(none)
    checks["a bag without the cloud topic: the topic is named"] = "no messages on /velodyne_points" in none
    checks["a bag without the cloud topic: no bag was usable, exit 2"] = (
        r.returncode == 2 and "the bag could not be used" in none and "steady motion" not in none)
    for what, ok in checks.items():
        print(("ok   " if ok else "FAIL ") + what)
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
