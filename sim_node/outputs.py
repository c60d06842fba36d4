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
"""What the plant publishes: /clock, odom, the ground truth (odom, disturbance, the
command applied) and its status, with one message per topic refilled every period
(rmfc_ros.ros.messages). This is the `out` of sim_node.stepping.PlantLoop."""
from __future__ import annotations

import time

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock

from rmfc_ros.ros import messages as M
from rmfc_ros.ros.qos import LOOP_QOS
from sim_node.supervisor import Outcome


class PlantOutputs:
    """node: the PlantNode (publishers, health, logger); sim: its Simulator; follows: a
    fleet follower (no /clock); summary() -> dict: the counters the last status carries
    beside the outcome."""

    def __init__(self, node, sim, frames, follows: bool, summary):
        self.sim, self.frames, self.summary = sim, frames, summary
        self.health, self.log = node.health, node.get_logger()
        # reliable in both modes: a reliable publisher matches reliable subscribers (the
        # nodes' default, lockstep's every-tick-is-a-sample) and best-effort ones (rclcpp's
        # ClockQoS, the qos_overrides the stack gives its realtime nodes) alike
        self.clock_pub = None if follows else node.create_publisher(Clock, "/clock", LOOP_QOS)
        self.odom_pub = node.create_publisher(Odometry, "odom", LOOP_QOS)
        self.truth_pub = node.create_publisher(Odometry, "ground_truth/odom", LOOP_QOS)
        self.dist_pub = node.create_publisher(AccelStamped, "ground_truth/disturbance", LOOP_QOS)
        self.applied_pub = node.create_publisher(WrenchStamped, "ground_truth/cmd_wrench", LOOP_QOS)
        self._msgs = {"clock": Clock(), "truth": Odometry(), "odom": Odometry(), "dist": AccelStamped(),
                      "applied": WrenchStamped()}
        self._held = []            # (publisher, message) of the ground truth, see sample()

    def sample(self, ns: int, odom, truth) -> None:
        """/clock and odom of sample k now; its ground truth once the command is in.
        odom, truth: the sample's measured and true Odom (Simulator.measure()).

        On one executor every message published before the estimator's disturbance waits
        its turn in the odom -> cmd_wrench window, and the ground truth is only recorded:
        held, it goes out when the command arrives (measured, realtime, one process: two
        recorder callbacks fewer in the window). It is the same data with the same stamps.
        """
        if self.clock_pub is not None:
            self.clock_pub.publish(M.clock_msg(ns, out=self._msgs["clock"]))
        truth_msg = M.odom_msg(truth, ns, out=self._msgs["truth"], frames=self.frames)
        # without sensor noise the measured odometry is the true one: one message for both
        self.odom_pub.publish(truth_msg if odom is truth else
                              M.odom_msg(odom, ns, out=self._msgs["odom"], frames=self.frames))
        self._held.append((self.truth_pub, truth_msg))

    def release(self) -> None:
        """Publish the held ground truth (before its messages are refilled)."""
        for pub, msg in self._held:
            pub.publish(msg)
        self._held.clear()

    def applied(self, cmd, ns: int) -> None:
        """The command (4,) applied to sample ns, and the disturbance the scenario applied with it."""
        self.release()
        dist = M.accel_msg(self.sim.true_disturbance(cmd), ns, frame=self.frames.odom, out=self._msgs["dist"])
        self._held.append((self.dist_pub, dist))
        self.applied_pub.publish(M.wrench_msg(cmd, ns, out=self._msgs["applied"], frame=self.frames.base))

    def failsafe_engaged(self, sup) -> None:
        self.health.count("failsafe")
        self.health.set("failsafe_t", f"{sup.failsafe_at:.2f}")
        self.log.warn(f"FAILSAFE at t = {sup.failsafe_at:.2f} s: {sup.failsafe_reason}; levelling and "
                      f"descending for {sup.failsafe_duration} s, then the run ends as failed")

    def ended(self, outcome: Outcome) -> None:
        """The outcome and counters into the last diagnostics status (so the bag), logged."""
        self.release()
        h, s = self.health, self.summary()
        if outcome.ok:
            self.log.info(f"{self.sim.k} steps in {s['stepping_s']:.3f} s wall ({s['deadline_misses']} deadline "
                          f"misses, {s['overruns']} overruns)")
        else:
            self.log.error(outcome.reason)
            h.level, h.message = DiagnosticStatus.ERROR, outcome.reason
            h.set("reason", outcome.reason)
        h.set("outcome", "completed" if outcome.ok else "failed")
        h.set("outcome_kind", outcome.kind)
        for key, value in s.items():
            if key != "stepping_s":
                h.set(key, value)
        h.publish(force=True)

    def flush(self, within: float) -> None:
        """Wait (within s in all) for the last status and ground truth to reach their readers:
        a reader that died never acknowledges, so a failed run still exits at once."""
        end = time.monotonic() + within
        for pub in (self.health.pub, self.applied_pub, self.truth_pub, self.dist_pub):
            left = end - time.monotonic()
            if left <= 0 or not pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))):
                break
