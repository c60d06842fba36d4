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
"""The Flight value every entry point takes: checked when made (one ConfigError line),
frozen, its duration resolved from the trajectory, and the same flight whichever route
flies it (headless, batched, the nodes' parameters)."""
import dataclasses
import pickle

import numpy as np
import pytest
import yaml

from rmfc_ros.core.control.factory import BUILTIN_OPTIONS, ControlOptions
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle, vehicle_to_dict
from rmfc_ros.experiments.batch import fly_batch
from rmfc_ros.experiments.closed_loop import fly, simulate
from rmfc_ros.experiments.runs import table_runs
from rmfc_ros.stack.params import node_params

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`

OWN_OPTIONS = {"window_position": 15, "window_attitude": 7, "command_filter_wn": 20.0}


@pytest.mark.parametrize("bad, says", [
    ({"controller": "pid"}, "unknown controller 'pid'"),
    ({"scenario": "mars"}, "mars"),
    ({"vehicle": "no_such"}, "unknown vehicle 'no_such'"),
    ({"trajectory": "zigzag"}, "zigzag"),
    ({"duration": -1.0}, "duration must be"),
    ({"duration": float("nan")}, "duration must be"),
    ({"noise_seed": -2}, "noise seed"),
    ({"mode": "fast"}, "mode 'fast'"),
    ({"options": {"feedforwrd": False}}, "unknown controller option 'feedforwrd'"),
    ({"options": {"estimator_mode": "literal"}, "controller": "bs"}, "uses no estimator"),
    ({"draws": {"mass": 1.2}}, "unknown drawn parameter 'mass'"),
])
def test_a_bad_flight_is_one_line_before_anything_flies(bad, says):
    with pytest.raises(ConfigError, match=says) as e:
        Flight(**bad)
    assert "\n" not in str(e.value)


def test_a_flight_is_frozen_resolves_its_duration_and_pickles():
    f = Flight(trajectory="circle", options={"feedforward": False}, draws={"mass_factor": 1.1})
    assert f.duration == 0.0 and f.seconds == 30.0            # the circle's
    assert f.replace(trajectory="square").seconds == 40.0     # resolved again, not kept
    assert f.replace(duration=5.0).seconds == 5.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.controller = "bs"
    with pytest.raises(TypeError):
        f.options["feedforward"] = True
    assert pickle.loads(pickle.dumps(f)) == f                  # a pool's job


def test_a_flight_flies_the_same_headless_and_batched():
    flights = [Flight(scenario="payload", duration=6.0, draws={"mass_factor": m, "noise_seed": 3}) for m in (0.9, 1.1)]
    batch = fly_batch(flights)
    for i, f in enumerate(flights):
        log = fly(f)
        assert batch.ise[i] == pytest.approx(log.ise(), rel=1e-9, abs=1e-12)
    assert batch.ise[0] != batch.ise[1]                       # the draws act


def test_fly_is_simulate_of_the_flights_models():
    f = Flight(scenario="wind", controller="mfc", duration=8.0, noise_seed=4)
    sc, v = f.models()
    direct = simulate(load_scenario("wind").with_seed(4), ControlOptions(controller="mfc"), vehicle=v, duration=8.0)
    np.testing.assert_array_equal(fly(f).q_true, direct.q_true)
    assert sc.seed == 4


def test_a_batch_refuses_flights_that_do_not_share_a_law_and_a_trajectory():
    with pytest.raises(ConfigError, match=r"differ in controller, options \(bs, rmfc\): fly a batch per law$"):
        fly_batch([Flight(duration=1.0), Flight(controller="bs", duration=1.0)])


def test_the_options_of_a_given_gains_file_are_flown(tmp_path, gains_file_with):
    """`options:` of a gains file given with --gains FILE (or DIR, for the table and the
    sweeps) used to be ignored: only config/gains/<law>.yaml's were read."""
    own = str(gains_file_with(tmp_path / "own.yaml", OWN_OPTIONS))
    bare = str(gains_file_with(tmp_path / "bare.yaml", None))
    pick = ("window_position", "window_attitude", "command_filter_wn")
    o = Flight(gains_file=own).control_options()
    assert {k: getattr(o, k) for k in pick} == OWN_OPTIONS
    b = Flight(gains_file=bare).control_options()   # a given file without options: the built-in values
    assert {k: getattr(b, k) for k in pick} == {k: BUILTIN_OPTIONS[k] for k in pick}
    assert Flight(gains_file=own, options={"window_position": 9}).control_options().window_position == 9
    flown, plain = Flight(gains_file=own, duration=4.0), Flight(gains_file=bare, duration=4.0)
    ise = fly(flown).ise()
    assert ise != pytest.approx(fly(plain).ise(), rel=1e-3)
    assert float(fly_batch([flown]).ise[0]) == pytest.approx(ise, rel=1e-9)
    with pytest.raises(ConfigError, match="these flights differ in options$"):
        fly_batch([flown, plain])
    gains_file_with(tmp_path / "dir" / "rmfc.yaml", OWN_OPTIONS)
    spec, = table_runs(["basic"], ["rmfc"], runs=1, profiles=("full",), noise_levels=(), gains=tmp_path / "dir")
    o = spec.flight.control_options()
    assert {k: getattr(o, k) for k in pick} == OWN_OPTIONS


def test_a_vehicles_own_gains_fly_where_no_gains_file_is_given(tmp_path, gains_file_with):
    """A vehicle file's `gains:` directory holds the gains tuned on it: a flight that names
    none flies them, on every route (headless, batched, a table, the nodes' parameters); a
    law the directory lacks takes config/gains/<law>.yaml, and a given file wins."""
    own = gains_file_with(tmp_path / "tuned" / "rmfc.yaml", OWN_OPTIONS)
    body = {**vehicle_to_dict(load_vehicle("ardrone")), "gains": str(tmp_path / "tuned")}
    body.pop("name")
    (tmp_path / "v.yaml").write_text(yaml.safe_dump(body))
    vehicle = str(tmp_path / "v.yaml")
    f = Flight(vehicle=vehicle, duration=4.0)
    assert (f.gains_file, f.gains_path) == ("", str(own))
    o = f.control_options()
    assert {k: getattr(o, k) for k in OWN_OPTIONS} == OWN_OPTIONS
    assert f.replace(controller="bs").gains_path == ""          # the law's own default, not rmfc's file
    assert Flight(vehicle="ardrone").gains_path == ""
    shipped = Flight(vehicle=vehicle, duration=4.0, gains_file="config/gains/rmfc.yaml")
    assert shipped.gains_path == "config/gains/rmfc.yaml"
    ise = fly(f).ise()
    assert ise != pytest.approx(fly(shipped).ise(), rel=1e-3)   # the vehicle's gains are what flew
    assert float(fly_batch([f]).ise[0]) == pytest.approx(ise, rel=1e-9)
    spec, = table_runs(["basic"], ["rmfc"], runs=1, profiles=("full",), noise_levels=(), vehicle=vehicle)
    assert spec.flight.gains_path == str(own)
    ctrl = dict(node_params(f, None))["controller_node"]
    assert ctrl["gains_file"] == str(own)


def test_a_vehicle_whose_gains_directory_lacks_a_law_says_so_once_and_flies_the_default(tmp_path, caplog):
    import logging

    from rmfc_ros.core.paths import config_dir
    (tmp_path / "gains").mkdir()
    (tmp_path / "gains" / "bs.yaml").write_text((config_dir() / "gains" / "bs.yaml").read_text())
    d = {**vehicle_to_dict(load_vehicle("crazyflie")), "name": "cf_once", "gains": str(tmp_path / "gains")}
    (tmp_path / "cf_once.yaml").write_text(yaml.safe_dump(d))
    with caplog.at_level(logging.WARNING, logger="rmfc_ros.gains"):
        flights = [Flight(vehicle=str(tmp_path / "cf_once.yaml"), controller=law) for law in ("rmfc", "rmfc", "bs")]
    assert [f.gains_path for f in flights] == ["", "", str(tmp_path / "gains" / "bs.yaml")]
    assert [r.getMessage() for r in caplog.records] == [
        f"vehicle cf_once: {tmp_path / 'gains'} has no rmfc.yaml; rmfc flies config/gains/rmfc.yaml, tuned on the "
        "AR.Drone (rmfc tune writes one for this vehicle)"]
