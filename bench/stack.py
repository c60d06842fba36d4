"""ROS stack speed beside its floor, measured in the same run (issue 3).

floor: the same five nodes, topics, QoS, use_sim_time and executor, with callbacks that
do nothing but forward prebuilt messages -- the cost of rclpy itself. The prebuilt
messages carry what the stack's carry (frame ids, a one-point reference): rclpy's cost
to serialize and deserialize a message grows with its content, and an empty
MultiDOFJointTrajectory would leave part of rclpy's work on the stack's side.
stack: `rmfc run` (lockstep, recording on) in one process and across processes, each
run alternated with a floor run so both see the same machine load; the ratios are of
the medians. realtime: odom -> cmd_wrench latency and the 100 Hz period jitter.

    .venv/bin/python bench/stack.py [--duration 40] [--repeats 3]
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
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros import messages as M
from rmfc_ros.node_common import LOOP_QOS, TOPICS, default_environment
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


def floor_run(n_steps: int) -> float:
    """Wall seconds per step of the do-nothing topology."""
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    nodes = [Node(n, context=ctx, parameter_overrides=[] if n in ("plant", "recorder") else SIM)
             for n in ("plant", "trajectory", "estimator", "controller", "recorder")]
    plant, traj, est, ctrl, rec = nodes
    pubs = {t: plant.create_publisher(c, t, LOOP_QOS) for t, c in
            (("/clock", Clock), ("odom", Odometry), ("ground_truth/odom", Odometry),
             ("ground_truth/disturbance", AccelStamped))}
    ref_pub = traj.create_publisher(MultiDOFJointTrajectory, "reference", LOOP_QOS)
    dist_pub = est.create_publisher(AccelStamped, "disturbance", LOOP_QOS)
    cmd_pub = ctrl.create_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS)
    odom, ref, acc, cmd = _loop_messages()
    state = {"k": 0, "have": set()}

    def sample():
        st = M.stamp(M.step_ns(state["k"], 0.01))
        odom.header.stamp = st
        pubs["/clock"].publish(Clock(clock=st))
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
    ex = SingleThreadedExecutor(context=ctx)
    for n in nodes:
        ex.add_node(n)
    end = time.monotonic() + 5
    while pubs["odom"].get_subscription_count() < 3 and time.monotonic() < end:
        ex.spin_once(timeout_sec=0.05)
    time.sleep(0.5)
    for _ in range(20):
        ex.spin_once(timeout_sec=0.01)
    t0 = time.monotonic()
    sample()
    while state["k"] <= n_steps:
        ex.spin_once(timeout_sec=1.0)
    wall = time.monotonic() - t0
    for n in nodes:
        n.destroy_node()
    rclpy.shutdown(context=ctx)
    return wall / n_steps


def pct(a, q):
    return float(np.percentile(a, q)) * 1e3


def main() -> None:
    default_environment()
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=40.0)
    ap.add_argument("--repeats", type=int, default=3, help="alternated floor/stack runs")
    ap.add_argument("--parts", default="one,proc,rt", help="any of one, proc, rt")
    args = ap.parse_args()
    parts = set(args.parts.split(","))
    n = int(round(args.duration / 0.01))
    tmp = Path(tempfile.mkdtemp(prefix="rmfc-bench-"))
    print(f"# ROS stack benchmark, {args.duration:.0f} s flights ({n} steps), {os.cpu_count()} cores, "
          f"{args.repeats} alternated repeats")
    floors, ones, procs = [], [], []
    for r in range(args.repeats):
        floors.append(floor_run(n))
        if "one" in parts:
            # step time from the first sample to the last, as the floor is timed
            ones.append(run_stack(tmp / f"one{r}", "basic", "rmfc", duration=args.duration)["step_wall_s"] / n)
        if "proc" in parts:
            procs.append(run_processes(tmp / f"proc{r}", "basic", "rmfc", duration=args.duration)["step_wall_s"] / n)
    floor = float(np.median(floors))
    show = lambda xs: " ".join(f"{x * 1e3:.2f}" for x in xs)
    print(f"floor (do-nothing nodes, same topology)   {floor * 1e3:6.3f} ms/step  RTF {0.01 / floor:5.2f}x"
          f"  (runs: {show(floors)})")
    if ones:
        one = float(np.median(ones))
        print(f"stack, one process, recording on          {one * 1e3:6.3f} ms/step  RTF {0.01 / one:5.2f}x  "
              f"= {one / floor:.2f}x the floor  (runs: {show(ones)}; "
              f"run by run {' '.join(f'{o / f:.2f}' for o, f in zip(ones, floors))})")
    if procs:
        proc = float(np.median(procs))
        ref = f"= {proc / one:.2f}x the one-process step time" if ones else ""
        print(f"stack, five processes, recording on       {proc * 1e3:6.3f} ms/step  RTF {0.01 / proc:5.2f}x  "
              f"{ref}  (runs: {show(procs)})")
    if "rt" in parts:
        rt = run_stack(tmp / "rt", "basic", "rmfc", duration=args.duration, mode="realtime")
        lat = np.array(rt["latencies"])
        per = np.diff(np.array(rt["publish_times"]))
        missed = int(np.sum(per > 0.015))
        print(f"realtime: odom->cmd_wrench latency p50 {pct(lat, 50):.2f} ms  p99 {pct(lat, 99):.2f} ms  "
              f"max {lat.max() * 1e3:.2f} ms  ({len(lat)} of {rt['steps']} samples answered)")
        print(f"realtime: period p50 {pct(per, 50):.2f} ms  p99 {pct(per, 99):.2f} ms  max {per.max() * 1e3:.2f} ms  "
              f"missed 10 ms periods (> 15 ms): {missed}")


if __name__ == "__main__":
    main()
