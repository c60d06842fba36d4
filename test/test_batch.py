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
"""The batched core: vehicle i of a batch equals the scalar run of the same case."""
from dataclasses import replace

import numpy as np
import pytest

from rmfc_ros.core.control.factory import ControlOptions, controller_spec, controllers, load_gains
from rmfc_ros.core.scenario import scenario_from_dict
from rmfc_ros.core.trajectories import load_trajectory
from rmfc_ros.core.vehicles import load_vehicle
from rmfc_ros.experiments.batch import Case, simulate_batch
from rmfc_ros.experiments.closed_loop import simulate

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`

DISTURBANCES = {"none": {}, "wind": {"wind": {}}, "turbulence": {"turbulence": {"w20": 15.4, "mean_wind": [2.0, 0, 0]}},
                "air_wind": {"air_wind": {"velocity": [4.0, 1.0, 0.0]}},
                "noise": {"noise": {"amplitude": 0.001, "velocity": 0.005, "rates": 0.002, "distribution": "normal"}},
                "delay": {"delay": {"samples": 2}, "noise": {"amplitude": 0.002}}}


def cases(controller, kind):
    """Three different flights: vehicles, masses, model errors, gains, seeds."""
    out = []
    base = load_gains(controller)
    for i, (vehicle, payload, inertia) in enumerate((("ardrone", 1.0, 1.0), ("ardrone", 1.3, 0.7), ("f450", 1.1, 1.2))):
        sc = scenario_from_dict({"name": kind, "seed": 10 + i, "payload_mass_factor": payload,
                                 "model_inertia_factor": inertia, **DISTURBANCES[kind]})
        tuned = controller_spec(controller).tuned
        g = type(base)(**{k: (np.asarray(getattr(base, k)) * (1 + 0.05 * i if k in tuned else 1.0)).tolist()
                          for k in vars(base)})
        # the AR.Drone's gains on the F450's 50 ms motor lag near divergence, where rounding
        # parts the routes: the lag has its own test (test_motor_lag_in_a_batch_is_the_scalar_run)
        out.append(Case(sc, replace(load_vehicle(vehicle), motor_time_constant=0.0), g))
    return out


@pytest.mark.parametrize("kind", sorted(DISTURBANCES))
@pytest.mark.parametrize("controller", list(controllers()))
def test_vehicle_i_of_a_batch_is_the_scalar_run(controller, kind):
    opts = ControlOptions(controller=controller)
    traj = load_trajectory("square")
    cs = cases(controller, kind)
    out = simulate_batch(cs, opts, traj, duration=12.0, log=True)
    for i, c in enumerate(cs):
        log = simulate(c.scenario, opts, c.gains, vehicle=c.vehicle, trajectory=traj, duration=12.0)
        assert log.diverged == out.diverged[i]
        n = len(log.t)
        np.testing.assert_allclose(out.log["q_true"][i, :n], log.q_true, atol=1e-9, rtol=0)
        np.testing.assert_allclose(out.log["cmd"][i, :n], log.cmd, atol=1e-8, rtol=0)
        assert out.ise[i] == pytest.approx(log.ise(), rel=1e-9, abs=1e-15)
        assert out.isci[i] == pytest.approx(log.isci(), rel=1e-9)
        assert out.fitness[i] == pytest.approx(log.fitness(), rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("controller", ["rmfc", "bs", "indi"])
def test_motor_lag_in_a_batch_is_the_scalar_run(controller):
    """Rotors that lag their command (first order, each vehicle its time constant, one
    vehicle without) fly as the scalar plant's, which integrates the rotor speeds too.
    (At 50 ms the F450 under R-MFC or INDI nearly diverges, 3-7 m of error, and the two
    routes part at 1e-5 m: rounding grown by a loop near its limit, not a difference.)"""
    opts = ControlOptions(controller=controller)
    traj = load_trajectory("square")
    cs = [Case(c.scenario, replace(c.vehicle, motor_time_constant=tau), c.gains)
          for c, tau in zip(cases(controller, "wind"), (0.02, 0.0, 0.03))]
    out = simulate_batch(cs, opts, traj, duration=12.0, log=True)
    rms = []
    for i, c in enumerate(cs):
        log = simulate(c.scenario, opts, c.gains, vehicle=c.vehicle, trajectory=traj, duration=12.0)
        assert not log.diverged and not out.diverged[i]
        np.testing.assert_allclose(out.log["q_true"][i], log.q_true, atol=1e-9, rtol=0)
        assert out.ise[i] == pytest.approx(log.ise(), rel=1e-9, abs=1e-15)
        rms.append(log.ise())
    lagless = simulate(cs[0].scenario, opts, cs[0].gains, vehicle=replace(cs[0].vehicle, motor_time_constant=0.0),
                       trajectory=traj, duration=12.0)
    assert rms[0] != lagless.ise()          # the lag changes the flight


def test_a_diverging_vehicle_stops_counting_where_the_scalar_run_stops():
    from rmfc_ros.core.scenario import load_scenario
    opts = ControlOptions(controller="rmfc", estimator_mode="literal")   # kappa = 0: unstable
    cs = [Case(load_scenario("basic")), Case(load_scenario("basic"))]
    out = simulate_batch(cs, opts, duration=40.0)
    log = simulate(load_scenario("basic"), opts)
    assert log.diverged and out.diverged.all()
    assert out.t_end[0] == pytest.approx(log.t[-1])
    assert out.ise[0] == pytest.approx(log.ise(), rel=1e-9)
    assert out.isci[0] == pytest.approx(log.isci(), rel=1e-9)


def test_a_batch_refuses_what_it_cannot_share():
    from rmfc_ros.core.scenario import load_scenario
    from rmfc_ros.core.validation import ConfigError
    with pytest.raises(ConfigError):
        simulate_batch([Case(load_scenario("basic")), Case(load_scenario("wind"))])
    with pytest.raises(ConfigError):
        simulate_batch([])
    assert controller_spec("rmfc")
