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
"""Field-by-field conversion between ROS messages and the core's plain numbers: the
builders here, the readers in rmfc_ros.ros.decode (re-exported).

No rclpy here, only message classes: stamps are integer nanoseconds of sim time, so a
stamp t_k = k Ts is exact and two streams are matched by equality. The builders take an
optional `out` message to fill in place: a node publishing at 100 Hz keeps one message
per topic and refills it (publish serializes at once, so reuse is safe), which spares
constructing the nested message objects every period.
"""
from __future__ import annotations

import math

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import AccelStamped, PoseStamped, Transform, Twist, WrenchStamped
from nav_msgs.msg import Odometry, Path
from rosgraph_msgs.msg import Clock
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from rmfc_ros.core.odometry import Odom
from rmfc_ros.core.timebase import step_ns  # noqa: F401  (re-exported for the nodes)
from rmfc_ros.core.trajectories.base import Reference
from rmfc_ros.ros.decode import (  # noqa: F401  (re-exported: M.to_ns, M.wrench_from_msg, ...)
    accel_from_msg,
    generalized_from_msg,
    reference_from_msg,
    statuses,
    to_ns,
    wrench_from_msg,
)

ODOM_FRAME, BASE_FRAME = "odom", "base_link"


class Frames:
    """The frame ids of one vehicle: ODOM_FRAME and BASE_FRAME after `prefix` (a fleet's
    "uav1/", the `frame_prefix` parameter of every node; "" alone), as tf2 names them."""

    def __init__(self, prefix: str = ""):
        self.prefix = prefix
        self.odom, self.base = prefix + ODOM_FRAME, prefix + BASE_FRAME


FRAMES = Frames()


def _floats(v) -> list:
    return np.asarray(v, dtype=float).tolist()


def set_stamp(t: Time, ns: int) -> None:
    t.sec, t.nanosec = ns // 1_000_000_000, ns % 1_000_000_000


def clock_msg(ns: int, out: Clock | None = None) -> Clock:
    m = Clock() if out is None else out
    set_stamp(m.clock, ns)
    return m


def odom_msg(o: Odom, ns: int, out: Odometry | None = None, frames: Frames = FRAMES) -> Odometry:
    m = Odometry() if out is None else out
    set_stamp(m.header.stamp, ns)
    m.header.frame_id = frames.odom
    m.child_frame_id = frames.base
    pose, twist = m.pose.pose, m.twist.twist
    p, q = pose.position, pose.orientation
    p.x, p.y, p.z = _floats(o.position)
    q.x, q.y, q.z, q.w = _floats(o.orientation)
    lin, ang = twist.linear, twist.angular
    lin.x, lin.y, lin.z = _floats(o.linear)
    ang.x, ang.y, ang.z = _floats(o.angular)
    return m


def reference_msg(r: Reference, ns: int, out: MultiDOFJointTrajectory | None = None,
                  frames: Frames = FRAMES) -> MultiDOFJointTrajectory:
    """One point for base_link: pose, velocity and acceleration (yaw rate/acceleration in
    angular.z), stamped with the time it is the reference for."""
    m = MultiDOFJointTrajectory() if out is None else out
    set_stamp(m.header.stamp, ns)
    if out is None or not out.points:   # `out` from an earlier call has the point to refill
        m.header.frame_id = frames.odom
        m.joint_names = [frames.base]
        m.points = [MultiDOFJointTrajectoryPoint(transforms=[Transform()], velocities=[Twist()],
                                                 accelerations=[Twist()])]
    pt = m.points[0]
    tf, vel, acc = pt.transforms[0], pt.velocities[0], pt.accelerations[0]
    tr = tf.translation
    tr.x, tr.y, tr.z = _floats(r.position)
    tf.rotation.z, tf.rotation.w = math.sin(r.yaw / 2), math.cos(r.yaw / 2)
    lv, la = vel.linear, acc.linear
    lv.x, lv.y, lv.z = _floats(r.velocity)
    la.x, la.y, la.z = _floats(r.acceleration)
    vel.angular.z, acc.angular.z = float(r.yaw_rate), float(r.yaw_acceleration)
    return m


PATH_STEP = 0.05   # [s] between the poses of a reference Path (20 Hz: smooth at 1 m/s)


def path_times(duration: float, step: float = PATH_STEP) -> list[float]:
    """Sample times [s] of a reference path over [0, duration]."""
    n = max(1, int(round(duration / step)))
    return [duration * i / n for i in range(n + 1)]


def pose_stamped(position, yaw: float, ns: int, frame: str) -> PoseStamped:
    m = PoseStamped()
    set_stamp(m.header.stamp, ns)
    m.header.frame_id = frame
    p = m.pose.position
    p.x, p.y, p.z = _floats(position)
    m.pose.orientation.z, m.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return m


def path_msg(refs, frames: Frames = FRAMES, ns: int | None = None) -> Path:
    """nav_msgs/Path of References in the odom frame, stamped at ns (default: the first's)."""
    m = Path()
    m.header.frame_id = frames.odom
    set_stamp(m.header.stamp, ns if ns is not None else int(round(refs[0].t * 1e9)) if refs else 0)
    m.poses = [pose_stamped(r.position, r.yaw, int(round(r.t * 1e9)), frames.odom) for r in refs]
    return m


def accel_msg(a, ns: int, frame: str = ODOM_FRAME, out: AccelStamped | None = None) -> AccelStamped:
    """6 generalized accelerations (linear: x, y, z; angular: phi, theta, psi rows)."""
    m = AccelStamped() if out is None else out
    set_stamp(m.header.stamp, ns)
    m.header.frame_id = frame
    lin, ang = m.accel.linear, m.accel.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = _floats(a)
    return m


def wrench_msg(cmd, ns: int, out: WrenchStamped | None = None, frame: str = BASE_FRAME) -> WrenchStamped:
    m = WrenchStamped() if out is None else out
    set_stamp(m.header.stamp, ns)
    m.header.frame_id = frame
    u1, u2, u3, u4 = _floats(cmd)
    w = m.wrench
    w.force.z = u1
    w.torque.x, w.torque.y, w.torque.z = u2, u3, u4
    return m
