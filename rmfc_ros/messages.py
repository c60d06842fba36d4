"""Field-by-field conversion between ROS messages and the core's plain numbers.

No rclpy here, only message classes: stamps are integer nanoseconds of sim time, so a
stamp t_k = k Ts is exact and two streams are matched by equality.
"""
from __future__ import annotations

import math

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import AccelStamped, Transform, Twist, WrenchStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from rmfc_ros.odometry import Odom
from rmfc_ros.timebase import step_ns  # noqa: F401  (re-exported for the nodes)
from rmfc_ros.trajectory import Reference

ODOM_FRAME, BASE_FRAME = "odom", "base_link"


def stamp(ns: int) -> Time:
    return Time(sec=int(ns // 1_000_000_000), nanosec=int(ns % 1_000_000_000))


def to_ns(t: Time) -> int:
    return int(t.sec) * 1_000_000_000 + int(t.nanosec)


def clock_msg(ns: int) -> Clock:
    return Clock(clock=stamp(ns))


def odom_msg(o: Odom, ns: int) -> Odometry:
    m = Odometry()
    m.header.stamp = stamp(ns)
    m.header.frame_id = ODOM_FRAME
    m.child_frame_id = BASE_FRAME
    p, q = m.pose.pose.position, m.pose.pose.orientation
    p.x, p.y, p.z = (float(v) for v in o.position)
    q.x, q.y, q.z, q.w = (float(v) for v in o.orientation)
    lin, ang = m.twist.twist.linear, m.twist.twist.angular
    lin.x, lin.y, lin.z = (float(v) for v in o.linear)
    ang.x, ang.y, ang.z = (float(v) for v in o.angular)
    return m


def odom_from_msg(m: Odometry) -> Odom:
    p, q = m.pose.pose.position, m.pose.pose.orientation
    lin, ang = m.twist.twist.linear, m.twist.twist.angular
    return Odom(to_ns(m.header.stamp) * 1e-9, np.array([p.x, p.y, p.z]), np.array([q.x, q.y, q.z, q.w]),
                np.array([lin.x, lin.y, lin.z]), np.array([ang.x, ang.y, ang.z]))


def reference_msg(r: Reference, ns: int) -> MultiDOFJointTrajectory:
    m = MultiDOFJointTrajectory()
    m.header.stamp = stamp(ns)
    m.header.frame_id = ODOM_FRAME
    m.joint_names = [BASE_FRAME]
    tf = Transform()
    tf.translation.x, tf.translation.y, tf.translation.z = (float(v) for v in r.position)
    tf.rotation.z, tf.rotation.w = math.sin(r.yaw / 2), math.cos(r.yaw / 2)
    vel, acc = Twist(), Twist()
    vel.linear.x, vel.linear.y, vel.linear.z = (float(v) for v in r.velocity)
    acc.linear.x, acc.linear.y, acc.linear.z = (float(v) for v in r.acceleration)
    vel.angular.z, acc.angular.z = float(r.yaw_rate), float(r.yaw_acceleration)
    m.points = [MultiDOFJointTrajectoryPoint(transforms=[tf], velocities=[vel], accelerations=[acc])]
    return m


def reference_from_msg(m: MultiDOFJointTrajectory) -> Reference:
    if not m.points or not m.points[0].transforms:
        raise ValueError("reference holds no point")
    pt = m.points[0]
    tf = pt.transforms[0]
    vel = pt.velocities[0] if pt.velocities else Twist()
    acc = pt.accelerations[0] if pt.accelerations else Twist()
    yaw = 2.0 * math.atan2(tf.rotation.z, tf.rotation.w)
    vals = [tf.translation.x, tf.translation.y, tf.translation.z, vel.linear.x, vel.linear.y,
            vel.linear.z, acc.linear.x, acc.linear.y, acc.linear.z, yaw, vel.angular.z, acc.angular.z]
    if not all(math.isfinite(v) for v in vals):
        raise ValueError("reference holds NaN or Inf")
    return Reference(to_ns(m.header.stamp) * 1e-9, np.array(vals[0:3]), np.array(vals[3:6]),
                     np.array(vals[6:9]), yaw, vals[10], vals[11])


def accel_msg(a, ns: int, frame: str = ODOM_FRAME) -> AccelStamped:
    m = AccelStamped()
    m.header.stamp = stamp(ns)
    m.header.frame_id = frame
    lin, ang = m.accel.linear, m.accel.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = (float(v) for v in a)
    return m


def accel_from_msg(m: AccelStamped) -> np.ndarray:
    lin, ang = m.accel.linear, m.accel.angular
    a = np.array([lin.x, lin.y, lin.z, ang.x, ang.y, ang.z])
    if not np.all(np.isfinite(a)):
        raise ValueError("disturbance holds NaN or Inf")
    return a


def wrench_msg(cmd, ns: int) -> WrenchStamped:
    m = WrenchStamped()
    m.header.stamp = stamp(ns)
    m.header.frame_id = BASE_FRAME
    m.wrench.force.z = float(cmd[0])
    m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z = (float(v) for v in cmd[1:4])
    return m


def wrench_from_msg(m: WrenchStamped) -> np.ndarray:
    """(u1, u2, u3, u4); force.x/y must be 0 (a quadrotor's thrust is along body z)."""
    f, t = m.wrench.force, m.wrench.torque
    cmd = np.array([f.z, t.x, t.y, t.z])
    if not np.all(np.isfinite(cmd)) or not (math.isfinite(f.x) and math.isfinite(f.y)):
        raise ValueError("wrench holds NaN or Inf")
    return cmd
