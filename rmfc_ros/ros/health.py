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
"""Node health on `diagnostics` (diagnostic_msgs/DiagnosticArray, ROS's convention):
counters of what a node refused, whether its links are matched, and the run's outcome.

Every rmfc node keeps one Health. Its status (name = the node's full name) goes out when
it changes, at most every `min_interval` wall seconds, and is kept for late joiners
(HEALTH_QOS, transient local). The plant starts the flight only once every node
publishing diagnostics says its links are matched, and the recorder writes every status
into the bag, so `rmfc score` reads what each node refused and how the run ended.

Links are matched when every endpoint the ROS graph shows on the node's topics is
matched with the node's own subscription or publisher, and each topic in `required`
has at least that many matched publishers.
"""
from __future__ import annotations

import os
import socket
import time
from collections import Counter

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType

from rmfc_ros.ros import messages as M
from rmfc_ros.ros.decode import UNNAMED, no_answer_value, statuses
from rmfc_ros.ros.qos import HEALTH_QOS, LATCHED_MANY_QOS

IGNORED_TOPICS = ("/rosout", "/parameter_events")
READY = "links matched"


def full_name(node) -> str:
    return f"{node.get_namespace().rstrip('/')}/{node.get_name()}"


def endpoint_name(info) -> str:
    """The full name of the node behind a TopicEndpointInfo. The graph learns an
    endpoint's node name after the endpoint itself, so a new node may be unnamed for a
    moment: it still counts everywhere (a second plant too)."""
    if info.node_name == "_NODE_NAME_UNKNOWN_":
        return UNNAMED
    return f"{info.node_namespace.rstrip('/')}/{info.node_name}"


class Health:
    """counts: Counter of refusals and events by reason; set(key, value) for facts (the
    outcome, the failsafe time); ready: links matched, as of the last tick."""

    def __init__(self, node, required: dict | None = None, min_interval: float = 0.5, stamp=None):
        """stamp: () -> ns for the header (default: the node's clock, sim time with
        use_sim_time), so the bag files each status at the sample it speaks of."""
        self.node = node
        self.stamp = stamp or (lambda: node.get_clock().now().nanoseconds)
        self.required = dict(required or {})
        self.counts = Counter()
        # where the node runs: a lockstep plant tells a stopped peer (waited for) from one
        # whose process exited (the run fails) by these, at once (sim_node/peers.py)
        self.facts = {"pid": os.getpid(), "host": socket.gethostname()}
        self.ready = False
        self.hold = None      # a reason the node is not ready whatever its links (lifecycle.py)
        self.level = DiagnosticStatus.OK
        self.message = "waiting for links"
        self.min_interval = min_interval
        self.heartbeat = 1.0
        self.sources = {}     # topic -> SingleSource whose twin must be matched too (watch)
        self._sent = None
        self._sent_at = -1e9
        self.topic = node.resolve_topic_name("diagnostics")
        self.pub = node.create_publisher(DiagnosticArray, "diagnostics", HEALTH_QOS)
        self._msg = DiagnosticArray()
        # wall clock: before the flight sim time stands still, and readiness must go out then
        self._wall = Clock(clock_type=ClockType.STEADY_TIME)   # the timer does not keep it alive
        self.timer = node.create_timer(0.1, self.tick, clock=self._wall)

    def watch(self, *sources) -> None:
        """Judge these SingleSources' topics by both of their subscriptions."""
        for src in sources:
            self.sources[src.doorbell.topic_name] = src

    def count(self, reason: str, n: int = 1) -> None:
        """Add n (negative: take back what was counted) to a reason's count."""
        self.counts[reason] += n
        if not self.counts[reason]:
            del self.counts[reason]

    def refuse(self, what: str, reason: str) -> bool:
        """Count a refused `what` (a topic) by reason; log the 1st, 1000th, ... of each.
        Returns False, what a SingleSource callback returns for a message not taken."""
        key = f"{what}: {reason}"
        self.counts[key] += 1
        n = self.counts[key]
        if n == 1 or n % 1000 == 0:
            self.node.get_logger().warn(f"rejected {what} ({reason}), {n} so far")
        return False

    def set(self, key: str, value) -> None:
        self.facts[key] = value

    def no_answer(self, ns: int, why: str, law: bool = True) -> None:
        """This node will send nothing for sample ns [ns] (its own output failed a gate,
        why): said at once, so that a lockstep plant ends the flight (the law's failure if
        `law`, else the stack's) instead of waiting for the answer (sim_node/peers.py)."""
        self.facts["no_answer"] = no_answer_value(ns, why, law)
        self.publish(force=True)

    def _loop_endpoints(self):
        """(kind, topic, endpoints, their fewest matched peers) of each of the node's
        subscriptions ("sub") and publishers ("pub"); a SingleSource is its two."""
        node = self.node
        for sub in node.subscriptions:
            t = sub.topic_name
            if not (t.startswith(IGNORED_TOPICS) or t == self.topic):
                src = self.sources.get(t)
                if src is not None and src.doorbell is sub:
                    yield "sub", t, 2, src.publisher_count()
                else:    # any other subscription, the time source's /clock among them
                    yield "sub", t, 1, sub.get_publisher_count()
        for pub in node.publishers:
            t = pub.topic_name
            if not (t.startswith(IGNORED_TOPICS) or t == self.topic):
                yield "pub", t, 1, pub.get_subscription_count()

    def endpoints(self) -> dict:
        """{"sub /topic" or "pub /topic": (endpoints, fewest matched)}: what the plant adds
        up over every node before the flight (topology_waiting)."""
        out = {}
        for kind, t, n, matched in self._loop_endpoints():
            key = f"{kind} {t}"
            had = out.get(key, (0, matched))
            out[key] = (had[0] + n, min(had[1], matched))
        return out

    def waiting_for(self) -> list[str]:
        """Topics whose graph endpoints are not all matched (or fewer than required)."""
        node, out = self.node, []
        for kind, t, _, matched in self._loop_endpoints():
            if kind == "sub":
                need = max(node.count_publishers(t), self.required.get(t, 0))
            else:
                need = node.count_subscribers(t)
            if matched < need:
                out.append(t)
        return out

    def tick(self) -> None:
        """Recompute the link state (0.05 ms) and publish. Never sticky: a node that said
        "matched" before the graph showed it a new peer (the plant's twin subscription,
        say) takes it back until that peer is matched too, so the plant's start_settle
        sees it."""
        if not self.node.context.ok():   # shutting down (SIGINT): nothing to report to
            return
        if self.level != DiagnosticStatus.ERROR:
            waiting = self.waiting_for()
            self.ready = not waiting and self.hold is None
            links = READY if not waiting else "waiting for links: " + ", ".join(sorted(set(waiting)))
            self.message = self.hold or links
        self.publish()

    def status(self) -> tuple:
        links = {k: f"{n} {m}" for k, (n, m) in self.endpoints().items()}
        return (self.level, self.message, tuple(sorted(self.counts.items())),
                tuple(sorted((k, str(v)) for k, v in {**self.facts, **links}.items())))

    def publish(self, force: bool = False) -> None:
        """Send the status if it changed (and min_interval passed), every `heartbeat` s
        anyway, or if `force`. The heartbeat also covers a subscriber that matched after
        the last change: the EventsExecutor is not woken for a transient-local sample
        delivered at matching (measured: the plant never heard a status sent before)."""
        st = self.status()
        now = time.monotonic()
        # a change of the link state goes out at once: the plant's start_settle must see a
        # node take back "matched" when its graph shows it a new peer (a twin subscription)
        flipped = self._sent is not None and st[1] != self._sent[1]
        due = (flipped or now - self._sent_at >= self.heartbeat
               or (st != self._sent and now - self._sent_at >= self.min_interval))
        if not (force or due):
            return
        self._sent, self._sent_at = st, now
        m = self._msg
        M.set_stamp(m.header.stamp, self.stamp())
        values = [KeyValue(key=k, value=str(v)) for k, v in st[2]] + [KeyValue(key=k, value=v) for k, v in st[3]]
        m.status = [DiagnosticStatus(level=st[0], name=full_name(self.node), message=st[1], values=values)]
        self.pub.publish(m)


def topology_waiting(reports: dict, outside: dict | None = None) -> str | None:
    """Why the reported topology is not matched yet, or None. reports: {node name:
    endpoints() of that node}; outside: {node name: {"pub /topic" or "sub /topic":
    endpoints}} of the nodes on those topics that report nothing (a controller of the
    user's own: docs/controller-contract.md), counted as peers but not checked. Each
    endpoint must be matched with every endpoint of the other kind that any node has on
    its topic: each node alone only knows the peers its graph shows, and two nodes that
    have not discovered each other both say matched (measured: a recorder's disturbance
    subscription matched at t = 2.1 s, 211 samples late; a recorder that had not matched
    an outside controller recorded none of a 5 s lockstep flight's commands)."""
    total = {}
    for eps in [*reports.values(), *({k: (n, 0) for k, n in o.items()} for o in (outside or {}).values())]:
        for key, (n, _) in eps.items():
            total[key] = total.get(key, 0) + n
    for name, eps in reports.items():
        for key, (_, matched) in eps.items():
            kind, topic = key.split(" ", 1)
            need = total.get(f"{'pub' if kind == 'sub' else 'sub'} {topic}", 0)
            if matched < need:
                return f"{name}: {key} matched with {matched} of {need}"
    return None


def reported_endpoints(values: dict) -> dict:
    """The endpoints() a node's status carries, from its key-values."""
    out = {}
    for k, v in values.items():
        if k.startswith(("sub /", "pub /")):
            n, m = v.split()
            out[k] = (int(n), int(m))
    return out


def stop_with_plant(node, wanted: bool) -> None:
    """With `wanted` (the node's stop_with_plant): node.done once its namespace's
    plant_node has put the run's outcome on diagnostics, so run_node ends the node as the
    plant ends itself, and a launch has no node left to signal."""
    if not wanted:
        return
    plant = f"{node.get_namespace().rstrip('/')}/plant_node"

    def on_status(msg: DiagnosticArray) -> None:
        if "outcome" in statuses(msg).get(plant, (None, None, {}))[2]:
            node.done = True
    # every node of the vehicle reports on diagnostics: a reader of depth 1 (HEALTH_QOS)
    # keeps only the newest status, and on a busy machine another node's overwrote the
    # plant's outcome before it was taken
    node.create_subscription(DiagnosticArray, "diagnostics", on_status, LATCHED_MANY_QOS)
