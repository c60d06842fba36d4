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
"""What the recorder does with each message, without ROS: hold it, write it when its
sample is complete, count the samples missing between stamps, and keep a failed write
counted instead of fatal (docs/architecture.md, "Bags").

Messages are held as they come and written when the sample's last message arrives
(ground_truth/cmd_wrench), or once FLUSH_AT are held (a source without a plant, such as a
vehicle's odometry alone). On one executor this takes the bag's disk work, and the
occasional chunk close, out of the odom -> cmd_wrench window: the plant publishes that
message after it took the command. Measured, realtime: the chunk closes were the
latency's p99 tail (0.25 ms in the window instead of 0.02). A crash loses at most the
messages held since.
"""
from __future__ import annotations

import struct

from rmfc_ros.bag.mcap_io import BagWriter

FLUSH_AT = 32


def stamp_of(data: bytes, offset: int = 4) -> int:
    """Stamp [ns] of a CDR-serialized stamped message (little-endian encapsulation): at
    byte 4 for a message that starts with its header (or a Clock), at 8 for an array of
    stamped messages (TFMessage, MarkerArray: its length, then its first element's header)."""
    sec, nsec = struct.unpack_from("<iI", data, offset)
    return sec * 1_000_000_000 + nsec


class Recording:
    """writer: the bag; Ts_ns: the sample period [ns]; sample_topics: the topics with a
    message every sample (their stamp gaps are counted); last_topic: the sample's last
    message; count(reason, n) and error(text): where refusals and a write error go."""

    def __init__(self, writer: BagWriter, Ts_ns: int, sample_topics, last_topic: str, count, error):
        self.writer, self.Ts_ns, self.last_topic = writer, Ts_ns, last_topic
        self.sample_topics = set(sample_topics)
        self._count, self._error = count, error
        self.write_error = None
        self.gaps = {}                      # topic -> samples missing between stamps
        self._last = {}                     # topic -> newest stamp
        self._jumps = {}                    # topic -> (stamp before its last gap, the gap) until the next stamp
        self._pending = []

    def add(self, topic: str, data: bytes, offset: int = 4) -> int | None:
        """Take one message (raw CDR; its stamp at byte `offset`); the stamp [ns] of the
        sample it completed, if it was the sample's last message."""
        if topic in self.sample_topics:
            self.track(topic, stamp_of(data))
        self._pending.append((topic, data, stamp_of(data, offset)))
        last = topic == self.last_topic
        if last or len(self._pending) >= FLUSH_AT:
            self.flush()
        return stamp_of(data) if last else None

    def track(self, topic: str, ns: int) -> None:
        """Count samples missing between consecutive stamps of a per-sample topic. A stamp
        ahead of the timeline that the next stamp does not follow (it goes on from before
        the jump) was one stray message, not lost samples: its gap is taken back and it
        counts once, as off the timeline (a foreign /clock at +1000 s is 1, not 100,000)."""
        last = self._last.get(topic)
        jump = self._jumps.pop(topic, None)
        if jump is not None and ns <= jump[0] + self.Ts_ns:
            before, missing = jump
            self.gaps[topic] -= missing
            self._count(f"samples missing on {topic}", -missing)
            self._count(f"stamps off the timeline on {topic}", 1)
            last = self._last[topic] = before
        if last is not None and ns > last + self.Ts_ns:
            missing = (ns - last) // self.Ts_ns - 1
            self.gaps[topic] = self.gaps.get(topic, 0) + missing
            self._count(f"samples missing on {topic}", missing)
            self._jumps[topic] = (last, missing)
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
                self._error(self.write_error)
        if self.write_error is not None:
            self._count("messages not recorded (write error)", len(self._pending))
        self._pending.clear()

    def count(self, topic: str) -> int:
        """Messages of `topic` written so far."""
        return self.writer.counts.get(topic, 0)
