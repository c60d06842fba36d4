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
"""A controller of your own, outside the package (docs/controller-contract.md): a cascaded
PD on the AR.Drone. It imports nothing of rmfc_ros. Fly it with

    rmfc run --external-controller &   python examples/outside_node/pd_controller.py
"""
import numpy as np
import rclpy
from geometry_msgs.msg import Vector3, Wrench, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from scipy.spatial.transform import Rotation
from std_msgs.msg import Header
from trajectory_msgs.msg import MultiDOFJointTrajectory

M, G, INERTIA = 0.429, 9.81, np.array([0.0022, 0.0029, 0.0048])   # config/vehicles/ardrone.yaml


class PDController(Node):
    def __init__(self):
        super().__init__("my_controller")
        self.odom, self.ref = None, None
        self.pub = self.create_publisher(WrenchStamped, "cmd_wrench", 100)
        self.create_subscription(Odometry, "odom", lambda m: self.take("odom", m), 100)
        self.create_subscription(MultiDOFJointTrajectory, "reference", lambda m: self.take("ref", m), 100)

    def take(self, kind, msg):      # a command for each odom, once the reference of its stamp is here
        setattr(self, kind, msg)
        if self.odom is not None and self.ref is not None and self.odom.header.stamp == self.ref.header.stamp:
            self.pub.publish(self.command(self.odom, self.ref.points[0]))
            self.odom = None

    def command(self, o, r):
        vec = lambda v: np.array([v.x, v.y, v.z])   # noqa: E731
        att = Rotation.from_quat([getattr(o.pose.pose.orientation, a) for a in "xyzw"])
        yaw = 2 * np.arctan2(r.transforms[0].rotation.z, r.transforms[0].rotation.w)
        U = M * (vec(r.accelerations[0].linear) + 9 * (vec(r.transforms[0].translation) - vec(o.pose.pose.position))
                 + 6 * (vec(r.velocities[0].linear) - att.apply(vec(o.twist.twist.linear)))   # twist: base_link
                 + [0, 0, G])                                                # the thrust vector [N]
        Uh = Rotation.from_euler("z", -yaw).apply(U)                        # in the reference's yaw frame
        eta_d = np.array([np.arcsin(-Uh[1] / np.linalg.norm(U)), np.arctan2(Uh[0], Uh[2]), yaw])
        err = (eta_d - att.as_euler("ZYX")[::-1] + np.pi) % (2 * np.pi) - np.pi    # (phi, theta, psi)
        torque = INERTIA * (900 * err - 60 * vec(o.twist.twist.angular))
        return WrenchStamped(header=Header(stamp=o.header.stamp, frame_id=o.child_frame_id),  # odom's stamp
                             wrench=Wrench(force=Vector3(z=float(U @ att.apply([0, 0, 1]))),
                                           torque=Vector3(**dict(zip("xyz", map(float, torque))))))


if __name__ == "__main__":
    rclpy.init()
    try:
        rclpy.spin(PDController())
    except (KeyboardInterrupt, ExternalShutdownException):     # Ctrl-C, or the stack's SIGINT
        pass
