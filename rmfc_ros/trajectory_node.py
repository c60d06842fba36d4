"""trajectory_node: publishes the eq. (36) reference for every /clock tick it hears."""
from __future__ import annotations

from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros import messages as M
from rmfc_ros.node_common import LOOP_QOS, declare, run_node
from rmfc_ros.trajectory import SquareTrajectory


class TrajectoryNode(Node):
    def __init__(self, **kw):
        super().__init__("trajectory_node", **kw)
        T = declare(self, "step_duration", 5.0, "T of eq. 36 [s]", 0.1, 100.0)
        Lr = declare(self, "side", 2.0, "Lr of eq. 36 [m]", -100.0, 100.0)
        self.traj = SquareTrajectory(T=T, Lr=Lr)
        self.pub = self.create_publisher(MultiDOFJointTrajectory, "reference", LOOP_QOS)
        self.msg = MultiDOFJointTrajectory()   # refilled every tick (messages.py)
        self.create_subscription(Clock, "/clock", self.on_clock, LOOP_QOS)

    def on_clock(self, msg: Clock) -> None:
        ns = M.to_ns(msg.clock)
        self.pub.publish(M.reference_msg(self.traj.sample(ns * 1e-9), ns, out=self.msg))


def main(args=None):
    return run_node(TrajectoryNode, args)
