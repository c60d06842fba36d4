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
"""What a lockstep plant waits on, without rclpy: the nodes that published the flight's
loop topics when it started, and the processes behind them.

A peer that is merely slow (descheduled, SIGSTOPped, paging) is waited for; one that is
gone ends the run as an infrastructure failure, naming it. Gone means: its node left the
ROS graph (a clean exit: ~0.2 s), or its process no longer exists. The second is read
from /proc with the pid and host every rmfc node puts in its diagnostics status
(rmfc_ros.ros.health), because the graph keeps a SIGKILLed process's endpoints until its
DDS participant's lease expires (Fast DDS: 20 s), and a lease short enough to notice a
kill within a second would also expire for a stopped process that is only slow. A peer
on another host, or a node that reports no pid, is judged by the graph alone.
"""
from __future__ import annotations

import socket
import time
from pathlib import Path

from rmfc_ros.ros.decode import UNNAMED, no_answer_of

RUNNING, STOPPED, GONE = "running", "stopped", "gone"


def process_state(pid: int, proc: Path = Path("/proc")) -> str:
    """RUNNING, STOPPED (SIGSTOP, a debugger) or GONE (no such process, or a zombie that
    exited and was not yet reaped), from /proc/<pid>/stat's state field."""
    try:
        stat = (proc / str(pid) / "stat").read_text()
    except OSError:
        return GONE
    state = stat.rsplit(")", 1)[1].split()[0]      # the name in parentheses may hold spaces
    return GONE if state in "ZX" else STOPPED if state in "Tt" else RUNNING


class Peers:
    """The nodes a flight started with, by loop topic. statuses: {node name: (level,
    message, values)} as heard on diagnostics (kept up to date by the caller);
    nodes(): the node names in the ROS graph now; publishers(topic): the names of its
    publishers now."""

    def __init__(self, me: str, statuses: dict, nodes, publishers, host: str | None = None,
                 proc: Path = Path("/proc")):
        self.me, self.statuses, self.nodes, self.publishers = me, statuses, nodes, publishers
        self.host = host or socket.gethostname()
        self.proc = proc
        self.loop = {}                 # loop topic -> the publishers it had at the start
        self.sources = {}              # every watched topic -> the publishers it had at the start
        self.told = set()              # (topic, node) of the intruders new_intruders() returned

    def start(self, topics, watched=()) -> None:
        """Remember who publishes each loop topic, and each of `watched` (the ground truth,
        diagnostics), as the flight starts. A loop topic has one publisher: a second one
        already there (another stack on the domain and namespace, discovered between the
        start gate's look and this one) is an intruder from the first watch on. It was
        taken into the start, and a second `rmfc run` then waited forever for the first
        stack's controller to answer its sample 0."""
        self.loop = {t: sorted(self.publishers(t))[:1] for t in topics}
        self.sources = {**self.loop, **{t: sorted(self.publishers(t)) for t in watched if t not in self.loop}}

    def state(self, name: str) -> str | None:
        """The process state of node `name` if it runs on this host and said its pid, else None."""
        values = self.statuses.get(name, (None, None, {}))[2]
        if values.get("host") != self.host or not str(values.get("pid", "")).isdigit():
            return None
        return process_state(int(values["pid"]), self.proc)

    def names(self) -> list[str]:
        """Every peer by its full name, this node and any the graph had not named yet left out."""
        return sorted({n for names in self.loop.values() for n in names if n.startswith("/") and n != self.me})

    def gone(self) -> str | None:
        """Why a peer the flight started with is gone, or None."""
        in_graph = set(self.nodes())
        for name in self.names():
            if self.state(name) == GONE:
                pid = self.statuses[name][2]["pid"]
                return f"{name} is gone: its process {pid} exited"
            if name not in in_graph:
                return f"{name} is gone: it left the ROS graph"
        return None

    def no_answer(self, ns: int) -> tuple[str, bool] | None:
        """(why, the law's?) if a peer said it will send nothing for sample ns [ns]
        (rmfc_ros.ros.health.Health.no_answer), else None."""
        for name in self.names():
            said = no_answer_of(self.statuses.get(name, (None, None, {}))[2])
            if said is not None and said[0] == ns:
                return f"{name} sends nothing for it: {said[2]}", said[1]
        return None

    def intruders(self) -> list[tuple[str, str]]:
        """(topic, node) of every publisher on a watched topic that was not there at the
        start, by count (a second plant is usually called plant_node too)."""
        found = []
        for topic, names in self.sources.items():
            extra = list(self.publishers(topic))
            for n in names:
                if n in extra:
                    extra.remove(n)
            found += [(topic, n) for n in extra]
        return found

    def name_of(self, topic: str, wait: float) -> str:
        """The name of a new publisher on `topic`, UNNAMED if the graph has none after
        `wait` s (wall): the graph learns a node's name a moment after its endpoints.
        Lockstep, where nothing moves meanwhile, waits so that the run's end names whom it
        ends for; realtime flies its failsafe at once and names the node when the graph can
        (FlightSupervisor.amend_reason)."""
        end = time.monotonic() + wait
        while True:
            named = [n for t, n in self.intruders() if t == topic and n != UNNAMED]
            if named or time.monotonic() >= end:
                return named[0] if named else UNNAMED
            time.sleep(0.01)

    def first_intruder(self, wait: float) -> tuple[str, str] | None:
        """(topic, node) of the first intruder, named after up to `wait` s (name_of), or
        None: what foreign_publishers stop ends the run for."""
        found = self.intruders()
        return (found[0][0], self.name_of(found[0][0], wait)) if found else None

    def new_intruders(self) -> list[tuple[str, str]]:
        """The intruders not returned before, each (topic, node) once: what foreign_publishers
        warn logs."""
        new = [i for i in dict.fromkeys(self.intruders()) if i not in self.told]
        self.told.update(new)
        return new

    def intruder(self) -> str | None:
        """The intruders as one line, or None: while the loop waits, the message it waits
        for may have been crowded out of a queue by one."""
        found = self.intruders()
        if not found:
            return None
        topic = found[0][0]
        return f"{', '.join(n for t, n in found if t == topic)} also publishes {topic}"

    def stopped(self) -> list[str]:
        """Which peers' processes are stopped by a signal: what a long wait is usually about."""
        return [n for n in self.names() if self.state(n) == STOPPED]
