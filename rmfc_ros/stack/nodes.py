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
    file in config/ ("" = none); entry: the console script's target."""

    module: str
    cls: str
    config: str = ""

    @property
    def entry(self) -> str:
        return f"{self.module}:main"


NODES = {
    "plant_node": NodeEntry("sim_node.plant_node", "PlantNode", "plant.yaml"),
    "trajectory_node": NodeEntry("rmfc_ros.ros.nodes.trajectory_node", "TrajectoryNode", "trajectory.yaml"),
    "estimator_node": NodeEntry("rmfc_ros.ros.nodes.estimator_node", "EstimatorNode", "estimator.yaml"),
    "controller_node": NodeEntry("rmfc_ros.ros.nodes.controller_node", "ControllerNode", "controller.yaml"),
    "recorder_node": NodeEntry("rmfc_ros.ros.nodes.recorder_node", "RecorderNode", "recorder.yaml"),
    "viz_node": NodeEntry("rmfc_ros.ros.nodes.viz_node", "VizNode", "viz.yaml"),
}


def console_scripts() -> list[str]:
    return [f"{name} = {e.entry}" for name, e in NODES.items()]


def node_module(name: str):
    return importlib.import_module(NODES[name].module)


def node_class(name: str):
    return getattr(node_module(name), NODES[name].cls)


def node_spec(name: str) -> tuple:
    """The node's PARAMS (rmfc_ros.ros.params.Param)."""
    return node_module(name).PARAMS
