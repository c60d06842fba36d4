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
"""viz_node: what RViz and Foxglove draw of a flight, from the vehicle's own topics.

sub: odom, reference, cmd_wrench, disturbance (each optional: a real vehicle's odometry
alone is enough); pub: tracking_error (geometry_msgs/Vector3Stamped, reference - odom
position [m] of each stamp both have), /tf (tf2_msgs/TFMessage, odom -> base_link for
every odometry message, frame ids with the vehicle's frame_prefix), /tf_static with
world_frame (once, world_frame -> odom at origin.*: where the vehicle's odom frame starts,
as a fleet file places it), flown_path (nav_msgs/Path, a pose every PATH_STEP s of sim
time, sent every PATH_PUBLISH_STEP s), markers (visualization_msgs/MarkerArray every
MARKER_STEP s: the vehicle, the thrust vector u1 along body z, and the estimated
disturbance dF^'s position rows at the vehicle).
Without tf2_msgs (a ROS install that lacks it) TF is off, said in one log line, and the
rest is published.
"""
from __future__ import annotations

import numpy as np
from geometry_msgs.msg import AccelStamped, Point, TransformStamped, Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry, Path
from rclpy.node import Node
from trajectory_msgs.msg import MultiDOFJointTrajectory
from visualization_msgs.msg import Marker, MarkerArray

from rmfc_ros.core.rotations import quaternion_to_euler, thrust_direction
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.health import stop_with_plant
from rmfc_ros.ros.lifetime import run_node
from rmfc_ros.ros.params import (
    END_PARAMS,
    FRAME_PARAMS,
    REALTIME_PARAMS,
    Param,
    declare,
    frames_from_params,
    live_parameters,
)
from rmfc_ros.ros.qos import LOOP_QOS, STATIC_TF_QOS

MARKER_STEP = 0.1       # [s] sim time between marker arrays (10 Hz: enough to watch)
PATH_PUBLISH_STEP = 0.5  # [s] sim time between flown_path messages (each holds the whole path)
MAX_POSES = 20_000      # flown_path keeps at most this many poses (then every other)
THRUST_SCALE = 0.05     # [m/N] drawn length of u1
DISTURBANCE_SCALE = 0.1  # [m / (m/s^2)] drawn length of dF^'s position rows


def _arrow(mid: int, frame: str, start, vec, rgba, ns_stamp: int, ns: str) -> Marker:
    m = Marker()
    M.set_stamp(m.header.stamp, ns_stamp)
    m.header.frame_id, m.ns, m.id = frame, ns, mid
    m.type, m.action = Marker.ARROW, Marker.ADD
    m.points = [Point(x=float(a), y=float(b), z=float(c)) for a, b, c in (start, np.asarray(start) + vec)]
    m.scale.x, m.scale.y, m.scale.z = 0.02, 0.04, 0.06    # shaft, head diameters, head length [m]
    m.color.r, m.color.g, m.color.b, m.color.a = rgba
    m.pose.orientation.w = 1.0
    return m


PARAMS = (Param("arm", 0.18, "drawn arm length of the vehicle [m]", (0.01, 10.0), live=True),
          Param("world_frame", "", "a frame shared by a fleet: published on /tf_static as the parent of this "
                "vehicle's odom frame at origin.*; empty = none"),
          *(Param(f"origin.{axis}", 0.0, f"{axis} of the odom frame's origin in world_frame [m]", (-1e6, 1e6))
            for axis in "xyz"),
          *FRAME_PARAMS, *END_PARAMS, *REALTIME_PARAMS)


def _placed(parent: str, child: str, origin) -> TransformStamped:
    """parent -> child, translated by origin [m], stamp 0 (static: valid at any time)."""
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = parent, child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = (float(v) for v in origin)
    t.transform.rotation.w = 1.0
    return t


class VizNode(Node):
    def __init__(self, **kw):
        super().__init__("viz_node", **kw)
        self.frames = frames_from_params(self)
        stop_with_plant(self, declare(self, END_PARAMS[0]))
        self.arm, world, *origin = (declare(self, p) for p in PARAMS[:5])
        live_parameters(self, PARAMS, {"arm": lambda v: setattr(self, "arm", float(v))})
        try:
            from tf2_msgs.msg import TFMessage
        except ImportError:
            self.tf_pub = None
            self.get_logger().info("tf2_msgs is not installed: /tf is off (paths and markers are published; "
                                   "`make ros2-tools` or a ROS install has it)")
        else:
            self.tf_pub = self.create_publisher(TFMessage, "/tf", LOOP_QOS)
            self._tf = TFMessage(transforms=[TransformStamped()])
            if world:
                self.static_pub = self.create_publisher(TFMessage, "/tf_static", STATIC_TF_QOS)
                self.static_pub.publish(TFMessage(transforms=[_placed(world, self.frames.odom, origin)]))
        self.path_pub = self.create_publisher(Path, "flown_path", LOOP_QOS)
        self.marker_pub = self.create_publisher(MarkerArray, "markers", LOOP_QOS)
        self.error_pub = self.create_publisher(Vector3Stamped, "tracking_error", LOOP_QOS)
        self._error = Vector3Stamped()
        self._error.header.frame_id = self.frames.odom
        self.refs = {}          # stamp ns -> reference position, until its odometry comes
        self.positions = {}     # stamp ns -> measured position, until its reference comes
        self.path = M.path_msg([], self.frames)
        self.cmd = None        # last (u1, u2, u3, u4)
        self.estimate = None   # last dF^ (6,)
        self._next_pose = 0
        self._next_path = 0
        self._next_markers = 0
        self.create_subscription(Odometry, "odom", self.on_odom, LOOP_QOS)
        self.create_subscription(MultiDOFJointTrajectory, "reference", self.on_reference, LOOP_QOS)
        self.create_subscription(WrenchStamped, "cmd_wrench", self.on_cmd, LOOP_QOS)
        self.create_subscription(AccelStamped, "disturbance", self.on_estimate, LOOP_QOS)

    def on_reference(self, msg: MultiDOFJointTrajectory) -> None:
        try:
            ref = M.reference_from_msg(msg)
        except ValueError:
            return
        self.match(M.to_ns(msg.header.stamp), ref=ref.position)

    def match(self, ns: int, ref=None, pos=None) -> None:
        """Publish reference - odom position once both of stamp ns are in (either order)."""
        if ref is not None:
            pos = self.positions.pop(ns, None)
            if pos is None:
                self.refs[ns] = ref
        else:
            ref = self.refs.pop(ns, None)
            if ref is None:
                self.positions[ns] = pos
        for box in (self.refs, self.positions):    # a stamp that never pairs: dropped
            while len(box) > 200:
                del box[next(iter(box))]
        if ref is not None and pos is not None:
            e = np.asarray(ref) - pos
            M.set_stamp(self._error.header.stamp, ns)
            self._error.vector.x, self._error.vector.y, self._error.vector.z = (float(v) for v in e)
            self.error_pub.publish(self._error)

    def on_cmd(self, msg: WrenchStamped) -> None:
        try:
            self.cmd = M.wrench_from_msg(msg)
        except ValueError:
            pass        # drawn from the last good one

    def on_estimate(self, msg: AccelStamped) -> None:
        try:
            self.estimate = M.accel_from_msg(msg)
        except ValueError:
            pass

    def on_odom(self, msg: Odometry) -> None:
        ns = M.to_ns(msg.header.stamp)
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        values = np.array([p.x, p.y, p.z, q.x, q.y, q.z, q.w])
        if not np.isfinite(values).all() or values[3:] @ values[3:] < 0.5:   # no pose to draw
            return
        self.match(ns, pos=values[:3].copy())
        if self.tf_pub is not None:
            t = self._tf.transforms[0]
            t.header.stamp = msg.header.stamp
            t.header.frame_id, t.child_frame_id = self.frames.odom, self.frames.base
            t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = p.x, p.y, p.z
            t.transform.rotation = q
            self.tf_pub.publish(self._tf)
        if ns >= self._next_pose:
            self._next_pose = ns + int(M.PATH_STEP * 1e9)
            pose = M.pose_stamped((p.x, p.y, p.z), 0.0, ns, self.frames.odom)
            pose.pose.orientation = q
            self.path.poses.append(pose)
            if len(self.path.poses) > MAX_POSES:
                self.path.poses = self.path.poses[::2]
        if ns >= self._next_path:
            self._next_path = ns + int(PATH_PUBLISH_STEP * 1e9)
            self.path.header.stamp = msg.header.stamp
            self.path_pub.publish(self.path)
        if ns >= self._next_markers:
            self._next_markers = ns + int(MARKER_STEP * 1e9)
            self.marker_pub.publish(self.markers(ns, np.array([p.x, p.y, p.z]), (q.x, q.y, q.z, q.w)))

    def markers(self, ns: int, pos, quat) -> MarkerArray:
        """The vehicle (two crossed arms in base_link), the thrust and the estimate."""
        body = Marker()
        M.set_stamp(body.header.stamp, ns)
        body.header.frame_id, body.ns, body.id = self.frames.base, "vehicle", 0
        body.type, body.action = Marker.LINE_LIST, Marker.ADD
        a = self.arm
        body.points = [Point(x=x, y=y) for x, y in ((a, 0.0), (-a, 0.0), (0.0, a), (0.0, -a))]
        body.scale.x = 0.02
        body.color.r, body.color.g, body.color.b, body.color.a = 0.2, 0.2, 0.2, 1.0
        body.pose.orientation.w = 1.0
        out = [body]
        if self.cmd is not None:
            z_body = thrust_direction(quaternion_to_euler(*quat))   # body z in the odom frame
            out.append(_arrow(1, self.frames.odom, pos, THRUST_SCALE * self.cmd[0] * z_body, (0.9, 0.3, 0.1, 1.0),
                              ns, "thrust"))
        if self.estimate is not None:
            out.append(_arrow(2, self.frames.odom, pos, DISTURBANCE_SCALE * self.estimate[:3], (0.1, 0.4, 0.9, 1.0),
                              ns, "disturbance_estimate"))
        return MarkerArray(markers=out)


def main(args=None):
    return run_node(VizNode, args)
