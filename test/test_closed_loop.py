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
"""40 s closed-loop flights, headless: stability, robustness ordering, feedforward.

These fly the untuned default gains (Table 2 for R-MFC, its PD gains with alpha = Bc for
MFC, a1 = a2 = sqrt(K_ES - 1) for BS), so they do not move when `rmfc tune` rewrites
config/gains/; the tuned gains' table is in the README."""
import functools

import numpy as np
import pytest

from rmfc_ros.core.control.factory import ControlOptions, controller_spec
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.trajectories.square import SquareTrajectory
from rmfc_ros.experiments.closed_loop import simulate
from rmfc_ros.experiments.paper import PAPER_SCENARIOS as SCENARIOS
from rmfc_ros.experiments.paper import paper_value

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`


@functools.lru_cache(maxsize=None)
def flight(scenario, controller, feedforward=True):
    return simulate(load_scenario(scenario), ControlOptions(controller=controller, feedforward=feedforward),
                    gains=controller_spec(controller).gains())


@pytest.mark.parametrize("controller", ["rmfc", "mfc", "bs"])
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_stable_for_40_s(scenario, controller):
    log = flight(scenario, controller)
    assert len(log.t) == 4001 and log.t[-1] == pytest.approx(40.0)
    err = np.abs(log.q_ref[:, :3] - log.q_true[:, :3])
    assert err.max() < 0.5                         # never far from the square
    assert np.all(np.abs(log.q_true[:, 3:5]) < 0.6)  # attitude bounded
    assert np.all(np.isfinite(log.cmd))
    # lands on the end point; BS, with no integral action, sags under the payload
    end_tol = 0.25 if controller == "bs" and scenario == "payload" else 0.05
    assert np.abs(log.q_ref[-1, :3] - log.q_true[-1, :3]).max() < end_tol


def test_backstepping_degrades_under_payload_rmfc_does_not():
    bs_basic, bs_payload = flight("basic", "bs").ise(), flight("payload", "bs").ise()
    rmfc_payload = flight("payload", "rmfc").ise()
    assert bs_payload > 4 * bs_basic
    assert rmfc_payload < bs_payload / 10


def test_backstepping_degrades_under_wind_rmfc_does_not():
    assert flight("wind", "bs").ise() > 4 * flight("basic", "bs").ise()
    assert flight("wind", "rmfc").ise() < 2 * flight("basic", "rmfc").ise()


@pytest.mark.parametrize("scenario", ["basic", "payload", "wind"])
def test_feedforward_off_tracks_worse(scenario):
    """docs/paper/READING.md: eq. 31 without chi_r'' only covers constant references."""
    on, off = flight(scenario, "rmfc").ise(), flight(scenario, "rmfc", feedforward=False).ise()
    assert off > 5 * on


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_rmfc_at_or_below_paper_ise(scenario):
    assert flight(scenario, "rmfc").ise() <= paper_value(scenario, "rmfc")[0]


@pytest.mark.parametrize("scenario", ["basic", "uncertainty", "noise", "wind"])
def test_rmfc_isci_within_3_percent_of_paper(scenario):
    """Where the scenario matches the text (payload does not: docs/paper/READING.md)."""
    ours, paper = flight(scenario, "rmfc").isci(), paper_value(scenario, "rmfc")[1]
    assert abs(ours / paper - 1) < 0.03


def test_rmfc_estimate_follows_the_wind():
    log = flight("wind", "rmfc")
    gust = (log.t > 12) & (log.t < 30)
    err = log.estimate[gust, :3] - log.true_disturbance[gust, :3]
    assert np.sqrt(np.mean(err ** 2)) < 0.1 * np.sqrt(np.mean(log.true_disturbance[gust, :3] ** 2)) + 0.05


def test_the_as_printed_profile_takes_its_kappa_from_the_vehicle_flown():
    """R-MFC's literal eq. 8 gain kappa = 3 Bc is the Bc of the table's vehicle: a
    Crazyflie table's as-printed flights had the AR.Drone's (Bc 16x smaller)."""
    from rmfc_ros.core.model import NominalModel
    from rmfc_ros.core.vehicles import load_vehicle
    from rmfc_ros.experiments.runs import table_runs
    for vehicle in ("ardrone", "crazyflie"):
        (spec,) = [s for s in table_runs(("basic",), ("rmfc",), runs=1, profiles=("as printed",), noise_levels=(),
                                         vehicle=vehicle)]
        bc = NominalModel(load_vehicle(vehicle).model_params()).input_gain
        assert np.allclose(spec.gains.kappa, 3.0 * bc, rtol=1e-12), vehicle


def test_a_fast_square_flies_instead_of_climbing_away():
    """T = 2.5 s asks to decelerate downward faster than g; |U| made it climb and diverge
    at 3.3 s."""
    log = simulate(load_scenario("basic"), ControlOptions(controller="rmfc"), trajectory=SquareTrajectory(T=2.5))
    assert not log.diverged
    assert np.abs(log.q_true[:, :3] - log.q_ref[:, :3]).max() < 1.5
