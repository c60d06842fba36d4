"""ROS stack speed beside its floor, measured in the same run (issue 3).

floor: the same five nodes, topics, QoS, use_sim_time and executor, with callbacks that
do nothing but forward prebuilt messages -- the cost of rclpy itself. The prebuilt
messages carry what the stack's carry (frame ids, a one-point reference): rclpy's cost
to serialize and deserialize a message grows with its content, and an empty
MultiDOFJointTrajectory would leave part of rclpy's work on the stack's side.
stack: `rmfc run` (lockstep, recording on) in one process and across processes, each
run alternated with a floor run so both see the same machine load; the ratios are of
the medians. realtime: odom -> cmd_wrench latency and the 100 Hz period jitter, after a
bare 100 Hz timer on the same executor (timer_floor) shows what the machine itself does.

Both executors (node_common.make_executor) are measured, each beside its own floor.

    .venv/bin/python bench/stack.py [--duration 40] [--repeats 3] [--executors single,events]
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import rclpy
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros import messages as M
from rmfc_ros.node_common import (LOOP_QOS, TOPICS, default_environment, make_executor,
                                  startup_objects_frozen)
from rmfc_ros.bag import message_class
from rmfc_ros.stack import run_processes, run_stack

SIM = [Parameter("use_sim_time", value=True)]


def _loop_messages():
    """One message of each loop topic with the content the stack's nodes put in it."""
    from rmfc_ros.odometry import Odom
    from rmfc_ros.trajectory import SquareTrajectory
    one = np.ones(3)
    odom = M.odom_msg(Odom(0.0, one, np.array([0.0, 0.0, 0.0, 1.0]), one, one), 0)
    return (odom, M.reference_msg(SquareTrajectory().sample(1.0), 0), M.accel_msg(np.ones(6), 0),
            M.wrench_msg(np.ones(4), 0))


def floor_run(n_steps: int, executor: str) -> tuple[float, float]:
    """(mean, median) wall seconds per step of the do-nothing topology."""
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    # the stack's start order (stack.node_params), which is also the executor's order
    nodes = [Node(n, context=ctx, parameter_overrides=[] if n in ("plant", "recorder") else SIM)
             for n in ("recorder", "trajectory", "controller", "estimator", "plant")]
    rec, traj, ctrl, est, plant = nodes
    pubs = {t: plant.create_publisher(c, t, LOOP_QOS) for t, c in
            (("/clock", Clock), ("odom", Odometry), ("ground_truth/odom", Odometry),
             ("ground_truth/disturbance", AccelStamped))}
    ref_pub = traj.create_publisher(MultiDOFJointTrajectory, "reference", LOOP_QOS)
    dist_pub = est.create_publisher(AccelStamped, "disturbance", LOOP_QOS)
    cmd_pub = ctrl.create_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS)
    odom, ref, acc, cmd = _loop_messages()
    clock = Clock()              # refilled, as the plant node does
    state = {"k": 0, "have": set()}
    sent = []

    def sample():
        sent.append(time.monotonic())
        ns = M.step_ns(state["k"], 0.01)
        M.set_stamp(odom.header.stamp, ns)
        pubs["/clock"].publish(M.clock_msg(ns, out=clock))
        pubs["ground_truth/odom"].publish(odom)
        pubs["odom"].publish(odom)

    def on_cmd(_):
        pubs["ground_truth/disturbance"].publish(acc)
        state["k"] += 1
        if state["k"] <= n_steps:
            sample()

    def ctrl_in(kind):
        def cb(m):
            state["have"].add(kind)
            if len(state["have"]) == 3:
                state["have"].clear()
                cmd.header.stamp = m.header.stamp
                cmd_pub.publish(cmd)
        return cb

    def on_odom_est(m):
        acc.header.stamp = m.header.stamp
        dist_pub.publish(acc)

    def on_clock(m):
        ref.header.stamp = m.clock
        ref_pub.publish(ref)

    plant.create_subscription(WrenchStamped, "cmd_wrench", on_cmd, LOOP_QOS)
    traj.create_subscription(Clock, "/clock", on_clock, LOOP_QOS)
    est.create_subscription(Odometry, "odom", on_odom_est, LOOP_QOS)
    est.create_subscription(WrenchStamped, "cmd_wrench", lambda m: None, LOOP_QOS)
    ctrl.create_subscription(Odometry, "odom", ctrl_in("o"), LOOP_QOS)
    ctrl.create_subscription(MultiDOFJointTrajectory, "reference", ctrl_in("r"), LOOP_QOS)
    ctrl.create_subscription(AccelStamped, "disturbance", ctrl_in("d"), LOOP_QOS)
    for t, tn in TOPICS.items():
        rec.create_subscription(message_class(tn), t, lambda d: None, LOOP_QOS, raw=True)
    ex = make_executor(ctx, executor)
    for n in nodes:
        ex.add_node(n)
    end = time.monotonic() + 5
    while pubs["odom"].get_subscription_count() < 3 and time.monotonic() < end:
        ex.spin_once(timeout_sec=0.05)
    time.sleep(0.5)
    for _ in range(20):
        ex.spin_once(timeout_sec=0.01)
    with startup_objects_frozen():    # as the stack's run does
        t0 = time.monotonic()
        sample()
        while state["k"] <= n_steps:
            ex.spin_once(timeout_sec=1.0)
        wall = time.monotonic() - t0
    for n in nodes:
        n.destroy_node()
    rclpy.shutdown(context=ctx)
    return wall / n_steps, float(np.median(np.diff(sent)))


def show(xs) -> str:
    return " ".join(f"{x * 1e3:.2f}" for x in xs)


def pct(a, q):
    return float(np.percentile(a, q)) * 1e3


def lockstep(n: int, executor: str, repeats: int, parts: set, tmp: Path) -> None:
    floors, ones, procs = [], [], []     # (mean, median) step time of each run [s]
    for r in range(repeats):
        floors.append(floor_run(n, executor))
        if "one" in parts:
            info = run_stack(tmp / f"one-{executor}{r}", "basic", "rmfc", duration=n * 0.01, executor=executor)
            # from the first sample to the last, as the floor is timed
            ones.append((info["step_wall_s"] / n, float(np.median(np.diff(info["publish_times"])))))
        if "proc" in parts:
            info = run_processes(tmp / f"proc-{executor}{r}", "basic", "rmfc", duration=n * 0.01,
                                 executor=executor)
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
        proc = float(np.median(procs))
        ref = f"= {proc / one:.2f}x the one-process step time" if ones else ""
        print(f"[{executor}] stack, five processes, recording on      {proc * 1e3:6.3f} ms/step  "
              f"RTF {0.01 / proc:5.2f}x  {ref}  (runs: {show(procs)})")


def timer_floor(n: int, executor: str) -> None:
    """The realtime mode's floor: one node whose 100 Hz wall timer does nothing but note the
    time, on the same executor. Its late periods are the machine's (a VM's stalls), not
    the stack's; measured right before the stack's realtime runs."""
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = Node("timer_floor", context=ctx)
    ticks = []
    node.create_timer(0.01, lambda: ticks.append(time.monotonic()))
    ex = make_executor(ctx, executor)
    ex.add_node(node)
    with startup_objects_frozen():
        while len(ticks) <= n:
            ex.spin_once(timeout_sec=0.1)
    node.destroy_node()
    rclpy.shutdown(context=ctx)
    per = np.diff(np.array(ticks))
    print(f"[{executor}] realtime floor (a bare 100 Hz timer): period p50 {pct(per, 50):.2f} p99 {pct(per, 99):.2f} "
          f"max {per.max() * 1e3:.2f} ms, late periods (> 15 ms): {int(np.sum(per > 0.015))}")


def realtime(n: int, executor: str, processes: bool, tmp: Path) -> None:
    run = run_processes if processes else run_stack
    info = run(tmp / f"rt-{executor}-{'proc' if processes else 'one'}", "basic", "rmfc", duration=n * 0.01,
               mode="realtime", executor=executor)
    lat = np.array(info["latencies"])
    per = np.diff(np.array(info["publish_times"]))
    missed = int(np.sum(per > 0.015))
    where = "five processes" if processes else "one process"
    print(f"[{executor}] realtime, {where}: odom->cmd_wrench latency p50 {pct(lat, 50):.2f} ms  "
          f"p99 {pct(lat, 99):.2f} ms  max {lat.max() * 1e3:.2f} ms  ({len(lat)} of {info['steps']} answered); "
          f"period p50 {pct(per, 50):.2f} p99 {pct(per, 99):.2f} max {per.max() * 1e3:.2f} ms, "
          f"missed 10 ms periods (> 15 ms): {missed}")


def main() -> None:
    default_environment()
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=40.0)
    ap.add_argument("--repeats", type=int, default=3, help="alternated floor/stack runs")
    ap.add_argument("--parts", default="one,proc,rt,rtproc", help="any of one, proc, rt, rtproc")
    ap.add_argument("--executors", default="single,events")
    args = ap.parse_args()
    parts = set(args.parts.split(","))
    n = int(round(args.duration / 0.01))
    tmp = Path(tempfile.mkdtemp(prefix="rmfc-bench-"))
    print(f"# ROS stack benchmark, {args.duration:.0f} s flights ({n} steps), {os.cpu_count()} cores, "
          f"{args.repeats} alternated repeats")
    for executor in args.executors.split(","):
        if parts & {"one", "proc"}:
            lockstep(n, executor, args.repeats, parts, tmp)
        if parts & {"rt", "rtproc"}:
            timer_floor(n, executor)
        if "rt" in parts:
            realtime(n, executor, False, tmp)
        if "rtproc" in parts:
            realtime(n, executor, True, tmp)


if __name__ == "__main__":
    main()
