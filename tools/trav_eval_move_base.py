#!/usr/bin/env python3
"""Trial client of `trav_eval --navigator move_base` (launch_docs/evaluation.md): drives navigation
trials through move_base on a running eval_move_base.launch graph and writes one JSON line per trial.

For each trial of the --trials file (a JSON array written by trav_eval: index, start [x, y], yaw,
goal [x, y], timeout [s], goal_tolerance [m]) it cancels move_base's goal, places the robot at the
start (trav_sim_node's ~start_x/~start_y/~start_yaw and sim/reset), waits --settle seconds of
simulated time, clears move_base's costmaps, sends the goal through the move_base action and
watches odom and sim/events until the trial ends:
  goal     the robot is within goal_tolerance of the goal (odometry, as the internal navigator)
  event    the simulator reported a collision, rollover, stuck or left the map (its sim/events line)
  timeout  `timeout` simulated seconds since the goal was sent
  aborted  move_base ended the goal (gave up after its recovery behaviours) short of the goal
The record also holds the trajectory (every 0.1 s simulated), the IMU samples ([a_z, up], for the
stability metric), the wall time and move_base's last warnings and errors during the trial (its
planners' and recovery behaviours' messages on /rosout: "messages", [time from the goal, level,
text], the last MAX_MESSAGES, a message repeated at once counted rather than kept twice) and, at
each trajectory sample, the latest command on /cmd_vel ("commands", [forward speed, yaw rate]),
which tells a robot that stalled under a command from one the controller stopped.
trav_eval turns the records into its trial results and the failures' causes.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import threading
import time

ENDED_STATES = None  # actionlib terminal states, filled in once actionlib is imported
MAX_MESSAGES = 5     # move_base's last warnings and errors kept per trial
LOG_LEVELS = {4: "warn", 8: "error", 16: "fatal"}  # rosgraph_msgs/Log levels from WARN up
MOVE_BASE = "/move_base"  # the node whose /rosout messages are kept (its planners run inside it)


class TrialWatch:
    """What the subscribers see during one trial; thread-safe."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.active = False
        self.goal = (0.0, 0.0)
        self.tolerance = 0.5
        self.end: str | None = None
        self.event = ""
        self.trajectory: list[list[float]] = []
        self.commands: list[list[float]] = []  # the latest /cmd_vel at each trajectory sample
        self.command = [0.0, 0.0]
        self.imu: list[list[float]] = []
        self.next_sample = 0.0
        self.end_stamp = 0.0
        self.last_stamp = 0.0
        self.start_stamp = 0.0
        self.messages: list[list] = []  # [time from the goal, level, text, repeats]

    def begin(self, goal: tuple[float, float], tolerance: float, stamp: float = 0.0) -> None:
        with self.lock:
            self.active, self.goal, self.tolerance = True, goal, tolerance
            self.end, self.event = None, ""
            self.trajectory, self.commands, self.imu, self.messages = [], [], [], []
            self.command = [0.0, 0.0]
            self.next_sample = 0.0
            self.start_stamp = stamp

    def finish(self, end: str, stamp: float) -> None:
        """The first end wins."""
        with self.lock:
            if self.active and self.end is None:
                self.end, self.end_stamp, self.active = end, stamp, False

    def on_odom(self, msg) -> None:
        p = msg.pose.pose.position
        t = msg.header.stamp.to_sec()
        with self.lock:
            self.last_stamp = t
            if not self.active:
                return
            if t >= self.next_sample:
                self.trajectory.append([round(p.x, 4), round(p.y, 4)])
                self.commands.append(list(self.command))
                self.next_sample = t + 0.1
            reached = math.hypot(p.x - self.goal[0], p.y - self.goal[1]) < self.tolerance
        if reached:
            self.finish("goal", t)

    def on_cmd_vel(self, msg) -> None:
        """geometry_msgs/Twist from /cmd_vel: what the controller commands."""
        with self.lock:
            self.command = [round(msg.linear.x, 3), round(msg.angular.z, 3)]

    def on_imu(self, msg) -> None:
        q = msg.orientation
        up = 1.0 - 2.0 * (q.x * q.x + q.y * q.y)  # R(2, 2): the body's z axis against the world's
        with self.lock:
            if self.active:
                self.imu.append([round(msg.linear_acceleration.z, 5), round(up, 6)])

    def on_rosout(self, msg) -> None:
        """rosgraph_msgs/Log from /rosout_agg: move_base's warnings and errors during a trial."""
        level = LOG_LEVELS.get(msg.level)
        if level is None or msg.name != MOVE_BASE:
            return
        with self.lock:
            if not self.active:
                return
            if self.messages and self.messages[-1][1:3] == [level, msg.msg]:
                self.messages[-1][3] += 1
                return
            t = round(max(0.0, msg.header.stamp.to_sec() - self.start_stamp), 2)
            self.messages = (self.messages + [[t, level, msg.msg, 1]])[-MAX_MESSAGES:]

    def on_event(self, msg) -> None:
        with self.lock:
            if not self.active:
                return
            self.event = msg.data
            stamp = self.last_stamp
        self.finish("event", stamp)


def load_trials(path: str) -> list[dict]:
    with open(path) as f:
        trials = json.load(f)
    if not isinstance(trials, list):
        raise ValueError(f"{path}: expected a JSON array of trials")
    for t in trials:
        for key in ("index", "start", "yaw", "goal", "timeout", "goal_tolerance"):
            if key not in t:
                raise ValueError(f"{path}: trial {t.get('index', '?')} has no '{key}'")
    return trials


class Graph:
    """The running graph: move_base's action, trav_sim_node's reset, the costmaps' clearing."""

    def __init__(self, args, watch: TrialWatch) -> None:
        import actionlib
        import rospy
        from actionlib_msgs.msg import GoalStatus
        from move_base_msgs.msg import MoveBaseAction
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import Imu
        from rosgraph_msgs.msg import Log
        from std_msgs.msg import String
        from std_srvs.srv import Empty, Trigger
        global ENDED_STATES
        ENDED_STATES = {GoalStatus.SUCCEEDED: "succeeded", GoalStatus.ABORTED: "aborted",
                        GoalStatus.REJECTED: "rejected", GoalStatus.PREEMPTED: "preempted",
                        GoalStatus.RECALLED: "recalled", GoalStatus.LOST: "lost"}
        self.rospy, self.args = rospy, args
        deadline = time.time() + args.wait
        # rospy reads /use_sim_time once, in init_node: the master and the launch's parameters first.
        wall_wait(lambda: sim_time_is_set(), deadline, "the ROS master and /use_sim_time")
        rospy.init_node("trav_eval_move_base")
        # Simulated time must run before anything below can time out in it.
        wall_wait(lambda: rospy.wait_for_message("/clock", Clock, timeout=5.0), deadline, "/clock (trav_sim_node)")
        rospy.Subscriber("/odom", Odometry, watch.on_odom, queue_size=50)
        rospy.Subscriber("/imu/data", Imu, watch.on_imu, queue_size=400)
        rospy.Subscriber("/cmd_vel", Twist, watch.on_cmd_vel, queue_size=20)
        rospy.Subscriber("/sim/events", String, watch.on_event, queue_size=20)
        rospy.Subscriber("/rosout_agg", Log, watch.on_rosout, queue_size=100)
        for name in ("/sim/reset", "/move_base/clear_costmaps"):
            wall_wait(lambda: rospy.wait_for_service(name, timeout=5.0), deadline, name)
        self.reset = rospy.ServiceProxy("/sim/reset", Trigger)
        self.clear = rospy.ServiceProxy("/move_base/clear_costmaps", Empty)
        self.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        wall_wait(lambda: self.client.wait_for_server(rospy.Duration(2.0)), deadline, "the move_base action")
        self.sim_node = args.sim_node

    def place(self, trial: dict) -> None:
        rp = self.rospy
        self.client.cancel_all_goals()
        rp.set_param(f"{self.sim_node}/start_x", float(trial["start"][0]))
        rp.set_param(f"{self.sim_node}/start_y", float(trial["start"][1]))
        rp.set_param(f"{self.sim_node}/start_yaw", float(trial["yaw"]))
        res = self.reset()
        if not res.success:
            raise RuntimeError(f"trial {trial['index']}: sim/reset {res.message}")
        rp.sleep(self.args.settle)
        self.clear()
        rp.sleep(0.2)

    def goal(self, trial: dict):
        from move_base_msgs.msg import MoveBaseGoal
        g = MoveBaseGoal()
        g.target_pose.header.frame_id = "odom"
        g.target_pose.header.stamp = self.rospy.Time.now()
        g.target_pose.pose.position.x, g.target_pose.pose.position.y = map(float, trial["goal"])
        g.target_pose.pose.orientation.w = 1.0
        return g


def sim_time_is_set() -> bool:
    import rosgraph
    try:
        return rosgraph.Master("/trav_eval_move_base").getParam("/use_sim_time") is True
    except Exception:  # no master yet, or no such parameter yet
        time.sleep(0.5)
        return False


def wall_wait(call, deadline: float, what: str) -> None:
    """Retries `call` (which raises or returns False on a timeout) until the wall-clock deadline."""
    while True:
        try:
            if call() is not False:
                return
        except Exception:  # rospy.ROSException on a timeout
            pass
        if time.time() > deadline:
            raise RuntimeError(f"timed out waiting for {what}")


def run_trial(graph: Graph, watch: TrialWatch, trial: dict) -> dict:
    rp = graph.rospy
    wall0 = time.time()
    graph.place(trial)
    t0 = rp.Time.now().to_sec()
    watch.begin(tuple(map(float, trial["goal"])), float(trial["goal_tolerance"]), t0)
    graph.client.send_goal(graph.goal(trial))
    state = -1
    short_since = None
    while not rp.is_shutdown() and watch.end is None:
        now = rp.Time.now().to_sec()
        state = graph.client.get_state()
        if now - t0 > float(trial["timeout"]):
            watch.finish("timeout", now)
        elif state in ENDED_STATES:
            # move_base is done with the goal; a success there still needs the odometry's tolerance
            short_since = now if short_since is None else short_since
            if now - short_since > 1.0:
                watch.finish("aborted", now)
        rp.sleep(0.05)
    graph.client.cancel_all_goals()
    with watch.lock:
        rec = {"index": trial["index"], "end": watch.end or "aborted", "time": round(max(0.0, watch.end_stamp - t0), 3),
               "wall_s": round(time.time() - wall0, 2), "move_base_state": state,
               "trajectory": watch.trajectory or [[float(trial["start"][0]), float(trial["start"][1])]],
               "imu": watch.imu, "messages": [list(m) for m in watch.messages],
               "commands": [list(c) for c in watch.commands]}
        if watch.end == "event":
            rec["event"] = watch.event
    return rec


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--trials", required=True, help="JSON array of trials (written by trav_eval)")
    parser.add_argument("--out", required=True, help="JSON-lines file, one record per trial (appended, flushed)")
    parser.add_argument("--settle", type=float, default=1.0, help="[s, simulated] after placing the robot, before the goal")
    parser.add_argument("--wait", type=float, default=180.0, help="[s, wall] for the graph to come up")
    parser.add_argument("--sim-node", default="/trav_sim_node", help="trav_sim_node's name (its ~start_* parameters)")
    args, _ = parser.parse_known_args()
    try:
        trials = load_trials(args.trials)
        watch = TrialWatch()
        graph = Graph(args, watch)
        with open(args.out, "a") as out:
            for trial in trials:
                rec = run_trial(graph, watch, trial)
                if graph.rospy.is_shutdown():
                    raise RuntimeError("ROS shut down during a trial")
                out.write(json.dumps(rec) + "\n")
                out.flush()
    except (RuntimeError, ValueError, OSError) as e:
        print(f"trav_eval_move_base: {e}", file=sys.stderr, flush=True)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
