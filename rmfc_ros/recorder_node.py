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
        for t, tname in TOPICS.items():
            self.create_subscription(message_class(tname), t, self._writer_for(names[t]), LOOP_QOS, raw=True)

    def _writer_for(self, topic: str):
        w = self.writer

        def cb(data: bytes) -> None:
            w.write(topic, data, stamp_of(data))
        return cb

    def count(self, topic: str) -> int:
        return self.writer.counts.get(topic, 0)

    def close(self) -> None:
        self.writer.close()


def main(args=None):
    return run_node(RecorderNode, args)
