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
"""The parameters of a flight's nodes, from its Flight: the one source that `rmfc run`
(one process or a process each) and the launch files start the nodes with."""
from __future__ import annotations

from pathlib import Path

import yaml

from rmfc_ros.core.control.base import gains_to_dict
from rmfc_ros.core.control.factory import controller_spec, file_options
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.flight_args import EXTERNAL_WAIT
from rmfc_ros.core.paths import yaml_where
from rmfc_ros.core.scenario import scenario_to_dict
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle, vehicle_to_dict
from rmfc_ros.ros.qos import CLOCK_RELIABILITY_PARAMETER
from rmfc_ros.stack.nodes import NODES, node_priority, node_spec


def node_params(flight: Flight, bag, frame_prefix: str = "", fleet: dict | None = None) -> list[tuple[str, dict]]:
    """(node name, parameters) of every node of a flight, in start order (the plant last).
    bag: the recorder's directory, None = no recorder (nothing waits for one); frame_prefix:
    the vehicle's frame ids' prefix (a fleet's uav1/); fleet: the plant's `clock` and
    `fleet` parameters in a fleet (plant_node). A flight with draws flies from files
    (flight_files). An external controller (Flight.external) is the user's node: neither
    controller_node nor estimator_node starts, and the plant waits for one more odom
    subscriber and one cmd_wrench publisher (StartGate) up to EXTERNAL_WAIT s."""
    if flight.draws:
        raise ConfigError("a flight with drawn parameters flies through ROS from files: "
                          "rmfc_ros.stack.params.flight_files writes them")
    frames = {"frame_prefix": frame_prefix} if frame_prefix else {}
    ctrl = {"controller": flight.controller, "scenario": flight.scenario, "gains_file": flight.gains_path,
            "vehicle": flight.vehicle, **flight.options, **frames}
    sim = {"use_sim_time": True, **frames}
    # realtime: /clock taken best effort (a late tick is superseded by the next one)
    clock = {CLOCK_RELIABILITY_PARAMETER: "best_effort"} if flight.mode == "realtime" else {}
    recorded = bag is not None
    nodes = [("recorder_node", {"bag": str(bag), **clock})] if recorded else []
    nodes += [("trajectory_node", {"trajectory": flight.trajectory, **sim, **clock})]
    if not flight.external:          # else the user's node commands: it subscribes odom as ours do
        nodes.append(("controller_node", {**ctrl, **sim}))
    if flight.viz:
        nodes.insert(1, ("viz_node", {**sim, "arm": load_vehicle(flight.vehicle).arm or 0.18}))
    estimated = not flight.external and bool(controller_spec(flight.controller).estimator_modes)
    if estimated:
        nodes.append(("estimator_node", {**ctrl, **sim}))
    # a user starts an external controller by hand: the plant waits for it EXTERNAL_WAIT s
    waits = {"start_timeout": EXTERNAL_WAIT} if flight.external else {}
    nodes.append(("plant_node", {"scenario": flight.scenario, "vehicle": flight.vehicle, "plant": flight.plant,
                                 "trajectory": flight.trajectory, **frames, "duration": float(flight.duration),
                                 "noise_seed": flight.noise_seed, "mode": flight.mode, "wait_for_recorder": recorded,
                                 "wait_for_nodes": ",".join(name for name, _ in nodes if name != "viz_node"),
                                 # odom subscribers: the recorder if any, the controller, the estimator if any
                                 "wait_for_subscribers": 1 + recorded + estimated, **waits, **(fleet or {})}))
    if flight.realtime_priority:
        for name, params in nodes:
            params["realtime_priority"] = node_priority(name, flight.realtime_priority)
    return nodes


def flight_files(flight: Flight, where: Path, name: str, gains=None) -> Flight:
    """The same flight with its drawn scenario and vehicle (and `gains`, a gains object,
    if given) written to where/<name>-<kind>.yaml: what the nodes read is on disk."""
    where.mkdir(parents=True, exist_ok=True)
    scenario, vehicle = flight.models()
    files = {"scenario": scenario_to_dict(scenario), "vehicle": vehicle_to_dict(vehicle)}
    if gains is not None:
        # the options go with the gains they came with (control.factory.file_options)
        options = dict(file_options(flight.controller, flight.gains_path or None))
        files["gains"] = {flight.controller: gains_to_dict(gains), **({"options": options} if options else {})}
    paths = {}
    for kind, data in files.items():
        paths[kind] = where / f"{name}-{kind}.yaml"
        paths[kind].write_text(yaml.safe_dump(data, sort_keys=False))
    return flight.replace(scenario=str(paths["scenario"]), vehicle=str(paths["vehicle"]), draws={}, noise_seed=-1,
                          gains_file=str(paths.get("gains", flight.gains_path)))


# parameters rclpy declares on every node itself
RCLPY_PARAMS = ("use_sim_time",)


def _flat(d: dict, prefix: str = ""):
    """(name, value) of a ros__parameters mapping; nested mappings are dotted names
    (limits: {jump: 0.3} is limits.jump), as rcl reads them."""
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _flat(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}", v


def _nodes_of(key: str) -> list[str]:
    """The registry's nodes a params file key applies to: /** (or *) all, else the node
    its last segment names (/uav1/plant_node, plant_node)."""
    last = str(key).rstrip("/").rsplit("/", 1)[-1]
    return list(NODES) if last in ("**", "*") else [last] if last in NODES else []


def _as_rcl_reads(value, default):
    """rcl's YAML reads 1e400 or 1.0e400 as a double (PyYAML, YAML 1.1: a string)."""
    if isinstance(default, float) and isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


def check_params_file(path) -> None:
    """Refuse, in one ConfigError line naming the file and the key, a ROS params file the
    nodes could not take as meant: not YAML, not a mapping of node keys to
    {ros__parameters: {...}}, a key naming no node, a parameter no node it names has, or
    a value of the wrong type, out of range or not a choice (the nodes would fail with a
    traceback, or silently ignore the name)."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except yaml.YAMLError as e:
        raise ConfigError(f"params file {path}: not YAML ({getattr(e, 'problem', None) or e}{yaml_where(e)})") \
            from None
    if not isinstance(data, dict) or not data:
        got = "an empty file" if data is None else f"a {type(data).__name__}" if data != {} else "{}"
        raise ConfigError(f"params file {path}: must map node names (or /**) to ros__parameters, got {got}")
    for key, body in data.items():
        nodes = _nodes_of(key)
        if not nodes:
            raise ConfigError(f"params file {path}: {key!r} names no node of the stack ({', '.join(NODES)})")
        if not isinstance(body, dict) or not isinstance(body.get("ros__parameters"), dict) or len(body) != 1:
            raise ConfigError(f"params file {path}: {key}: expected one mapping, ros__parameters")
        specs = {n: {p.name: p for p in node_spec(n)} for n in nodes}
        items = list(_flat(body["ros__parameters"]))
        if not items:
            raise ConfigError(f"params file {path}: {key}: no parameter")
        for name, value in items:
            if name in RCLPY_PARAMS or name.startswith("qos_overrides."):
                continue
            having = [spec[name] for spec in specs.values() if name in spec]
            if not having:
                raise ConfigError(f"params file {path}: {key}: {name} is not a parameter of "
                                  f"{', '.join(nodes) if len(nodes) < len(NODES) else 'any node'}")
            for p in having:
                why = p.refuse(_as_rcl_reads(value, p.default))
                if why:
                    raise ConfigError(f"params file {path}: {key}: {why}")


def checked_params_files(files) -> list[str]:
    """The paths of ROS params files, each checked (check_params_file); a missing or bad
    one is a ConfigError."""
    for f in files:
        if not Path(f).is_file():
            raise ConfigError(f"params file {f} does not exist")
        check_params_file(f)
    return [str(f) for f in files]


def params_file_args(files) -> list[str]:
    """--ros-args --params-file F ... for existing files; a missing one is a ConfigError."""
    out = ["--ros-args"]
    for f in checked_params_files(files):
        out += ["--params-file", f]
    return out


def ros_args(params: dict, files=()) -> list[str]:
    """The command line of a node: params files, then -p name:=value for each parameter."""
    out = params_file_args(files)
    for k, v in params.items():
        if v == "":
            continue   # an empty string is the node's default anyway
        v = str(v).lower() if isinstance(v, bool) else repr(v) if isinstance(v, float) else str(v)
        out += ["-p", f"{k}:={v}"]
    return out
