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
"""Topics and QoS: the names and types of a run's topics, and the profiles they use
(docs/architecture.md, "Topics"). Names are relative, so a namespace per vehicle works."""
from __future__ import annotations

import importlib.util

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions
from rosgraph_msgs.msg import Clock

# Reliable, keep-last 100: the lockstep loop must not lose a sample; depth covers bursts
# when a subscriber lags (the recorder).
LOOP_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                      reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
TOPICS = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "odom": "nav_msgs/msg/Odometry",
    "ground_truth/odom": "nav_msgs/msg/Odometry",
    "reference": "trajectory_msgs/msg/MultiDOFJointTrajectory",
    "disturbance": "geometry_msgs/msg/AccelStamped",
    "cmd_wrench": "geometry_msgs/msg/WrenchStamped",
    "ground_truth/disturbance": "geometry_msgs/msg/AccelStamped",
    "ground_truth/cmd_wrench": "geometry_msgs/msg/WrenchStamped",
    "diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
}
# What viz_node and trajectory_node publish for RViz and Foxglove (recorded too); /tf and
# /tf_static only where tf2_msgs is installed. reference_path and /tf_static are sent once,
# transient local.
VIEW_TOPICS = {
    "reference_path": "nav_msgs/msg/Path",
    "flown_path": "nav_msgs/msg/Path",
    "markers": "visualization_msgs/msg/MarkerArray",
    "tracking_error": "geometry_msgs/msg/Vector3Stamped",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/tf_static": "tf2_msgs/msg/TFMessage",
}
LATCHED_TOPICS = ("reference_path", "/tf_static", "diagnostics")
# /clock as rclcpp's ClockQoS publishes it (best effort, keep last 1): what `ros2 bag play
# --clock` sends (the plant publishes /clock reliable, which any subscriber matches). A
# subscriber takes it with qos_overrides./clock.subscription.reliability:=best_effort.
CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.BEST_EFFORT,
                       durability=DurabilityPolicy.VOLATILE)
CLOCK_RELIABILITY_PARAMETER = "qos_overrides./clock.subscription.reliability"
# /tf_static as tf2's StaticTransformBroadcaster offers it: sent once, kept for late joiners
STATIC_TF_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Node health (counters, link state, the run's outcome): the last status of each node is
# kept for late joiners, so a plant started after the others still hears that they are ready.
HEALTH_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                        reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# A latched topic of several senders (every node's diagnostics, each vehicle's /tf_static)
# as it is read, or replayed from one bag: transient local, deep as tf2's static listener,
# since depth 1 keeps only the newest sample of a keyless topic and a burst of them (one
# from each sender) left one
LATCHED_MANY_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.RELIABLE,
                              durability=DurabilityPolicy.TRANSIENT_LOCAL)
# The recorder's progress: the newest sample it holds (lockstep flow control, plant_node).
PROGRESS_TOPIC = "recorder/progress"


def view_topics() -> dict:
    """VIEW_TOPICS whose message package this installation has."""
    return {t: n for t, n in VIEW_TOPICS.items() if importlib.util.find_spec(n.split("/")[0]) is not None}


def overridable(qos: QoSProfile) -> dict:
    """create_subscription keywords for a subscription that takes qos_overrides: a copy of
    `qos` (rclpy writes the overrides into the profile it is given, and a shared one would
    carry them to every endpoint created after it in the process)."""
    copy = QoSProfile(history=qos.history, depth=qos.depth, reliability=qos.reliability,
                      durability=qos.durability)
    return {"qos_profile": copy, "qos_overriding_options": QoSOverridingOptions.with_default_policies()}


def clock_subscription(node, callback):
    """/clock, reliable (lockstep: every tick is a sample) unless the node is started with
    qos_overrides./clock.subscription.reliability:=best_effort (a replayed or realtime
    clock); depth and history may be overridden the same way."""
    return node.create_subscription(Clock, "/clock", callback, **overridable(LOOP_QOS))
