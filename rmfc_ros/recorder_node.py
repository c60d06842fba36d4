"""recorder_node: every topic of a run, raw CDR bytes, into a rosbag2 MCAP directory.

Log time of each message = its own stamp (header.stamp, or the Clock value), read from
the CDR bytes without deserializing (both start right after the 4-byte encapsulation
header), so a bag's time axis is sim time. SIGINT/SIGTERM close a valid bag.
"""
from __future__ import annotations

import struct

from rclpy.node import Node

from rmfc_ros.bag import BagWriter, message_class, qos_yaml
from rmfc_ros.node_common import LOOP_QOS, TOPICS, declare, run_node
from rmfc_ros.validation import ConfigError


def stamp_of(data: bytes) -> int:
    """Stamp [ns] of a CDR-serialized stamped message (little-endian encapsulation)."""
    sec, nsec = struct.unpack_from("<iI", data, 4)
    return sec * 1_000_000_000 + nsec


# Messages are held as they come and written when the sample's cmd_wrench (the loop's
# last message) arrives, or once this many are held (a source without cmd_wrench, such
# as a vehicle's odometry alone). On one executor this takes the bag's disk work, and
# the occasional chunk close, out of the odom -> cmd_wrench window: the recorder's
# cmd_wrench callback runs after the plant's (rmfc_ros.stack creates the plant first).
# Measured, realtime: the chunk closes were the latency's p99 tail (0.25 ms in the
# window instead of 0.02). A crash loses at most the messages held since the last cmd_wrench.
FLUSH_AT = 32


class RecorderNode(Node):
    def __init__(self, **kw):
        super().__init__("recorder_node", **kw)
        bag = declare(self, "bag", "", "output rosbag2 directory (must not exist or be empty)")
        if not bag:
            raise ValueError("parameter bag: give the output directory, -p bag:=DIR")
        ns = self.get_namespace().rstrip("/")
        names = {t: (t if t.startswith("/") else f"{ns}/{t}") for t in TOPICS}
        qos = qos_yaml(reliable=True, depth=LOOP_QOS.depth)
        try:
            self.writer = BagWriter(bag, {names[t]: (TOPICS[t], qos) for t in TOPICS})
        except ConfigError as e:
            raise ValueError(str(e)) from None
        self._cmd_topic = names["cmd_wrench"]
        self._pending = []
        for t, tname in TOPICS.items():
            self.create_subscription(message_class(tname), t, self._writer_for(names[t]), LOOP_QOS, raw=True)

    def _writer_for(self, topic: str):
        pending = self._pending
        last_of_sample = topic == self._cmd_topic

        def cb(data: bytes) -> None:
            pending.append((topic, data))
            if last_of_sample or len(pending) >= FLUSH_AT:
                self.flush()
        return cb

    def flush(self) -> None:
        """Write what is held, in arrival order."""
        w = self.writer
        for topic, data in self._pending:
            w.write(topic, data, stamp_of(data))
        self._pending.clear()

    def count(self, topic: str) -> int:
        """Messages of `topic` written so far."""
        return self.writer.counts.get(topic, 0)

    def close(self) -> None:
        self.flush()
        self.writer.close()


def main(args=None):
    return run_node(RecorderNode, args)
