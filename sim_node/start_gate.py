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
"""The plant's start gate: sample 0 goes out only once every link of the run is matched
(rmfc_ros.ros.health) and has stayed so for start_settle s, never before DISCOVERY_S
after the node was created (a second plant must have seen the first), never with two
cmd_wrench publishers, and never beside another plant (one plant per namespace and one
clock), and (foreign_publishers stop) never with two publishers on any loop topic. In
flight it keeps watching for a second plant (the later one yields)."""
from __future__ import annotations

import time

from rmfc_ros.ros.decode import statuses
from rmfc_ros.ros.health import READY, endpoint_name, full_name, reported_endpoints, topology_waiting
from rmfc_ros.ros.qos import PROGRESS_TOPIC
from rmfc_ros.ros.sim_clock import FIRST_TICK

# Wall seconds a plant listens to the graph before its flight may start (two plants on
# one domain: the second must see the first; localhost discovery takes ~0.1 s).
DISCOVERY_S = 1.0
# Wall seconds a plant that refused to fly beside another stays in the graph before it
# exits: the other must see it too and end its own flight (deny by default), and one that
# refused at once could leave before a loaded peer discovered it, which then flew on.
# Longer than a missed discovery announcement's wait for the next (3 s).
REFUSAL_LINGER = 3.5
# Wall seconds a topic's endpoint names are kept while its endpoint count stays the same.
GRAPH_REFRESH_S = 1.0


class GraphNames:
    """The full node names behind a topic's publishers or subscriptions, as the plant's
    graph shows them. A list costs ~50 us per topic and endpoint, a count ~6 us: asked
    at 10 Hz the lists took half the plant's CPU while it waited for its start. So a list
    is read again when its count changes or GRAPH_REFRESH_S passed (one node leaving as
    another joins keeps the count), and forget() makes the next reads fresh."""

    def __init__(self, node, clock=time.monotonic):
        self.node, self.clock, self._seen = node, clock, {}

    def names(self, kind: str, topic: str) -> list[str]:
        """kind "pub" or "sub": one name per endpoint, so a node with two counts twice."""
        node = self.node
        count = node.count_publishers(topic) if kind == "pub" else node.count_subscribers(topic)
        had, now = self._seen.get((kind, topic)), self.clock()
        if had is None or had[0] != count or now - had[1] > GRAPH_REFRESH_S:
            read = node.get_publishers_info_by_topic if kind == "pub" else node.get_subscriptions_info_by_topic
            infos = read(topic)
            had = self._seen[kind, topic] = (count, now, [endpoint_name(i) for i in infos])
        return list(had[2])

    def forget(self) -> None:
        self._seen.clear()


class StartGate:
    """node: the PlantNode (its graph, health, outputs' odom publisher and cmd_wrench source);
    cfg: its parameter values (wait_for_subscribers, wait_for_nodes, wait_for_recorder,
    start_settle, start_timeout); followers: a fleet leader's follower namespaces;
    follows: a fleet follower (publishes no /clock); fail(reason): end the run."""

    def __init__(self, node, cfg, followers: list[str], follows: bool, fail, clock=time.monotonic):
        self.node, self.cfg, self.followers, self.follows, self.fail = node, cfg, followers, follows, fail
        self.clock = clock
        ns = node.get_namespace().rstrip("/")
        self.wait_for_nodes = [n if n.startswith("/") else f"{ns}/{n}"
                               for n in map(str.strip, cfg.wait_for_nodes.split(",")) if n]
        self.created = clock()
        self.ready_at = None
        self.peers = {}                # node name -> (level, message, values) from diagnostics
        self.plants_started = set()    # wall time [s] each plant heard of started its flight
        self.started_at = None
        self.linger_until = 0.0        # clock() until which a refusing plant stays in the graph
        self.graph = GraphNames(node, clock)

    # ---- what the plant hears ---------------------------------------------------------------
    def on_status(self, msg) -> dict:
        """A DiagnosticArray: peers' readiness, and flight start times of plants."""
        got = statuses(msg)
        self.peers.update(got)
        for _, _, values in got.values():
            if "started_at" in values:
                self.plants_started.add(float(values["started_at"]))
        return got

    def publishers(self, topic: str) -> list[str]:
        """The full names of the nodes publishing `topic`, this one included."""
        return self.graph.names("pub", topic)

    def other_publishers(self, topic: str) -> list[str]:
        """Nodes publishing `topic`, less this node's own publisher: by count, not by name,
        since a second plant is usually called plant_node too."""
        names = self.publishers(topic)
        if full_name(self.node) in names:
            names.remove(full_name(self.node))
        return names

    def own_topics(self) -> tuple:
        """The topics only this plant may publish: odom, and /clock unless it follows one."""
        odom = self.node.out.odom_pub.topic_name
        return (odom,) if self.follows else ("/clock", odom)

    # ---- before the flight --------------------------------------------------------------------
    def waiting_for(self) -> str | None:
        """Why the flight cannot start yet, or None."""
        node, cfg = self.node, self.cfg
        subs = node.out.odom_pub.get_subscription_count()
        if subs < cfg.wait_for_subscribers:
            return f"{subs} of {cfg.wait_for_subscribers} odom subscribers"
        if cfg.wait_for_subscribers and node.cmd_source.publisher_count() < 1:
            return "a cmd_wrench publisher"
        own = node.health.waiting_for()
        if own:
            return "links " + ", ".join(own)
        if cfg.wait_for_recorder and node.count_publishers(PROGRESS_TOPIC) < 1:
            return "the recorder"
        # the nodes named, and any other the graph shows publishing diagnostics: a node
        # still starting may not be in this plant's graph yet, so the list is what counts
        names = list(dict.fromkeys(self.wait_for_nodes + self.other_publishers(node.health.topic)))
        for name in names:
            if self.peers.get(name, (None, ""))[1] != READY:
                return f"{name} ({self.peers.get(name, (None, 'no status yet'))[1]})"
        for f in self.followers:
            st = self.peers.get(f"{f}/plant_node")
            if st is None or "armed" not in st[2]:
                return f"the follower {f}/plant_node ({st[1] if st else 'no status yet'})"
        reports = {name: reported_endpoints(self.peers[name][2]) for name in names}
        reports[full_name(node)] = node.health.endpoints()
        return topology_waiting(reports, self.silent_endpoints(reports))

    def silent_endpoints(self, reports: dict) -> dict:
        """{node name: {"pub /topic" or "sub /topic": endpoints}} of the nodes this plant's
        graph shows on the reported topics that report no status: an outside controller,
        whose cmd_wrench the recorder must have matched before the flight, as it must
        every node's."""
        out = {}
        topics = {key.split(" ", 1)[1] for eps in reports.values() for key in eps}
        for topic in sorted(topics):
            for kind in ("pub", "sub"):
                for name in self.graph.names(kind, topic):
                    if name not in reports:
                        eps = out.setdefault(name, {})
                        eps[f"{kind} {topic}"] = eps.get(f"{kind} {topic}", 0) + 1
        return out

    def ready(self) -> bool:
        """One attempt to open the gate: True once the flight may start. Fails the run
        beside a second plant, with two command sources, or after start_timeout."""
        now = self.clock()
        if self.held(now):
            return False
        self.ready_at = self.ready_at or now
        if now - self.ready_at < self.cfg.start_settle or now - self.created < DISCOVERY_S:
            return False
        self.graph.forget()            # the start itself is decided on a fresh read of the graph
        if self.held(now):
            return False
        sources = self.node.get_publishers_info_by_topic(self.node.cmd_source.doorbell.topic_name)
        if len(sources) > 1:
            self.fail(f"{len(sources)} publishers on cmd_wrench ({', '.join(map(endpoint_name, sources))}): "
                      "exactly one controller may command the vehicle")
            return False
        if self.cfg.foreign_publishers == "stop":
            for topic in self.node.watched_topics():
                names = self.publishers(topic)
                if topic != self.node.health.topic and len(names) > 1:
                    self.fail(f"{len(names)} publishers on {topic} ({', '.join(names)}): one publisher per "
                              "loop topic (foreign_publishers)")
                    return False
        if sources:
            self.node.cmd_source.source = bytes(sources[0].endpoint_gid)
        self.started_at = time.time()
        return True

    def held(self, now: float) -> bool:
        """True while the flight may not start: refused (the run failed) or waiting_for."""
        if self.refuse_second_plant(started=False) or self.heard_another_clock():
            return True
        why = self.waiting_for()
        if why is not None:
            self.ready_at = None
            if now - self.created > self.cfg.start_timeout:
                self.fail(f"not started after {self.cfg.start_timeout} s: waiting for {why}")
            return True
        return False

    # ---- in flight ------------------------------------------------------------------------------
    def earlier_plant(self) -> bool:
        """Has a plant that started its flight before this one been heard of? Discovery
        has no bound (a missed announcement waits for the next, 3 s later), so two plants
        can both start; the one that started later yields, whichever sees it first."""
        return any(t < self.started_at for t in self.plants_started if t != self.started_at)

    def refuse_second_plant(self, started: bool) -> bool:
        """Before the flight: fail if /clock or odom has another publisher. In flight: fail
        if a plant that started earlier is heard of (earlier_plant)."""
        for topic in self.own_topics():
            others = self.other_publishers(topic)
            if others and (not started or self.earlier_plant()):
                self.linger_until = self.clock() + REFUSAL_LINGER
                self.fail(f"{topic} already has a publisher ({', '.join(others)}): one plant per "
                          "namespace and one clock")
                return True
        return False

    def heard_another_clock(self) -> bool:
        """Before the flight: fail if a peer already took a /clock tick. This plant's first
        tick is its flight's, so that tick was another plant's: a stack started while
        another flew took its clock, and the ticks from 0 of its own plant were then older
        than its last and refused, and the flight hung at its second sample."""
        if self.follows:
            return False
        for name, (_, _, values) in sorted(self.peers.items()):
            if FIRST_TICK in values:
                self.fail(f"{name} took a /clock tick at t={values[FIRST_TICK]} s before this plant's flight: "
                          "another plant's clock (one plant per namespace and one clock)")
                return True
        return False

    def watch(self) -> bool:
        """In flight: yield to an earlier plant (False: the run ended). Other publishers are
        the plant's to judge (PlantNode.watch)."""
        return not self.refuse_second_plant(started=True)
