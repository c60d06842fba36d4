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
"""estimator_node: dF^ (R-MFC) or F^ (MFC) from odom and the last cmd_wrench, a managed
node (rmfc_ros.ros.lifecycle: configure builds the estimator, activate publishes).

sub: odom, cmd_wrench (from one publisher, source_lock.py); pub: disturbance
(AccelStamped, 6 generalized accelerations in linear/angular, stamped as the odom it
belongs to), diagnostics. The estimate for odom_k uses the command stamped t_{k-1}; if
odom_k arrives first it waits for it (lockstep), and a newer odom ends the wait with the
last command held. Every input passes the gates (inputs.py) and the first valid message
of a stamp wins; an estimate outside the limits is never published.
"""
from __future__ import annotations

from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry

from rmfc_ros.core.control.factory import make_controller, make_estimator
from rmfc_ros.core.safety import OdomGate, check_estimate
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.control_params import CONTROL_PARAMS, control_params, declare_control_params
from rmfc_ros.ros.health import Health, stop_with_plant
from rmfc_ros.ros.inputs import odom_input, wrench_input
from rmfc_ros.ros.lifecycle import AUTOSTART, ManagedNode
from rmfc_ros.ros.lifetime import run_node
from rmfc_ros.ros.params import (
    END_PARAMS,
    FRAME_PARAMS,
    LIMIT_PARAMS,
    REALTIME_PARAMS,
    declare,
    fixed,
    frames_from_params,
    limits_from_params,
    live_parameters,
)
from rmfc_ros.ros.qos import LOOP_QOS
from rmfc_ros.ros.sim_clock import SimClock
from rmfc_ros.ros.source_lock import SingleSource

# the controller's parameters (the estimator runs the mode that goes with the law), read once
PARAMS = (*fixed(CONTROL_PARAMS), AUTOSTART, *FRAME_PARAMS, *END_PARAMS, *LIMIT_PARAMS, *REALTIME_PARAMS)


class EstimatorNode(ManagedNode):
    def __init__(self, **kw):
        super().__init__("estimator_node", **kw)
        self.est = None
        self.health = Health(self)
        self.limits, setters = limits_from_params(self)
        self.frames = frames_from_params(self)
        stop_with_plant(self, declare(self, END_PARAMS[0]))
        declare_control_params(self)
        live_parameters(self, PARAMS, setters, unlocked=lambda: not self.configured)
        self.start()

    def configure_core(self) -> None:
        """The estimator from the parameters (lifecycle.py); then the endpoints."""
        opts, gains, model = control_params(self)
        try:
            self.est = make_estimator(model, opts, make_controller(model, opts, gains))
        except ConfigError as e:
            raise ValueError(str(e)) from None
        if self.est is None:
            self.get_logger().info(f"{opts.controller} needs no estimate: publishing nothing")
        self.Ts_ns = M.step_ns(1, opts.Ts)
        self.gate = OdomGate(self.Ts_ns, self.limits)
        self.clock = SimClock(self, self.Ts_ns, self.health)
        self.health.stamp = self.clock.now_ns
        self.cmds = {}          # stamp ns -> wrench
        self.pending = None     # (ns, q, q_dot) of an odom waiting for its previous command
        self.last_ns = None     # newest odom estimated
        self.health.required = {self.resolve_topic_name("odom"): 1, self.resolve_topic_name("cmd_wrench"): 1}
        self.pub = self.create_lifecycle_publisher(AccelStamped, "disturbance", LOOP_QOS)
        self.msg = AccelStamped()   # refilled every period (messages.py)
        self.odom_sub = self.create_subscription(Odometry, "odom", self.on_odom, LOOP_QOS)   # gated (controller_node)
        self.cmd_source = SingleSource(self, WrenchStamped, "cmd_wrench", LOOP_QOS, self.on_cmd)
        self.health.watch(self.cmd_source)

    def release_core(self) -> None:
        if self.clock.sub is not None:
            self.destroy_subscription(self.clock.sub)
        self.destroy_subscription(self.odom_sub)
        self.destroy_subscription(self.cmd_source.doorbell)
        self.cmd_source.destroy()
        self.health.sources.clear()
        self.destroy_lifecycle_publisher(self.pub)
        self.est = None

    def on_cmd(self, msg: WrenchStamped) -> bool:
        got = wrench_input(msg, self.limits, self.frames)
        if isinstance(got, str):
            return self.health.refuse("cmd_wrench", got)
        ns, cmd = got
        if ns in self.cmds or (self.last_ns is not None and ns < self.last_ns - self.Ts_ns):
            return self.health.refuse("cmd_wrench", "a second command for a stamp, or an old one")
        self.cmds[ns] = cmd
        if self.pending is not None:
            self.try_estimate(*self.pending)
        return True

    def on_odom(self, msg: Odometry) -> bool:
        if self.est is None:
            return True
        got = odom_input(msg, self.gate, self.clock.now_ns(), self.frames)
        if isinstance(got, str):
            return self.health.refuse("odom", got)
        if self.pending is not None:      # a newer sample: estimate the old one, command held
            self.estimate(*self.pending, None)
        self.try_estimate(*got)
        return True

    def try_estimate(self, ns, q, q_dot) -> None:
        if self.last_ns is None:
            self.estimate(ns, q, q_dot, None)
        elif ns - self.Ts_ns in self.cmds:
            self.estimate(ns, q, q_dot, self.cmds.pop(ns - self.Ts_ns))
        else:
            self.pending = (ns, q, q_dot)

    def estimate(self, ns, q, q_dot, wrench) -> None:
        self.pending = None
        self.last_ns = ns
        for old in [k for k in self.cmds if k < ns - self.Ts_ns]:
            del self.cmds[old]
        d = self.est.update(q, q_dot, wrench)
        why = check_estimate(d, self.limits)
        if why:
            self.health.refuse("disturbance (own output)", why)
            self.health.no_answer(ns, why)
            return
        self.pub.publish(M.accel_msg(d, ns, frame=self.frames.odom, out=self.msg))

    def close(self) -> None:
        if self.configured:
            self.cmd_source.destroy()


def main(args=None):
    return run_node(EstimatorNode, args)
