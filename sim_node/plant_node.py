"""plant_node: the simulator on ROS (DESIGN.md sections 1, 4, 5).

pub: /clock, odom (measured), ground_truth/odom, ground_truth/disturbance; sub: cmd_wrench.
lockstep: publish sample k, wait for the cmd_wrench stamped t_k, integrate to t_{k+1};
a command missing for step_timeout wall seconds is a counted deadline miss (the last
command is held). realtime: a 100 Hz wall timer steps with the latest command (ZOH).
Both modes start once the subscribers are matched (try_start).
"""
from __future__ import annotations

import json
import time

import numpy as np
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from rmfc_ros import messages as M
from rmfc_ros.node_common import LOOP_QOS, declare, refuse_runtime_changes, run_node
from rmfc_ros.scenario import load_scenario
from rmfc_ros.validation import ConfigError
from sim_node.dynamics import PlantParams
from sim_node.simulator import Simulator


class PlantNode(Node):
    def __init__(self, **kw):
        super().__init__("plant_node", **kw)
        scenario = declare(self, "scenario", "basic", "scenario name or YAML path")
        self.mode = declare(self, "mode", "lockstep", "time mode", choices=("lockstep", "realtime"))
        self.duration = declare(self, "duration", 40.0, "flight time [s]", 0.01, 3600.0)
        Ts = declare(self, "period", 0.01, "control period [s]", 0.001, 0.1)
        self.timeout = declare(self, "step_timeout", 2.0, "lockstep wall timeout for a command [s]", 0.001, 60.0)
        seed = declare(self, "noise_seed", -1, "noise seed, -1 = the scenario's", -1, 2 ** 31 - 1)
        self.min_subs = declare(self, "wait_for_subscribers", 1, "odom subscribers to wait for", 0, 100)
        self.start_timeout = declare(self, "start_timeout", 30.0, "wall time to wait for them [s]", 0.1, 3600.0)
        self.max_misses = declare(self, "max_deadline_misses", 20, "consecutive misses that end the run", 1, 1000000)
        self.abort_distance = declare(self, "abort_distance", 100.0, "distance from the origin that "
                                      "ends the run as diverged [m]", 1.0, 1e6)
        self.settle = declare(self, "start_settle", 0.5, "wait after they appear, for the other "
                              "nodes' links to match too [s]", 0.0, 60.0)
        self.timing_file = declare(self, "timing_file", "", "JSON file to write the wall times of "
                                   "samples and command latencies to at exit; empty = none")
        refuse_runtime_changes(self, ["scenario", "mode", "duration", "period", "noise_seed"])
        try:
            sc = load_scenario(scenario)
        except ConfigError as e:
            raise ValueError(str(e)) from None
        if seed >= 0:
            sc = sc.with_seed(seed)
        self.sim = Simulator(sc, PlantParams(), Ts)
        self.n_steps = int(round(self.duration / Ts))
        self.Ts = Ts
        self.deadline_misses = 0
        self._consecutive_misses = 0
        self.rejected = 0
        self.done = False
        self.failed = None
        self.started = False
        self._created = time.monotonic()
        self.cmd = self.sim.last_cmd.copy()
        self.clock_pub = self.create_publisher(Clock, "/clock", LOOP_QOS)
        self.odom_pub = self.create_publisher(Odometry, "odom", LOOP_QOS)
        self.truth_pub = self.create_publisher(Odometry, "ground_truth/odom", LOOP_QOS)
        self.dist_pub = self.create_publisher(AccelStamped, "ground_truth/disturbance", LOOP_QOS)
        # one message per topic, refilled every period (messages.py)
        self._msgs = {"clock": Clock(), "truth": Odometry(), "odom": Odometry(), "dist": AccelStamped()}
        self.cmd_sub = self.create_subscription(WrenchStamped, "cmd_wrench", self.on_cmd, LOOP_QOS)
        self._ready_at = None
        self._held = []            # (publisher, message) of the ground truth, see publish_sample
        self.publish_times = []    # wall time [s, monotonic] of each sample's odom
        self.latencies = []        # realtime: odom publish -> its cmd_wrench received [s]
        self.late_commands = 0     # realtime: commands that came after the next tick
        if self.mode == "lockstep":
            # start-up checks and the deadline watchdog; a timer firing every few steps
            # costs the loop an executor pass, so a quarter of the timeout, at most 0.1 s
            self.create_timer(max(0.001, min(0.1, self.timeout / 4)), self.on_watchdog)
        else:
            self.create_timer(Ts, self.on_tick)

    def stepping_time(self) -> float:
        """Wall seconds from the first sample to the last (start-up excluded)."""
        return self.publish_times[-1] - self.publish_times[0] if self.publish_times else 0.0

    def timing(self) -> dict:
        """Wall-clock record of the flight: steps, deadline misses, the monotonic time [s]
        of each sample's odom and, in realtime mode, each odom -> cmd_wrench latency [s]
        (late commands included) and how many commands came after the next tick."""
        return {"steps": self.sim.k, "stepping_s": self.stepping_time(), "deadline_misses": self.deadline_misses,
                "failed": self.failed, "publish_times": self.publish_times, "latencies": self.latencies,
                "late_commands": self.late_commands}

    def close(self) -> None:
        if self.timing_file:
            with open(self.timing_file, "w") as f:
                json.dump(self.timing(), f)

    def ns(self) -> int:
        return M.step_ns(self.sim.k, self.Ts)

    def publish_sample(self) -> None:
        """/clock and odom of sample k now; its ground truth once the command is in.

        On one executor every message published before the estimator's disturbance waits
        its turn in the odom -> cmd_wrench window, and the ground truth is only recorded:
        held, it goes out when the command arrives (measured, realtime, one process: two
        recorder callbacks fewer in the window). It is the same data with the same stamps.
        """
        odom, truth = self.sim.measure()
        ns = self.ns()
        self.clock_pub.publish(M.clock_msg(ns, out=self._msgs["clock"]))
        truth_msg = M.odom_msg(truth, ns, out=self._msgs["truth"])
        # without sensor noise the measured odometry is the true one: one message for both
        self.odom_pub.publish(truth_msg if odom is truth else M.odom_msg(odom, ns, out=self._msgs["odom"]))
        self.publish_times.append(time.monotonic())
        self._held.append((self.truth_pub, truth_msg))

    def release(self) -> None:
        """Publish the held ground truth (before its messages are refilled)."""
        for pub, msg in self._held:
            pub.publish(msg)
        self._held.clear()

    def advance(self, cmd) -> None:
        self.release()
        dist = M.accel_msg(self.sim.true_disturbance(cmd), self.ns(), out=self._msgs["dist"])
        self._held.append((self.dist_pub, dist))
        if self.sim.k >= self.n_steps:
            self.release()
            self.done = True
            self.get_logger().info(f"{self.sim.k} steps in {self.stepping_time():.3f} s wall "
                                   f"({self.deadline_misses} deadline misses)")
            return
        self.sim.step(cmd)
        x = self.sim.plant.state
        if not (np.isfinite(x).all() and np.linalg.norm(x[0:3]) < self.abort_distance):
            self.fail(f"the vehicle diverged at t={self.sim.t:.2f} s")
            return
        self.publish_sample()

    def on_cmd(self, msg: WrenchStamped) -> None:
        self._consecutive_misses = 0
        try:
            cmd = M.wrench_from_msg(msg)
        except ValueError as e:
            self.rejected += 1
            self.get_logger().warn(f"rejected cmd_wrench: {e}; holding the last command")
            return
        if self.mode == "realtime":
            # every command is charged to the sample it answers, a late one too (it is
            # still applied, from the next tick on), so the percentiles cover them all
            k = M.to_ns(msg.header.stamp) // M.step_ns(1, self.Ts)
            if 0 <= k < len(self.publish_times):
                self.latencies.append(time.monotonic() - self.publish_times[k])
                self.late_commands += k < self.sim.k
            self.cmd = cmd
            self.release()
            return
        if self.done or not self.started or M.to_ns(msg.header.stamp) != self.ns():
            return   # stale or early: lockstep only takes the command for the current sample
        self.cmd = cmd
        self.advance(cmd)

    def try_start(self) -> None:
        """Both modes: publish sample 0 once the odom subscribers and a cmd_wrench publisher
        have been matched for start_settle s (so a node still starting misses nothing);
        fail the run after start_timeout."""
        now = time.monotonic()
        ready = (self.odom_pub.get_subscription_count() >= self.min_subs
                 and self.cmd_sub.get_publisher_count() >= (1 if self.min_subs else 0))
        if ready and self._ready_at is None:
            self._ready_at = now
        if ready and now - self._ready_at >= self.settle:
            self.started = True
            self.publish_sample()
        elif now - self._created > self.start_timeout:
            self.fail(f"only {self.odom_pub.get_subscription_count()} of "
                      f"{self.min_subs} odom subscribers after {self.start_timeout} s")

    def fail(self, why: str) -> None:
        """End the run as failed: logged, kept in `failed` (the node's exit status 1)."""
        self.failed = why
        self.get_logger().error(why)
        self.release()
        self.done = True

    def in_flight(self) -> bool:
        """True between sample 0 and the end; before it, one attempt to start the flight."""
        if self.done:
            return False
        if not self.started:
            self.try_start()
            return False
        return True

    def on_watchdog(self) -> None:
        if not self.in_flight():
            return
        if time.monotonic() - self.publish_times[-1] > self.timeout:
            self.deadline_misses += 1
            self._consecutive_misses += 1
            if self._consecutive_misses >= self.max_misses:
                self.fail(f"no command for {self._consecutive_misses} periods in a row")
                return
            self.get_logger().warn(f"no cmd_wrench for t={self.sim.t:.2f} s within "
                                   f"{self.timeout} s: deadline miss {self.deadline_misses}, holding")
            self.advance(self.cmd)

    def on_tick(self) -> None:
        if self.in_flight():
            self.advance(self.cmd)


def main(args=None):
    return run_node(PlantNode, args)
