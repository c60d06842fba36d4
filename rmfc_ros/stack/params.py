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
from rmfc_ros.core.control.factory import controller_spec
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.scenario import scenario_to_dict
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import load_vehicle, vehicle_to_dict
from rmfc_ros.ros.qos import CLOCK_RELIABILITY_PARAMETER


def node_params(flight: Flight, bag, frame_prefix: str = "", fleet: dict | None = None) -> list[tuple[str, dict]]:
    """(node name, parameters) of every node of a flight, in start order (the plant last).
    frame_prefix: the vehicle's frame ids' prefix (a fleet's uav1/); fleet: the plant's
    `clock` and `fleet` parameters in a fleet (plant_node). A flight with draws flies from
    files (flight_files)."""
    if flight.draws:
        raise ConfigError("a flight with drawn parameters flies through ROS from files: "
                          "rmfc_ros.stack.params.flight_files writes them")
    frames = {"frame_prefix": frame_prefix} if frame_prefix else {}
    ctrl = {"controller": flight.controller, "scenario": flight.scenario, "gains_file": flight.gains_file,
            "vehicle": flight.vehicle, **flight.options, **frames}
    sim = {"use_sim_time": True, **frames}
    # a realtime plant's /clock is best effort (plant_node), and so is what takes it
    clock = {CLOCK_RELIABILITY_PARAMETER: "best_effort"} if flight.mode == "realtime" else {}
    nodes = [("recorder_node", {"bag": str(bag), **clock}),
             ("trajectory_node", {"trajectory": flight.trajectory, **sim, **clock}),
             ("controller_node", {**ctrl, **sim})]
    if flight.viz:
        nodes.insert(1, ("viz_node", {**sim, "arm": load_vehicle(flight.vehicle).arm or 0.18}))
    estimated = bool(controller_spec(flight.controller).estimator_modes)
    if estimated:
        nodes.append(("estimator_node", {**ctrl, **sim}))
    nodes.append(("plant_node", {"scenario": flight.scenario, "vehicle": flight.vehicle,
                                 "trajectory": flight.trajectory, **frames, "duration": float(flight.duration),
                                 "noise_seed": flight.noise_seed, "mode": flight.mode, "wait_for_recorder": True,
                                 "wait_for_nodes": ",".join(name for name, _ in nodes if name != "viz_node"),
                                 # odom subscribers: recorder, controller and the estimator if any
                                 "wait_for_subscribers": 3 if estimated else 2, **(fleet or {})}))
    return nodes


def flight_files(flight: Flight, where: Path, name: str, gains=None) -> Flight:
    """The same flight with its drawn scenario and vehicle (and `gains`, a gains object,
    if given) written to where/<name>-<kind>.yaml: what the nodes read is on disk."""
    where.mkdir(parents=True, exist_ok=True)
    scenario, vehicle = flight.models()
    files = {"scenario": scenario_to_dict(scenario), "vehicle": vehicle_to_dict(vehicle)}
    if gains is not None:
        files["gains"] = {flight.controller: gains_to_dict(gains)}
    paths = {}
    for kind, data in files.items():
        paths[kind] = where / f"{name}-{kind}.yaml"
        paths[kind].write_text(yaml.safe_dump(data, sort_keys=False))
    return flight.replace(scenario=str(paths["scenario"]), vehicle=str(paths["vehicle"]), draws={}, noise_seed=-1,
                          gains_file=str(paths.get("gains", flight.gains_file)))


def checked_params_files(files) -> list[str]:
    """The paths of ROS params files; a missing one is a ConfigError."""
    for f in files:
        if not Path(f).is_file():
            raise ConfigError(f"params file {f} does not exist")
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
