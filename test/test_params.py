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
"""One parameter spec per node (its PARAMS): the declarations, the set_parameters policy,
config/<node>.yaml and the README's tables all come from it, and the generated files are
current (`make params`)."""
import subprocess
import sys

import pytest
import rclpy
import yaml
from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter

from rmfc_ros.core.control.base import gains_to_dict
from rmfc_ros.core.control.factory import load_gains
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.paths import config_dir
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle, vehicle_to_dict
from rmfc_ros.ros.control_params import control_params
from rmfc_ros.ros.params import Param, declare_params, live_parameters
from rmfc_ros.ros.qos import CLOCK_RELIABILITY_PARAMETER
from rmfc_ros.stack import paramdocs
from rmfc_ros.stack.nodes import NODES, node_class, node_spec
from rmfc_ros.stack.params import checked_params_files, node_params

KINDS = {bool: ParameterType.PARAMETER_BOOL, int: ParameterType.PARAMETER_INTEGER,
         float: ParameterType.PARAMETER_DOUBLE, str: ParameterType.PARAMETER_STRING}


@pytest.fixture
def ctx():
    c = rclpy.Context()
    rclpy.init(context=c)
    yield c
    rclpy.shutdown(context=c)


def _node(name, ctx, tmp_path, **kw):
    params = [Parameter("bag", value=str(tmp_path / "bag"))] if name == "recorder_node" else []
    return node_class(name)(context=ctx, parameter_overrides=params, **kw)


@pytest.mark.contract
def test_the_generated_params_files_and_readme_tables_are_current():
    assert paramdocs.outdated() == [], "run `make params`"


@pytest.mark.parametrize("name", list(NODES))
def test_a_node_declares_exactly_its_spec(name, ctx, tmp_path):
    node = _node(name, ctx, tmp_path, namespace="/uav7")
    try:
        spec = node_spec(name)
        declared = {p for p in node._parameters if p not in ("use_sim_time", "start_type_description_service")
                    and not p.startswith("qos_overrides.")}
        assert declared == {p.name for p in spec}
        for p in spec:
            assert node.describe_parameter(p.name).type == KINDS[type(p.default)], p.name
            if name != "recorder_node" or p.name != "bag":
                assert node.get_parameter(p.name).value == p.default, p.name
    finally:
        node.destroy_node()


@pytest.mark.parametrize("name", [n for n, e in NODES.items() if e.config])
def test_a_params_file_restates_the_spec_and_a_namespaced_node_takes_it(name, tmp_path):
    data = yaml.safe_load((config_dir() / NODES[name].config).read_text())
    assert list(data) == ["/**"]
    values = data["/**"]["ros__parameters"]
    assert values == {p.name: p.default for p in node_spec(name)}
    c = rclpy.Context()
    extra = ["-p", f"bag:={tmp_path / 'bag'}"] if name == "recorder_node" else []
    rclpy.init(context=c, args=["--ros-args", "--params-file", str(config_dir() / NODES[name].config),
                                "-r", "__ns:=/uav3", *extra])
    try:
        node = node_class(name)(context=c)
        assert node.get_namespace() == "/uav3"
        node.destroy_node()
    finally:
        rclpy.shutdown(context=c)


def test_live_parameters_apply_and_fixed_ones_are_refused(ctx, tmp_path):
    node = _node("plant_node", ctx, tmp_path)
    try:
        live = [p for p in node_spec("plant_node") if p.live]
        fixed = [p for p in node_spec("plant_node") if not p.live]
        assert {p.name for p in live} >= {"step_timeout", "abort_distance", "limits.max_speed"}
        assert node.set_parameters([Parameter("abort_distance", value=42.0)])[0].successful
        assert node.sup.abort_distance == 42.0
        assert node.set_parameters([Parameter("limits.max_speed", value=3.0)])[0].successful
        assert node.limits.max_speed == 3.0
        for p in fixed[:3]:
            r = node.set_parameters([Parameter(p.name, value=p.default)])[0]
            assert not r.successful and "fixed for the run" in r.reason
        r = node.set_parameters([Parameter("abort_distance", value=0.5)])[0]     # below its range
        assert not r.successful
    finally:
        node.destroy_node()


def test_a_spec_with_a_live_parameter_and_no_setter_is_refused(ctx):
    node = rclpy.create_node("spec_test", context=ctx)
    try:
        spec = (Param("gain", 1.0, "a live gain [1/s]", (0.0, 10.0), live=True),
                Param("mode", "a", "a choice", choices=("a", "b")))
        v = declare_params(node, spec)
        assert (v.gain, v.mode) == (1.0, "a")
        with pytest.raises(RuntimeError, match="live parameters"):
            live_parameters(node, spec, {})
        live_parameters(node, spec, {"gain": lambda x: None})
        assert not node.set_parameters([Parameter("mode", value="b")])[0].successful
    finally:
        node.destroy_node()


def test_a_bad_value_is_one_line(ctx):
    node = rclpy.create_node("spec_test2", context=ctx,
                             parameter_overrides=[Parameter("mode", value="c"), Parameter("gain", value=20)])
    try:
        with pytest.raises(ValueError, match=r"gain must be a floating-point number"):
            declare_params(node, (Param("gain", 1.0, "g", (0.0, 10.0)),))
        with pytest.raises(ValueError, match=r"mode='c' must be one of \('a', 'b'\)"):
            declare_params(node, (Param("mode", "a", "m", choices=("a", "b")),))
    finally:
        node.destroy_node()


def test_every_route_starts_the_nodes_with_the_flights_parameters(tmp_path):
    """node_params is what rmfc run, --processes and the launch files start: from the Flight."""
    flight = Flight(scenario="wind", controller="bs", vehicle="crazyflie", trajectory="circle", duration=7.0,
                    noise_seed=3, options={"feedforward": False}, mode="realtime", viz=False)
    nodes = dict(node_params(flight, tmp_path / "bag"))
    assert list(nodes) == ["recorder_node", "trajectory_node", "controller_node", "plant_node"]   # bs: no estimator
    plant = nodes["plant_node"]
    assert (plant["scenario"], plant["vehicle"], plant["trajectory"], plant["duration"], plant["noise_seed"],
            plant["mode"]) == ("wind", "crazyflie", "circle", 7.0, 3, "realtime")
    assert nodes["controller_node"]["feedforward"] is False and nodes["controller_node"]["controller"] == "bs"
    assert nodes["trajectory_node"][CLOCK_RELIABILITY_PARAMETER] == "best_effort"     # a realtime /clock
    for name, params in nodes.items():     # every name is one the node's spec declares
        spec = {p.name for p in node_spec(name)} | {"use_sim_time", CLOCK_RELIABILITY_PARAMETER}
        assert set(params) <= spec, name
    with pytest.raises(ConfigError, match="drawn parameters"):
        node_params(flight.replace(draws={"mass_factor": 1.2}), tmp_path / "bag")


BAD_PARAMS_FILES = {
    "a string": ('"hello"\n', "must map node names"),
    "an array": ("[1, 2]\n", "must map node names"),
    "empty": ("", "an empty file"),
    "malformed YAML": ("plant_node:\n  ros__parameters: {period: [\n", "not YAML"),
    "NaN": ("/**:\n  ros__parameters:\n    limits:\n      jump: .nan\n", "limits.jump must be in"),
    "1e400": ("plant_node:\n  ros__parameters:\n    period: 1.0e400\n", "period must be in [0.001, 0.1], got inf"),
    "out of range": ("plant_node:\n  ros__parameters:\n    period: 5.0\n", "period must be in"),
    "an integer for a float": ("plant_node:\n  ros__parameters:\n    period: 1\n", "write 20.0, not 20"),
    "not a choice": ("plant_node:\n  ros__parameters:\n    mode: fast\n", "must be one of"),
    "an unknown name": ("plant_node:\n  ros__parameters:\n    perod: 0.01\n", "perod is not a parameter of plant_node"),
    "an unknown name for every node": ("/**:\n  ros__parameters:\n    perod: 0.01\n",
                                       "perod is not a parameter of any"),
    "no such node": ("plantnode:\n  ros__parameters:\n    period: 0.01\n", "'plantnode' names no node"),
    "no ros__parameters": ("plant_node:\n  period: 0.01\n", "expected one mapping, ros__parameters"),
}


@pytest.mark.parametrize("what", list(BAD_PARAMS_FILES))
def test_a_bad_params_file_is_one_line_naming_file_and_key_and_exit_2(what, tmp_path):
    """rmfc run --params-file: refused before any node starts (the nodes would fail with a
    traceback, or silently ignore an unknown name or a file that is not a mapping)."""
    text, expected = BAD_PARAMS_FILES[what]
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    p = subprocess.run([sys.executable, "-m", "rmfc_ros.cli", "run", "--params-file", str(f), "--bag",
                        str(tmp_path / "bag")], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, p.stdout + p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"rmfc: error: params file {f}") and expected in lines[0], p.stderr
    assert not (tmp_path / "bag").exists()      # nothing flew


def test_the_shipped_params_files_and_a_namespaced_key_pass_the_check(tmp_path):
    files = sorted(config_dir().glob("*.yaml"))
    assert len(files) == len([e for e in NODES.values() if e.config])
    f = tmp_path / "ok.yaml"
    f.write_text("/uav1/plant_node:\n  ros__parameters:\n    command_timeout: 1.0\n    limits: {jump: 0.3}\n"
                 "/**:\n  ros__parameters:\n    use_sim_time: true\n")
    assert checked_params_files([*files, f]) == [*map(str, files), str(f)]


def test_a_controller_node_flies_its_vehicles_gains_when_given_none(ctx, tmp_path, gains_file_with):
    """A controller_node with a vehicle whose file names a gains directory and no
    gains_file takes that directory's file: its gains and its options."""
    options = {"window_position": 15, "window_attitude": 7, "command_filter_wn": 20.0}
    gains_file_with(tmp_path / "tuned" / "rmfc.yaml", options)
    body = {**vehicle_to_dict(load_vehicle("ardrone")), "gains": str(tmp_path / "tuned")}
    (tmp_path / "v.yaml").write_text(yaml.safe_dump(body))
    node = rclpy.create_node("controller_node", context=ctx,
                             parameter_overrides=[Parameter("vehicle", value=str(tmp_path / "v.yaml"))])
    try:
        opts, gains, _ = control_params(node)
        assert (opts.window_position, opts.window_attitude, opts.command_filter_wn) == (15, 7, 20.0)
        assert gains_to_dict(gains) == gains_to_dict(load_gains("rmfc", tmp_path / "tuned" / "rmfc.yaml"))
    finally:
        node.destroy_node()


def test_a_controller_node_takes_its_gains_files_options(ctx, tmp_path, gains_file_with):
    """control_params (controller_node, estimator_node): the windows and the filter a
    gains_file parameter's file sets are the parameters' defaults and what the law gets."""
    options = {"window_position": 15, "window_attitude": 7, "command_filter_wn": 20.0}
    own = str(gains_file_with(tmp_path / "own.yaml", options))
    node = rclpy.create_node("controller_node", context=ctx, parameter_overrides=[Parameter("gains_file", value=own)])
    try:
        opts, _, _ = control_params(node)
        assert (opts.window_position, opts.window_attitude, opts.command_filter_wn) == (15, 7, 20.0)
        assert node.get_parameter("window_position").value == 15
    finally:
        node.destroy_node()
