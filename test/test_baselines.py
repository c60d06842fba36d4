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
"""The baselines a reviewer expects (SE(3), integral backstepping, INDI) beside the
paper's three: each tracks the square, and the ones whose structure promises it reject a
constant unknown force with no steady-state error."""
import numpy as np
import pytest

from rmfc_ros.core.control.factory import ControlOptions
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.trajectories import load_trajectory
from rmfc_ros.core.trajectories.square import SquareTrajectory
from rmfc_ros.experiments.closed_loop import simulate

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`

HOVER = SquareTrajectory(Lr=0.0, duration=20.0)


@pytest.mark.parametrize("controller", ["se3", "ibs", "indi"])
def test_each_baseline_tracks_the_square(controller):
    log = simulate(load_scenario("basic"), ControlOptions(controller=controller))
    assert not log.diverged
    assert np.abs(log.q_true[:, :3] - log.q_ref[:, :3]).max() < 0.1
    assert log.ise() < 0.01


@pytest.mark.parametrize("controller", ["ibs", "indi", "rmfc", "mfc"])
def test_a_constant_force_leaves_no_steady_state_error(controller):
    """Payload x 1.5 the controller does not know of: 2 m/s^2 of unknown force."""
    log = simulate(load_scenario("payload"), ControlOptions(controller=controller), trajectory=HOVER)
    assert np.abs(log.q_true[-1, :3]).max() < 1e-3


@pytest.mark.parametrize("controller", ["bs", "se3"])
def test_without_integral_action_the_same_force_leaves_a_sag(controller):
    log = simulate(load_scenario("payload"), ControlOptions(controller=controller), trajectory=HOVER)
    assert log.q_true[-1, 2] < -0.05


def test_se3_flies_a_yaw_that_winds_past_pi_without_a_jump():
    traj = load_trajectory("circle")               # yaw = the lap's phase: 0 -> 17 rad
    log = simulate(load_scenario("basic"), ControlOptions(controller="se3"), trajectory=traj)
    assert not log.diverged and traj.sample(traj.duration).yaw > 2 * np.pi
    yaw_err = np.angle(np.exp(1j * (log.q_ref[:, 5] - log.q_true[:, 5])))
    assert np.abs(yaw_err).max() < 0.05
    jumps = np.abs(np.diff(log.cmd[:, 1:], axis=0)).max(axis=0)
    assert jumps.max() < 0.01            # [N m] a step: no wrap of pi anywhere in the law


def test_indi_knows_the_wrench_its_lagging_rotors_give():
    """INDI adds its increment to the input the rotors apply. With a motor lag (the
    Crazyflie's 72 ms) its actuator model is the plant's motors: the rotor speeds it
    assumes are the plant's to 1e-6 of hover at every step, and the flight that lost the
    vehicle when INDI took its last command for the applied one now flies."""
    from rmfc_ros.core.vehicles import load_vehicle
    from rmfc_ros.experiments.closed_loop import ControlSide
    from rmfc_ros.plant.simulator import Simulator
    vehicle = load_vehicle("crazyflie").replace(motor_time_constant=0.072)    # RotorPy's tau_m
    scenario, opts, traj = load_scenario("basic"), ControlOptions(controller="indi"), load_trajectory("square")
    sim, side = Simulator(scenario, vehicle, opts.Ts), ControlSide(scenario, opts, None, vehicle)
    worst = 0.0
    for _ in range(500):
        odom, _ = sim.measure()
        cmd, _, _ = side.step(odom, traj.sample(sim.t))
        sim.step(cmd)
        worst = max(worst, float(np.max(np.abs(side.controller._rotors - sim.plant.state[12:16]))))
    assert worst < 1e-6 * vehicle.hover_speed
    assert not simulate(scenario, opts, vehicle=vehicle, trajectory=traj).diverged
