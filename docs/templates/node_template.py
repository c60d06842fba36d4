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
"""A node template: copy to rmfc_ros/ros/nodes/<name>.py, add one line to the node
registry (rmfc_ros/stack/nodes.py: module, class, params file), run `make params`
(config/<name>.yaml and the README's table) and reinstall (its console script and
`ros2 run rmfc_ros <name>`). A node is wiring: its parameters from PARAMS, messages in
and out through rmfc_ros.ros.messages, the math in rmfc_ros.core, its health on
diagnostics. This one publishes the tracking error's norm [m] of each odom sample."""
from __future__ import annotations

import numpy as np
from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros.ros import messages as M
from rmfc_ros.ros.health import Health
from rmfc_ros.ros.lifetime import run_node
from rmfc_ros.ros.params import FRAME_PARAMS, Param, declare_params, live_parameters
from rmfc_ros.ros.qos import LOOP_QOS

PARAMS = (Param("scale", 1.0, "multiplies the published norm", (0.0, 1e6), live=True), *FRAME_PARAMS)


class ErrorNormNode(Node):
    def __init__(self, **kw):
        super().__init__("error_norm_node", **kw)
        self.cfg = declare_params(self, PARAMS)
        live_parameters(self, PARAMS, {"scale": lambda v: setattr(self.cfg, "scale", float(v))})
        self.health = Health(self)
        self.refs = {}                              # stamp [ns] -> reference position (3,)
        self.pub = self.create_publisher(Vector3Stamped, "error_norm", LOOP_QOS)
        self.msg = Vector3Stamped()
        self.create_subscription(MultiDOFJointTrajectory, "reference", self.on_reference, LOOP_QOS)
        self.create_subscription(Odometry, "odom", self.on_odom, LOOP_QOS)

    def on_reference(self, msg) -> None:
        self.refs[M.to_ns(msg.header.stamp)] = M.reference_from_msg(msg).position

    def on_odom(self, msg) -> None:
        ns = M.to_ns(msg.header.stamp)
        ref = self.refs.pop(ns, None)
        if ref is None:
            return self.health.refuse("odom", "no reference of its stamp")
        q, _ = M.generalized_from_msg(msg)
        M.set_stamp(self.msg.header.stamp, ns)
        self.msg.vector.x = float(self.cfg.scale * np.linalg.norm(ref - q[:3]))
        self.pub.publish(self.msg)


def main(args=None):
    return run_node(ErrorNormNode, args)
