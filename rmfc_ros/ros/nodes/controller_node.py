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
"""controller_node: any registered law (parameter `controller`) on ROS, a managed node
(rmfc_ros.ros.lifecycle: configure loads the gains, activate publishes).

sub: odom, reference, disturbance (not for BS); pub: cmd_wrench stamped as the odom it
answers, diagnostics. It computes once it holds
odom, reference and (if used) disturbance of one stamp. Every input passes the gates
(inputs.py), the first valid message of a stamp wins, and a command is published only
if finite, saturated to the limits (counted) otherwise.
"""
from __future__ import annotations

import numpy as np
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros.core.control.factory import make_controller
from rmfc_ros.core.safety import OdomGate, StampGate, check_command, saturate_command
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.control_params import CONTROL_PARAMS, control_params, declare_control_params
from rmfc_ros.ros.health import Health, stop_with_plant
from rmfc_ros.ros.inputs import estimate_input, odom_input, reference_input
from rmfc_ros.ros.lifecycle import AUTOSTART, ManagedNode
from rmfc_ros.ros.lifetime import run_node
from rmfc_ros.ros.params import (
    END_PARAMS,
    FRAME_PARAMS,
    LIMIT_PARAMS,
    REALTIME_PARAMS,
    declare,
    frames_from_params,
    limits_from_params,
    live_parameters,
)
from rmfc_ros.ros.qos import LOOP_QOS
from rmfc_ros.ros.sim_clock import SimClock

PARAMS = (*CONTROL_PARAMS, AUTOSTART, *FRAME_PARAMS, *END_PARAMS, *LIMIT_PARAMS, *REALTIME_PARAMS)


class ControllerNode(ManagedNode):
    def __init__(self, **kw):
        super().__init__("controller_node", **kw)
        self.ctrl = None
        self.health = Health(self)
        self.limits, setters = limits_from_params(self)
        self.frames = frames_from_params(self)
        stop_with_plant(self, declare(self, END_PARAMS[0]))
        setters["feedforward"] = lambda v: self.ctrl is not None and setattr(self.ctrl, "feedforward", bool(v))
        setters["max_tilt"] = lambda v: self.ctrl is not None and setattr(self.ctrl, "max_tilt", float(v))
        declare_control_params(self)
        live_parameters(self, PARAMS, setters, unlocked=lambda: not self.configured)
        self.start()

    def configure_core(self) -> None:
        """Gains, model and law from the parameters (lifecycle.py); then the endpoints."""
        opts, gains, model = control_params(self)
        try:
            self.ctrl = make_controller(model, opts, gains)
        except ConfigError as e:
            raise ValueError(str(e)) from None
        self.needs_estimate = opts.estimator_mode is not None
        self.health.set("controller", opts.controller)       # the law that flew, for the bag's readers
        Ts_ns = M.step_ns(1, opts.Ts)
        self.clock = SimClock(self, Ts_ns, self.health)
        self.health.stamp = self.clock.now_ns
        self.gates = {"odom": OdomGate(Ts_ns, self.limits), "reference": StampGate(Ts_ns),
                      "disturbance": StampGate(Ts_ns)}
        self.inputs = {"odom": {}, "reference": {}, "disturbance": {}}
        self.needed = ("odom", "reference", "disturbance") if self.needs_estimate else ("odom", "reference")
        self.last_ns = None
        self.health.required = {self.resolve_topic_name(k): 1 for k in self.needed}
        self.pub = self.create_lifecycle_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS)
        self.msg = WrenchStamped()   # refilled every period (messages.py)
        # plain subscriptions: the gates refuse what a second publisher can send that would
        # hurt (a stamp out of the window, an implausible value, a jump), and the first valid
        # message of a stamp wins. Only cmd_wrench, the actuator command, has one source
        # (source_lock.py): its twin subscription doubles the topic's DDS delivery.
        self.subs = [self.create_subscription(Odometry, "odom", self.on_odom, LOOP_QOS),
                     self.create_subscription(MultiDOFJointTrajectory, "reference", self.on_reference, LOOP_QOS)]
        if self.needs_estimate:
            self.subs.append(self.create_subscription(AccelStamped, "disturbance", self.on_disturbance, LOOP_QOS))

    def release_core(self) -> None:
        if self.clock.sub is not None:
            self.destroy_subscription(self.clock.sub)
        for sub in self.subs:
            self.destroy_subscription(sub)
        self.destroy_lifecycle_publisher(self.pub)
        self.ctrl = None

    @property
    def rejected(self) -> int:
        return sum(self.health.counts.values())

    def now(self) -> int:
        return self.clock.now_ns()

    def on_odom(self, msg) -> bool:
        got = odom_input(msg, self.gates["odom"], self.now(), self.frames)
        return self.take("odom", got if isinstance(got, str) else (got[0], got[1:]))

    def on_reference(self, msg) -> bool:
        got = reference_input(msg, self.gates["reference"], self.limits, self.now(), self.frames)
        return self.take("reference", got)

    def on_disturbance(self, msg) -> bool:
        got = estimate_input(msg, self.gates["disturbance"], self.limits, self.now(), self.frames)
        return self.take("disturbance", got)

    def take(self, kind: str, got) -> bool:
        if isinstance(got, str):
            return self.health.refuse(kind, got)
        ns, value = got
        if self.last_ns is not None and ns <= self.last_ns:
            return self.health.refuse(kind, "a sample already answered")
        self.inputs[kind][ns] = value
        if all(ns in self.inputs[k] for k in self.needed):
            self.answer(ns, *(self.inputs[k].pop(ns) for k in self.needed))
        return True

    def answer(self, ns: int, odom, ref, est=None) -> None:
        self.last_ns = ns
        for box in self.inputs.values():
            for old in [k for k in box if k <= ns]:
                del box[old]
        q, q_dot = odom
        try:
            cmd = self.ctrl.compute(q, q_dot, ref, est)
        except ValueError as e:
            self.health.refuse("cmd_wrench (own output)", str(e))
            self.health.no_answer(ns, f"the law failed: {e}")
            return
        why = check_command(cmd, self.limits)
        if why:
            if not np.isfinite(cmd).all():
                self.health.refuse("cmd_wrench (own output)", why)
                self.get_logger().warn(f"t={ns * 1e-9:.2f} s: the law gave a non-finite command; no command")
                self.health.no_answer(ns, "the law gave a non-finite command")
                return
            self.health.count(f"cmd_wrench saturated: {why}")
            cmd = saturate_command(cmd, self.limits)
        self.pub.publish(M.wrench_msg(cmd, ns, out=self.msg, frame=self.frames.base))


def main(args=None):
    return run_node(ControllerNode, args)
