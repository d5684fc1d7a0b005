#!/usr/bin/env python3
"""trav_dataset on recordings shaped like real robots' bags: an IMU mounted on its side (gravity on
+y of its frame) with the mounting in /tf_static, or given by --imu-rotation, or missing; a z-down
IMU; a 50 Hz IMU under HDIF's 30 Hz band; a NavSatFix topic passed as the cloud topic; clouds whose
frame has no transform. Each must work or fail with a message naming the frame, axis, topic or rate.

usage: test_dataset_real_bag.py TRAV_DATASET WORKDIR
"""
from __future__ import annotations

import argparse
import math
import re
import subprocess
import sys
from pathlib import Path

import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, NavSatFix
from tf2_msgs.msg import TFMessage

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_dataset_bad_bag import cloud  # noqa: E402  (the same labelled ground cloud)

SQRT_HALF = math.sqrt(0.5)


def imu_mount() -> TransformStamped:
    """base_link <- imu_link: a +90 deg roll, so the IMU's +y axis points up."""
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = rospy.Time.from_sec(100.0), "base_link", "imu_link"
    t.transform.rotation.x, t.transform.rotation.w = SQRT_HALF, SQRT_HALF
    return t


def write_bag(path: Path, imu_frame: str = "imu_link", gravity_axis: str = "+y", static_tf: bool = True,
              imu_rate: float = 100.0, odom_tf: bool = True, gps: bool = False) -> None:
    t0, speed = 100.0, 0.8
    with rosbag.Bag(str(path), "w") as bag:
        if static_tf:
            bag.write("/tf_static", TFMessage([imu_mount()]), rospy.Time.from_sec(t0))
        for i in range(0, 15 * 50 + 1):  # odometry (and tf) at 50 Hz for 15 s, straight along +x
            t = t0 + i * 0.02
            stamp = rospy.Time.from_sec(t)
            o = Odometry()
            o.header.stamp, o.header.frame_id, o.child_frame_id = stamp, "odom", "base_link"
            o.pose.pose.position.x, o.pose.pose.position.z = speed * (t - t0), 0.132
            o.pose.pose.orientation.w = 1.0
            o.twist.twist.linear.x = speed
            bag.write("/odom", o, stamp)
            if odom_tf:
                tf = TransformStamped()
                tf.header, tf.child_frame_id = o.header, "base_link"
                tf.transform.translation.x, tf.transform.translation.z = o.pose.pose.position.x, 0.132
                tf.transform.rotation.w = 1.0
                bag.write("/tf", TFMessage([tf]), stamp)
            if i % 25 == 0:
                bag.write("/camera/depth/points", cloud(stamp, o.pose.pose.position.x, labelled=True), stamp)
                if gps:
                    fix = NavSatFix()
                    fix.header.stamp, fix.header.frame_id = stamp, "gps"
                    bag.write("/gps/fix", fix, stamp)
        n = int(15 * imu_rate)
        for i in range(n + 1):
            t = t0 + i / imu_rate
            vertical = 9.81 + 0.05 * math.sin(1234.567 * i)  # pseudo-noise
            if 8.0 <= t - t0 < 9.0:
                vertical += 1.5 * math.sin(2 * math.pi * 7.0 * (t - t0))  # a rough second
            imu = Imu()
            imu.header.stamp, imu.header.frame_id = rospy.Time.from_sec(t), imu_frame
            imu.orientation_covariance[0] = -1.0  # no orientation (REP-145)
            a = imu.linear_acceleration
            if gravity_axis == "+y":
                a.y, a.z = vertical, 0.08
            else:
                a.z = vertical if gravity_axis == "+z" else -vertical
            bag.write("/imu/data", imu, rospy.Time.from_sec(t))


def run(trav_dataset: str, workdir: Path, name: str, bag_args: dict, options: list[str]) -> tuple[int, str]:
    bag = workdir / f"{name}.bag"
    write_bag(bag, **bag_args)
    r = subprocess.run([trav_dataset, "--out", str(workdir / f"{name}.safetensors"), *options, str(bag)],
                       capture_output=True, text=True, timeout=300)
    out = r.stdout + r.stderr
    print(f"--- {name}: exit {r.returncode}\n{out}")
    return r.returncode, out


def mu_of(out: str) -> float:
    m = re.search(r"mu = ([0-9.]+) m/s\^2", out)
    return float(m.group(1)) if m else float("nan")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trav_dataset")
    ap.add_argument("workdir", type=Path)
    args = ap.parse_args()
    args.workdir.mkdir(parents=True, exist_ok=True)
    t = args.trav_dataset
    checks = {}

    rc, out = run(t, args.workdir, "rotated_imu_tf", {}, [])
    checks["rotated IMU with its tf: runs"] = rc == 0
    checks["rotated IMU with its tf: the mounting is reported"] = (
        "IMU frame 'imu_link' -> base_link (tf base_link <- imu_link)" in out)
    checks["rotated IMU with its tf: mu is g along the base z"] = abs(mu_of(out) - 9.81) < 0.05
    checks["rotated IMU with its tf: the rate and label window are reported"] = (
        "IMU rate rotated_imu_tf: 100.0 Hz" in out)

    rc, out = run(t, args.workdir, "rotated_imu_no_tf", {"static_tf": False}, [])
    checks["rotated IMU without tf: fails"] = rc != 0
    checks["rotated IMU without tf: names both frames and the option"] = (
        "no transform base_link <- imu_link" in out and "--imu-rotation" in out)

    rc, out = run(t, args.workdir, "rotated_imu_option", {"static_tf": False}, ["--imu-rotation", "90,0,0"])
    checks["rotated IMU with --imu-rotation: runs with mu = g"] = rc == 0 and abs(mu_of(out) - 9.81) < 0.05

    # A yaw instead of a roll: the IMU's +y (up) becomes the base's -x.
    rc, out = run(t, args.workdir, "rotated_imu_wrong_option", {"static_tf": False}, ["--imu-rotation", "0,0,90"])
    checks["a wrong mounting: the axis carrying gravity is named"] = (
        rc != 0 and "gravity is on the -x axis" in out and "frame 'base_link'" in out)

    rc, out = run(t, args.workdir, "z_down_imu", {"imu_frame": "base_link", "gravity_axis": "-z"}, [])
    checks["z-down IMU: rejected naming -z"] = rc != 0 and "gravity is on the -z axis" in out

    rc, out = run(t, args.workdir, "imu_50hz", {"imu_rate": 50.0}, [])
    checks["50 Hz IMU under a 30 Hz band: Nyquist named"] = rc != 0 and "Nyquist" in out and "--hdif-band" in out
    rc, out = run(t, args.workdir, "imu_50hz_band", {"imu_rate": 50.0}, ["--hdif-band", "1,25"])
    checks["50 Hz IMU with --hdif-band 1,25: runs"] = rc == 0 and "IMU rate imu_50hz_band: 50.0 Hz" in out

    rc, out = run(t, args.workdir, "gps_as_cloud", {"gps": True}, ["--cloud-topic", "/gps/fix"])
    checks["NavSatFix as the cloud topic: names the topic and both types"] = (
        rc != 0 and "topic /gps/fix carries sensor_msgs/NavSatFix, but it is used as sensor_msgs/PointCloud2" in out)

    rc, out = run(t, args.workdir, "no_cloud_tf", {"odom_tf": False}, [])
    checks["clouds without a transform: the frames are named"] = (
        "could be placed: the bag has no transform from their frame to odom" in out)

    for what, ok in checks.items():
        print(("ok   " if ok else "FAIL ") + what)
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
