"""ROS stack speed beside its floor, measured in the same run (issue 3).

floor: the same five nodes, topics, QoS, use_sim_time and executor, with callbacks that
do nothing but forward prebuilt messages -- the cost of rclpy itself. stack: `rmfc run`
(lockstep, recording on) in one process and across processes. realtime: odom ->
cmd_wrench latency and the 100 Hz period jitter.

    .venv/bin/python bench/stack.py [--duration 40]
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
    odom, ref, acc, cmd = Odometry(), MultiDOFJointTrajectory(), AccelStamped(), WrenchStamped()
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
    args = ap.parse_args()
    n = int(round(args.duration / 0.01))
    tmp = Path(tempfile.mkdtemp(prefix="rmfc-bench-"))
    print(f"# ROS stack benchmark, {args.duration:.0f} s flights ({n} steps), {os.cpu_count()} cores")
    floor = floor_run(n)
    one = run_stack(tmp / "one", "basic", "rmfc", duration=args.duration)
    one_step = one["step_wall_s"] / n     # first sample to last, as the floor is timed
    floor2 = floor_run(n)
    floor = min(floor, floor2)
    print(f"floor (do-nothing nodes, same topology)   {floor * 1e3:6.3f} ms/step  RTF {0.01 / floor:5.2f}x")
    print(f"stack, one process, recording on          {one_step * 1e3:6.3f} ms/step  RTF {0.01 / one_step:5.2f}x  "
          f"= {one_step / floor:.2f}x the floor  (with start-up: {one['wall_s']:.1f} s)")
    proc = run_processes(tmp / "proc", "basic", "rmfc", duration=args.duration)
    proc_step = proc["step_wall_s"] / n
    print(f"stack, five processes, recording on       {proc_step * 1e3:6.3f} ms/step  RTF {0.01 / proc_step:5.2f}x  "
          f"= {proc_step / one_step:.2f}x the one-process step time  (with start-up: {proc['wall_s']:.1f} s)")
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
