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
"""The plant's flight logic without ROS: the supervisor's states and outcome kinds, the
sample loop with its holds, and the lockstep and realtime steppers, on the real simulator
with a clock the test advances (sim_node.supervisor, sim_node.stepping)."""
import numpy as np
import pytest

from rmfc_ros.core.safety import Limits
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.timebase import step_ns
from rmfc_ros.core.vehicles import load_vehicle
from sim_node.simulator import Simulator
from sim_node.stepping import FleetHold, LeaderClock, LockstepStepper, PlantLoop, RealtimeStepper, RecorderWindow
from sim_node.supervisor import ENDED, FAILSAFE, FLEW, FLYING, INFRASTRUCTURE, VEHICLE, FlightSupervisor, Outcome

TS = 0.01


class Wall:
    """A wall clock the test sets."""

    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


class Record:
    """The loop's `out`: what the plant node would publish, kept."""

    def __init__(self):
        self.samples, self.commands, self.outcomes, self.failsafes, self.released = [], [], [], 0, 0

    def sample(self, ns):
        self.samples.append(ns)

    def applied(self, cmd, ns):
        self.commands.append((ns, np.array(cmd)))

    def release(self):
        self.released += 1

    def failsafe_engaged(self, sup):
        self.failsafes += 1

    def ended(self, outcome):
        self.outcomes.append(outcome)


def flight(n_steps=20, holds=(), clock=None):
    sim = Simulator(load_scenario("basic"), load_vehicle("ardrone"), TS)
    sup = FlightSupervisor(failsafe_duration=0.05, abort_distance=100.0, limits=Limits())
    out = Record()
    return PlantLoop(sim, n_steps, sup, out, holds, clock or Wall()), out


def test_the_supervisor_goes_waiting_flying_failsafe_ended_once():
    sup = FlightSupervisor(0.5, 100.0, Limits())
    assert sup.state == "waiting"
    sup.engage_failsafe(1.0, "no")            # not flying yet: nothing happens
    assert sup.state == "waiting"
    sup.start()
    assert sup.state == FLYING
    sup.engage_failsafe(2.0, "the controller is gone", INFRASTRUCTURE)
    assert sup.state == FAILSAFE and sup.in_failsafe
    assert sup.judge(2.2, np.zeros(16)) is None
    o = sup.judge(2.5, np.zeros(16))
    assert o == Outcome(INFRASTRUCTURE, "failsafe at t = 2.00 s: the controller is gone") and sup.state == ENDED
    assert sup.end(Outcome(FLEW)) == o            # the first ending stays


def test_a_diverged_state_is_a_vehicle_failure():
    sup = FlightSupervisor(0.5, 100.0, Limits())
    sup.start()
    far = np.zeros(16)
    far[0] = 150.0
    assert sup.judge(3.0, far).kind == VEHICLE
    nan = FlightSupervisor(0.5, 100.0, Limits())
    nan.start()
    assert nan.judge(1.0, np.full(16, np.nan)) == Outcome(VEHICLE, "the vehicle diverged at t=1.00 s")


def test_a_lockstep_flight_takes_only_the_command_of_each_sample_and_flies_to_the_end():
    loop, out = flight(n_steps=5)
    loop.sup.start()
    step = LockstepStepper(loop, step_timeout=2.0, start_timeout=30.0, controller_present=lambda: True)
    step.start()
    hover = loop.sim.last_cmd.copy()
    for k in range(6):
        assert step.on_command(step_ns(k + 1, TS), hover) == "not for the current sample"
        assert step.on_command(step_ns(k, TS), hover) is None
    assert out.samples == [step_ns(k, TS) for k in range(6)]
    assert [ns for ns, _ in out.commands] == out.samples       # each sample's command recorded with it
    assert out.outcomes == [Outcome(FLEW)] and loop.sup.ended


@pytest.mark.parametrize("present, kind", [(True, VEHICLE), (False, INFRASTRUCTURE)])
def test_a_missing_command_is_the_laws_failure_unless_the_controller_left(present, kind):
    """A controller in the graph that does not answer (its own output refused) failed the
    flight; one that left the graph is the stack's failure, not the law's."""
    loop, out = flight(n_steps=200)
    loop.sup.start()
    step = LockstepStepper(loop, 2.0, 30.0, lambda: present)
    step.start()
    loop.clock.t += 1.0
    step.on_timer()
    assert not loop.sup.in_failsafe                            # within step_timeout: waited for
    loop.clock.t += 1.5
    step.on_timer()
    assert out.failsafes == 1 and step.deadline_misses == 1
    assert loop.sup.ended and out.outcomes[0].kind == kind     # the failsafe flown to its end
    assert len(out.commands) == round(0.05 / TS)                # the failsafe flew samples 0-4


def test_the_recorder_window_holds_a_sample_and_a_gone_recorder_ends_the_flight():
    present = [True]
    window = RecorderWindow(TS, lambda: present[0], window=3)
    loop, out = flight(n_steps=50, holds=[window])
    loop.sup.start()
    step = LockstepStepper(loop, 2.0, 30.0, lambda: True)
    step.start()
    hover = loop.sim.last_cmd.copy()
    for k in range(3):
        step.on_command(step_ns(k, TS), hover)
    assert len(out.samples) == 3 and loop.blocked            # sample 3 waits for the recorder to hold 0
    assert step.on_command(step_ns(3, TS), hover) == "not for the current sample"
    window.record(step_ns(0, TS))
    loop.resume()
    assert len(out.samples) == 4 and not loop.blocked
    assert step.on_command(step_ns(3, TS), hover) is None
    assert loop.blocked and len(out.samples) == 4               # sample 4 waits for the recorder to hold 1
    present[0] = False                                         # the recorder's process is gone
    step.on_timer()
    assert out.outcomes[0].kind == INFRASTRUCTURE and "the recorder is gone" in out.outcomes[0].reason


def test_a_follower_waits_for_the_leaders_tick_and_a_leader_for_its_fleet():
    tick = LeaderClock(lambda: True)
    loop, out = flight(holds=[tick])
    loop.send()
    assert out.samples == [] and loop.held_by() == "the clock"
    tick.record(0)
    loop.resume()
    assert out.samples == [0]
    fleet = FleetHold(["/uav2"], TS, lambda f: False, lambda text: None)
    leader, lout = flight(holds=[fleet])
    leader.sim.k = 2
    assert leader.held_by() == "the fleet"
    fleet.gone(0.02)                                           # a follower that vanished is dropped
    assert leader.held_by() is None


def test_realtime_waits_for_the_first_command_then_steps_with_the_newest():
    loop, out = flight(n_steps=100)
    loop.sup.start()
    warnings = []
    rt = RealtimeStepper(loop, step_timeout=2.0, command_timeout=0.2, warn=warnings.append)
    rt.start()
    for _ in range(3):                                         # no command yet: sample 0 waits
        loop.clock.t += TS
        rt.on_timer()
    assert out.samples == [0]
    assert rt.on_command(step_ns(1, TS), loop.sim.last_cmd) == "stamp ahead of the clock"
    assert rt.on_command(0, loop.sim.last_cmd) is None
    for _ in range(5):
        loop.clock.t += TS
        rt.on_timer()
    assert len(out.samples) == 6 and rt.overruns == 0
    loop.clock.t += 5 * TS                                     # a late tick
    rt.on_timer()
    assert rt.overruns == 1 and warnings
    for _ in range(25):                                        # the command is older than 0.2 s now
        loop.clock.t += TS
        rt.on_timer()
    assert out.failsafes == 1 and loop.sup.ended and out.outcomes[0].kind == VEHICLE
