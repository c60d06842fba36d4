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
"""Every registry of the package in one table, what `rmfc list` shows: kind -> its entries,
each checked against its kind's contract when it is read, and one line about each.

Laws, trajectories and disturbances are found module by module and checked as they are
found (rmfc_ros.core.registry.discover); a vehicle, scenario or trajectory preset is a
YAML file, loaded (so validated) when listed; plant bodies are rmfc_ros.plant.BODIES, and
nodes rmfc_ros.stack.nodes.NODES. A broken entry is a ConfigError naming its file, which
`rmfc list` prints in one line (exit 2).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from rmfc_ros.core import disturbances
from rmfc_ros.core.control.factory import controllers
from rmfc_ros.core.scenario import available_scenarios, load_scenario
from rmfc_ros.core.trajectories import available_trajectories, kinds, load_trajectory
from rmfc_ros.core.vehicles import PLANTS, available_vehicles, load_vehicle
from rmfc_ros.plant import BODIES
from rmfc_ros.stack.nodes import NODES


@dataclass(frozen=True)
class Registry:
    """entries() -> {name: entry}, every entry checked; line(name, entry) -> what `rmfc
    list` prints after the name; what: the kind in a few words (the parser's help)."""

    entries: Callable[[], dict]
    line: Callable[[str, object], str]
    what: str


def _trajectories() -> dict:
    return {n: kinds().get(n) or load_trajectory(n) for n in available_trajectories()}


def _trajectory_line(name: str, entry) -> str:
    return f"kind, {entry.__module__}" if isinstance(entry, type) else f"preset, {entry.duration:g} s"


REGISTRIES = {
    "controllers": Registry(controllers, lambda n, s: f"{s.label:8s} {s.reference}",
                            "control laws (--controller)"),
    "trajectories": Registry(_trajectories, _trajectory_line, "reference kinds and presets (--trajectory)"),
    "vehicles": Registry(lambda: {n: load_vehicle(n) for n in available_vehicles()}, lambda n, v: v.source,
                         "vehicle files (--vehicle)"),
    "disturbances": Registry(lambda: dict(sorted(disturbances.registry().items())),
                             lambda n, c: f"{c.KIND:12s} {c.__module__}", "a scenario file's disturbance keys"),
    "scenarios": Registry(lambda: {n: load_scenario(n) for n in available_scenarios()},
                          lambda n, s: s.description, "scenario files (--scenario)"),
    "plants": Registry(lambda: BODIES, lambda n, c: f"{c.__module__}.{c.__name__}, default vehicle {PLANTS[n]}",
                       "plant bodies (--plant)"),
    "nodes": Registry(lambda: NODES, lambda n, e: f"{e.module}.{e.cls}", "the package's ROS 2 nodes (ros2 run)"),
}
