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
"""rmfc replay: republish a bag's messages on their topics, in stamp order, with the
bag's sim-time /clock -- paced at a rate factor of sim time, or (rate 0) as fast as the
subscribers acknowledge them (reliable QoS, wait_for_all_acked). A fleet's bags (one per
vehicle, bag.mcap_io.bags_under) replay as one flight: each vehicle's topics, and once the
topics every bag recorded alike (/clock, /tf, /tf_static)."""
from __future__ import annotations

import time
from itertools import groupby
from pathlib import Path

from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock

from rmfc_ros.bag.mcap_io import bag_messages, message_class
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.qos import LATCHED_MANY_QOS, LATCHED_TOPICS, LOOP_QOS


def raw_messages(paths, topics=None) -> list[tuple[int, str, str, bytes]]:
    """[(log_time_ns, topic, type, cdr_bytes)] of a bag or of a fleet's bags (a list), in
    log-time order; a topic that several bags hold (the fleet's one /clock, the shared
    /tf) is taken from the first that has it."""
    out, taken = [], set()
    for path in ([paths] if isinstance(paths, (str, Path)) else paths):
        got = [m for m in bag_messages(path, topics) if m[1] not in taken]
        taken |= {m[1] for m in got}
        out += got
    out.sort(key=lambda m: m[0])       # stable: a bag's order within a stamp is kept
    if topics:
        missing = set(topics) - {t for _, t, _, _ in out}
        if missing:
            raise ConfigError(f"{paths} has no messages on {sorted(missing)}")
    return out


class Replayer:
    """Publishers for the topics of a bag (or a fleet's bags) on `node`; play() sends the
    messages."""

    def __init__(self, node, bags, topics=None):
        self.node = node
        self.messages = raw_messages(bags, topics)
        self.pubs = {}
        for _, topic, tname, _ in self.messages:
            if topic not in self.pubs:
                # a latched topic (reference_path) goes out as it was recorded: transient local
                latched = any(topic == t or topic.endswith("/" + t) for t in LATCHED_TOPICS)
                self.pubs[topic] = node.create_publisher(message_class(tname), topic,
                                                         LATCHED_MANY_QOS if latched else LOOP_QOS)
        # a replay without the bag's /clock still drives sim-time subscribers
        self.own_clock = "/clock" not in self.pubs
        if self.own_clock:
            self.pubs["/clock"] = node.create_publisher(Clock, "/clock", LOOP_QOS)

    def matched(self) -> bool:
        """Every publisher has a subscriber and is matched with each one the ROS graph
        shows: a volatile subscriber matched later loses what came before. The replay's own
        /clock waits only for the subscribers there are (no node may run on sim time)."""
        for topic, p in self.pubs.items():
            wanted = self.node.count_subscribers(topic)
            if not (topic == "/clock" and self.own_clock):
                wanted = max(1, wanted)
            if p.get_subscription_count() < wanted:
                return False
        return True

    def play(self, rate: float = 1.0, after_each=None, ack_timeout: float = 5.0) -> int:
        """Publish every stamp's messages; after_each(stamp_ns) runs after each stamp (a
        caller spinning its own executor). Returns the number of messages sent."""
        if rate < 0:
            raise ConfigError(f"rate must be >= 0, got {rate}")
        sent, t_bag0, t_wall0 = 0, None, time.monotonic()
        for ns, group in groupby(self.messages, key=lambda m: m[0]):
            if t_bag0 is None:
                t_bag0 = ns
            if rate > 0:
                delay = t_wall0 + (ns - t_bag0) * 1e-9 / rate - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            if self.own_clock:
                self.pubs["/clock"].publish(M.clock_msg(ns))
            for _, topic, _, data in group:
                self.pubs[topic].publish(bytes(data))
                sent += 1
            if rate == 0 and after_each is None:
                for p in self.pubs.values():
                    p.wait_for_all_acked(Duration(seconds=ack_timeout))
            if after_each:
                after_each(ns)
        return sent
