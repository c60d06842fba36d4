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

from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from rmfc_ros.ros import messages as M
from rmfc_ros.bag.mcap_io import BagWriter, message_class, qos_yaml
from rmfc_ros.ros.health import Health
from rmfc_ros.ros.node_common import LOOP_QOS, PROGRESS_TOPIC, TOPICS, declare, live_parameters, run_node
from rmfc_ros.core.validation import ConfigError


def stamp_of(data: bytes) -> int:
    """Stamp [ns] of a CDR-serialized stamped message (little-endian encapsulation)."""
    sec, nsec = struct.unpack_from("<iI", data, 4)
    return sec * 1_000_000_000 + nsec


# Messages are held as they come and written when the sample's last message arrives
# (ground_truth/cmd_wrench), or once this many are held (a source without a plant, such
# as a vehicle's odometry alone). On one executor this takes the bag's disk work, and
# the occasional chunk close, out of the odom -> cmd_wrench window: the plant publishes
# that message after it took the command. Measured, realtime: the chunk closes were the
# latency's p99 tail (0.25 ms in the window instead of 0.02). A crash loses at most the
# messages held since.
FLUSH_AT = 32
PROGRESS_EVERY = 10
SAMPLE_TOPICS = ("/clock", "odom", "ground_truth/odom", "reference", "disturbance", "cmd_wrench",
                 "ground_truth/disturbance", "ground_truth/cmd_wrench")


class RecorderNode(Node):
    def __init__(self, **kw):
        super().__init__("recorder_node", **kw)
        bag = declare(self, "bag", "", "output rosbag2 directory (must not exist or be empty)")
        Ts = declare(self, "period", 0.01, "sample period [s], to find gaps in stamps", 0.001, 0.1)
        live_parameters(self, {})
        if not bag:
            raise ValueError("parameter bag: give the output directory, -p bag:=DIR")
        ns = self.get_namespace().rstrip("/")
        names = {t: (t if t.startswith("/") else f"{ns}/{t}") for t in TOPICS}
        qos = qos_yaml(reliable=True, depth=LOOP_QOS.depth)
        try:
            self.writer = BagWriter(bag, {names[t]: (TOPICS[t], qos) for t in TOPICS})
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
        self.health = Health(self)
        self.progress = self.create_publisher(Clock, PROGRESS_TOPIC, LOOP_QOS)
        self._progress_msg = Clock()
        events = SubscriptionEventCallbacks(message_lost=self.on_lost)
        for t, tname in TOPICS.items():
            self.create_subscription(message_class(tname), t, self._writer_for(names[t]), LOOP_QOS, raw=True,
                                     event_callbacks=events)

    def on_lost(self, status) -> None:
        self.lost += status.total_count_change
        self.health.count("messages lost (rmw)", status.total_count_change)

    def _writer_for(self, topic: str):
        pending = self._pending
        last_of_sample = topic == self._flush_topic
        per_sample = topic in self._sample_topics

        def cb(data: bytes) -> None:
            if per_sample:
                self.track(topic, stamp_of(data))
            pending.append((topic, data))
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
                for topic, data in self._pending:
                    self.writer.write(topic, data, stamp_of(data))
            except OSError as e:
                self.write_error = f"{e.strerror or e} at t={stamp_of(self._pending[-1][1]) * 1e-9:.2f} s"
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
