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
import signal
import socket
import subprocess
import time

import numpy as np
import pytest

from rmfc_ros.core.safety import Limits
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.timebase import step_ns
from rmfc_ros.core.vehicles import load_vehicle
from rmfc_ros.plant.simulator import Simulator
from rmfc_ros.ros.decode import UNNAMED
from sim_node.peers import GONE, RUNNING, STOPPED, Peers, process_state
from sim_node.stepping import (
    WAIT_CHECK,
    FleetHold,
    LeaderClock,
    LockstepStepper,
    PlantLoop,
    RealtimeStepper,
    RecorderWindow,
)
from sim_node.supervisor import ENDED, FAILSAFE, FLEW, FLYING, INFRASTRUCTURE, VEHICLE, FlightSupervisor, Outcome

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`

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

    def sample(self, ns, odom, truth):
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
    hover = np.zeros(16)
    hover[2] = 1.0                                # 1 m up: not landed
    assert sup.judge(2.2, hover) is None
    o = sup.judge(2.5, hover)
    assert o == Outcome(INFRASTRUCTURE, "failsafe at t = 2.00 s: the controller is gone") and sup.state == ENDED
    assert sup.end(Outcome(FLEW)) == o            # the first ending stays


def test_a_failsafe_names_a_node_the_graph_named_late_but_an_outcome_stays():
    """Realtime flies the failsafe the moment a second publisher appears, often before the
    graph has its node's name ("a node not yet named in the graph" in a CI run's reason)."""
    sup = FlightSupervisor(0.5, 100.0, Limits())
    sup.start()
    sup.engage_failsafe(1.0, f"{UNNAMED} also publishes /cmd_wrench", INFRASTRUCTURE)
    sup.amend_reason(UNNAMED, "/attacker")
    o = sup.judge(1.5, np.zeros(16))                  # on the ground, at rest
    assert o.reason == "failsafe at t = 1.00 s: /attacker also publishes /cmd_wrench; the vehicle landed"
    sup.amend_reason("/attacker", "/someone_else")
    assert sup.outcome.reason == o.reason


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
    step = LockstepStepper(loop, step_timeout=2.0, controller_present=lambda: True,
                           peers=Peers("/plant_node", {}, list, lambda t: []), warn=print)
    step.start()
    hover = loop.sim.last_cmd.copy()
    for k in range(6):
        assert step.on_command(step_ns(k + 1, TS), hover) == "not for the current sample"
        assert step.on_command(step_ns(k, TS), hover) is None
    assert out.samples == [step_ns(k, TS) for k in range(6)]
    assert [ns for ns, _ in out.commands] == out.samples       # each sample's command recorded with it
    assert out.outcomes == [Outcome(FLEW)] and loop.sup.ended


@pytest.fixture
def controller_process():
    """A real process standing in for the controller's (a sleep the test stops or kills)."""
    p = subprocess.Popen(["sleep", "60"])
    yield p
    p.kill()
    p.wait()


def wait_state(pid, state):
    deadline = time.monotonic() + 5.0
    while process_state(pid) != state:
        assert time.monotonic() < deadline, process_state(pid)
        time.sleep(0.01)


def test_a_process_is_running_stopped_or_gone(controller_process):
    pid = controller_process.pid
    assert process_state(pid) == RUNNING
    controller_process.send_signal(signal.SIGSTOP)
    wait_state(pid, STOPPED)
    controller_process.kill()            # not reaped yet: a zombie, which has exited
    wait_state(pid, GONE)
    controller_process.wait()
    assert process_state(pid) == GONE


class Graph:
    """The ROS graph a Peers reads: node names and each topic's publishers (test-set)."""

    def __init__(self):
        self.nodes = ["/plant_node", "/controller_node"]
        self.publishers = {"/odom": ["/plant_node"], "/cmd_wrench": ["/controller_node"]}


def lockstep(pid, n_steps=200, host=None):
    """A flying lockstep loop whose controller reported `pid` on `host` (this one by default)."""
    graph, warnings = Graph(), []
    statuses = {"/controller_node": (0, "links matched", {"pid": str(pid), "host": host or socket.gethostname()})}
    peers = Peers("/plant_node", statuses, lambda: graph.nodes, lambda t: graph.publishers.get(t, []))
    loop, out = flight(n_steps=n_steps)
    loop.sup.start()
    peers.start(["/odom", "/cmd_wrench"])
    step = LockstepStepper(loop, 2.0, lambda: "/controller_node" in graph.publishers["/cmd_wrench"], peers,
                           warnings.append)
    step.start()
    return loop, out, step, graph, warnings


def wait(loop, step, seconds, dt=0.25):    # a binary fraction: exact sums
    for _ in range(round(seconds / dt)):
        loop.clock.t += dt
        step.on_timer()


def test_a_stopped_controller_is_waited_for_with_a_warning_every_step_timeout(controller_process):
    """SIGSTOP for 10 wall seconds: no failsafe, a line every 2 s naming the stopped
    peer, and the flight goes on where it was once the command comes."""
    loop, out, step, graph, warnings = lockstep(controller_process.pid)
    controller_process.send_signal(signal.SIGSTOP)
    wait_state(controller_process.pid, STOPPED)
    wait(loop, step, 10.0)
    assert not loop.sup.in_failsafe and not loop.sup.ended and out.samples == [0]
    assert len(warnings) == 5 and step.deadline_misses == 1
    assert warnings[0].startswith("waiting 2.0 s for cmd_wrench at t=0.00 s; stopped: /controller_node")
    assert step.on_command(0, loop.sim.last_cmd) is None and out.samples == [0, step_ns(1, TS)]
    wait(loop, step, 3.0)                  # a second wait warns from its own start
    assert len(warnings) == 6 and warnings[-1].startswith("waiting 2.0 s")


@pytest.mark.parametrize("how", ["killed", "left the graph"])
def test_a_gone_controller_ends_the_wait_as_an_infrastructure_failure_naming_it(controller_process, how):
    loop, out, step, graph, _ = lockstep(controller_process.pid)
    if how == "killed":                    # its endpoints stay in the graph (the DDS lease)
        controller_process.kill()
        wait_state(controller_process.pid, GONE)
    else:
        graph.nodes.remove("/controller_node")
    wait(loop, step, WAIT_CHECK + 0.1)
    assert out.failsafes == 1 and loop.sup.ended          # the failsafe flown to its end
    o = out.outcomes[0]
    assert o.kind == INFRASTRUCTURE and "waiting for cmd_wrench: /controller_node is gone" in o.reason
    assert ("process" in o.reason) == (how == "killed")


def test_a_peer_on_another_host_is_judged_by_the_graph_only(controller_process):
    loop, out, step, graph, warnings = lockstep(controller_process.pid, host="elsewhere")
    controller_process.kill()
    wait_state(controller_process.pid, GONE)
    wait(loop, step, 3.0)
    assert not loop.sup.in_failsafe and warnings[0].endswith("every peer is running")


def test_a_new_publisher_on_a_loop_topic_during_a_wait_ends_the_run(controller_process):
    loop, out, step, graph, _ = lockstep(controller_process.pid)
    graph.publishers["/odom"].append("/attacker")
    wait(loop, step, 1.0)
    assert not loop.sup.in_failsafe                       # before step_timeout: a wait like any
    wait(loop, step, 1.5)
    assert out.outcomes[0].kind == INFRASTRUCTURE and "/attacker also publishes /odom" in out.outcomes[0].reason


def test_a_refused_command_for_the_current_sample_is_the_laws_failure_at_once(controller_process):
    loop, out, step, _, _ = lockstep(controller_process.pid)
    step.on_invalid(step_ns(5, TS), "non-finite command")            # another sample's: nothing
    assert not loop.sup.in_failsafe
    step.on_invalid(0, "non-finite command")
    assert out.failsafes == 1 and out.outcomes[0].kind == VEHICLE
    assert "the command for t=0.00 s was refused: non-finite command" in out.outcomes[0].reason


def test_the_recorder_window_holds_a_sample_and_a_gone_recorder_ends_the_flight():
    present = [True]
    window = RecorderWindow(TS, lambda: present[0], window=3)
    loop, out = flight(n_steps=50, holds=[window])
    loop.sup.start()
    step = LockstepStepper(loop, 2.0, lambda: True, Peers("/plant_node", {}, list, lambda t: []), print)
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


def test_a_second_publisher_on_a_loop_topic_at_the_start_is_an_intruder_at_once():
    """Another stack's controller discovered between the start gate and the start: two
    publishers on cmd_wrench from the start. It was taken in (a second rmfc run then waited
    for the first stack's controller for ever); now it is an intruder at the first watch."""
    graph = {"/cmd_wrench": ["/controller_node", "/controller_node"], "/odom": ["/plant_node"],
             "/diagnostics": ["/plant_node", "/controller_node", "/controller_node"]}
    peers = Peers("/plant_node", {}, lambda: ["/plant_node", "/controller_node"], lambda t: graph.get(t, []))
    peers.start(["/odom", "/cmd_wrench"], ["/diagnostics"])
    assert peers.intruders() == [("/cmd_wrench", "/controller_node")]
    assert peers.intruder() == "/controller_node also publishes /cmd_wrench"
    assert peers.first_intruder(0.0) == ("/cmd_wrench", "/controller_node")      # foreign_publishers stop


def test_foreign_publishers_warn_tells_of_each_intruder_once():
    """warn logs a (topic, node) the first watch that finds it, and not at every watch
    after: a stray `ros2 topic pub` would otherwise log 10 times a second."""
    graph = {"/odom": ["/plant_node"], "/diagnostics": ["/plant_node"]}
    peers = Peers("/plant_node", {}, lambda: ["/plant_node"], lambda t: graph.get(t, []))
    peers.start(["/odom"], ["/diagnostics"])
    assert peers.new_intruders() == [] and peers.first_intruder(0.0) is None
    graph["/odom"] = ["/plant_node", "/_ros2cli_1"]
    assert peers.new_intruders() == [("/odom", "/_ros2cli_1")]
    assert peers.new_intruders() == []
    graph["/diagnostics"] = ["/plant_node", "/_ros2cli_1"]
    assert peers.new_intruders() == [("/diagnostics", "/_ros2cli_1")]


def test_a_failsafe_that_meets_the_recorder_window_sends_every_sample_it_flies():
    """The controller lost while sample 3 waits for the recorder: the failsafe flies on
    from there. Every sample it applies a command to went out first (the held one was
    flown unsent: after a controller kill 5 of 6 bags missed samples)."""
    window = RecorderWindow(TS, lambda: True, window=3)
    loop, out = flight(n_steps=40, holds=[window])
    loop.sup.start()
    step = LockstepStepper(loop, 2.0, lambda: True, Peers("/plant_node", {}, list, lambda t: []), print)
    step.start()
    for k in range(3):
        step.on_command(step_ns(k, TS), loop.sim.last_cmd.copy())
    assert loop.blocked
    loop.sup.engage_failsafe(loop.sim.t, "the controller is gone", INFRASTRUCTURE)
    k = 0
    while not loop.sup.ended:
        window.record(step_ns(k, TS))          # the recorder takes one sample at a time
        loop.resume()
        k += 1
    applied = [ns for ns, _ in out.commands]
    assert out.samples == [step_ns(i, TS) for i in range(len(out.samples))]     # none skipped
    assert set(applied) <= set(out.samples)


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
    # only sample 0's command came: the next four ticks held it, and the fifth overran too
    assert rt.overruns == 1 and rt.late_periods == 5
    for _ in range(25):                                        # the command is older than 0.2 s now
        loop.clock.t += TS
        rt.on_timer()
    assert out.failsafes == 1 and loop.sup.ended and out.outcomes[0].kind == VEHICLE


@pytest.mark.parametrize("late_every", [3, 50])
def test_realtime_says_once_a_second_how_many_periods_were_late_and_ends_over_budget_as_the_machines(late_every):
    """A command that misses its tick: each such period is late. Over the 5 % budget the
    plant says so at most once a second while it flies, naming the command's source, and
    the flight ends as an infrastructure failure that says what to do; within it, nothing."""
    loop, out = flight(n_steps=300)
    loop.sup.start()
    warnings = []
    rt = RealtimeStepper(loop, step_timeout=2.0, command_timeout=0.2, warn=warnings.append,
                         source=lambda: "/my_controller")
    rt.start()
    for k in range(301):                         # samples 0..300, each stepped by one tick
        late = k % late_every == late_every - 1  # this sample's command misses its tick
        if not late:
            loop.clock.t += 0.002
            rt.on_command(step_ns(k, TS), loop.sim.last_cmd)
        loop.clock.t += TS - 0.002 * (not late)
        rt.on_timer()
        if late:
            rt.on_command(step_ns(k, TS), loop.sim.last_cmd)
    o = out.outcomes[0]
    n_late = len(range(late_every - 1, 301, late_every))
    assert rt.periods == 301 and rt.late_periods == n_late and rt.late_commands == n_late
    if late_every == 3:
        assert 2 <= len(warnings) <= 3                           # 3 s of flight: once a second at most
        assert "periods late" in warnings[0] and "from /my_controller" in warnings[0]
        assert o.kind == INFRASTRUCTURE
        assert o.reason == ("this machine did not hold 100 Hz: 100 of 301 periods late (budget 5%); "
                            "use realtime_priority or lockstep")
    else:                                        # 2 %: within the budget, nothing to say
        assert o.ok and warnings == []


def test_a_vehicle_whose_odometry_no_node_would_take_has_diverged_at_that_sample():
    """The nodes refuse odometry beyond their limits and send nothing for it; the plant
    applies the same gate to what it publishes, so lockstep ends the flight then."""
    loop, out = flight()
    loop.sup.start()
    loop.send()
    loop.sim.plant.state[3] = 40.0                 # beyond limits.max_speed (30 m/s)
    loop.advance(loop.sim.last_cmd)
    assert out.samples == [0]
    o = out.outcomes[0]
    assert o.kind == VEHICLE and "speed" in o.reason and "beyond what a node takes" in o.reason


@pytest.mark.parametrize("law, kind", [(True, VEHICLE), (False, INFRASTRUCTURE)])
def test_a_peer_that_says_it_sends_nothing_for_the_sample_ends_the_wait(controller_process, law, kind):
    loop, out, step, graph, _ = lockstep(controller_process.pid)
    statuses = step.peers.statuses
    statuses["/controller_node"][2]["no_answer"] = f"0 {'law' if law else 'stack'} the law failed: singular"
    wait(loop, step, WAIT_CHECK)
    o = out.outcomes[0]
    assert o.kind == kind and "/controller_node sends nothing for it: the law failed: singular" in o.reason
