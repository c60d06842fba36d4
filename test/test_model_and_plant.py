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
import math

import numpy as np
import pytest

from rmfc_ros.core.control.factory import ControlOptions, make_controller, make_estimator
from rmfc_ros.core.control.laws.bs import BSGains
from rmfc_ros.core.control.laws.mfc import MFCGains
from rmfc_ros.core.control.laws.rmfc import RMFCGains
from rmfc_ros.core.model import ModelParams, NominalModel, thrust_vector_to_attitude
from rmfc_ros.core.odometry import generalized_from_odom, odom_from_state
from rmfc_ros.core.rotations import thrust_direction
from rmfc_ros.core.trajectories.base import Reference
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle
from rmfc_ros.plant.paper import Quadrotor

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`

NOMINAL = load_vehicle().model_params()


@pytest.mark.parametrize("psi_r", [0.0, 0.4, -1.2])
def test_eq5_round_trip(psi_r):
    rng = np.random.default_rng(0)
    for _ in range(200):
        U = rng.normal(size=3) * [2, 2, 1] + [0, 0, 5]
        u1, phi, theta = thrust_vector_to_attitude(U, psi_r, max_tilt=math.radians(89))
        np.testing.assert_allclose(u1 * thrust_direction((phi, theta, psi_r)), U, atol=1e-9)


def test_tilt_is_clipped_not_nan():
    u1, phi, theta = thrust_vector_to_attitude(np.array([100.0, 0.0, 0.1]), 0.0, math.radians(30))
    assert math.isfinite(theta) and abs(theta) <= math.radians(30) + 1e-12


def test_plant_hover_is_equilibrium():
    plant = Quadrotor(load_vehicle())
    plant.reset(position=(1.0, 2.0, 3.0))
    hover = np.array([0.429 * 9.81, 0.0, 0.0, 0.0])
    for k in range(300):
        plant.step(hover, k * 0.01, 0.01)
    np.testing.assert_allclose(plant.state[:12], [1, 2, 3] + [0] * 9, atol=1e-9)


def test_shared_first_stage_follows_the_state_it_was_taken_at():
    """The plant node asks for the true q'' and then steps from the same point, sharing one
    derivative; a state changed in place (or another command) must not reuse it."""
    plant = Quadrotor(load_vehicle())
    hover = np.array([0.429 * 9.81, 0.0, 0.0, 0.0])
    before = plant.generalized_acceleration(hover, 0.0)
    plant.state[9] = 0.5                      # in place: same array, new roll rate
    after = plant.generalized_acceleration(hover, 0.0)
    assert not np.allclose(before, after)
    fresh = Quadrotor(load_vehicle())
    fresh.state[:] = plant.state
    np.testing.assert_array_equal(after, fresh.generalized_acceleration(hover, 0.0))
    plant.step(hover, 0.0, 0.01)
    fresh._rates = None                       # stepped without the shared stage: same result
    fresh.step(hover, 0.0, 0.01)
    np.testing.assert_array_equal(plant.state, fresh.state)


def test_plant_conserves_energy_without_thrust_or_drag():
    plant = Quadrotor(load_vehicle().replace(Kft=0.0, Kfa=0.0, gyroscopic=False))
    plant.reset(position=(0, 0, 10))
    plant.state[3:6] = (1.0, -0.5, 2.0)
    plant.state[9:12] = (0.3, -0.2, 0.5)     # tumbling: Euler's equations exchange p, q, r
    e0 = plant.energy()
    for k in range(200):
        plant.step(np.zeros(4), k * 0.01, 0.01)
    assert plant.state[2] < 10.0              # it fell
    assert abs(plant.energy() - e0) < 1e-7 * abs(e0)


def test_rotor_saturation_limits_thrust():
    plant = Quadrotor(load_vehicle())
    u = plant.applied_wrench(plant.rotor_command([1e3, 0, 0, 0]))
    # 2 x hover speed per rotor: 4 x the hover thrust
    assert abs(u[0] - 4 * 0.429 * 9.81) < 1e-9


@pytest.mark.parametrize("controller", ["rmfc", "mfc", "bs"])
def test_controllers_hold_hover(controller):
    model = NominalModel(NOMINAL)
    opts = ControlOptions(controller=controller)
    ctrl = make_controller(model, opts)
    est = make_estimator(model, opts, ctrl)
    odom = odom_from_state(0.0, (0.5, -1.0, 2.0), (0, 0, 0), (0, 0, 0), (0, 0, 0))
    q, qd = generalized_from_odom(odom)
    ref = Reference(0.0, q[:3].copy(), np.zeros(3), np.zeros(3))
    cmd_prev = None
    for _ in range(50):
        e = est.update(q, qd, cmd_prev) if est else None
        cmd = ctrl.compute(q, qd, ref, e)
        cmd_prev = cmd
    np.testing.assert_allclose(cmd, [0.429 * 9.81, 0, 0, 0], atol=1e-9)


@pytest.mark.parametrize("make", [
    lambda: RMFCGains(K_ES=(-1.0,) * 6),
    lambda: RMFCGains(K_DI=(5.0, 5.0, float("nan"), 5.0, 5.0, 5.0)),
    lambda: RMFCGains(kappa=(-0.1,) * 6),
    lambda: MFCGains(K_D=(0.0,) * 6),
    lambda: MFCGains(alpha_scale=(1.0,) * 5),
    lambda: BSGains(a1="fast"),
    lambda: ModelParams(m=float("nan"), Ix=1.0, Iy=1.0, Iz=1.0),
    lambda: load_vehicle().replace(substeps=0),
    lambda: ControlOptions(window_position=10),
    lambda: ControlOptions(controller="pid"),
])
def test_bad_parameters_are_refused(make):
    with pytest.raises(ConfigError) as err:
        opts = make()
        if isinstance(opts, ControlOptions):
            make_estimator(NominalModel(NOMINAL), opts, make_controller(NominalModel(NOMINAL), opts))
    assert str(err.value)  # a message naming the parameter


def test_nan_measurement_is_refused_not_a_nan_command():
    ctrl = make_controller(NominalModel(NOMINAL), ControlOptions(controller="bs"))
    ref = Reference(0.0, np.zeros(3), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError):
        ctrl.compute(np.array([0, 0, float("nan"), 0, 0, 0]), np.zeros(6), ref)


def test_eq5_never_turns_a_downward_demand_into_thrust():
    u1, phi, theta = thrust_vector_to_attitude([0.3, 0.0, -2.0])
    assert u1 == 0.0 and np.isfinite([phi, theta]).all()
    assert thrust_vector_to_attitude([0.0, 0.0, 4.0])[0] == pytest.approx(4.0)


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


def test_every_plant_a_flight_names_has_a_body_with_the_body_interface():
    from rmfc_ros.core.vehicles import PLANTS
    from rmfc_ros.plant import BODIES, Body
    assert set(BODIES) == set(PLANTS)
    wanted = [m for m in vars(Body) if not m.startswith("_")] + ["state"]
    for name, cls in BODIES.items():
        body = cls(load_vehicle(PLANTS[name] if name == "paper" else "rotorpy:" + PLANTS[name]))
        assert all(hasattr(body, m) for m in wanted), (name, [m for m in wanted if not hasattr(body, m)])
        assert np.asarray(body.state).shape == (16,)
