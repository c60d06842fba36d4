"""controller_node: R-MFC, MFC or BS (parameter `controller`) on ROS.

sub: odom, reference, disturbance (not for BS); pub: cmd_wrench stamped as the odom it
answers. It computes once it holds odom, reference and (if used) disturbance of one stamp.
A NaN/Inf or backwards-stamped input is rejected and counted; no NaN is ever published.
"""
from __future__ import annotations

import numpy as np
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros import messages as M
from rmfc_ros.factory import make_controller
from rmfc_ros.node_common import LOOP_QOS, control_options_from_params, run_node
from rmfc_ros.validation import ConfigError


class ControllerNode(Node):
    def __init__(self, **kw):
        super().__init__("controller_node", **kw)
        opts, gains, model = control_options_from_params(self)
        try:
            self.ctrl = make_controller(model, opts, gains)
        except ConfigError as e:
            raise ValueError(str(e)) from None
        self.needs_estimate = opts.estimator_mode is not None
        self.inputs = {"odom": {}, "reference": {}, "disturbance": {}}
        self.last_ns = None
        self.rejected = 0
        self.pub = self.create_publisher(WrenchStamped, "cmd_wrench", LOOP_QOS)
        self.msg = WrenchStamped()   # refilled every period (messages.py)
        self.create_subscription(Odometry, "odom", lambda m: self.on_input("odom", m), LOOP_QOS)
        self.create_subscription(MultiDOFJointTrajectory, "reference",
                                 lambda m: self.on_input("reference", m), LOOP_QOS)
        if self.needs_estimate:
            self.create_subscription(AccelStamped, "disturbance",
                                     lambda m: self.on_input("disturbance", m), LOOP_QOS)

    def on_input(self, kind: str, msg) -> None:
        ns = M.to_ns(msg.header.stamp)
        if self.last_ns is not None and ns <= self.last_ns:
            return   # a sample already answered, or older
        self.inputs[kind][ns] = msg
        needed = ("odom", "reference", "disturbance") if self.needs_estimate else ("odom", "reference")
        if all(ns in self.inputs[k] for k in needed):
            self.answer(ns, *(self.inputs[k].pop(ns) for k in needed))

    def answer(self, ns: int, odom, ref, dist=None) -> None:
        self.last_ns = ns
        for box in self.inputs.values():
            for old in [k for k in box if k <= ns]:
                del box[old]
        try:
            q, q_dot = M.generalized_from_msg(odom)
            est = M.accel_from_msg(dist) if dist is not None else None
            cmd = self.ctrl.compute(q, q_dot, M.reference_from_msg(ref), est)
            if not np.isfinite(cmd).all():
                raise ValueError("the law gave a non-finite command")
        except ValueError as e:
            self.rejected += 1
            self.get_logger().warn(f"t={ns * 1e-9:.2f} s: rejected input ({e}); no command")
            return
        self.pub.publish(M.wrench_msg(cmd, ns, out=self.msg))


def main(args=None):
    return run_node(ControllerNode, args)
