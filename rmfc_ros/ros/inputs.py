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
"""Messages through the gates (safety.py): each function returns the decoded values, or
a str naming why the message is refused. The nodes count refusals by that reason.

Frames are the vehicle's (messages.Frames, a fleet's prefixed): odometry in odom with
child base_link, references and estimates in odom, wrenches in base_link.
"""
from __future__ import annotations

from rmfc_ros.core.safety import (
    OdomGate,
    StampGate,
    check_command,
    check_estimate,
    check_quaternion,
    check_reference,
)
from rmfc_ros.ros import messages as M


def _frame(msg, frame: str) -> str | None:
    if msg.header.frame_id != frame:
        return f"frame {msg.header.frame_id!r} is not {frame!r}"
    return None


def odom_input(msg, gate: OdomGate, now_ns: int, frames: M.Frames = M.FRAMES):
    """(ns, q, q_dot) of an Odometry that passes `gate` (accepted into it), else a reason."""
    why = _frame(msg, frames.odom)
    if why is None and msg.child_frame_id != frames.base:
        why = f"child frame {msg.child_frame_id!r} is not {frames.base!r}"
    if why:
        return why
    o = msg.pose.pose.orientation
    why = check_quaternion(o.x, o.y, o.z, o.w, gate.lim)
    if why:
        return why
    try:
        q, q_dot = M.generalized_from_msg(msg)
    except ValueError:
        return "non-finite or degenerate odometry"
    ns = M.to_ns(msg.header.stamp)
    why = gate.check(q, q_dot, ns, now_ns)
    if why:
        return why
    gate.accept(q, q_dot, ns)
    return ns, q, q_dot


def _stamped_input(msg, decode, check, gate: StampGate, now_ns: int, frames: M.Frames):
    """(ns, value) of a message in the odom frame whose decode(msg) passes check(value)
    and the stamp gate (accepted into it), else a reason; decode raises ValueError(reason)."""
    why = _frame(msg, frames.odom)
    if why:
        return why
    try:
        value = decode(msg)
    except ValueError as e:
        return str(e)
    ns = M.to_ns(msg.header.stamp)
    why = check(value) or gate.check(ns, now_ns)
    if why:
        return why
    gate.accept(ns)
    return ns, value


def reference_input(msg, gate: StampGate, lim, now_ns: int, frames: M.Frames = M.FRAMES):
    """(ns, Reference) of a MultiDOFJointTrajectory that passes, else a reason; its yaw
    rotation must be a unit quaternion like an odometry's."""
    if msg.points and msg.points[0].transforms:
        r = msg.points[0].transforms[0].rotation
        why = check_quaternion(r.x, r.y, r.z, r.w, lim)
        if why:
            return why
    return _stamped_input(msg, M.reference_from_msg, lambda r: check_reference(r.position, lim), gate, now_ns,
                          frames)


def estimate_input(msg, gate: StampGate, lim, now_ns: int, frames: M.Frames = M.FRAMES):
    """(ns, estimate (6,)) of an AccelStamped that passes, else a reason."""
    return _stamped_input(msg, M.accel_from_msg, lambda a: check_estimate(a, lim), gate, now_ns, frames)


def wrench_input(msg, lim, frames: M.Frames = M.FRAMES):
    """(ns, cmd (4,)) of a WrenchStamped in BASE_FRAME within the limits, else a reason
    (stamps are the receiver's to judge: what is current differs by node)."""
    why = _frame(msg, frames.base)
    if why:
        return why
    try:
        cmd = M.wrench_from_msg(msg)
    except ValueError:
        return "non-finite command"
    why = check_command(cmd, lim)
    if why:
        return why
    return M.to_ns(msg.header.stamp), cmd
