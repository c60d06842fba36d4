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
"""Registries and their contracts: every controller x vehicle x trajectory flies headless,
one case of each new kind flies through ROS as it does headless, the layers import as
documented, and the params files hold the declared defaults."""
import subprocess
import sys
import textwrap
from functools import lru_cache

import numpy as np
import pytest

from rmfc_ros.core.control.factory import ControlOptions, controllers
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.scenario import load_scenario
from rmfc_ros.core.trajectories import available_trajectories, kinds, load_trajectory
from rmfc_ros.core.trajectories.square import SquareTrajectory
from rmfc_ros.core.vehicles import available_vehicles, load_vehicle
from rmfc_ros.experiments.closed_loop import simulate

CONTROLLERS = list(controllers())
VEHICLES = available_vehicles()
HOVER = SquareTrajectory(Lr=0.0, duration=3.0)
STEP = SquareTrajectory(T=4.0, Lr=1.0, t1=(0.5, 0.5, 0.5), t3=(50.0, 50.0, 50.0), duration=5.0)


def test_the_registries_hold_what_the_issue_names():
    assert {"rmfc", "mfc", "bs", "pd"} <= set(CONTROLLERS)
    assert {"square", "circle", "figure8", "helix", "waypoints", "samples"} <= set(kinds())
    assert {"ardrone", "crazyflie", "f450"} <= set(VEHICLES)
    for v in VEHICLES:
        assert load_vehicle(v).source, f"{v}.yaml must say where its numbers come from"


# the laws that lose the undisturbed 1 m step on a lagged vehicle's own gains (README, Extending)


def listed_losses(law: str) -> dict:
    """{(vehicle, case): why} of what `law`'s default gains are said to lose: each
    vehicle file's `loses:` for the law, and the law's gains file's for each vehicle (a
    new law lists its own, a new vehicle its own: each is one file). A case: a shipped
    scenario, "step", or "step+<disturbance key>"."""
    from rmfc_ros.core.control.factory import file_loses
    out = {}
    for vehicle, case, why in [(v, c, w) for v in VEHICLES for name, c, w in load_vehicle(v).loses if name == law]:
        out[(vehicle, case)] = why
    for vehicle, case, why in file_loses(law):
        assert (vehicle, case) not in out, f"{law} on {vehicle}, {case}: in both files"
        out[(vehicle, case)] = why
    return out


def flown(controller, vehicle, traj, scenario=None, duration=None):
    """The headless flight of a law on a vehicle with the gains tuned on it (Flight.gains)."""
    own = Flight(controller=controller, vehicle=vehicle)
    return simulate(scenario or load_scenario("basic"), own.control_options(), own.gains(),
                    vehicle=load_vehicle(vehicle), trajectory=traj, duration=duration)


@pytest.mark.contract
@pytest.mark.parametrize("vehicle", VEHICLES)
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_every_controller_flies_every_vehicle_in_hover_and_a_step(controller, vehicle):
    for traj, bound in ((HOVER, 1e-3), (STEP, 0.3)):
        log = flown(controller, vehicle, traj)
        error = np.abs(log.q_true[:, :3] - log.q_ref[:, :3]).max()
        flies = not log.diverged and np.isfinite(log.cmd).all() and error < bound
        assert flies != (traj is STEP and (vehicle, "step") in listed_losses(controller)), (controller, vehicle, error)


@pytest.mark.contract
@pytest.mark.parametrize("trajectory", [t for t in available_trajectories()])
@pytest.mark.parametrize("vehicle", VEHICLES)
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_every_controller_tracks_every_trajectory_on_every_vehicle(controller, vehicle, trajectory):
    if (vehicle, "basic") in listed_losses(controller):
        pytest.skip(f"{controller}'s default gains lose basic on the {vehicle} (its file says why)")
    log = flown(controller, vehicle, load_trajectory(trajectory), duration=8.0)
    assert not log.diverged
    assert np.isfinite(log.cmd).all()
    assert np.abs(log.q_true[:, :3] - log.q_ref[:, :3]).max() < 0.3


def test_a_vehicle_file_is_the_controller_model_too():
    """The bug: a heavier plant was controlled with the AR.Drone's model and reproduced the
    payload row. A heavier *vehicle* is known to its controller and flies like basic."""
    ardrone = load_vehicle("ardrone")
    heavy = ardrone.replace(m=ardrone.m * 1.5, name="heavy")
    opts = ControlOptions(controller="bs")
    basic = simulate(load_scenario("basic"), opts).ise()
    payload = simulate(load_scenario("payload"), opts).ise()
    known = simulate(load_scenario("basic"), opts, vehicle=heavy).ise()
    assert known < 0.1 * payload and known < 10 * basic


def test_a_vehicle_file_may_say_mass_and_inertia(tmp_path):
    import yaml

    from rmfc_ros.core.validation import ConfigError
    from rmfc_ros.core.vehicles import vehicle_to_dict
    d = vehicle_to_dict(load_vehicle("crazyflie"))
    long = {k: v for k, v in d.items() if k not in ("m", "Ix", "Iy", "Iz")}
    long.update(mass=d["m"], inertia=[d["Ix"], d["Iy"], d["Iz"]])
    (tmp_path / "cf.yaml").write_text(yaml.safe_dump(long))
    assert load_vehicle(str(tmp_path / "cf.yaml")) == load_vehicle("crazyflie")
    for bad, why in (({**long, "m": 1.0}, "mass and m both given"),
                     ({**long, "inertia": [1.0, 2.0]}, "inertia must be [Ix, Iy, Iz]")):
        (tmp_path / "bad.yaml").write_text(yaml.safe_dump(bad))
        with pytest.raises(ConfigError, match=why.replace("[", r"\[").replace("]", r"\]")):
            load_vehicle.__wrapped__(str(tmp_path / "bad.yaml"))


def test_the_core_and_the_headless_route_import_without_rclpy(tmp_path):
    csv = tmp_path / "short.csv"
    csv.write_text("t,x,y,z\n0,0,0,0\n2,0,0,0.5\n")
    code = textwrap.dedent(f"""
        import importlib, pkgutil, sys
        class Block:
            def find_spec(self, name, path=None, target=None):
                if name.split('.')[0] in ('rclpy', 'rcl_interfaces', 'nav_msgs', 'geometry_msgs'):
                    raise ImportError('rclpy is blocked in this test')
        sys.meta_path.insert(0, Block())
        import rmfc_ros.core
        for m in pkgutil.walk_packages(rmfc_ros.core.__path__, 'rmfc_ros.core.'):
            importlib.import_module(m.name)
        import rmfc_ros.plant.paper, rmfc_ros.plant.simulator
        import rmfc_ros.experiments.closed_loop, rmfc_ros.experiments.runs, rmfc_ros.experiments.tuning
        from rmfc_ros.cli import main
        sys.exit(main(['run', '--headless', '--trajectory', {str(csv)!r}]))
    """)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "ISE=" in p.stdout


@pytest.mark.contract
def test_cli_choices_and_table_labels_come_from_the_registry():
    from rmfc_ros.cli.commands import build_parser
    from rmfc_ros.experiments.runs import table_runs
    from rmfc_ros.experiments.table import label
    run = next(a for a in build_parser()._subparsers._group_actions[0].choices["run"]._actions
               if a.dest == "controller")
    assert list(run.choices) == CONTROLLERS
    assert {r.controller for r in table_runs(["basic"], runs=1, noise_levels=())} == set(CONTROLLERS)
    for c in CONTROLLERS:
        assert label(c) == controllers()[c].label


@pytest.mark.contract
def test_every_name_the_readme_lists_is_registered():
    """The README names the shipped pieces; `rmfc list` (from the registries) is the whole
    list, so a new law's file needs no README line, and a name dropped from a registry
    cannot stay in the README."""
    import re
    from pathlib import Path

    from rmfc_ros.stack.registries import REGISTRIES
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    listed = readme.split("## What is in it", 1)[1].split("\n\n", 2)[1]
    names = {n for n in re.findall(r"`([a-z0-9_]+)`", listed)}
    registered = {n for r in REGISTRIES.values() for n in r.entries()}
    assert len(names) > 20 and names <= registered, sorted(names - registered)


@pytest.mark.contract
def test_rmfc_list_shows_every_entry_of_every_registry_once_with_a_line_each():
    """One table of registries (stack.registries) is what `rmfc list` prints and what its
    `kind` argument accepts: a kind added there is listed, a kind dropped is refused."""
    import subprocess
    import sys

    from rmfc_ros.stack.registries import REGISTRIES
    out = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "list"], capture_output=True, text=True,
                         timeout=120, check=True).stdout
    kinds = [line[:-1] for line in out.splitlines() if not line.startswith(" ")]
    assert kinds == list(REGISTRIES) and {"plants", "nodes"} <= set(kinds)
    for kind, reg in REGISTRIES.items():
        block = out.split(f"{kind}:\n", 1)[1].split("\n", len(reg.entries()))[:len(reg.entries())]
        assert [line.split()[0] for line in block] == list(reg.entries()), (kind, block)
        assert all(len(line.split()) >= 2 for line in block), (kind, block)   # a line about each
    assert "rotorpy" in out.split("plants:", 1)[1] and "plant_node" in out.split("nodes:", 1)[1]


def test_a_namespaced_node_takes_a_params_file():
    import rclpy

    from rmfc_ros.core.paths import config_dir
    from rmfc_ros.ros.nodes.trajectory_node import TrajectoryNode
    f = config_dir() / "trajectory.yaml"
    ctx = rclpy.Context()
    rclpy.init(context=ctx, args=["--ros-args", "--params-file", str(f), "-r", "__ns:=/uav3",
                                  "-p", "trajectory:=figure8"])
    try:
        node = TrajectoryNode(context=ctx)
        assert node.get_namespace() == "/uav3"
        assert type(node.traj).__name__ == "Figure8Trajectory"
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


@pytest.mark.parametrize("controller, trajectory, vehicle, scenario, duration", [
    ("rmfc", "figure8", "crazyflie", "basic", None),      # the README's example, whole flight
    ("pd", "waypoints", "f450", "gusty", 8.0),            # a new law, kind, vehicle and disturbances
])
def test_a_new_kind_through_ros_equals_headless(tmp_path, controller, trajectory, vehicle, scenario, duration):
    from rmfc_ros.experiments.closed_loop import fly
    from rmfc_ros.experiments.score import bag_series
    from rmfc_ros.stack.inprocess import run_stack
    bag = tmp_path / "run"
    flight = Flight(scenario=scenario, controller=controller, duration=duration or 0.0, vehicle=vehicle,
                    trajectory=trajectory)
    info = run_stack(flight, bag)
    assert info["done"], info.get("error")
    s = bag_series(bag)
    log = fly(flight)
    assert len(s["t"]) == len(log.t)
    np.testing.assert_allclose(s["q_true"], log.q_true, atol=1e-9, rtol=0)
    np.testing.assert_allclose(s["cmd"], log.cmd, atol=1e-9, rtol=0)


def _disturbance_cases() -> dict:
    from rmfc_ros.core import disturbances
    return {k: getattr(cls, "EXAMPLE", {}) for k, cls in disturbances.registry().items()}


DISTURBANCE_CASES = _disturbance_cases()


@pytest.mark.contract
def test_every_registered_disturbance_builds_from_its_example():
    from rmfc_ros.core.scenario import scenario_from_dict
    for key, params in DISTURBANCE_CASES.items():
        sc = scenario_from_dict({"name": key, key: params})
        assert list(sc.disturbances) == [key] and len(sc.build()) == 1


@pytest.mark.contract
def test_every_listed_loss_is_a_case_the_tests_fly():
    """A misspelt case in a `loses:` would be held to no flight: each names a registered
    law, a shipped vehicle, and a shipped scenario, the step, or the step through a
    registered disturbance."""
    from rmfc_ros.core.scenario import available_scenarios
    cases = {*available_scenarios(), "step", *(f"step+{k}" for k in DISTURBANCE_CASES)}
    for v in VEHICLES:
        for law, case, _ in load_vehicle(v).loses:
            assert law in CONTROLLERS and case in cases, (v, law, case)
    for law in CONTROLLERS:
        for vehicle, case in listed_losses(law):
            assert vehicle in VEHICLES and case in cases, (law, vehicle, case)


@pytest.mark.contract
@pytest.mark.parametrize("key", sorted(DISTURBANCE_CASES))
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_every_controller_flies_through_every_disturbance_or_is_listed_as_losing_it(controller, key):
    from rmfc_ros.core.scenario import scenario_from_dict
    sc = scenario_from_dict({"name": key, "seed": 3, key: DISTURBANCE_CASES[key]})
    for vehicle in VEHICLES:
        log = flown(controller, vehicle, STEP, sc)
        error = float(np.abs(log.q_true[:, :3] - log.q_ref[:, :3]).max())
        flies = not log.diverged and np.isfinite(log.cmd).all() and error < 0.5
        listed = listed_losses(controller)    # one that loses the step loses it through anything
        loses = (vehicle, "step") in listed or (vehicle, f"step+{key}") in listed
        assert flies != loses, (controller, key, vehicle, error)


def test_rmfc_run_reads_a_params_file(tmp_path):
    """A params file changes what the nodes do (here the controller's tilt limit), under
    the run's own flags; a missing one is one line and exit 2."""
    from rmfc_ros.cli import main
    missing = main(["run", "--params-file", str(tmp_path / "none.yaml"), "--bag", str(tmp_path / "b0")])
    assert missing == 2 and not (tmp_path / "b0").exists()
    f = tmp_path / "p.yaml"
    f.write_text("/**:\n  ros__parameters:\n    max_tilt: 0.05\n    controller: mfc\n")
    from rmfc_ros.experiments.score import bag_series
    from rmfc_ros.stack.inprocess import run_stack
    info = run_stack(Flight(duration=8.0), tmp_path / "b1", params_files=(str(f),))
    assert info["done"]
    s = bag_series(tmp_path / "b1")
    # the controller stayed R-MFC (the run's own parameter wins) but tilts at most 0.05 rad
    assert np.abs(s["q_true"][:, 3:5]).max() < 0.08
    log = simulate(load_scenario("basic"), ControlOptions(controller="rmfc", max_tilt=0.05), duration=8.0)
    np.testing.assert_allclose(s["cmd"], log.cmd, atol=1e-9, rtol=0)


@lru_cache(maxsize=None)
def lost_defaults(law: str) -> dict:
    """{(vehicle, scenario): why} of every shipped scenario `law` loses on every shipped
    vehicle's default gains (Flight's: the vehicle's file, else config/gains/<law>.yaml),
    40 s of the square on the batched core, by the tables' rule: diverged, or RMS error
    over 1 m. One batch per set of disturbance keys (basic, payload, ... share one)."""
    from collections import defaultdict

    from rmfc_ros.core import metrics
    from rmfc_ros.core.scenario import available_scenarios
    from rmfc_ros.experiments.batch import batch_key, fly_batch
    groups = defaultdict(list)
    for v in VEHICLES:
        for sc in available_scenarios():
            f = Flight(scenario=sc, controller=law, vehicle=v)
            groups[(batch_key(f), tuple(load_scenario(sc).disturbances))].append(f)
    out = {}
    for fs in groups.values():
        r = fly_batch(fs)
        for f, ise, diverged, t_end in zip(fs, r.ise, r.diverged, r.t_end):
            rms = metrics.rms_error(float(ise), f.seconds)
            if diverged or not rms <= metrics.LOST_RMS_M:
                out[(f.vehicle, f.scenario)] = (f"diverged at t={float(t_end):.1f} s" if diverged else
                                                f"RMS error {rms:.2f} m")
    return out


@pytest.mark.contract
@pytest.mark.parametrize("vehicle", VEHICLES)
@pytest.mark.parametrize("law", [pytest.param(c, marks=pytest.mark.xdist_group(f"defaults-{c}")) for c in CONTROLLERS])
def test_every_default_flies_every_shipped_scenario_or_its_vehicle_file_says_it_loses_it(law, vehicle):
    """A user's first try of a law on a shipped scenario and vehicle never diverges
    unannounced: the vehicle's file (or the law's gains file) names every case its
    default gains lose, with why; a case that starts or stops losing fails here until the
    file says so."""
    lost = {k: why for k, why in lost_defaults(law).items() if k[0] == vehicle}   # one batch a law
    listed = {k: why for k, why in listed_losses(law).items() if k[0] == vehicle and not k[1].startswith("step")}
    assert set(lost) == set(listed), {"lost, not listed": {k: lost[k] for k in sorted(set(lost) - set(listed))},
                                      "listed, flies": sorted(set(listed) - set(lost))}


def _plugins(tmp_path, monkeypatch, name: str, files: dict):
    """A package of plug-in modules, importable, as a kind's folder is."""
    pkg = tmp_path / name
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    for mod, text in files.items():
        (pkg / f"{mod}.py").write_text(textwrap.dedent(text))
    monkeypatch.syspath_prepend(str(tmp_path))
    import importlib
    return importlib.import_module(name)


LAW = """
    from dataclasses import dataclass
    from rmfc_ros.core.control.base import CascadeController, ControllerSpec
    @dataclass
    class G:
        kp: float = 1.0
    class L(CascadeController):
        name = "bad"
        def position_law(self, e, e_dot, acc_r, est):
            return e
        def attitude_law(self, e, e_dot, acc_r, eta_dot, est):
            return e
    SPEC = ControllerSpec("bad", "Bad", L, G, tuned=("kp",))
"""
NO_ATTITUDE = LAW.replace("def attitude_law", "def attitude_lw")


@pytest.mark.parametrize("case, text, says", [
    ("no attitude law", NO_ATTITUDE, "controller L does not implement attitude_law"),
    ("a gain without a default", LAW.replace("kp: float = 1.0", "kp: float"), "field 'kp' has no default"),
    ("a tuned field it lacks", LAW.replace('tuned=("kp",)', 'tuned=("kd",)'), "tunes 'kd', not a field of G"),
    ("a syntax error", "def f(:\n", "cannot be imported: SyntaxError"),
])
def test_a_broken_law_file_is_one_line_naming_the_file_and_what_it_lacks(tmp_path, monkeypatch, case, text, says):
    from rmfc_ros.core.control.factory import check_spec
    from rmfc_ros.core.registry import discover
    from rmfc_ros.core.validation import ConfigError
    pkg = _plugins(tmp_path, monkeypatch, f"laws_{abs(hash(case))}", {"bad": text})
    pick = lambda mod: [(mod.SPEC.name, mod.SPEC)]   # noqa: E731
    with pytest.raises(ConfigError) as e:
        discover(pkg, pick, check_spec)
    assert str(e.value).startswith(str(tmp_path)) and "bad.py" in str(e.value) and says in str(e.value)
    assert "\n" not in str(e.value)


def test_a_trajectory_without_sample_and_two_entries_of_one_name_are_refused_naming_the_files(tmp_path, monkeypatch):
    from rmfc_ros.core.registry import defined_here, discover
    from rmfc_ros.core.trajectories import check_trajectory
    from rmfc_ros.core.trajectories.base import Trajectory
    from rmfc_ros.core.validation import ConfigError
    body = """
        from dataclasses import dataclass
        from rmfc_ros.core.trajectories.base import Trajectory
        @dataclass(frozen=True)
        class T(Trajectory):
            KIND = "wobble"
            duration: float = 10.0
    """
    pick = lambda mod: [(c.KIND, c) for c in defined_here(mod, lambda c: issubclass(c, Trajectory) and c.KIND)]  # noqa
    pkg = _plugins(tmp_path, monkeypatch, "traj_a", {"wobble": body})
    with pytest.raises(ConfigError, match=r"wobble\.py: trajectory T \(KIND 'wobble'\) does not implement sample"):
        discover(pkg, pick, check_trajectory)
    good = body.rstrip(" ") + "            def sample(self, t):\n                return None\n"
    pkg = _plugins(tmp_path, monkeypatch, "traj_b", {"a": good, "b": good})
    with pytest.raises(ConfigError, match=r"b\.py: 'wobble' is registered by .*a\.py already"):
        discover(pkg, pick, check_trajectory)
