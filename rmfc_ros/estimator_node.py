"""estimator_node: dF^ (R-MFC) or F^ (MFC) from odom and the last cmd_wrench.

sub: odom, cmd_wrench; pub: disturbance (AccelStamped, 6 generalized accelerations in
linear/angular, stamped as the odom it belongs to). The estimate for odom_k uses the
command stamped t_{k-1}; if odom_k arrives first it waits for it (lockstep), and a newer
odom ends the wait with the last command held.
"""
from __future__ import annotations

from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node

from rmfc_ros import messages as M
from rmfc_ros.factory import make_controller, make_estimator
from rmfc_ros.node_common import LOOP_QOS, control_options_from_params, run_node
from rmfc_ros.validation import ConfigError


class EstimatorNode(Node):
    def __init__(self, **kw):
        super().__init__("estimator_node", **kw)
        opts, gains, model = control_options_from_params(self)
        try:
            self.est = make_estimator(model, opts, make_controller(model, opts, gains))
        except ConfigError as e:
            raise ValueError(str(e)) from None
        if self.est is None:
            self.get_logger().info("backstepping needs no estimate: publishing nothing")
        self.Ts_ns = M.step_ns(1, opts.Ts)
        self.cmds = {}          # stamp ns -> wrench
        self.pending = None     # odom waiting for its previous command
        self.last_ns = None
        self.rejected = 0
        self.pub = self.create_publisher(AccelStamped, "disturbance", LOOP_QOS)
        self.msg = AccelStamped()   # refilled every period (messages.py)
        self.create_subscription(Odometry, "odom", self.on_odom, LOOP_QOS)
        self.create_subscription(WrenchStamped, "cmd_wrench", self.on_cmd, LOOP_QOS)

    def on_cmd(self, msg: WrenchStamped) -> None:
        try:
            self.cmds[M.to_ns(msg.header.stamp)] = M.wrench_from_msg(msg)
        except ValueError as e:
            self.rejected += 1
            self.get_logger().warn(f"rejected cmd_wrench: {e}")
            return
        if self.pending is not None:
            self.try_estimate(self.pending)

    def on_odom(self, msg: Odometry) -> None:
        if self.est is None:
            return
        if self.pending is not None:      # a newer sample: estimate the old one, command held
            self.estimate(self.pending, None)
        self.try_estimate(msg)

    def try_estimate(self, msg: Odometry) -> None:
        ns = M.to_ns(msg.header.stamp)
        if self.last_ns is None:
            self.estimate(msg, None)
        elif ns - self.Ts_ns in self.cmds:
            self.estimate(msg, self.cmds.pop(ns - self.Ts_ns))
        else:
            self.pending = msg

    def estimate(self, msg: Odometry, wrench) -> None:
        self.pending = None
        ns = M.to_ns(msg.header.stamp)
        if self.last_ns is not None and ns <= self.last_ns:
            self.rejected += 1
            self.get_logger().warn("odom stamp did not advance: rejected")
            return
        try:
            q, q_dot = M.generalized_from_msg(msg)
        except ValueError as e:
            self.rejected += 1
            self.get_logger().warn(f"rejected odom: {e}")
            return
        self.last_ns = ns
        for old in [k for k in self.cmds if k < ns - self.Ts_ns]:
            del self.cmds[old]
        self.pub.publish(M.accel_msg(self.est.update(q, q_dot, wrench), ns, out=self.msg))


def main(args=None):
    return run_node(EstimatorNode, args)
