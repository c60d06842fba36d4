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
header), so a bag's time axis is sim time. SIGINT/SIGTERM close a valid bag. The holding,
writing and gap counting are rmfc_ros.bag.record's (no ROS); this node wires it to the
subscriptions, the flow control and the end of the flight.

Nothing is lost silently:
- lockstep: after writing sample k (its ground_truth/cmd_wrench, the plant's last
  message of a sample) the recorder publishes k on recorder/progress every
  PROGRESS_EVERY samples, and the plant never runs more than RECORD_WINDOW samples ahead
  of it (sim_node/stepping.py), so a stopped recorder pauses the flight;
- realtime: rclpy's message-lost events and gaps in each per-sample topic's stamps are
  counted, published in diagnostics and written into metadata.yaml's custom_data;
- a write that fails (disk full, read-only) is logged once, the flight goes on
  unrecorded, and what was written stays readable (complete chunks, bag/mcap_io.py).
"""
from __future__ import annotations

import json
import time

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.clock import Clock as WallClock
from rclpy.clock import ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock

from rmfc_ros.bag.mcap_io import BagWriter, message_class, qos_yaml
from rmfc_ros.bag.record import Recording
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.decode import statuses
from rmfc_ros.ros.health import Health, endpoint_name
from rmfc_ros.ros.lifetime import run_node
from rmfc_ros.ros.params import REALTIME_PARAMS, Param, declare_params, live_parameters
from rmfc_ros.ros.qos import (
    LATCHED_MANY_QOS,
    LATCHED_TOPICS,
    LOOP_QOS,
    PROGRESS_TOPIC,
    TOPICS,
    overridable,
    view_topics,
)
from rmfc_ros.ros.source_lock import Attributed

ARRAY_TYPES = ("tf2_msgs/msg/TFMessage", "visualization_msgs/msg/MarkerArray")


PROGRESS_EVERY = 10
END_GRACE = 1.0   # [s] stop_with_plant: wall time after the plant's outcome to take its last messages
LINGER_MIN = 0.5  # [s] after a signal, how long the recorder waits for the plant's outcome whatever the graph says
SAMPLE_TOPICS = ("/clock", "odom", "ground_truth/odom", "reference", "disturbance", "cmd_wrench",
                 "ground_truth/disturbance", "ground_truth/cmd_wrench")

PARAMS = (Param("bag", "", "output rosbag2 directory (must not exist or be empty)"),
          Param("period", 0.01, "sample period [s], to find gaps in stamps", (0.001, 0.1)),
          Param("stop_with_plant", False, "end (close the bag, exit) once the plant's outcome is in diagnostics "
                "and its samples are recorded"), *REALTIME_PARAMS)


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
        self.lost = 0                       # rmw message-lost events (realtime overflow)
        # topic -> [the most publishers matched at once, the node names seen publishing it,
        # how many are matched now], from the subscriptions' matched events: what `rmfc
        # score` judges sources by
        self.seen_publishers = {}
        self._unnamed = set()     # topics with a publisher the graph had not named yet
        self._flush_topic = names["ground_truth/cmd_wrench"]
        # stamped with the newest sample recorded: the bag's time axis is the flight's, and
        # the recorder (no use_sim_time) would otherwise stamp its status with wall time
        self.health = Health(self, stamp=lambda: self.writer.newest_ns())
        self.recording = Recording(self.writer, self.Ts_ns, [names[t] for t in SAMPLE_TOPICS], self._flush_topic,
                                   self.health.count, self.on_write_error)
        self.progress = self.create_publisher(Clock, PROGRESS_TOPIC, LOOP_QOS)
        self._progress_msg = Clock()
        self.done = False
        self._outcome_at = None        # wall time the plant's outcome was heard
        self._plant_samples = None
        self._plant = f"{ns}/plant_node"
        self._plant_key = self._plant.encode()
        wall = WallClock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.25, self.name_publishers, clock=wall)
        if self.stop_with_plant:
            self.create_subscription(DiagnosticArray, "diagnostics", self.on_diagnostics, LATCHED_MANY_QOS)
            self.create_timer(0.05, self.check_end, clock=wall)
        self.plant_outcome = False   # the plant's outcome is in the bag
        self._linger_from = None     # wall time [s] linger() was first asked
        self.status_owner, self.forged = {}, {}   # status name -> the GID its statuses come from; refused ones
        self.diagnostics = None
        for t, tname in topics.items():
            write = self._writer_for(names[t], tname in ARRAY_TYPES)
            if t == "diagnostics":     # each status only from the publisher that first sent its name
                # only the plant's statuses (the verdict) are attributed: with all of them the recorder
                # fell behind a flood on another topic and lost a message
                self.diagnostics = Attributed(self, DiagnosticArray, t, LATCHED_MANY_QOS, self._status_writer(write),
                                              patience=0.002, wanted=self._verdict_bearing,
                                              event_callbacks=self._events(names[t]))
                continue
            # /clock takes qos_overrides (qos.clock_subscription): best effort in realtime
            qos = (overridable(LOOP_QOS) if t == "/clock" else
                   {"qos_profile": LATCHED_MANY_QOS if t in LATCHED_TOPICS else LOOP_QOS})
            self.create_subscription(message_class(tname), t, write, raw=True,
                                     event_callbacks=self._events(names[t]), **qos)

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

    def _events(self, topic: str) -> SubscriptionEventCallbacks:
        """One subscription's rmw events: messages lost, counted under its topic's name, and
        publishers matched: how many at once at most, and their node names (the graph's, at
        each match: a publisher's endpoint is in it before its first message can come)."""
        def on_lost(status) -> None:
            if topic.endswith("/diagnostics"):
                # each node's writer keeps only its newest status (HEALTH_QOS): one it replaced
                # before the recorder took it is state superseded, not a sample lost; counted
                self.health.count(f"statuses superseded (rmw) on {topic}", status.total_count_change)
                return
            self.lost += status.total_count_change
            self.health.count(f"messages lost (rmw) on {topic}", status.total_count_change)
            self.get_logger().warn(f"rmw lost {status.total_count_change} message(s) on {topic}")

        def on_matched(status) -> None:
            seen = self.seen_publishers.setdefault(topic, [0, set(), 0])
            seen[0] = max(seen[0], status.current_count)
            seen[2] = status.current_count
            if status.current_count > 0:      # (a match made as the subscription was created comes
                self._unnamed.add(topic)      # with no change counted)
                self.name_publishers()
        return SubscriptionEventCallbacks(message_lost=on_lost, matched=on_matched)

    def name_publishers(self) -> None:
        """Add the graph's node names of the publishers of each topic that matched one not
        yet named (the graph learns an endpoint's node name after the endpoint); on the
        wall timer until every one is named, and at close. The counts are what score
        judges by; the names say who."""
        for topic in list(self._unnamed):
            names = [endpoint_name(i) for i in self.get_publishers_info_by_topic(topic)]
            known = [n for n in names if n.startswith("/")]
            self.seen_publishers[topic][1].update(known)
            if len(known) == len(names) >= self.seen_publishers[topic][2]:
                self._unnamed.discard(topic)

    def _writer_for(self, topic: str, array: bool = False):
        add, offset, progress, msg = self.recording.add, 8 if array else 4, self.progress, self._progress_msg
        Ts_ns = self.Ts_ns

        def cb(data: bytes) -> None:
            done = add(topic, data, offset)
            if done is not None and (done // Ts_ns) % PROGRESS_EVERY == 0:
                M.set_stamp(msg.clock, done)
                progress.publish(msg)
        return cb

    def _verdict_bearing(self, data: bytes) -> bool:
        """Might this diagnostics message (CDR) carry a status of this vehicle's plant?"""
        return self._plant_key in data

    def _status_writer(self, write):
        """The diagnostics writer: a plant's status goes into the bag only from the
        publisher that first sent a status of its name (its Health publisher: its GID, for
        the node's life). A node that takes a dead plant's name cannot put a verdict in the
        bag: its statuses are refused, counted (rmfc.forged_statuses) and warned once. The
        other nodes' statuses are written as they come."""
        def on_status(data: bytes, gid) -> None:
            if not self._verdict_bearing(data):
                write(data)
                return
            array = deserialize_message(data, DiagnosticArray).status
            names = [st.name for st in array]
            forged = [n for n in names if n in self.status_owner and self.status_owner[n] != gid]
            if forged:
                for n in forged:
                    self.forged[n] = self.forged.get(n, 0) + 1
                    if self.forged[n] == 1:
                        who = self.diagnostics.publisher_name(gid) if gid else "a publisher no one can name"
                        self.get_logger().warn(f"refused a status in the name of {n} from {who}: not the "
                                               "publisher its statuses came from")
                return
            if gid is not None:
                for n in names:
                    self.status_owner.setdefault(n, gid)
            write(data)
            self.plant_outcome |= any(st.name == self._plant and any(kv.key == "outcome" for kv in st.values)
                                      for st in array)
        return on_status

    def linger(self) -> bool:
        """After SIGINT or SIGTERM (run_node): keep taking messages until the plant's outcome
        is in the bag, while the plant is still in the graph (and LINGER_MIN s in any case:
        its last status may still be on its way as it leaves). A launch's Ctrl-C signals
        every node at once, and the recorder that closed first left a bag with no outcome."""
        if self.plant_outcome:
            return False
        now = time.monotonic()
        self._linger_from = self._linger_from or now
        if now - self._linger_from < LINGER_MIN:
            return True
        plant = self._plant.rsplit("/", 1)
        return (plant[1], plant[0] or "/") in {(n, ns.rstrip("/") or "/") for n, ns in
                                               self.get_node_names_and_namespaces()}

    def on_write_error(self, why: str) -> None:
        self.get_logger().error(f"bag write failed ({why}): the flight goes on unrecorded; what was written "
                                "stays readable")
        self.health.set("write_error", why)

    @property
    def failed(self) -> str | None:
        """Why the record is not the whole flight (run_node exits 1 with it), or None."""
        gaps = sum(self.gaps.values())
        if self.write_error or self.lost or gaps:
            return (f"the bag is not the whole flight: {self.lost} messages lost, {gaps} samples missing"
                    + (f", write error: {self.write_error}" if self.write_error else ""))
        return None

    @property
    def write_error(self) -> str | None:
        return self.recording.write_error

    @property
    def gaps(self) -> dict:
        return self.recording.gaps

    def flush(self) -> None:
        self.recording.flush()

    def count(self, topic: str) -> int:
        """Messages of `topic` written so far."""
        return self.recording.count(topic)

    def summary(self) -> dict:
        """Losses, for metadata.yaml's custom_data and the run summary."""
        return {"lost_messages": self.lost, "sample_gaps": dict(self.gaps), "write_error": self.write_error}

    def close(self) -> None:
        self.flush()
        if self.diagnostics is not None:
            self.diagnostics.destroy()
        self.name_publishers()
        s = self.summary()
        custom = {"rmfc.lost_messages": str(s["lost_messages"]),
                  "rmfc.sample_gaps": str(sum(s["sample_gaps"].values())),
                  "rmfc.write_error": s["write_error"] or "",
                  "rmfc.forged_statuses": json.dumps(dict(sorted(self.forged.items()))),
                  "rmfc.publishers": json.dumps({t: {"at_once": n, "nodes": sorted(names)}
                                                 for t, (n, names, _) in sorted(self.seen_publishers.items())})}
        try:
            self.writer.close(custom)
        except OSError as e:
            self.get_logger().error(f"bag close failed ({e.strerror or e}): the bag has no summary; "
                                    "readers take it up to its last complete chunk")


def main(args=None):
    return run_node(RecorderNode, args)
