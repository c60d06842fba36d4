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
"""The second plant: RotorPy's Multirotor behind the paper plant's interface
(rmfc_ros.plant.rotorpy_plant), checked against RotorPy's own simulate()."""
import math

import numpy as np
import pytest

from rmfc_ros.core.flight import Flight
from rmfc_ros.core.scenario import scenario_from_dict
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle
from rmfc_ros.experiments.batch import fly_batch
from rmfc_ros.experiments.closed_loop import ControlSide, fly
from rmfc_ros.plant import BODIES
from rmfc_ros.plant.simulator import Simulator

rotorpy = pytest.importorskip("rotorpy")
from rotorpy.estimators.nullestimator import NullEstimator  # noqa: E402
from rotorpy.sensors.external_mocap import MotionCapture  # noqa: E402
from rotorpy.sensors.imu import Imu  # noqa: E402
from rotorpy.simulate import simulate  # noqa: E402
from rotorpy.trajectories.hover_traj import HoverTraj  # noqa: E402
from rotorpy.world import World  # noqa: E402

# payload, a steady and a turbulent air wind (continuous: RotorPy's time is a float sum,
# the plant's integer nanoseconds, so a forcing that jumps could switch a step apart)
WINDY = {"name": "windy", "payload_mass_factor": 1.2, "seed": 4,
         "air_wind": {"velocity": [1.5, -1.0, 0.2]}, "turbulence": {"w20": 2.0}}


class Replay:
    """A RotorPy controller that answers with a recorded command sequence."""

    def __init__(self, cmds):
        self.cmds, self.k = cmds, 0

    def update(self, t, state, flat):
        cmd = self.cmds[min(self.k, len(self.cmds) - 1)]
        self.k += 1
        return {"cmd_thrust": float(cmd[0]), "cmd_moment": np.array(cmd[1:4]),
                "cmd_motor_speeds": np.zeros(4), "cmd_q": np.array([0, 0, 0, 1.0]), "cmd_w": np.zeros(3)}


def test_the_rotorpy_plant_is_rotorpys_own_simulate_for_the_same_commands():
    """A closed-loop flight on the rotorpy plant (SE(3) on RotorPy's Crazyflie, 6 s of the
    square, payload and wind) records its commands; RotorPy's simulate() fed those commands
    with the same wind profile gives the same states at every sample."""
    vehicle = load_vehicle("rotorpy:crazyflie")
    scenario = scenario_from_dict(WINDY)
    flight = Flight(plant="rotorpy", vehicle="crazyflie", controller="se3", duration=6.0)
    sim = Simulator(scenario, vehicle, 0.01, "rotorpy")
    side = ControlSide(scenario, flight.control_options(), flight.gains(), vehicle)
    traj = flight.load_trajectory()
    states, cmds = [], []
    for _ in range(600):
        odom, _ = sim.measure()
        cmd, _, _ = side.step(odom, traj.sample(sim.t))
        states.append(dict(sim.plant.rp))
        cmds.append(cmd)
        sim.step(cmd)
    states.append(dict(sim.plant.rp))
    assert np.max(np.abs(np.array([s["x"] for s in states]) - [traj.sample(0.01 * k).position
                                                               for k in range(601)])) < 0.5   # it flew

    fresh = Simulator(scenario, vehicle, 0.01, "rotorpy").plant      # the same wind, drawn again
    t, state, *_ = simulate(World.empty((-50, 50, -50, 50, -50, 50)), dict(states[0]), fresh.body, Replay(cmds),
                            HoverTraj(), fresh.wind, Imu(), MotionCapture(100.0), NullEstimator(), 5.995, 0.01,
                            0.25, use_mocap=False, terminate=False)
    assert len(t) == 601
    for key in ("x", "v", "q", "w", "rotor_speeds"):
        mine = np.array([s[key] for s in states])
        assert np.max(np.abs(mine - state[key])) <= 1e-9 * max(1.0, np.max(np.abs(mine))), key


def test_rotorpys_vehicle_is_one_set_of_data_for_the_plant_and_the_nominal_model():
    v = load_vehicle("rotorpy:crazyflie")
    from rotorpy.vehicles.crazyflie_params import quad_params as q
    assert (v.m, v.Ix, v.Iy, v.Iz, v.thrust_coeff, v.drag_coeff, v.motor_time_constant) == \
        (q["mass"], q["Ixx"], q["Iyy"], q["Izz"], q["k_eta"], q["k_m"], q["tau_m"])
    assert v.max_speed_factor * v.hover_speed == pytest.approx(q["rotor_speed_max"])
    # the mixer is RotorPy's allocation: RotorPy's wrench of rotor speeds is A Omega^2
    plant = BODIES["rotorpy"](v)
    omega = np.array([1500.0, 1700.0, 1600.0, 1800.0])
    F, M = plant.body.compute_body_wrench(np.zeros(3), omega, np.zeros(3))
    assert np.concatenate(([F[2]], M)) == pytest.approx(v.mixer() @ omega ** 2, rel=1e-12, abs=1e-15)
    assert "RotorPy" in v.source and v.rotorpy == "crazyflie"


def test_a_payload_and_an_eq38_gust_act_on_the_rotorpy_plant():
    """Hover with the hover command of the nominal mass: a payload sinks the vehicle; the
    gust, carried as the air velocity whose drag gives eq. 38's acceleration, pushes it
    along +x as the paper's gust does (before the motor lag and drag change it)."""
    v = load_vehicle("rotorpy:crazyflie")
    hold = np.array([v.m * 9.81, 0.0, 0.0, 0.0])
    heavy = Simulator(scenario_from_dict({"name": "p", "payload_mass_factor": 1.5}), v, 0.01, "rotorpy")
    for _ in range(50):
        heavy.step(hold)
    assert heavy.plant.state[2] < -0.05
    gust = Simulator(scenario_from_dict({"name": "w", "wind": {"t_start": 0.0}}), v, 0.01, "rotorpy")
    a = gust.plant.wind.accel(0.01)
    w = gust.plant.wind.update(0.01)
    assert w[0] / a[0] == pytest.approx(v.m / (4 * 1.0 * v.hover_speed * 10.2506e-07), rel=1e-3)
    assert gust.plant.generalized_acceleration(hold, 0.01)[0] == pytest.approx(a[0], rel=0.02)


def test_the_rotorpy_plant_refuses_what_it_cannot_fly():
    with pytest.raises(ConfigError, match="unknown vehicle rotorpy:ardrone: RotorPy has .*crazyflie, .*hummingbird"):
        Flight(plant="rotorpy", vehicle="ardrone")
    with pytest.raises(ConfigError, match="RotorPy's vehicles"):
        Flight(plant="rotorpy", vehicle="config/vehicles/ardrone.yaml")
    with pytest.raises(ConfigError, match="RotorPy's vehicles"):
        Simulator(scenario_from_dict({"name": "b"}), load_vehicle("ardrone"), 0.01, "rotorpy")
    with pytest.raises(ConfigError, match="batched core flies the paper plant"):
        fly_batch([Flight(plant="rotorpy", vehicle="crazyflie")])
    with pytest.raises(ConfigError, match="plant 'gazebo' must be one of"):
        Flight(plant="gazebo")
    with pytest.raises(ConfigError, match="unknown vehicle rotorpy:nope"):
        load_vehicle("rotorpy:nope")


def test_the_paper_plant_flies_rotorpys_vehicle_with_its_motor_lag():
    """The same Vehicle on both plants: the paper plant flies it with its 72 ms lag (and no
    drag), close to RotorPy's for a gentle flight."""
    a = fly(Flight(plant="paper", vehicle="rotorpy:crazyflie", controller="se3", duration=8.0))
    b = fly(Flight(plant="rotorpy", vehicle="crazyflie", controller="se3", duration=8.0))
    assert not a.diverged and not b.diverged
    assert math.isclose(a.ise(), b.ise(), rel_tol=0.5)
    assert a.ise() != b.ise()


def test_the_rotorpy_plant_through_the_ros_nodes_equals_headless(tmp_path, domain):
    """plant_node with plant:=rotorpy, the controller's and estimator's nominal model from
    the same RotorPy file: the bag's samples are the headless flight's (payload and wind,
    R-MFC's estimator on; 6 s, before R-MFC's paper gains lose the lagging Crazyflie)."""
    from rmfc_ros.experiments.score import bag_series
    from rmfc_ros.stack.inprocess import run_stack
    flight = Flight(plant="rotorpy", vehicle="crazyflie", controller="rmfc", scenario="payload", duration=6.0)
    info = run_stack(flight, tmp_path / "bag")
    assert info["done"]
    s, log = bag_series(tmp_path / "bag"), fly(flight)
    assert len(s["t"]) == len(log.t) == 601
    np.testing.assert_allclose(s["q_true"], log.q_true, atol=1e-9, rtol=0)
    np.testing.assert_allclose(s["cmd"], log.cmd, atol=1e-9, rtol=0)
    np.testing.assert_allclose(s["estimate"], log.estimate, atol=1e-9, rtol=0)


class OurReference:
    """A RotorPy trajectory that gives RotorPy's controller our trajectory's samples."""

    def __init__(self, traj):
        self.traj = traj

    def update(self, t):
        r = self.traj.sample(t)
        return {"x": np.array(r.position), "x_dot": np.array(r.velocity), "x_ddot": np.array(r.acceleration),
                "x_dddot": np.zeros(3), "x_ddddot": np.zeros(3), "yaw": float(r.yaw), "yaw_dot": float(r.yaw_rate),
                "yaw_ddot": float(r.yaw_acceleration)}


def test_se3_without_angular_velocity_feedforward_is_rotorpys_se3control_on_rotorpys_simulator(tmp_path):
    """RotorPy's published SE(3) gains in RotorPy's own form of the law (SE3Control: e_W = W -
    (0, 0, psi_d'), no Wd' term): our law with angular_velocity_feedforward 0, on the
    rotorpy plant, flies the states RotorPy's simulate() flies with RotorPy's SE3Control
    on the same reference, to 1e-9, over 10 s of the square. With Lee et al.'s feed-forward
    (the default) the flight differs."""
    from rotorpy.controllers.quadrotor_control import SE3Control

    from rmfc_ros.core.control.factory import load_gains
    from rmfc_ros.core.paths import config_dir
    lee = load_gains("se3", config_dir() / "gains" / "published" / "crazyflie" / "se3.yaml")
    rotorpys = type(lee)(**{**vars(lee), "angular_velocity_feedforward": 0.0})
    vehicle, scenario = load_vehicle("rotorpy:crazyflie"), scenario_from_dict({"name": "calm"})
    flight = Flight(plant="rotorpy", vehicle="crazyflie", controller="se3", duration=10.0)
    traj = flight.load_trajectory()

    def ours(gains):
        sim = Simulator(scenario, vehicle, 0.01, "rotorpy")
        side = ControlSide(scenario, flight.control_options(), gains, vehicle)
        states = [dict(sim.plant.rp)]
        for _ in range(1000):
            odom, _ = sim.measure()
            cmd, _, _ = side.step(odom, traj.sample(sim.t))
            sim.step(cmd)
            states.append(dict(sim.plant.rp))
        return states

    fresh = Simulator(scenario, vehicle, 0.01, "rotorpy").plant
    t, state, *_ = simulate(World.empty((-50, 50, -50, 50, -50, 50)), dict(fresh.rp), fresh.body,
                            SE3Control(fresh.quad_params), OurReference(traj), fresh.wind, Imu(),
                            MotionCapture(100.0), NullEstimator(), 9.995, 0.01, 0.25, use_mocap=False,
                            terminate=False)
    assert len(t) == 1001 and np.max(np.abs(state["x"][:, 0] - 2.0)) < 2.5    # it flew the square's x leg
    mine = ours(rotorpys)
    for key in ("x", "v", "q", "w", "rotor_speeds"):
        got = np.array([s[key] for s in mine])
        assert np.max(np.abs(got - state[key])) <= 1e-9 * max(1.0, np.max(np.abs(got))), key
    assert float(lee.angular_velocity_feedforward) == 1.0           # the default: Lee et al.'s form
    assert np.max(np.abs(np.array([s["x"] for s in ours(lee)]) - state["x"])) > 1e-6
