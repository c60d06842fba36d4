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
"""Disturbances beyond the paper and vehicles as data."""
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import quad

from rmfc_ros.core.disturbances.delay import MeasurementDelay
from rmfc_ros.core.disturbances.gust import GustBatch, WindGust
from rmfc_ros.core.disturbances.noise import SensorNoise
from rmfc_ros.core.disturbances.turbulence import DrydenTurbulence, dryden_scales
from rmfc_ros.core.scenario import load_scenario, scenario_from_dict
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle, vehicle_from_dict
from rmfc_ros.plant.paper import Quadrotor
from rmfc_ros.plant.paper_batch import BatchPlant
from rmfc_ros.plant.simulator import Simulator

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`


def test_dryden_field_has_its_standard_deviations_and_is_seeded():
    d = DrydenTurbulence(w20=7.7, altitude=2.0, mean_wind=(3.0, 0.0, 0.0), _scenario_seed=4)
    v = np.array([d.gust(t) for t in np.arange(0.0, 600.0, 0.05)])
    sigma, _ = dryden_scales(7.7, 2.0)
    np.testing.assert_allclose(v.std(axis=0), sigma, rtol=0.15)
    again = DrydenTurbulence(w20=7.7, altitude=2.0, mean_wind=(3.0, 0.0, 0.0), _scenario_seed=4)
    assert np.array_equal(again.gust(12.345), d.gust(12.345))
    other = DrydenTurbulence(w20=7.7, altitude=2.0, mean_wind=(3.0, 0.0, 0.0), _scenario_seed=5)
    assert not np.array_equal(other.gust(12.345), d.gust(12.345))


def test_the_dryden_filters_are_mil_f_8785cs_and_mil_hdbk_1797s_alike():
    """turbulence.py cited MIL-HDBK-1797's scales (L_w = h / 2, L_v = L_u / 2) and used
    MIL-F-8785C's (L_w = h, L_v = L_u): the two write the same spectra, and the field's
    filters have 8785C's time constants L / V."""
    V, step = 3.0, 0.0025
    s8, L8 = dryden_scales(7.7, 20.0)
    s7, L7 = dryden_scales(7.7, 20.0, standard="1797")
    assert np.allclose(L7, [L8[0], L8[1] / 2, L8[2] / 2]) and np.array_equal(s7, s8)
    s = 1j * np.logspace(-2, 2, 60)
    for i in (1, 2):
        tau8, tau7 = L8[i] / V, 2 * L7[i] / V
        h8785 = s8[i] * np.sqrt(L8[i] / (np.pi * V)) * (1 + np.sqrt(3) * tau8 * s) / (1 + tau8 * s) ** 2
        h1797 = s7[i] * np.sqrt(2 * L7[i] / (np.pi * V)) * (1 + np.sqrt(3) * tau7 * s) / (1 + tau7 * s) ** 2
        np.testing.assert_allclose(abs(h1797), abs(h8785), rtol=1e-12)
    d = DrydenTurbulence(w20=7.7, altitude=20.0, airspeed=V, step=step)
    for (Ad, _, _, _), L in zip(d.filters, L8):
        np.testing.assert_allclose(np.linalg.eigvals(Ad), np.exp(-step * V / L), rtol=1e-6)
    with pytest.raises(ConfigError, match="8785C"):
        dryden_scales(7.7, 20.0, standard="1797b")


def test_a_steady_wind_pushes_through_the_vehicles_drag():
    sc = scenario_from_dict({"name": "w", "air_wind": {"velocity": [5.0, 0.0, 0.0], "ramp": 0.01}})
    sim = Simulator(sc, load_vehicle("f450"))
    hover = np.array([1.5 * 9.81, 0.0, 0.0, 0.0])
    for _ in range(100):
        sim.step(hover)
    # F = Kft (w - v) along x, so a vehicle at rest accelerates downwind
    assert sim.plant.state[3] > 0.2 and abs(sim.plant.state[4]) < 1e-9


def test_noise_reaches_velocity_and_rates_and_the_pose_stream_is_the_papers():
    a = SensorNoise(amplitude=0.02, _scenario_seed=1)
    b = SensorNoise(amplitude=0.02, velocity=0.1, rates=0.05, _scenario_seed=1)
    p, e, v, w = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    pa, ea, va, wa = a.measure(p, e, v, w)
    pb, eb, vb, wb = b.measure(p, e, v, w)
    assert np.array_equal(pa, pb) and np.array_equal(ea, eb)        # same eq. 37 draws
    np.testing.assert_array_equal(pa, 0.02 * np.random.default_rng(1).random(6)[:3])
    assert not va.any() and vb.any() and wb.any()


def test_a_delay_reports_the_state_n_samples_old():
    d = MeasurementDelay(samples=2)
    out = [d.measure(np.full(3, k), np.zeros(3), np.zeros(3), np.zeros(3))[0][0] for k in range(6)]
    assert out == [0, 0, 0, 1, 2, 3]


@pytest.mark.parametrize("data, word", [
    ({"name": "x", "noise": {"amplitud": 0.1}}, "amplitud"),
    ({"name": "x", "turbulence": {"w20": -1}}, "w20"),
    ({"name": "x", "delay": {"samples": 1.5}}, "samples"),
    ({"name": "x", "gust": {}}, "gust"),
])
def test_every_scenario_key_is_checked(data, word):
    with pytest.raises(ConfigError, match=word):
        scenario_from_dict(data)


def test_the_ardrone_mixer_is_the_papers_plus_frame():
    v = load_vehicle("ardrone")
    b, d, l = v.thrust_coeff, v.drag_coeff, v.arm   # noqa: E741 (the paper's l)
    np.testing.assert_allclose(v.mixer(), [[b, b, b, b], [0, -l * b, 0, l * b], [-l * b, 0, l * b, 0],
                                           [-d, d, -d, d]], rtol=1e-15, atol=0)


def test_an_x_frame_rolls_with_the_rotors_on_its_left():
    v = load_vehicle("crazyflie")
    A = v.mixer()
    # rotors 1 (front-left) and 4 (back-left) lift the left side: +roll about x (FLU)
    assert A[1, 0] > 0 and A[1, 3] > 0 and A[1, 1] < 0 and A[1, 2] < 0
    assert abs(np.linalg.det(A)) > 0


def test_a_vehicle_file_with_an_unknown_key_is_refused():
    with pytest.raises(ConfigError, match="mass"):
        vehicle_from_dict({"name": "v", "mass": 1.0, "m": 1.0, "Ix": 1, "Iy": 1, "Iz": 1,
                           "thrust_coeff": 1e-6, "drag_coeff": 1e-8, "arm": 0.2})


@pytest.mark.parametrize("batched", [False, True])
def test_a_gust_is_integrated_over_every_step_it_covers_and_no_other(batched):
    """Eq. 38's gust acts for t_start < t <= t_end. Over the step [10, 10.01] it adds its
    integral to the velocity; sampled at 10 s exactly, RK4's first stage saw none of it (a
    sixth of a substep lost). Over [20, 20.01], after a t_end of 20 s, it adds nothing."""
    gust = WindGust(t_end=20.0)
    vehicle = load_vehicle()
    hover = np.array([vehicle.m * vehicle.g, 0.0, 0.0, 0.0])

    def dv(accel, t):
        if batched:
            plant = BatchPlant([vehicle], [vehicle.m], accel=accel and GustBatch([gust]).accel)
            plant.step(hover[None, :], t, 0.01)
            return plant.state[0, 3:6]
        plant = Quadrotor(vehicle, accel=accel)
        plant.step(hover, t, 0.01)
        return plant.state[3:6]

    exact = quad(gust.magnitude, 10.0, 10.01, epsabs=1e-14)[0] * np.asarray(gust.sign)
    assert np.allclose(dv(gust.accel, 10.0) - dv(None, 10.0), exact, rtol=1e-5, atol=1e-12)
    assert np.allclose(dv(gust.accel, 20.0) - dv(None, 20.0), 0.0, atol=1e-12)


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
