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
"""Messages read into the core's plain numbers, by attribute only: rclpy's message classes
(the nodes) and the bag reader's schema-built ones (scoring, plotting) alike. No ROS
import here, so the offline tools run without ROS. Stamps are integer nanoseconds."""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from rmfc_ros.core.odometry import generalized_coordinates
from rmfc_ros.core.trajectories.base import Reference

_ZERO = SimpleNamespace(x=0.0, y=0.0, z=0.0)
_ZERO_TWIST = SimpleNamespace(linear=_ZERO, angular=_ZERO)


def to_ns(t) -> int:
    return int(t.sec) * 1_000_000_000 + int(t.nanosec)


def generalized_from_msg(m) -> tuple[np.ndarray, np.ndarray]:
    """(q, q') of an Odometry, each (6,): odometry.generalized_from_odom without building
    the Odom first. Raises ValueError for a non-finite or degenerate message."""
    p, q = m.pose.pose.position, m.pose.pose.orientation
    lin, ang = m.twist.twist.linear, m.twist.twist.angular
    return generalized_coordinates([p.x, p.y, p.z], [q.x, q.y, q.z, q.w], [lin.x, lin.y, lin.z],
                                   [ang.x, ang.y, ang.z])


def reference_from_msg(m) -> Reference:
    if not m.points or not m.points[0].transforms:
        raise ValueError("reference holds no point")
    pt = m.points[0]
    tf = pt.transforms[0]
    vel = pt.velocities[0] if pt.velocities else _ZERO_TWIST
    acc = pt.accelerations[0] if pt.accelerations else _ZERO_TWIST
    yaw = 2.0 * math.atan2(tf.rotation.z, tf.rotation.w)
    vals = [tf.translation.x, tf.translation.y, tf.translation.z, vel.linear.x, vel.linear.y,
            vel.linear.z, acc.linear.x, acc.linear.y, acc.linear.z, yaw, vel.angular.z, acc.angular.z]
    if not all(math.isfinite(v) for v in vals):
        raise ValueError("reference holds NaN or Inf")
    return Reference(to_ns(m.header.stamp) * 1e-9, np.array(vals[0:3]), np.array(vals[3:6]),
                     np.array(vals[6:9]), yaw, vals[10], vals[11])


def accel_from_msg(m) -> np.ndarray:
    lin, ang = m.accel.linear, m.accel.angular
    vals = (lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
    if not all(map(math.isfinite, vals)):
        raise ValueError("disturbance holds NaN or Inf")
    return np.array(vals)


def wrench_from_msg(m) -> np.ndarray:
    """(u1, u2, u3, u4) [N, N m]. force.x/y are not used (a quadrotor's thrust is along
    body z) but must be finite like the rest: a NaN anywhere marks a broken message."""
    f, t = m.wrench.force, m.wrench.torque
    vals = (f.z, t.x, t.y, t.z)
    if not all(map(math.isfinite, vals)) or not (math.isfinite(f.x) and math.isfinite(f.y)):
        raise ValueError("wrench holds NaN or Inf")
    return np.array(vals)


# who a graph endpoint belongs to before the graph has learnt its node's name
# (rmfc_ros.ros.health.endpoint_name)
UNNAMED = "a node not yet named in the graph"


def statuses(msg) -> dict:
    """{node name: (level, message, {key: value})} of a DiagnosticArray."""
    return {s.name: (s.level, s.message, {kv.key: kv.value for kv in s.values}) for s in msg.status}


def no_answer_value(ns: int, why: str, law: bool) -> str:
    """A status's "no_answer" value: the node sends nothing for sample ns [ns], because
    why; law: the control law's failure (else the stack's). Read by no_answer_of."""
    return f"{ns} {'law' if law else 'stack'} {why}"


def no_answer_of(values: dict) -> tuple[int, bool, str] | None:
    """(ns, law, why) of a status's key-values with a "no_answer" (no_answer_value), else None."""
    stamp, _, rest = str(values.get("no_answer", "")).partition(" ")
    if not stamp.isdigit():
        return None
    kind, _, why = rest.partition(" ")
    return int(stamp), kind == "law", why
