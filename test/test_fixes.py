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
"""Bugs found in review, each with a test that fails on the code before its fix."""
import subprocess
import sys

import numpy as np
import pytest

from rmfc_ros.core.control.factory import ControlOptions
from rmfc_ros.core.model import thrust_vector_to_attitude
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.trajectories.square import SquareTrajectory
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle
from rmfc_ros.experiments.closed_loop import simulate
from sim_node.dynamics import Quadrotor
from sim_node.simulator import Simulator


def test_eq5_never_turns_a_downward_demand_into_thrust():
    u1, phi, theta = thrust_vector_to_attitude([0.3, 0.0, -2.0])
    assert u1 == 0.0 and np.isfinite([phi, theta]).all()
    assert thrust_vector_to_attitude([0.0, 0.0, 4.0])[0] == pytest.approx(4.0)


def test_a_fast_square_flies_instead_of_climbing_away():
    """T = 2.5 s asks to decelerate downward faster than g; |U| made it climb and diverge
    at 3.3 s."""
    log = simulate(load_scenario("basic"), ControlOptions(controller="rmfc"), trajectory=SquareTrajectory(T=2.5))
    assert not log.diverged
    assert np.abs(log.q_true[:, :3] - log.q_ref[:, :3]).max() < 1.5


def test_rotor_gyroscopic_torque_is_minus_omega_cross_h():
    """Rotors 1 and 3 turn about +z (the yaw row [-d, d, -d, d]): h = Jr (W1 - W2 + W3 - W4) e3,
    torque on the body -omega x h = (-q h, p h, 0)."""
    v = load_vehicle().replace(Kfa=0.0)
    on, off = Quadrotor(v), Quadrotor(v.replace(gyroscopic=False))
    x = on.state.copy()
    x[9:12] = (0.3, -0.2, 0.0)                       # p, q, r
    rotors = np.array([300.0, 250.0, 300.0, 250.0])
    d_on, d_off = on.derivative(x, 0.0, rotors), off.derivative(x, 0.0, rotors)
    h = v.rotor_inertia * (300.0 - 250.0 + 300.0 - 250.0)
    assert d_on[9] - d_off[9] == pytest.approx(-x[10] * h / v.Ix)
    assert d_on[10] - d_off[10] == pytest.approx(x[9] * h / v.Iy)


def test_the_gust_starts_after_t_10_not_one_rk4_stage_before():
    wind, calm = Simulator(load_scenario("wind")), Simulator(load_scenario("basic"))
    hover = np.array([0.429 * 9.81, 0.0, 0.0, 0.0])
    for _ in range(1000):                       # to t = 10.0 s exactly
        wind.step(hover)
        calm.step(hover)
    assert wind.t == 10.0
    np.testing.assert_array_equal(wind.plant.state, calm.plant.state)
    wind.step(hover)
    calm.step(hover)
    assert not np.array_equal(wind.plant.state, calm.plant.state)


def test_a_signal_after_a_node_ended_cannot_kill_its_exit():
    """A second Ctrl-C that came while a node was exiting killed it (exit -2, not its own
    exit code): CPython's finalization puts SIG_DFL back where a Python handler was. Once
    run_node has ended, the node ignores SIGINT and SIGTERM, so its exit code stands."""
    code = ("import os, signal, sys\n"
            "from rclpy.node import Node\n"
            "from rmfc_ros.ros.lifetime import run_node\n"
            "class Done(Node):\n"
            "    done, failed = True, 'the flight failed'\n"
            "    def __init__(self):\n"
            "        super().__init__('done_node')\n"
            "rc = run_node(Done)\n"
            "print(*(signal.getsignal(s) is signal.SIG_IGN for s in (signal.SIGINT, signal.SIGTERM)))\n"
            "os.kill(os.getpid(), signal.SIGINT)\n"
            "sys.exit(rc)\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 1 and p.stdout.split() == ["True", "True"], p.stdout + p.stderr


def test_a_misspelt_scenario_key_is_one_line_naming_it(tmp_path):
    f = tmp_path / "windy.yaml"
    f.write_text("name: windy\nwind:\n  t_strat: 10.0\n")
    with pytest.raises(ConfigError, match="t_strat"):
        load_scenario(str(f))
    f.write_text("name: windy\nwnd: {}\n")
    with pytest.raises(ConfigError, match="wnd"):
        load_scenario(str(f))
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "run", "--headless", "--scenario", str(f)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_tuning_refuses_an_unknown_controller_and_penalises_only_divergence(monkeypatch):
    from rmfc_ros.core.flight import Flight
    from rmfc_ros.experiments.tuning import PENALTY, Evaluator, bounds, decode
    with pytest.raises(ConfigError):
        decode("pid", [1.0] * 12)
    with pytest.raises(ConfigError):
        Evaluator(Flight(controller="pid", duration=1.0))([[1.0] * 12])
    with pytest.raises(ConfigError):     # a configuration error is not a bad genome
        Evaluator(Flight(duration=1.0, vehicle="no_such_vehicle"))([list(bounds("rmfc")[0])])
    lo, _ = bounds("rmfc")
    assert Evaluator(Flight(duration=2.0))([list(lo)])[0] < PENALTY
    import rmfc_ros.experiments.batch as batch

    def fails(exc):
        def simulate_batch(*a, **k):
            raise exc
        return simulate_batch
    monkeypatch.setattr(batch, "simulate_batch", fails(ValueError("non-finite measurement or estimate")))
    assert Evaluator(Flight(duration=2.0))([list(lo)]) == [PENALTY]     # a numerical failure: diverged
    monkeypatch.setattr(batch, "simulate_batch", fails(TypeError("a bug")))
    with pytest.raises(TypeError):                                     # a bug is not a bad genome
        Evaluator(Flight(duration=2.0))([list(lo)])


def test_populations_evaluated_together_score_as_each_alone_and_a_failure_stays_its_own(monkeypatch):
    """tuning.evaluate flies several Evaluators' flights in shared batches: each population
    scores what its Evaluator gives alone, and a numerical failure in one job's flights
    costs that job alone (the other keeps its real score)."""
    from rmfc_ros.core.flight import Flight
    from rmfc_ros.experiments.tuning import PENALTY, Evaluator, bounds, evaluate
    lo, hi = bounds("rmfc")
    genomes = [list(lo), list((lo + hi) / 2)]
    jobs = [(Evaluator(Flight(duration=2.0, vehicle=v), ("basic", "noise"), (1, 2)), genomes)
            for v in ("ardrone", "crazyflie")]
    alone = [ev(g) for ev, g in jobs]
    assert np.allclose(evaluate(jobs), alone, rtol=1e-12, atol=0)
    import rmfc_ros.experiments.batch as batch
    real = batch.simulate_batch

    def fails_on_the_crazyflie(cases, *a, **k):
        if any(c.vehicle.name == "crazyflie" for c in cases):
            raise FloatingPointError("overflow")
        return real(cases, *a, **k)
    monkeypatch.setattr(batch, "simulate_batch", fails_on_the_crazyflie)
    ardrone, crazyflie = evaluate(jobs)
    assert np.allclose(ardrone, alone[0], rtol=1e-12, atol=0) and crazyflie == [PENALTY, PENALTY]


def test_a_clock_qos_override_stays_on_the_clock_subscription():
    """rclpy writes qos_overrides into the profile it is handed: with the shared LOOP_QOS,
    one realtime run in a process made every later endpoint best effort (a plant then
    never heard recorder/progress)."""
    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.qos import ReliabilityPolicy

    from rmfc_ros.ros.qos import CLOCK_RELIABILITY_PARAMETER, LOOP_QOS, clock_subscription
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node("qos_check", context=ctx,
                                 parameter_overrides=[Parameter(CLOCK_RELIABILITY_PARAMETER, value="best_effort")])
        sub = clock_subscription(node, lambda m: None)
        assert sub.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
        assert LOOP_QOS.reliability == ReliabilityPolicy.RELIABLE
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
