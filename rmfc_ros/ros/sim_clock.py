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
"""A node's sim time, from /clock ticks that pass a ClockGate (rmfc_ros.core.safety).

rclpy's time source sets a node's time from any /clock message, so one tick at +1000 s
from any publisher moved it (and the trajectory node, which samples on each tick,
latched it: the flight failed safe). A SimClock takes the ticks itself, refuses a jump
ahead (counted by the node's Health as "/clock: ..."), and detaches rclpy's time source
from the node: the node's time is the gated one.
"""
from __future__ import annotations

from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from rmfc_ros.core.safety import ClockGate
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.qos import clock_subscription

# ticks in a row a best-effort clock may lose (realtime): the gate lets them pass
LOST_TICKS = 10
# status key: the sim time [s] of the first tick a node took (StartGate: none before its plant's flight)
FIRST_TICK = "first_tick_s"


class SimClock:
    """now_ns(): the node's time [ns] for its gates and status stamps.

    With use_sim_time: the last tick taken (0 before the first). Without: the node's own
    clock (the wall: a real vehicle's stamps), and no subscription unless on_tick is given.
    on_tick(ns): called with every tick taken; then the subscription is clock_subscription
    (reliable, so a lockstep tick is never lost, unless overridden to best effort), else
    best effort depth 1 as rclpy's time source subscribes (it matches any clock).
    period_ns: the control period, how far one tick may pass the last."""

    def __init__(self, node, period_ns: int, health, on_tick=None):
        self.node, self.health, self.on_tick = node, health, on_tick
        self.sim = bool(node.get_parameter("use_sim_time").value)
        self.ns = 0
        self.sub = None
        if self.sim:
            # rclpy has no public handle on a node's time source; without it the node's own
            # /clock subscription would go on taking every tick unchecked
            node._time_source.detach_node()
        if on_tick is not None:
            self.sub = clock_subscription(node, self._on_clock)
            lossy = self.sub.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
        elif self.sim:
            self.sub = node.create_subscription(Clock, "/clock", self._on_clock,
                                                QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
            lossy = True
        else:
            return
        self.gate = ClockGate(period_ns, LOST_TICKS if lossy else 1)

    def _on_clock(self, msg: Clock) -> bool:
        ns = M.to_ns(msg.clock)
        why = self.gate.check(ns)
        if why:
            return self.health.refuse("/clock", why)
        if self.gate.last is None:     # the plant's start gate refuses a peer that heard another plant's clock
            self.health.set(FIRST_TICK, f"{ns * 1e-9:.3f}")
        self.gate.accept(ns)
        self.ns = ns
        if self.on_tick is not None:
            self.on_tick(ns)
        return True

    def now_ns(self) -> int:
        return self.ns if self.sim else self.node.get_clock().now().nanoseconds
