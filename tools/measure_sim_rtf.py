#!/usr/bin/env python3
"""Measures a running simulation: the real-time factor (/clock advance per wall second) and the
rate of topics, for example the traversability layer's `timing` topic (one message per predicted
frame) to get the layer's update rate. Prints one JSON line.

  measure_sim_rtf.py --seconds 60 --warmup 20 \\
      --topic /move_base/local_costmap/traversability/timing \\
      --topic /move_base/global_costmap/traversability/timing --topic /camera/depth/points

Rates are per simulated second (what the robot sees) and per wall second. For topics carrying
std_msgs/String JSON with "total_ms" (the layer's and traversability_node's timing), the mean and
95th percentile of total_ms are reported too. --process NAME (repeatable) also reports the CPU that
each process whose command line contains NAME used during the measurement (user + system time per
wall second, in percent of one core, from /proc), and their sum: the CPU of the navigation loop.

  measure_sim_rtf.py --seconds 40 --process move_base --process traversability_node --process trav_sim_node"""
from __future__ import annotations

import argparse
import json
import os
import sys
import threading
import time

import rospy
import rostopic
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String


def find_processes(name: str) -> list[int]:
    """Process ids whose command line contains `name` (this script excluded)."""
    pids = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if name in cmd and "measure_sim_rtf" not in cmd:
            pids.append(int(entry))
    return pids


def cpu_seconds(pid: int) -> float | None:
    """User + system CPU time of a process [s] (fields 14 and 15 of /proc/PID/stat)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def parse_args() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=30.0, help="wall seconds to measure [30]")
    parser.add_argument("--warmup", type=float, default=5.0, help="wall seconds to wait before measuring [5]")
    parser.add_argument("--topic", action="append", default=[], help="topic whose rate to measure (repeatable)")
    parser.add_argument("--process", action="append", default=[],
                        help="report the CPU use of processes whose command line contains this (repeatable)")
    return parser.parse_args(rospy.myargv()[1:])


class Recorder:
    """/clock and the topics' messages, kept only while `measuring` is set."""

    def __init__(self, topics: list[str]) -> None:
        self.lock = threading.Lock()
        self.measuring = False
        self.clock: list[tuple[float, float]] = []
        self.counts: dict[str, list[tuple[float, float, float | None]]] = {t: [] for t in topics}

    def on_clock(self, m: Clock) -> None:
        if self.measuring:
            with self.lock:
                self.clock.append((time.monotonic(), m.clock.to_sec()))

    def on_msg(self, msg, topic: str) -> None:
        if not self.measuring:
            return
        total = None
        data = getattr(msg, "data", None)
        if isinstance(data, str) and data.startswith("{"):
            try:
                total = float(json.loads(data).get("total_ms"))
            except (ValueError, TypeError):
                total = None
        with self.lock:
            self.counts[topic].append((time.monotonic(), rospy.Time.now().to_sec(), total))

    def taken(self) -> tuple[list[tuple[float, float]], dict[str, list[tuple[float, float, float | None]]]]:
        with self.lock:
            return list(self.clock), {t: list(v) for t, v in self.counts.items()}


def subscribe(topics: list[str], rec: Recorder) -> bool:
    """Subscribes to /clock and each topic once it is published (30 s at most); False when one is not."""
    rospy.Subscriber("/clock", Clock, rec.on_clock, queue_size=1000)
    for t in topics:
        deadline = time.monotonic() + 30
        kind = None
        while kind is None and time.monotonic() < deadline:
            kind, _, _ = rostopic.get_topic_type(t)
            if kind is None:
                time.sleep(0.5)
        if kind is None:
            print(f"measure_sim_rtf: {t} is not published", file=sys.stderr)
            return False
        # Only timing lines are read; everything else is counted without deserialising (cheap, and
        # needs no Python message package).
        rospy.Subscriber(t, String if kind == "std_msgs/String" else rospy.AnyMsg, rec.on_msg, callback_args=t,
                         queue_size=100)
    return True


def topic_rates(got: dict[str, list[tuple[float, float, float | None]]], sim: float,
                wall: float) -> dict[str, object]:
    """Messages per simulated and per wall second of each topic, with total_ms statistics where present."""
    out: dict[str, object] = {}
    for t, v in got.items():
        entry: dict[str, object] = {"messages": len(v), "per_sim_s": round(len(v) / sim, 2),
                                    "per_wall_s": round(len(v) / wall, 2)}
        totals = sorted(x[2] for x in v if x[2] is not None)
        if totals:
            entry["total_ms_mean"] = round(sum(totals) / len(totals), 1)
            entry["total_ms_p95"] = round(totals[int(0.95 * (len(totals) - 1))], 1)
        out[t] = entry
    return out


def cpu_percent(pids: dict[str, list[int]], cpu_start: dict[int, float | None], cpu_end: dict[int, float | None],
                cpu_wall: float) -> dict[str, float]:
    """CPU of each --process name over the measurement, in percent of one core, and their total."""
    cpu: dict[str, float] = {}
    for name, found in pids.items():
        used = sum(cpu_end[p] - cpu_start[p] for p in found if cpu_start[p] is not None and cpu_end[p] is not None)
        cpu[name] = round(100.0 * used / cpu_wall, 1)
    cpu["total"] = round(sum(cpu.values()), 1)
    return cpu


def main() -> int:
    args = parse_args()
    rospy.init_node("measure_sim_rtf", anonymous=True, disable_signals=True)
    rec = Recorder(args.topic)
    if not subscribe(args.topic, rec):
        return 1
    time.sleep(args.warmup)
    pids = {name: find_processes(name) for name in args.process}
    for name, found in pids.items():
        if not found:
            print(f"measure_sim_rtf: no process matches '{name}'", file=sys.stderr)
            return 1
    cpu_start = {pid: cpu_seconds(pid) for found in pids.values() for pid in found}
    wall_start = time.monotonic()
    rec.measuring = True
    time.sleep(args.seconds)
    rec.measuring = False
    cpu_wall = time.monotonic() - wall_start
    cpu_end = {pid: cpu_seconds(pid) for pid in cpu_start}
    clock, got = rec.taken()
    if len(clock) < 2:
        print("measure_sim_rtf: no /clock", file=sys.stderr)
        return 1
    wall = clock[-1][0] - clock[0][0]
    sim = clock[-1][1] - clock[0][1]
    out: dict[str, object] = {"wall_s": round(wall, 2), "sim_s": round(sim, 2), "real_time_factor": round(sim / wall, 3)}
    out.update(topic_rates(got, sim, wall))
    if pids:
        out["cpu_percent_of_one_core"] = cpu_percent(pids, cpu_start, cpu_end, cpu_wall)
    print(json.dumps(out), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
