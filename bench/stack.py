# Copyright 2026 rmfc_ros maintainers
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.
"""ROS stack speed beside its floor, measured in the same run (issue 3).

floor: the same five nodes, topics, QoS, use_sim_time and executor, with callbacks that
do nothing but forward prebuilt messages -- the cost of rclpy itself. The prebuilt
messages carry what the stack's carry (frame ids, a one-point reference): rclpy's cost
to serialize and deserialize a message grows with its content, and an empty
MultiDOFJointTrajectory would leave part of rclpy's work on the stack's side.
stack: `rmfc run` (lockstep, recording on) in one process and across processes, each
run alternated with a floor run so both see the same machine load; the ratios are of
the medians; the five-process floor runs the do-nothing nodes a process each. realtime:
odom -> cmd_wrench latency and the 100 Hz period jitter, each after the same floor on a
100 Hz wall timer (what rclpy and the machine itself do).

Both executors (rmfc_ros.ros.lifetime.make_executor) are measured, each beside its own floor.

    .venv/bin/python bench/stack.py [--duration 40] [--repeats 3] [--executors single,events]
        [--parts one,proc,rt,rtproc] [--load N] [--priority P]
"""
from __future__ import annotations

import argparse
import multiprocessing
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import rclpy
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros.bag.mcap_io import message_class
from rmfc_ros.core.flight import Flight
from rmfc_ros.ros import default_environment
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.lifetime import make_executor, no_collection_in_flight
from rmfc_ros.ros.qos import LOOP_QOS, TOPICS
from rmfc_ros.ros.realtime import RealtimeScheduling
from rmfc_ros.stack.inprocess import run_stack
from rmfc_ros.stack.nodes import node_priority
from rmfc_ros.stack.processes import run_processes

SIM = [Parameter("use_sim_time", value=True)]


def _loop_messages():
    """One message of each loop topic with the content the stack's nodes put in it."""
    from rmfc_ros.core.odometry import Odom
    from rmfc_ros.core.trajectories.square import SquareTrajectory
    one = np.ones(3)
    odom = M.odom_msg(Odom(0.0, one, np.array([0.0, 0.0, 0.0, 1.0]), one, one), 0)
    return (odom, M.reference_msg(SquareTrajectory().sample(1.0), 0), M.accel_msg(np.ones(6), 0),
            M.wrench_msg(np.ones(4), 0))


# the stack's start order across processes; in one process they are created in reverse,
# the plant first, as rmfc_ros.stack.inprocess.run_stack creates its nodes
ROLES = ("recorder", "trajectory", "controller", "estimator", "plant")
CLOCK_SUBSCRIBERS = 5   # the trajectory's own, the time sources of the 3 sim-time nodes, the recorder


class Floor:
    """The do-nothing topology's nodes of some `roles` in one rclpy context: the plant
    role publishes sample k (/clock and odom; its ground truth once the command is in, as
    the plant node does) and the next one when cmd_wrench comes back (lockstep) or on a
    100 Hz wall timer (realtime), up to n_steps; the others
    only forward prebuilt messages. All roles in one context are the one-process floor;
    one role per process, the five-process one."""

    def __init__(self, ctx, roles, n_steps: int, realtime: bool = False):
        self.nodes = {r: Node(r, context=ctx, parameter_overrides=[] if r in ("plant", "recorder") else SIM)
                      for r in roles}
        self.n_steps = n_steps
        self.realtime = realtime
        self.k = 0
        self.sent = []       # wall time [s, monotonic] of each sample's odom
        self.latencies = []  # realtime: odom -> the cmd_wrench of its stamp [s], late ones too
        self.late = 0        # realtime: commands that came after the next tick
        self._have = set()
        self._held = []      # (publisher, message) of the ground truth, out once the command is in
        self.odom, self.ref, self.acc, self.cmd = _loop_messages()
        self.clock = Clock()     # refilled, as the plant node does
        make = {"plant": self._plant, "trajectory": self._trajectory, "estimator": self._estimator,
                "controller": self._controller, "recorder": self._recorder}
        for r, node in self.nodes.items():
            make[r](node)

    def _plant(self, node):
        self.pubs = {t: node.create_publisher(c, t, LOOP_QOS) for t, c in
                     (("/clock", Clock), ("odom", Odometry), ("ground_truth/odom", Odometry),
                      ("ground_truth/disturbance", AccelStamped))}
        self.cmd_sub = node.create_subscription(WrenchStamped, "cmd_wrench", self._on_cmd, LOOP_QOS)

    def _trajectory(self, node):
        pub = node.create_publisher(MultiDOFJointTrajectory, "reference", LOOP_QOS)

        def on_clock(m):
            self.ref.header.stamp = m.clock
            pub.publish(self.ref)
        node.create_subscription(Clock, "/clock", on_clock, LOOP_QOS)

    def _estimator(self, node):
        pub = node.create_publisher(AccelStamped, "disturbance", LOOP_QOS)

        def on_odom(m):
            self.acc.header.stamp = m.header.stamp
            pub.publish(self.acc)
        node.create_subscription(Odometry, "odom", on_odom, LOOP_QOS)
        node.create_subscription(WrenchStamped, "cmd_wrench", lambda m: None, LOOP_QOS)

    def _controller(self, node):
        pub = node.create_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS)

        def take(kind):
            def cb(m):
                self._have.add(kind)
                if len(self._have) == 3:
                    self._have.clear()
                    self.cmd.header.stamp = m.header.stamp
                    pub.publish(self.cmd)
            return cb
        node.create_subscription(Odometry, "odom", take("o"), LOOP_QOS)
        node.create_subscription(MultiDOFJointTrajectory, "reference", take("r"), LOOP_QOS)
        node.create_subscription(AccelStamped, "disturbance", take("d"), LOOP_QOS)

    def _recorder(self, node):
        for t, tn in TOPICS.items():
            node.create_subscription(message_class(tn), t, lambda d: None, LOOP_QOS, raw=True)

    def sample(self):
        ns = M.step_ns(self.k, 0.01)
        M.set_stamp(self.odom.header.stamp, ns)
        self.pubs["/clock"].publish(M.clock_msg(ns, out=self.clock))
        self.pubs["odom"].publish(self.odom)
        self.sent.append(time.monotonic())   # after the odom, as the plant node notes it
        self._held.append((self.pubs["ground_truth/odom"], self.odom))

    def _release(self):
        """The ground truth goes out once the command is in, as the plant node's does."""
        for pub, msg in self._held:
            pub.publish(msg)
        self._held.clear()

    def _next(self):
        self._release()
        self._held.append((self.pubs["ground_truth/disturbance"], self.acc))
        self.k += 1
        if self.k <= self.n_steps:
            self.sample()
        else:
            self._release()

    def _on_cmd(self, m):
        if not self.realtime:
            self._next()
            return
        k = M.to_ns(m.header.stamp) // M.step_ns(1, 0.01)    # charged as the plant node does
        if k < len(self.sent):
            self.latencies.append(time.monotonic() - self.sent[k])
            self.late += k < self.k
        self._release()

    def _matched(self, ex, settle: float) -> None:
        """Spin until every odom subscriber and the cmd_wrench publisher are matched, and
        `settle` s more for the links between the other roles."""
        end = time.monotonic() + 30
        while (self.pubs["odom"].get_subscription_count() < 3 or self.cmd_sub.get_publisher_count() < 1
               or self.pubs["/clock"].get_subscription_count() < CLOCK_SUBSCRIBERS) and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        end = time.monotonic() + settle
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.01)

    def fly(self, ex, settle: float):
        """Plant role: fly n_steps once matched. Lockstep: (mean, median) wall seconds per
        step. Realtime: (odom -> cmd_wrench latencies [s], odom wall times [s], late commands)."""
        self._matched(ex, settle)
        with no_collection_in_flight():    # as the stack's run does
            t0 = time.monotonic()
            self.sample()
            if self.realtime:
                self.nodes["plant"].create_timer(0.01, self._next)
            while self.k <= self.n_steps:
                ex.spin_once(timeout_sec=1.0)
            wall = time.monotonic() - t0
        if self.realtime:
            return self.latencies, self.sent, self.late
        return wall / self.n_steps, float(np.median(np.diff(self.sent)))

    def destroy(self):
        for n in self.nodes.values():
            n.destroy_node()


def floor_run(n_steps: int, executor: str, realtime: bool = False, priority: int = 0):
    """Floor.fly of the do-nothing topology in one process (at SCHED_FIFO `priority`, as
    run_stack flies a flight with that realtime_priority)."""
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    floor = Floor(ctx, ROLES[::-1], n_steps, realtime)
    ex = make_executor(ctx, executor)
    for n in floor.nodes.values():
        ex.add_node(n)
    try:
        with RealtimeScheduling(priority):
            return floor.fly(ex, settle=0.5)
    finally:
        floor.destroy()
        rclpy.shutdown(context=ctx)


def _floor_process(role: str, n_steps: int, executor: str, realtime: bool, results, priority: int = 0) -> None:
    """One role of the floor in its own process, at the priority the stack gives that
    node (stack.nodes.node_priority); the plant's puts what it flew in results."""
    default_environment()
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    floor = Floor(ctx, [role], n_steps, realtime)
    ex = make_executor(ctx, executor)
    for n in floor.nodes.values():
        ex.add_node(n)
    RealtimeScheduling(node_priority(f"{role}_node", priority)).apply()
    try:
        if role == "plant":
            results.put(floor.fly(ex, settle=1.0))
        else:
            # until the parent's SIGINT, which rclpy's signal handler turns into a shutdown
            while ctx.ok():
                ex.spin_once(timeout_sec=0.5)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        floor.destroy()      # DDS participants go away cleanly (no shared memory left behind)
        rclpy.try_shutdown(context=ctx)


def floor_processes(n_steps: int, executor: str, realtime: bool = False, priority: int = 0):
    """Floor.fly of the do-nothing topology with each of the five nodes in its own OS
    process, each spinning its own executor, as the stack's `--processes` runs them."""
    mp = multiprocessing.get_context("spawn")
    results = mp.Queue()
    procs = [mp.Process(target=_floor_process, args=(r, n_steps, executor, realtime, results, priority),
                        daemon=True) for r in ROLES]
    for p in procs:
        p.start()
    try:
        return results.get(timeout=120 + n_steps * 0.05)
    finally:
        procs[-1].join(10)   # the plant ends by itself once it has flown
        for p in procs:      # SIGINT: rclpy shuts the context down, the nodes are destroyed
            if p.is_alive():
                os.kill(p.pid, signal.SIGINT)
        for p in procs:
            p.join(10)
            if p.is_alive():
                p.kill()


def show(xs) -> str:
    return " ".join(f"{x * 1e3:.2f}" for x in xs)


def pct(a, q):
    return float(np.percentile(a, q)) * 1e3


def lockstep(n: int, executor: str, repeats: int, parts: set, tmp: Path, viz: bool = True) -> None:
    """The lockstep stack (with viz_node unless viz is False: the floor has none) beside its floor."""
    floors, ones, pfloors, procs = [], [], [], []     # (mean, median) step time of each run [s]
    for r in range(repeats):
        floors.append(floor_run(n, executor))
        if "one" in parts:
            info = run_stack(Flight(duration=n * 0.01, viz=viz), tmp / f"one-{executor}{r}", executor=executor)
            # from the first sample to the last, as the floor is timed
            ones.append((info["step_wall_s"] / n, float(np.median(np.diff(info["publish_times"])))))
        if "proc" in parts:
            pfloors.append(floor_processes(n, executor))
            info = run_processes(Flight(duration=n * 0.01, viz=viz), tmp / f"proc-{executor}{r}", executor=executor)
            procs.append(info["step_wall_s"] / n)
    floor, floor_med = np.median(floors, axis=0)
    print(f"[{executor}] floor (do-nothing nodes, same topology)  {floor * 1e3:6.3f} ms/step  "
          f"RTF {0.01 / floor:5.2f}x  median step {floor_med * 1e3:.3f} ms  (runs: {show(f[0] for f in floors)})")
    if ones:
        one, one_med = np.median(ones, axis=0)
        print(f"[{executor}] stack, one process, recording on         {one * 1e3:6.3f} ms/step  "
              f"RTF {0.01 / one:5.2f}x  = {one / floor:.2f}x the floor; median step {one_med * 1e3:.3f} ms "
              f"= {one_med / floor_med:.2f}x  (runs: {show(o[0] for o in ones)}; run by run "
              f"{' '.join(f'{o[0] / f[0]:.2f}' for o, f in zip(ones, floors))})")
    if procs:
        pfloor = float(np.median([f[0] for f in pfloors]))
        proc = float(np.median(procs))
        vs_one = f"; the one-process stack is {one / pfloor:.2f}x this floor" if ones else ""
        print(f"[{executor}] floor, five processes                    {pfloor * 1e3:6.3f} ms/step  "
              f"RTF {0.01 / pfloor:5.2f}x  = {pfloor / floor:.2f}x the one-process floor{vs_one}  "
              f"(runs: {show(f[0] for f in pfloors)})")
        ref = f"; {proc / one:.2f}x the one-process step time" if ones else ""
        print(f"[{executor}] stack, five processes, recording on      {proc * 1e3:6.3f} ms/step  "
              f"RTF {0.01 / proc:5.2f}x  = {proc / pfloor:.2f}x its floor{ref}  (runs: {show(procs)})")


def report_realtime(label: str, latencies, publish_times, steps: int, late: int) -> None:
    lat = np.array(latencies)
    per = np.diff(np.array(publish_times))
    print(f"{label}: odom->cmd_wrench latency p50 {pct(lat, 50):.2f} ms  p99 {pct(lat, 99):.2f} ms  "
          f"max {lat.max() * 1e3:.2f} ms  ({len(lat)} of {steps + 1} samples answered, {late} after "
          f"the next tick); period p50 {pct(per, 50):.2f} "
          f"p99 {pct(per, 99):.2f} max {per.max() * 1e3:.2f} ms, missed 10 ms periods (> 15 ms): "
          f"{int(np.sum(per > 0.015))}")


def realtime(n: int, executor: str, processes: bool, tmp: Path, priority: int = 0) -> None:
    """The realtime floor (the do-nothing topology on a 100 Hz wall timer: its late periods
    are the machine's, its latencies rclpy's), then the stack, the same way laid out, both
    at `priority`; with a priority, the same stack without it beside them."""
    where = "five processes" if processes else "one process"
    at = f" at priority {priority}" if priority else ""
    lat, sent, late = (floor_processes if processes else floor_run)(n, executor, realtime=True, priority=priority)
    report_realtime(f"[{executor}] realtime floor, {where}{at}", lat, sent, n, late)
    floor_p99 = pct(lat, 99)
    run = run_processes if processes else run_stack
    for p in ([priority, 0] if priority else [0]):
        info = run(Flight(duration=n * 0.01, mode="realtime", realtime_priority=p, viz=False),
                   tmp / f"rt-{executor}-{'proc' if processes else 'one'}-{p}", executor=executor)
        if not info.get("latencies"):
            print(f"[{executor}] realtime stack, {where}, priority {p}: no flight ({info.get('error')})")
            continue
        report_realtime(f"[{executor}] realtime stack, {where}" + (f" at priority {p}" if p else ", normal priority"),
                        info["latencies"], info["publish_times"], info["steps"], info["late_commands"])
        print(f"    p99 = {pct(info['latencies'], 99) / floor_p99:.2f}x the floor's; late periods "
              f"{info.get('late_periods')}, {'complete' if info['done'] else 'FAILED: ' + str(info.get('error'))}")


def main() -> None:
    default_environment()
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=40.0)
    ap.add_argument("--repeats", type=int, default=3, help="alternated floor/stack runs")
    ap.add_argument("--parts", default="one,proc,rt,rtproc", help="any of one, proc, rt, rtproc")
    ap.add_argument("--executors", default="single,events")
    ap.add_argument("--load", type=int, default=0, help="CPU-burning processes beside every run")
    ap.add_argument("--no-viz", action="store_true", help="lockstep parts without viz_node, as the floor is")
    ap.add_argument("--priority", type=int, default=0, help="realtime parts: SCHED_FIFO priority of the "
                    "plant (floor and stack alike; the stack also without it)")
    args = ap.parse_args()
    parts = set(args.parts.split(","))
    n = int(round(args.duration / 0.01))
    tmp = Path(tempfile.mkdtemp(prefix="rmfc-bench-"))
    print(f"# ROS stack benchmark, {args.duration:.0f} s flights ({n} steps), {os.cpu_count()} cores, "
          f"{args.repeats} alternated repeats, {args.load} CPU burners beside")
    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.load)]
    try:
        for executor in args.executors.split(","):
            if parts & {"one", "proc"}:
                lockstep(n, executor, args.repeats, parts, tmp, viz=not args.no_viz)
            if "rt" in parts:
                realtime(n, executor, False, tmp, args.priority)
            if "rtproc" in parts:
                realtime(n, executor, True, tmp, args.priority)
    finally:
        for b in burners:
            b.kill()


if __name__ == "__main__":
    main()
