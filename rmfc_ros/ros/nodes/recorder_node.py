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
"""recorder_node: every topic of a run, raw CDR bytes, into a rosbag2 MCAP directory.

Log time of each message = its own stamp (header.stamp, or the Clock value), read from
the CDR bytes without deserializing (both start right after the 4-byte encapsulation
header), so a bag's time axis is sim time. SIGINT/SIGTERM close a valid bag.

Nothing is lost silently:
- lockstep: after writing sample k (its ground_truth/cmd_wrench, the plant's last
  message of a sample) the recorder publishes k on recorder/progress every
  PROGRESS_EVERY samples, and the plant never runs more than RECORD_WINDOW samples ahead
  of it (plant_node), so a stopped recorder pauses the flight;
- realtime: rclpy's message-lost events and gaps in each per-sample topic's stamps are
  counted, published in diagnostics and written into metadata.yaml's custom_data;
- a write that fails (disk full, read-only) is logged once, the flight goes on
  unrecorded, and what was written stays readable (complete chunks, bag.py).
"""
from __future__ import annotations

import struct
import time

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.clock import Clock as WallClock
from rclpy.clock import ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from rmfc_ros.bag.mcap_io import BagWriter, message_class, qos_yaml
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.health import Health, statuses
from rmfc_ros.ros.lifetime import run_node
from rmfc_ros.ros.params import Param, declare_params, live_parameters
from rmfc_ros.ros.qos import HEALTH_QOS, LATCHED_TOPICS, LOOP_QOS, PROGRESS_TOPIC, TOPICS, overridable, view_topics


def stamp_of(data: bytes, offset: int = 4) -> int:
    """Stamp [ns] of a CDR-serialized stamped message (little-endian encapsulation): at
    byte 4 for a message that starts with its header (or a Clock), at 8 for an array of
    stamped messages (TFMessage, MarkerArray: its length, then its first element's header)."""
    sec, nsec = struct.unpack_from("<iI", data, offset)
    return sec * 1_000_000_000 + nsec


ARRAY_TYPES = ("tf2_msgs/msg/TFMessage", "visualization_msgs/msg/MarkerArray")


# Messages are held as they come and written when the sample's last message arrives
# (ground_truth/cmd_wrench), or once this many are held (a source without a plant, such
# as a vehicle's odometry alone). On one executor this takes the bag's disk work, and
# the occasional chunk close, out of the odom -> cmd_wrench window: the plant publishes
# that message after it took the command. Measured, realtime: the chunk closes were the
# latency's p99 tail (0.25 ms in the window instead of 0.02). A crash loses at most the
# messages held since.
FLUSH_AT = 32
PROGRESS_EVERY = 10
END_GRACE = 1.0   # [s] stop_with_plant: wall time after the plant's outcome to take its last messages
SAMPLE_TOPICS = ("/clock", "odom", "ground_truth/odom", "reference", "disturbance", "cmd_wrench",
                 "ground_truth/disturbance", "ground_truth/cmd_wrench")

PARAMS = (Param("bag", "", "output rosbag2 directory (must not exist or be empty)"),
          Param("period", 0.01, "sample period [s], to find gaps in stamps", (0.001, 0.1)),
          Param("stop_with_plant", False, "end (close the bag, exit) once the plant's outcome is in diagnostics "
                "and its samples are recorded"))


class RecorderNode(Node):
    def __init__(self, **kw):
        super().__init__("recorder_node", **kw)
        cfg = declare_params(self, PARAMS)
        bag, Ts, self.stop_with_plant = cfg.bag, cfg.period, cfg.stop_with_plant
        live_parameters(self, PARAMS, {})
        if not bag:
            raise ValueError("parameter bag: give the output directory, -p bag:=DIR")
        ns = self.get_namespace().rstrip("/")
        topics = {**TOPICS, **view_topics()}
        names = {t: (t if t.startswith("/") else f"{ns}/{t}") for t in topics}
        qos = qos_yaml(reliable=True)
        latched = qos_yaml(reliable=True, transient_local=True)
        try:
            self.writer = BagWriter(bag, {names[t]: (topics[t], latched if t in LATCHED_TOPICS else qos)
                                          for t in topics})
        except ConfigError as e:
            raise ValueError(str(e)) from None
        self.Ts_ns = M.step_ns(1, Ts)
        self.write_error = None
        self.lost = 0                       # rmw message-lost events (realtime overflow)
        self.gaps = {}                      # topic -> samples missing between stamps
        self._last = {}                     # topic -> newest stamp
        self._sample_topics = {names[t] for t in SAMPLE_TOPICS}
        self._flush_topic = names["ground_truth/cmd_wrench"]
        self._pending = []
        # stamped with the newest sample recorded: the bag's time axis is the flight's, and
        # the recorder (no use_sim_time) would otherwise stamp its status with wall time
        self.health = Health(self, stamp=lambda: self.writer.newest_ns())
        self.progress = self.create_publisher(Clock, PROGRESS_TOPIC, LOOP_QOS)
        self._progress_msg = Clock()
        self.done = False
        self._outcome_at = None        # wall time the plant's outcome was heard
        self._plant_samples = None
        self._plant = f"{ns}/plant_node"
        if self.stop_with_plant:
            self.create_subscription(DiagnosticArray, "diagnostics", self.on_diagnostics, HEALTH_QOS)
            self.create_timer(0.05, self.check_end, clock=WallClock(clock_type=ClockType.STEADY_TIME))
        events = SubscriptionEventCallbacks(message_lost=self.on_lost)
        for t, tname in topics.items():
            # /clock takes qos_overrides (qos.clock_subscription): best effort in realtime
            qos = (overridable(LOOP_QOS) if t == "/clock" else
                   {"qos_profile": HEALTH_QOS if t in LATCHED_TOPICS else LOOP_QOS})
            self.create_subscription(message_class(tname), t, self._writer_for(names[t], tname in ARRAY_TYPES),
                                     raw=True, event_callbacks=events, **qos)

    def on_diagnostics(self, msg: DiagnosticArray) -> None:
        level, _, values = statuses(msg).get(self._plant, (None, None, {}))
        if "outcome" in values and self._outcome_at is None:
            self._outcome_at = time.monotonic()
            self._plant_samples = int(values.get("samples", 0))

    def check_end(self) -> None:
        """stop_with_plant: done once every sample the plant reports is written (its
        ground_truth/cmd_wrench), or END_GRACE s after its outcome (a failed run's last
        sample may have no command)."""
        if self._outcome_at is None or self.done:
            return
        if self.count(self._flush_topic) >= self._plant_samples or time.monotonic() - self._outcome_at > END_GRACE:
            self.flush()
            self.done = True

    def on_lost(self, status) -> None:
        self.lost += status.total_count_change
        self.health.count("messages lost (rmw)", status.total_count_change)

    def _writer_for(self, topic: str, array: bool = False):
        pending = self._pending
        last_of_sample = topic == self._flush_topic
        per_sample = topic in self._sample_topics
        offset = 8 if array else 4

        def cb(data: bytes) -> None:
            if per_sample:
                self.track(topic, stamp_of(data))
            pending.append((topic, data, stamp_of(data, offset)))
            if last_of_sample or len(pending) >= FLUSH_AT:
                self.flush()
            if last_of_sample:
                k = stamp_of(data) // self.Ts_ns
                if k % PROGRESS_EVERY == 0:
                    M.set_stamp(self._progress_msg.clock, stamp_of(data))
                    self.progress.publish(self._progress_msg)
        return cb

    def track(self, topic: str, ns: int) -> None:
        """Count samples missing between consecutive stamps of a per-sample topic."""
        last = self._last.get(topic)
        if last is not None and ns > last + self.Ts_ns:
            missing = (ns - last) // self.Ts_ns - 1
            self.gaps[topic] = self.gaps.get(topic, 0) + missing
            self.health.count(f"samples missing on {topic}", missing)
        if last is None or ns > last:
            self._last[topic] = ns

    def flush(self) -> None:
        """Write what is held, in arrival order; after a failed write, drop it (counted)."""
        if self.write_error is None:
            try:
                for topic, data, ns in self._pending:
                    self.writer.write(topic, data, ns)
            except OSError as e:
                self.write_error = f"{e.strerror or e} at t={self._pending[-1][2] * 1e-9:.2f} s"
                self.get_logger().error(f"bag write failed ({self.write_error}): the flight goes on "
                                        "unrecorded; what was written stays readable")
                self.health.set("write_error", self.write_error)
        if self.write_error is not None:
            self.health.count("messages not recorded (write error)", len(self._pending))
        self._pending.clear()

    def count(self, topic: str) -> int:
        """Messages of `topic` written so far."""
        return self.writer.counts.get(topic, 0)

    def summary(self) -> dict:
        """Losses, for metadata.yaml's custom_data and the run summary."""
        return {"lost_messages": self.lost, "sample_gaps": dict(self.gaps), "write_error": self.write_error}

    def close(self) -> None:
        self.flush()
        s = self.summary()
        custom = {"rmfc.lost_messages": str(s["lost_messages"]),
                  "rmfc.sample_gaps": str(sum(s["sample_gaps"].values())),
                  "rmfc.write_error": s["write_error"] or ""}
        try:
            self.writer.close(custom)
        except OSError as e:
            self.get_logger().error(f"bag close failed ({e.strerror or e}): the bag has no summary; "
                                    "readers take it up to its last complete chunk")


def main(args=None):
    return run_node(RecorderNode, args)
