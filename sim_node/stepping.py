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
"""How a flight steps, without rclpy: the sample loop, what may hold a sample back, and a
stepper per time mode (docs/architecture.md, "Time").

PlantLoop: publish sample k (out.sample), take its command, record it (out.applied),
  integrate to k+1, let the supervisor judge, publish k+1, unless a hold keeps it back.
  Its odometry first passes the nodes' own odometry gate (rmfc_ros.core.safety.OdomGate,
  the plant's limits): a vehicle no node would take the odometry of has diverged (a
  vehicle failure at that sample), rather than a loop that waits for an answer that
  cannot come.
Holds (lockstep): the recorder window (sample k goes out once the recorder holds
  k - RECORD_WINDOW), the fleet (a leader's sample k+1 waits until every follower applied
  k), the leader's clock (a follower's sample k waits for tick k). Each names what it
  waits for and says when that is gone.
LockstepStepper: a command counts only for the sample it is stamped for, and the wall
  clock decides nothing: a late command or a held sample is waited for as long as its
  peers are there (a warning every step_timeout s names what it waits for and which peer
  processes are stopped); a peer gone (sim_node/peers.py), or a new publisher on a loop
  topic during a wait, ends the run as an infrastructure failure within WAIT_CHECK s or
  so, naming it. A command the plant refuses (non-finite, out of limits) for the current
  sample, or a law's node saying it will send nothing for it (its own output failed a
  gate: Health.no_answer), is the law's failure: the failsafe engages then.
RealtimeStepper: a 100 Hz wall timer steps with the newest valid command (ZOH), valid
  for command_timeout sim seconds after its stamp; sample 0 waits for the first command
  (step_timeout at most). A period is late if its tick came over 1.5x nominal after the
  last (an overrun) or its sample's command had not come by then (the one before it was
  held). Over REALTIME_BUDGET of them (the last second's, or the flight's so far) the
  plant says so, at most once a second, with the command source's latency; a flight over
  it at its end did not fly at its rate: it ends as the machine's failure
  (infrastructure), saying so.
Incidents (a second publisher on a loop topic, found by the plant node): lockstep ends the
  run, realtime flies the failsafe; both are infrastructure failures.
"""
from __future__ import annotations

import time

from rmfc_ros.core.odometry import generalized_from_odom
from rmfc_ros.core.safety import OdomGate
from rmfc_ros.core.timebase import REALTIME_BUDGET, step_ns
from sim_node.supervisor import FLEW, FLYING, INFRASTRUCTURE, VEHICLE, FlightSupervisor, Outcome

# Samples the plant may run ahead of the recorder (lockstep): below LOOP_QOS's depth of
# 100, so a reliable writer never overwrites a sample the recorder has not taken.
RECORD_WINDOW = 50
# [s wall] a lockstep wait this long looks at its peers (graph and /proc queries, made
# only while waiting so that a flowing loop never pays for them)
WAIT_CHECK = 0.25


class PlantLoop:
    """The sample loop of one flight. sim: rmfc_ros.plant.simulator.Simulator; n_steps: the
    flight's last sample index; out: the node's side, with sample(ns) (publish /clock and
    odom of the current sample), applied(cmd, ns) (record the command applied to it),
    release() (send what was held back) and ended(outcome)."""

    def __init__(self, sim, n_steps: int, sup: FlightSupervisor, out, holds=(), clock=time.monotonic):
        self.sim, self.n_steps, self.sup, self.out = sim, n_steps, sup, out
        self.gate = OdomGate(step_ns(1, sim.Ts), sup.limits)
        self.holds = list(holds)
        self.clock = clock
        self.publish_times = []       # wall time [s, monotonic] of each sample's odom
        self.blocked = False          # the next sample waits for a hold
        self.blocked_at = None        # wall time [s] it began waiting
        # how a flight that reached its last sample ended: a stepper may judge it otherwise
        # (realtime: whether it held its rate)
        self.last_sample = lambda: Outcome(FLEW)

    def ns(self) -> int:
        """The current sample's stamp [ns]."""
        return step_ns(self.sim.k, self.sim.Ts)

    def held_by(self) -> str | None:
        """What the current sample waits for (a hold's name), or None."""
        k, ns = self.sim.k, self.ns()
        return next((h.name for h in self.holds if h.holds(k, ns)), None)

    def send(self) -> None:
        """Publish the current sample, or mark it blocked if a hold keeps it back."""
        if self.held_by() is not None:
            self.blocked, self.blocked_at = True, self.clock()
            return
        ns = self.ns()
        odom, truth = self.sim.measure()
        why = self._refused(odom, ns)
        if why is not None:
            self.end(Outcome(VEHICLE, f"the vehicle diverged at t={self.sim.t:.2f} s: its odometry is beyond "
                                      f"what a node takes ({why})"))
            return
        self.out.sample(ns, odom, truth)
        self.publish_times.append(self.clock())

    def _refused(self, odom, ns: int) -> str | None:
        try:
            q, q_dot = generalized_from_odom(odom)
        except ValueError:
            return "non-finite or degenerate odometry"
        why = self.gate.check(q, q_dot, ns, ns)
        if why is None:
            self.gate.accept(q, q_dot, ns)
        return why

    def resume(self) -> None:
        """Send the sample that was waiting, once nothing holds it back, and fly on if in the
        failsafe. The sample goes out first in the failsafe too: flying it unsent lost one
        sample of every failsafe that met the recorder window (its /clock, odom and ground
        truth; the trajectory node then refused the next ticks as a jump)."""
        if self.blocked and not self.sup.ended and self.held_by() is None:
            self.blocked = False
            self.send()
            if self.sup.in_failsafe and not self.sup.ended:
                self.fly_failsafe()

    def advance(self, cmd) -> None:
        """Apply cmd (4,) [N, N m] to the current sample: record it, integrate to the next,
        judge, publish the next."""
        self.out.applied(cmd, self.ns())
        if self.sim.k >= self.n_steps:
            self.end(self.last_sample())
            return
        self.sim.step(cmd)
        outcome = self.sup.judge(self.sim.t, self.sim.plant.state)
        if outcome is not None:
            self.out.ended(outcome)
            return
        self.send()

    def end(self, outcome: Outcome) -> None:
        if not self.sup.ended:
            self.out.ended(self.sup.end(outcome))

    def failsafe_cmd(self):
        p = self.sim.plant
        return self.sup.failsafe_command(p.state, p.mass, (p.p.Ix, p.p.Iy, p.p.Iz), p.p.g)

    def fly_failsafe(self) -> None:
        """Step the failsafe law as far as the holds allow."""
        while not self.sup.ended and not self.blocked:
            self.advance(self.failsafe_cmd())

    def stepping_time(self) -> float:
        """Wall seconds from the first sample to the last (start-up excluded)."""
        return self.publish_times[-1] - self.publish_times[0] if self.publish_times else 0.0


# ---- holds ---------------------------------------------------------------------------------
class RecorderWindow:
    """Lockstep with a recorder: sample k waits until the recorder holds k - window.
    present() -> bool: is the recorder's progress publisher in the graph?"""

    name = "the recorder"

    def __init__(self, Ts: float, present, window: int = RECORD_WINDOW):
        self.Ts, self.present, self.window = Ts, present, window
        self.recorded_ns = -1          # newest sample the recorder holds

    def record(self, ns: int) -> None:
        self.recorded_ns = max(self.recorded_ns, ns)

    def holds(self, k: int, ns: int) -> bool:
        return self.recorded_ns < step_ns(k - self.window, self.Ts)

    def gone(self, t: float) -> str | None:
        return None if self.present() else f"the recorder is gone at t={t:.2f} s: nothing records the flight"


class FleetHold:
    """A fleet leader: sample k+1 waits until every follower still flying applied sample k.
    present(follower) -> bool: is its ground_truth/cmd_wrench publisher in the graph?"""

    name = "the fleet"

    def __init__(self, followers: list[str], Ts: float, present, warn):
        self.followers, self.Ts, self.present, self.warn = followers, Ts, present, warn
        self.applied = {}              # follower namespace -> newest sample it applied [ns]
        self.done = set()              # followers whose flight has ended

    def record(self, follower: str, ns: int) -> None:
        self.applied[follower] = max(self.applied.get(follower, -1), ns)

    def holds(self, k: int, ns: int) -> bool:
        prev = step_ns(k - 1, self.Ts)
        return any(self.applied.get(f, -1) < prev for f in self.followers if f not in self.done)

    def gone(self, t: float) -> str | None:
        """Drop a follower that vanished without an outcome (the fleet flies on)."""
        for f in self.followers:
            if f not in self.done and not self.present(f):
                self.warn(f"the follower {f} is gone at t={t:.2f} s")
                self.done.add(f)
        return None


class LeaderClock:
    """A fleet follower: sample k waits for the leader's tick k. present() -> bool: is
    there a /clock publisher?"""

    name = "the clock"

    def __init__(self, present):
        self.present = present
        self.tick_ns = -1              # the newest tick of the leader's clock

    def record(self, ns: int) -> None:
        self.tick_ns = max(self.tick_ns, ns)

    def holds(self, k: int, ns: int) -> bool:
        return self.tick_ns < ns

    def gone(self, t: float) -> str | None:
        return None if self.present() else f"the fleet's clock is gone at t={t:.2f} s (its leader plant ended)"


# ---- steppers ------------------------------------------------------------------------------
class LockstepStepper:
    """Lockstep (module doc). controller_present() -> bool: has cmd_wrench a publisher?
    peers: sim_node.peers.Peers (gone(), intruder(), stopped()); warn(text): a log line."""

    def __init__(self, loop: PlantLoop, step_timeout: float, controller_present, peers, warn):
        self.loop, self.step_timeout = loop, step_timeout
        self.controller_present, self.peers, self.warn, self.clock = controller_present, peers, warn, loop.clock
        self.deadline_misses = 0       # waits longer than step_timeout (each warned)
        self.latencies = []            # realtime's; lockstep measures none
        self._wait = (None, None)      # (wall time the current wait began, its last warning's length)

    def counters(self) -> dict:
        """What the plant's last status and timing file say of the stepping."""
        return {"deadline_misses": self.deadline_misses, "overruns": 0, "late_commands": 0, "late_periods": 0}

    def start(self) -> None:
        self.loop.send()

    def on_command(self, ns: int, cmd) -> str | None:
        """Take the command stamped ns [ns] for the current sample; a reason if refused."""
        loop = self.loop
        if ns != loop.ns() or loop.blocked or loop.sup.in_failsafe:
            return "not for the current sample"
        loop.advance(cmd)
        return None

    def on_invalid(self, ns: int, why: str) -> None:
        """The source's command for sample ns [ns] was refused (why): the law failed it."""
        loop = self.loop
        if ns == loop.ns() and not loop.blocked and loop.sup.state == FLYING:
            t = loop.sim.t
            loop.sup.engage_failsafe(t, f"the command for t={t:.2f} s was refused: {why}")
            loop.out.failsafe_engaged(loop.sup)
            loop.fly_failsafe()

    def on_incident(self, why: str) -> None:
        """The stack broke a rule of the run (a second publisher on a loop topic): lockstep
        ends the run at once as an infrastructure failure; what was flown is kept."""
        self.loop.end(Outcome(INFRASTRUCTURE, why))

    def on_timer(self) -> None:
        """The watchdog: a held sample's holds, the failsafe's steps, and a late command."""
        loop, now = self.loop, self.clock()
        if loop.sup.ended:
            return
        if loop.blocked:
            self._check_holds(now)
        elif loop.sup.in_failsafe:
            loop.fly_failsafe()
        else:
            self._check_wait(now, loop.publish_times[-1], "cmd_wrench", controller=True)

    def _check_holds(self, now: float) -> None:
        loop = self.loop
        why = loop.held_by()
        for h in loop.holds:
            if h.name == why and (gone := h.gone(loop.sim.t)):
                loop.end(Outcome(INFRASTRUCTURE, gone))
                return
        loop.resume()
        if loop.blocked:
            self._check_wait(now, loop.blocked_at, loop.held_by() or why, controller=False)

    def _check_wait(self, now: float, since: float, what: str, controller: bool) -> None:
        """A wait for `what` since wall time `since` [s]: end it if a peer is gone (or an
        intruder appeared), warn every step_timeout s while it lasts."""
        waited = now - since
        if waited < WAIT_CHECK:
            return
        loop, t = self.loop, self.loop.sim.t
        said = self.peers.no_answer(loop.ns()) if controller else None
        if said is not None:
            loop.sup.engage_failsafe(t, f"no command for t={t:.2f} s: {said[0]}",
                                     VEHICLE if said[1] else INFRASTRUCTURE)
            loop.out.failsafe_engaged(loop.sup)
            loop.fly_failsafe()
            return
        lost = self.peers.gone()
        if lost is None and controller and not self.controller_present():
            lost = "the controller (cmd_wrench's publisher) left the ROS graph"
        if lost is None and waited >= self.step_timeout:
            lost = self.peers.intruder()
        if lost is not None:
            reason = f"at t={t:.2f} s, waiting for {what}: {lost}"
            if controller:     # the vehicle has no controller: it flies the failsafe
                loop.sup.engage_failsafe(t, reason, INFRASTRUCTURE)
                loop.out.failsafe_engaged(loop.sup)
                loop.fly_failsafe()
            else:
                loop.end(Outcome(INFRASTRUCTURE, reason))
            return
        began, warned = self._wait if self._wait[0] == since else (since, None)
        if waited >= self.step_timeout and (warned is None or waited - warned >= self.step_timeout):
            self.deadline_misses += warned is None
            warned = waited
            stopped = self.peers.stopped()
            self.warn(f"waiting {waited:.1f} s for {what} at t={t:.2f} s"
                      + (f"; stopped: {', '.join(stopped)}" if stopped else "; every peer is running"))
        self._wait = (began, warned)


class FollowerStepper(LockstepStepper):
    """A fleet follower: sample 0 goes out with the leader's tick 0."""

    def start(self) -> None:
        self.loop.blocked, self.loop.blocked_at = True, self.clock()
        self.loop.resume()


REPORT_EVERY = 1.0     # [s wall] at most one "late" line this often


class RealtimeStepper:
    """Realtime (module doc). warn(text): a log line; source(): who sends cmd_wrench (a
    node's name), asked only when a report names it."""

    def __init__(self, loop: PlantLoop, step_timeout: float, command_timeout: float, warn,
                 source=lambda: "the controller"):
        self.loop, self.step_timeout, self.command_timeout = loop, step_timeout, command_timeout
        self.warn, self.clock, self.source = warn, loop.clock, source
        self.cmd = loop.sim.last_cmd.copy()
        self.cmd_ns = None             # stamp of self.cmd, None before the first
        self.deadline_misses = 0
        self.overruns = 0
        self.latencies = []            # odom publish -> its cmd_wrench received [s]
        self.late_commands = 0         # commands that came after the next tick
        self.late_periods = 0          # periods that overran or held an older command
        self.periods = 0               # periods stepped
        self._last_tick = None
        self._report = (None, 0, 0, 0)     # (wall time, late_periods, periods, latencies) at the last report
        loop.last_sample = self._judge

    def counters(self) -> dict:
        """What the plant's last status and timing file say of the stepping."""
        return {"deadline_misses": self.deadline_misses, "overruns": self.overruns,
                "late_commands": self.late_commands, "late_periods": self.late_periods}

    def start(self) -> None:
        self._last_tick = self.clock()
        self.loop.send()

    def on_invalid(self, ns: int, why: str) -> None:
        """A refused command is not applied: the newest valid one holds until command_timeout."""

    def on_incident(self, why: str) -> None:
        """The stack broke a rule of the run: the vehicle is in the air on a wall clock, so
        it flies the failsafe, and the run ends as an infrastructure failure."""
        loop = self.loop
        if loop.sup.state == FLYING:
            loop.sup.engage_failsafe(loop.sim.t, why, INFRASTRUCTURE)
            loop.out.failsafe_engaged(loop.sup)

    def on_command(self, ns: int, cmd) -> str | None:
        loop = self.loop
        if ns > loop.ns():
            return "stamp ahead of the clock"
        if self.cmd_ns is not None and ns <= self.cmd_ns:
            return "stamp not newer than the last accepted"
        # every command is charged to the sample it answers, a late one too (it is still
        # applied, from the next tick on), so the percentiles cover them all
        k = ns // step_ns(1, loop.sim.Ts)
        if 0 <= k < len(loop.publish_times):
            self.latencies.append(self.clock() - loop.publish_times[k])
            self.late_commands += k < loop.sim.k
        self.cmd, self.cmd_ns = cmd, ns
        loop.out.release()
        return None

    def on_timer(self) -> None:
        """One 100 Hz tick: the first command's wait, overruns, the command's validity, a step."""
        loop, now = self.loop, self.clock()
        sup = loop.sup
        if sup.ended:
            return
        if self.cmd_ns is None and not sup.in_failsafe:
            # like an offboard mode that needs a setpoint stream before it is entered:
            # sample 0 waits for the controller's first command (its first answer pays
            # one-time costs), for step_timeout at most
            self._last_tick = now
            if now - loop.publish_times[0] <= self.step_timeout:
                return
            self._engage(f"no first cmd_wrench within {self.step_timeout} s")
        overran = self._count_overrun(now)
        if not sup.in_failsafe:
            Ts_ns = step_ns(1, loop.sim.Ts)
            if loop.ns() - self.cmd_ns > Ts_ns * round(self.command_timeout / loop.sim.Ts):
                self._engage(f"no valid cmd_wrench for {self.command_timeout} s")
            self.periods += 1
            self.late_periods += overran or self.cmd_ns != loop.ns()
            self._tell(now)
        loop.advance(self.cmd if not sup.in_failsafe else loop.failsafe_cmd())

    def _engage(self, reason: str) -> None:
        self.deadline_misses += 1
        self.loop.sup.engage_failsafe(self.loop.sim.t, reason, VEHICLE)
        self.loop.out.failsafe_engaged(self.loop.sup)

    def _count_overrun(self, now: float) -> bool:
        overran = now - self._last_tick > 1.5 * self.loop.sim.Ts
        self.overruns += overran
        self._last_tick = now
        return overran

    def _tell(self, now: float) -> None:
        """At most every REPORT_EVERY s: the periods late since the last report, if over budget."""
        at, late0, periods0, lat0 = self._report
        if at is None:
            self._report = (now, self.late_periods, self.periods, len(self.latencies))
            return
        if now - at < REPORT_EVERY:
            return
        self._report = (now, self.late_periods, self.periods, len(self.latencies))
        late, periods = self.late_periods - late0, self.periods - periods0
        # a late period now and then is any shared machine's; over the budget, the last
        # second's or the flight's so far, the rate is not held
        if late <= REALTIME_BUDGET * periods and self.late_periods <= REALTIME_BUDGET * self.periods:
            return
        lat = sorted(self.latencies[lat0:])
        answer = (f"; cmd_wrench from {self.source()} came {1e3 * lat[len(lat) // 2]:.1f} ms (median), "
                  f"{1e3 * lat[-1]:.1f} ms (slowest) after its odom") if lat else "; no cmd_wrench came"
        hz = 1.0 / self.loop.sim.Ts
        self.warn(f"realtime at t={self.loop.sim.t:.2f} s: {late} of the last {periods} periods late "
                  f"({self.late_periods} of {self.periods} so far, budget {REALTIME_BUDGET:.0%}){answer}; "
                  f"this machine is not holding {hz:.0f} Hz: use realtime_priority or lockstep")

    def _judge(self) -> Outcome:
        """The last sample: a flight with more late periods than the budget did not fly at its rate."""
        n, m = self.late_periods, self.periods
        if m and n > REALTIME_BUDGET * m:
            return Outcome(INFRASTRUCTURE, f"this machine did not hold {1.0 / self.loop.sim.Ts:.0f} Hz: {n} of {m} "
                                           f"periods late (budget {REALTIME_BUDGET:.0%}); use realtime_priority "
                                           "or lockstep")
        return Outcome(FLEW)
