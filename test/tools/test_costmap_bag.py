#!/usr/bin/env python3
"""trav_costmap bag on a small recording written here: a robot pitched by 8 degrees driving along +x,
its camera mounted by /tf_static, four labelled clouds in the camera's frame, odometry, and a
NavSatFix topic. Checks one picture and one grid per cloud with the clouds' stamps, the occupancy
bag (one OccupancyGrid and one TraversabilityMap per cloud, frame odom, the cloud's stamp, the grid's
size), --every, --start/--end and --label-map, that the first cloud's grid equals `trav_costmap file` on the same
points levelled into the robot's frame, and that a wrong-type topic, a missing topic and a missing
transform fail with a message naming them.

usage: test_costmap_bag.py TRAV_COSTMAP WORKDIR
"""
from __future__ import annotations

import argparse
import json
import math
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import NavSatFix, PointCloud2, PointField
from tf2_msgs.msg import TFMessage

T0, SPEED, OMEGA, PITCH, HEIGHT = 100.0, 0.8, 0.1, math.radians(8.0), 0.132
CLOUD_TIMES = [T0 + 0.01 + 0.5 * k for k in range(4)]  # off the odometry's stamps: no ties
TRAIL, ROCK = 2, 6
FAILURES: list[str] = []


def check(ok: bool, what: str) -> None:
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILURES.append(what)


def rot_y(a: float) -> np.ndarray:
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def quat_y(a: float) -> tuple[float, float]:
    """(y, w) of a rotation by a about y."""
    return math.sin(a / 2), math.cos(a / 2)


CAMERA_T, CAMERA_PITCH = np.array([0.3, 0.0, 0.5]), math.radians(20.0)  # base_link <- camera_link


def robot_pose(t: float) -> tuple[np.ndarray, np.ndarray]:
    """odom <- base_link: (R, p), pitched nose-down by PITCH, no yaw."""
    return rot_y(PITCH), np.array([SPEED * (t - T0), 0.0, HEIGHT])


def world_points(robot_x: float) -> tuple[np.ndarray, np.ndarray]:
    """Level ground (trail) ahead of the robot and a rock block, in odom; off the cell edges. The block is
    lower than the safety net's step (0.13 m), so only its class makes it lethal."""
    g = np.arange(-0.5, 4.0, 0.05) + 0.0137
    gx, gy = np.meshgrid(robot_x + g, np.arange(-2.0, 2.0, 0.05) + 0.0137)
    ground = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)
    bx, by = np.meshgrid(robot_x + 2.0137 + np.arange(0, 0.4, 0.025), np.arange(-0.3, 0.1, 0.025) + 0.0137)
    rock = np.stack([bx.ravel(), by.ravel(), np.full(bx.size, 0.08)], axis=1)
    labels = np.concatenate([np.full(len(ground), TRAIL), np.full(len(rock), ROCK)]).astype(np.uint32)
    return np.concatenate([ground, rock]), labels


def in_camera(points_odom: np.ndarray, t: float) -> np.ndarray:
    R, p = robot_pose(t)
    Rc = R @ rot_y(CAMERA_PITCH)
    pc = R @ CAMERA_T + p
    return (points_odom - pc) @ Rc  # rows: Rc^T (q - pc)


def in_level_robot_frame(points_odom: np.ndarray, t: float) -> np.ndarray:
    """The frame the pipeline works in: the robot's position and heading (0 here), no pitch."""
    return points_odom - robot_pose(t)[1]


def cloud_msg(stamp: rospy.Time, xyz: np.ndarray, labels: np.ndarray) -> PointCloud2:
    m = PointCloud2()
    m.header.stamp, m.header.frame_id = stamp, "camera_link"
    m.fields = [PointField("x", 0, PointField.FLOAT32, 1), PointField("y", 4, PointField.FLOAT32, 1),
                PointField("z", 8, PointField.FLOAT32, 1), PointField("label", 12, PointField.UINT32, 1)]
    m.height, m.width, m.point_step = 1, len(xyz), 16
    m.row_step, m.is_dense = 16 * len(xyz), True
    m.data = b"".join(struct.pack("<fffI", *p, int(l)) for p, l in zip(xyz.astype(np.float32), labels))
    return m


def transform(stamp: rospy.Time, parent: str, child: str, p: np.ndarray, pitch: float) -> TransformStamped:
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = p
    t.transform.rotation.y, t.transform.rotation.w = quat_y(pitch)
    return t


def write_bag(path: Path) -> None:
    with rosbag.Bag(str(path), "w") as bag:
        bag.write("/tf_static", TFMessage([transform(rospy.Time.from_sec(T0), "base_link", "camera_link", CAMERA_T,
                                                     CAMERA_PITCH)]), rospy.Time.from_sec(T0))
        for i in range(0, 2 * 50 + 1):  # odometry and tf at 50 Hz for 2 s
            t = T0 + i * 0.02
            stamp = rospy.Time.from_sec(t)
            o = Odometry()
            o.header.stamp, o.header.frame_id, o.child_frame_id = stamp, "odom", "base_link"
            o.twist.twist.linear.x, o.twist.twist.angular.z = SPEED, OMEGA
            bag.write("/odom", o, stamp)
            bag.write("/tf", TFMessage([transform(stamp, "odom", "base_link", robot_pose(t)[1], PITCH)]), stamp)
            fix = NavSatFix()
            fix.header.stamp, fix.header.frame_id = stamp, "gps"
            bag.write("/gps/fix", fix, stamp)
        for t in CLOUD_TIMES:
            xyz, labels = world_points(robot_pose(t)[1][0])
            bag.write("/camera/depth/points", cloud_msg(rospy.Time.from_sec(t), in_camera(xyz, t), labels),
                      rospy.Time.from_sec(t))


def write_pcd(path: Path, xyz: np.ndarray, labels: np.ndarray) -> None:
    lines = ["VERSION .7", "FIELDS x y z label", "SIZE 4 4 4 4", "TYPE F F F U", "COUNT 1 1 1 1",
             f"WIDTH {len(xyz)}", "HEIGHT 1", "VIEWPOINT 0 0 0 1 0 0 0", f"POINTS {len(xyz)}", "DATA ascii"]
    lines += [f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g} {l}" for p, l in zip(xyz.astype(np.float32), labels)]
    path.write_text("\n".join(lines) + "\n")


def safetensors(path: Path) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    data = path.read_bytes()
    n = struct.unpack("<Q", data[:8])[0]
    header = json.loads(data[8:8 + n])
    out = {}
    for name, t in header.items():
        if name == "__metadata__":
            continue
        lo, hi = t["data_offsets"]
        dtype = {"F32": np.float32, "I32": np.int32}[t["dtype"]]
        out[name] = np.frombuffer(data[8 + n + lo:8 + n + hi], dtype=dtype).reshape(t["shape"])
    return out, header.get("__metadata__", {})


def run(tool: str, *args: str) -> subprocess.CompletedProcess:
    r = subprocess.run([tool, *args], capture_output=True, text=True, timeout=600)
    print(f"$ trav_costmap {' '.join(args)}  -> exit {r.returncode}")
    return r


def check_outputs(out: Path, occupancy: Path) -> dict[str, np.ndarray]:
    pictures = sorted(out.glob("costmap_*.png"))
    check(len(pictures) == len(CLOUD_TIMES), f"{len(pictures)} pictures for {len(CLOUD_TIMES)} clouds")
    grids, meta = safetensors(out / "grids.safetensors")
    check(grids["traversability"].shape == (4, 100, 100), f"grids of shape {grids['traversability'].shape}")
    stamps = [s + ns * 1e-9 for s, ns in grids["stamp"]]
    check(all(abs(a - b) < 1e-6 for a, b in zip(stamps, CLOUD_TIMES)), f"grid stamps {stamps}")
    check(all(abs(p[0] - SPEED * (t - T0)) < 1e-4 for p, t in zip(grids["pose"], CLOUD_TIMES)), "grid poses")
    check(np.allclose(grids["velocity"], [SPEED, OMEGA]), "velocities from /odom")
    check(meta.get("frame") == "odom" and (grids["state"] == 2).any(), "frame odom, lethal cells (the rock)")
    messages = list(rosbag.Bag(str(occupancy)).read_messages())
    occ = [m for topic, m, _ in messages if topic == "/traversability_node/traversability"]
    maps = [m for topic, m, _ in messages if topic == "/traversability_node/grid"]
    check(len(occ) == 4 and len(maps) == 4, f"{len(occ)} OccupancyGrids and {len(maps)} TraversabilityMaps")
    check(all(m.header.frame_id == "odom" for m in occ + maps), "occupancy bag in frame odom")
    check(all(abs(m.header.stamp.to_sec() - t) < 1e-6 for m, t in zip(occ, CLOUD_TIMES)), "occupancy stamps")
    check(all(m.info.width == 100 and m.info.height == 100 and abs(m.info.resolution - 0.1) < 1e-6 for m in occ),
          "occupancy 100 x 100 at 0.1 m")
    check(all(len(m.data) == 10000 and 100 in m.data and -1 in m.data for m in occ), "occupancy data")
    return grids


def check_same_as_file(tool: str, work: Path, grids: dict[str, np.ndarray]) -> None:
    t = CLOUD_TIMES[0]
    xyz, labels = world_points(robot_pose(t)[1][0])
    write_pcd(work / "first.pcd", in_level_robot_frame(xyz, t), labels)
    r = run(tool, "file", str(work / "first.pcd"), "--velocity", f"{SPEED},{OMEGA}", "--out", str(work / "file"))
    check(r.returncode == 0, "file mode runs")
    single, _ = safetensors(work / "file" / "costmap.safetensors")
    same_state = (single["state"] == grids["state"][0]).all()
    known = single["state"] == 1
    # The same points, levelled here and by the bag mode: float32 rounding apart, so last-bit differences.
    diff = float(np.abs(single["traversability"][known] - grids["traversability"][0][known]).max())
    check(same_state and known.any() and diff < 1e-4,
          f"first cloud's grid = file mode's ({known.sum()} traversable cells, states "
          f"{'equal' if same_state else 'DIFFER'}, max difference {diff:.2g})")


def check_label_map(tool: str, bag: str, work: Path) -> None:
    """A label map that maps the trail's id only: the rock's points become unknown (and are counted)."""
    (work / "trail_only.yaml").write_text("name: trail_only\nmap:\n  2: trail\n")
    r = run(tool, "bag", bag, "--label-map", str(work / "trail_only.yaml"), "--no-pictures", "--out", str(work / "map"))
    grids = safetensors(work / "map" / "grids.safetensors")[0] if r.returncode == 0 else None
    # Without its class the low rock is not lethal.
    mapped = [int((s == 2).sum()) for s in grids["state"]] if grids is not None else []
    plain = [int((s == 2).sum()) for s in safetensors(work / "all" / "grids.safetensors")[0]["state"]]
    check(len(mapped) == 4 and all(m == 0 < p for m, p in zip(mapped, plain))
          and "does not map the ids of 256 of 7456 points" in r.stderr,
          f"--label-map: unmapped rock ids unknown and named (lethal cells {mapped}, without the map {plain})")


def check_failures(tool: str, bag: str, work: Path) -> None:
    out = ["--out", str(work / "bad"), "--method", "tns"]
    r = run(tool, "bag", bag, "--cloud-topic", "/gps/fix", *out)
    check(r.returncode != 0 and "topic /gps/fix carries sensor_msgs/NavSatFix" in r.stderr, "wrong-type cloud topic named")
    r = run(tool, "bag", bag, "--odom-topic", "/gps/fix", *out)
    check(r.returncode != 0 and "topic /gps/fix carries sensor_msgs/NavSatFix" in r.stderr, "wrong-type odom topic named")
    r = run(tool, "bag", bag, "--cloud-topic", "/lidar/points", *out)
    check(r.returncode != 0 and "no messages on /lidar/points" in r.stderr and "/camera/depth/points" in r.stderr,
          "missing topic named, with the bag's cloud topics")
    r = run(tool, "bag", bag, "--robot-frame", "base_footprint", *out)
    check(r.returncode == 1 and "base_footprint" in r.stderr and "no transform" in r.stderr, "missing transform named")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trav_costmap")
    ap.add_argument("workdir")
    args = ap.parse_args()
    work = Path(args.workdir)
    work.mkdir(parents=True, exist_ok=True)
    for old in (work / "all").glob("costmap_*.png"):
        old.unlink()
    bag = work / "drive.bag"
    write_bag(bag)
    r = run(args.trav_costmap, "bag", str(bag), "--out", str(work / "all"), "--occupancy-bag", str(work / "grids.bag"))
    print(r.stdout + r.stderr)
    check(r.returncode == 0 and "predicted 4" in r.stdout and "left" in r.stderr, "bag mode runs, with progress")
    if r.returncode == 0:
        check_same_as_file(args.trav_costmap, work, check_outputs(work / "all", work / "grids.bag"))
    r = run(args.trav_costmap, "bag", str(bag), "--every", "2", "--method", "tns", "--no-pictures",
            "--out", str(work / "every"))
    check(r.returncode == 0 and safetensors(work / "every" / "grids.safetensors")[0]["state"].shape[0] == 2, "--every 2")
    r = run(args.trav_costmap, "bag", str(bag), "--start", "0.4", "--end", "1.2", "--method", "tns", "--no-pictures",
            "--out", str(work / "range"))
    check(r.returncode == 0 and safetensors(work / "range" / "grids.safetensors")[0]["state"].shape[0] == 2,
          "--start 0.4 --end 1.2: the clouds at 0.51 and 1.01 s")
    check_label_map(args.trav_costmap, str(bag), work)
    check_failures(args.trav_costmap, str(bag), work)
    if FAILURES:
        print(f"test_costmap_bag: {len(FAILURES)} failed")
        return 1
    print("test_costmap_bag: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
