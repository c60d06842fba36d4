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
"""`rmfc check -- COMMAND...`: the stack flown around a controller of the user's (the
command starts it), over a short battery of flights, and every breach of the node
contract (docs/controller-contract.md) that its bags show, each with the sample it
happened at, beside the built-in laws' scores on the same flights.

The battery is the registry tests' hover and 1 m step, and the paper's square (its first
15 s: x, then y, up 2 m), each lockstep and realtime. Every flight is recorded; the check
reads back the controller's own cmd_wrench (as sent, before any gate) against the odom
the plant sent, and the plant's and the recorder's accounts of the run.
"""
from __future__ import annotations

import math
import os
import resource
import shlex
import shutil
import signal
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from rmfc_ros.bag.mcap_io import read_bag
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.flight_args import EXTERNAL
from rmfc_ros.core.scenario import DEFAULT_SCENARIO
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.experiments.closed_loop import fly
from rmfc_ros.experiments.score import score_bag
from rmfc_ros.ros.decode import to_ns
from rmfc_ros.stack.nodes import node_priority

# name -> the trajectory (a square-kind file: core.trajectories.square) of each flight of the battery
BATTERY = {
    "hover": {"kind": "square", "Lr": 0.0, "duration": 3.0},
    "step": {"kind": "square", "T": 4.0, "Lr": 1.0, "t1": [0.5, 0.5, 0.5], "t3": [50.0, 50.0, 50.0],
             "duration": 5.0},
    "square": {"kind": "square", "duration": 15.0},
}
BUILT_IN = ("rmfc", "bs")                 # the laws whose scores stand beside the user's
EXTERNAL_PROCESS = "external_controller"  # its name among the flight's processes (and its log's)
CHECK_PRIORITY = 20                       # realtime flights' SCHED_FIFO priority (the plant's)
START_WAIT = 60.0                         # [s] for the user's node to come up, each flight
CMD, ODOM = "/cmd_wrench", "/odom"          # as the recorder names them (no namespace)


@dataclass
class Finding:
    """One kind of contract breach in one flight: what (one line), how many commands or
    samples it concerns, and the first sample (k, t [s]) it happened at."""

    what: str
    count: int = 1
    sample: int | None = None
    t: float | None = None

    def line(self) -> str:
        where = f" (first at sample {self.sample}, t={self.t:.3f} s)" if self.sample is not None else ""
        return f"{self.what}{f': {self.count} times' if self.count > 1 else ''}{where}"


@dataclass
class Checked:
    """One flight of the battery: its name, mode, bag, score (rmfc score's, or None) and findings."""

    name: str
    mode: str
    bag: Path
    score: dict | None = None
    findings: list = field(default_factory=list)
    built_in: dict = field(default_factory=dict)     # law -> ISE of its headless flight


def _first(findings: list, what: str, k: int, period_ns: int) -> None:
    """Count a breach `what` at sample k, keeping the first sample it happened at."""
    for f in findings:
        if f.what == what:
            f.count += 1
            return
    findings.append(Finding(what, 1, k, k * period_ns * 1e-9))


def _finite(m) -> bool:
    f, t = m.wrench.force, m.wrench.torque
    return all(math.isfinite(v) for v in (f.x, f.y, f.z, t.x, t.y, t.z))


def contract_findings(bag: Path, period_ns: int = 10_000_000, base_frame: str = "base_link") -> list[Finding]:
    """The breaches of the command contract in a bag: each cmd_wrench as the controller
    sent it against the odom the plant sent. A command must carry the stamp of an odom
    (the one it answers), be finite, be in base_link, and come once per sample; every odom
    sample must get its command."""
    data = read_bag(bag, truncated=[])
    odom = {to_ns(m.header.stamp) for _, m in data.get(ODOM, [])}
    cmds = [m for _, m in data.get(CMD, [])]
    out: list[Finding] = []
    if not odom:
        return [Finding("no odom in the bag: the flight never started")]
    seen = set()
    for m in cmds:
        ns = to_ns(m.header.stamp)
        k = int(round(ns / period_ns))
        if ns not in odom:
            before = max((s for s in odom if s <= ns), default=None)
            off = f"{(ns - before) * 1e-9:+.3f} s from the odom before it" if before is not None else \
                "before the first odom"
            _first(out, f"a command stamped with no odom's stamp ({off}; a command carries the stamp of the "
                   "odom it answers)", k, period_ns)
        if not _finite(m):
            _first(out, "a command with a NaN or infinite value (the plant refuses it)", k, period_ns)
        if m.header.frame_id != base_frame:
            _first(out, f"a command in frame {m.header.frame_id!r}, not {base_frame!r}", k, period_ns)
        if ns in seen:
            _first(out, "a second command for one sample (the plant takes the first)", k, period_ns)
        seen.add(ns)
    missing = sorted(odom - seen)
    if missing:
        k = int(round(missing[0] / period_ns))
        out.append(Finding(f"no command for an odom sample (of {len(odom)})", len(missing), k, k * period_ns * 1e-9))
    return out


def _run_findings(score: dict | None, run: dict) -> list[Finding]:
    """The breaches the plant and the recorder saw: a second publisher, commands refused
    by the plant's gates, and how the run ended (commands late beyond the realtime
    budget make the bag INCOMPLETE; a few within it are the wire's, not the node's)."""
    out = []
    if score is None:
        out.append(Finding(f"the flight did not finish: {run.get('failed')}: {run.get('error')}"))
        return out
    for node, counts in score["rejected"].items():
        for why, n in counts.items():
            if "cmd_wrench" in why and "saturated" not in why:
                out.append(Finding(f"{node} refused commands ({why})", n))
    for p in score["problems"]:
        out.append(Finding(f"the bag is INCOMPLETE: {p}"))
    return out


def battery_flight(name: str, mode: str, where: Path, vehicle: str = "", scenario: str = DEFAULT_SCENARIO,
                   controller: str = EXTERNAL) -> Flight:
    """The Flight of the battery's `name` in `mode`, its trajectory a file in `where`."""
    path = where / f"{name}.trajectory.yaml"
    path.write_text(yaml.safe_dump(BATTERY[name], sort_keys=False))
    return Flight(scenario=scenario, controller=controller, vehicle=vehicle, trajectory=str(path), mode=mode,
                  viz=False)


def start_command(command: list[str], log: Path, priority: int = 0) -> subprocess.Popen:
    """The user's controller, its output in `log`, in its own session (it never takes our
    terminal's Ctrl-C before the stack does); at SCHED_FIFO `priority` (0: normal) through
    chrt, which sets it before the command starts, so every thread the node makes has it
    (a preexec_fn is not safe beside this process's threads). Where the OS would refuse it
    (not root, RLIMIT_RTPRIO below it), the node flies at normal priority, as the stack's
    nodes do, saying so."""
    if priority and shutil.which("chrt"):
        if os.geteuid() == 0 or resource.getrlimit(resource.RLIMIT_RTPRIO)[0] >= priority:
            command = ["chrt", "-f", str(priority), *command]
        else:
            print(f"rmfc check: SCHED_FIFO {priority} is refused here: your node flies at normal priority",
                  file=sys.stderr)
    try:
        with open(log, "wb") as out:
            return subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT, env=dict(os.environ),
                                    start_new_session=True)
    except OSError as e:
        raise ConfigError(f"cannot start {shlex.join(command)}: {e.strerror}") from None


def flight_timeout(name: str) -> float:
    """[s] of wall time a battery flight may take, start-up included: a lockstep flight
    waits for a controller that never answers a sample, and this ends it."""
    return START_WAIT + 5.0 * BATTERY[name]["duration"]


def fly_checked(command: list[str], name: str, mode: str, out: Path, vehicle: str = "", priority: int = 0,
                timeout: float | None = None) -> Checked:
    """One flight of the battery around the user's controller, and what its bag shows.
    priority: realtime flights' SCHED_FIFO priority (the plant's; the user's node flies at
    a law's, just below); timeout: flight_timeout's by default."""
    from rmfc_ros.stack.processes import run_processes  # deferred: the analysis needs no ROS
    priority = priority if mode == "realtime" else 0
    flight = battery_flight(name, mode, out, vehicle).replace(realtime_priority=priority)
    bag = out / f"{name}-{mode}"
    logs = Path(f"{bag}.logs")          # beside the nodes' logs (run_processes)
    logs.mkdir(parents=True, exist_ok=True)
    procs = {EXTERNAL_PROCESS: start_command(command, logs / f"{EXTERNAL_PROCESS}.log",
                                             node_priority("controller_node", priority))}
    try:
        run = run_processes(flight, bag, wall_timeout=timeout or flight_timeout(name), procs=procs,
                            plant_params={"start_timeout": START_WAIT})
    finally:
        p = procs[EXTERNAL_PROCESS]
        if p.poll() is None:       # the stack ended it with SIGINT; a node that ignores it goes here
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    got = Checked(name, mode, bag)
    try:
        got.score = score_bag(bag) if bag.exists() else None
    except ConfigError as e:
        got.findings.append(Finding(f"the bag cannot be scored: {e}"))
    if bag.exists():
        got.findings += contract_findings(bag)
    got.findings += _run_findings(got.score, run)
    return got


def built_in_scores(names: list[str], out: Path, vehicle: str = "") -> dict:
    """{flight name: {law: ISE}} of the built-in laws flown headless on the battery's
    flights (lockstep through ROS flies the same samples: docs/architecture.md)."""
    return {n: {law: fly(battery_flight(n, "lockstep", out, vehicle, controller=law)).ise() for law in BUILT_IN}
            for n in names}
