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
"""The node registry: every node of the package, once. Its console script (setup.py reads
this file), its class, its params file under config/, and whether `rmfc run` and the
launch files start it. Standard library only, so setup.py can read it without ROS.

Adding a node: its module (a class with PARAMS and a main()), a line here, and
`make params` to write its config file and the README's table (docs/extending.md).
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass


@dataclass(frozen=True)
class NodeEntry:
    """module: where the class and main() are; cls: the node class; config: its params
    file in config/ ("" = none); below: how many SCHED_FIFO levels below the plant's a
    realtime flight runs it (docs/architecture.md, "Time": the plant highest, the laws,
    then the trajectory, then what only records or draws); entry: the console script's target."""

    module: str
    cls: str
    config: str = ""
    below: int = 0

    @property
    def entry(self) -> str:
        return f"{self.module}:main"


NODES = {
    "plant_node": NodeEntry("sim_node.plant_node", "PlantNode", "plant.yaml", 0),
    "trajectory_node": NodeEntry("rmfc_ros.ros.nodes.trajectory_node", "TrajectoryNode", "trajectory.yaml", 2),
    "estimator_node": NodeEntry("rmfc_ros.ros.nodes.estimator_node", "EstimatorNode", "estimator.yaml", 1),
    "controller_node": NodeEntry("rmfc_ros.ros.nodes.controller_node", "ControllerNode", "controller.yaml", 1),
    "recorder_node": NodeEntry("rmfc_ros.ros.nodes.recorder_node", "RecorderNode", "recorder.yaml", 3),
    "viz_node": NodeEntry("rmfc_ros.ros.nodes.viz_node", "VizNode", "viz.yaml", 3),
}


def node_priority(name: str, plant_priority: int) -> int:
    """The SCHED_FIFO priority of node `name` when the plant's is plant_priority (0: none)."""
    return max(1, plant_priority - NODES[name].below) if plant_priority > 0 else 0


def console_scripts() -> list[str]:
    return [f"{name} = {e.entry}" for name, e in NODES.items()]


def node_module(name: str):
    return importlib.import_module(NODES[name].module)


def node_class(name: str):
    return getattr(node_module(name), NODES[name].cls)


def node_spec(name: str) -> tuple:
    """The node's PARAMS (rmfc_ros.ros.params.Param)."""
    return node_module(name).PARAMS
