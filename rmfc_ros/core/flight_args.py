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
"""A flight's arguments, each declared once: name -> (default, help).

core.flight.Flight declares its fields from ARGS; the CLI's options, the launch arguments
and the plant node's parameters take their defaults and help from FLIGHT_DEFAULTS and
FLIGHT_HELP. This module imports no control law: the plant node declares its parameters
from it and never pays the laws' start-up (scipy.linalg, the law modules).
"""
from __future__ import annotations

from rmfc_ros.core.control import DEFAULT_CONTROLLER
from rmfc_ros.core.scenario import DEFAULT_SCENARIO
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY, Trajectory
from rmfc_ros.core.vehicles import PLANTS

MODES = ("lockstep", "realtime")
# the controller name of a flight whose controller is the user's own node, outside the
# stack (ROS only, docs/controller-contract.md): no controller_node or estimator_node starts
EXTERNAL = "external"
EXTERNAL_WAIT = 300.0   # [s] wall time the plant waits for an external controller to appear
MAX_DURATION = 3600.0   # [s], a flight's longest `duration` (the plant node's parameter range)

ARGS = {
    "scenario": (DEFAULT_SCENARIO, "scenario: a name (rmfc list scenarios) or a YAML file"),
    "controller": (DEFAULT_CONTROLLER, f"control law (rmfc list controllers), or {EXTERNAL}: your own node "
                   "commands, everything else starts and waits for it (docs/controller-contract.md)"),
    "vehicle": ("", f"vehicle: a name (rmfc list vehicles) or a YAML file; empty = the plant's: "
                f"{PLANTS['paper']}, or RotorPy's {PLANTS['rotorpy']} on plant rotorpy"),
    "trajectory": (DEFAULT_TRAJECTORY, "trajectory: a name (rmfc list trajectories) or a .yaml / .csv file"),
    "duration": (0.0, "flight time [s]; 0 = the trajectory's (40 s for the square)"),
    "noise_seed": (-1, "noise seed; -1 = the scenario's"),
    "gains_file": ("", "gains YAML; empty = the vehicle's (its gains: directory), else "
                   "config/gains/<controller>.yaml"),
    "mode": ("lockstep", "lockstep (every sample waits for its command: the wall clock decides nothing) or "
             "realtime (the plant steps on a 100 Hz wall timer)"),
    "realtime_priority": (0, "SCHED_FIFO priority of the plant (1-98), the other nodes just below it, memory "
                          "locked; 0 = normal scheduling"),
    "viz": (True, "with viz_node: /tf, paths, markers, tracking_error"),
    "plant": ("paper", "the body that flies: paper (the paper's model) or rotorpy (RotorPy's Multirotor, on "
              "RotorPy's vehicles)"),
}
# field -> its default: what the CLI, the launch files and the nodes take when given nothing
FLIGHT_DEFAULTS = {name: default for name, (default, _) in ARGS.items()}
# field -> what it is, for the CLI's help, the launch arguments' descriptions and node parameters
FLIGHT_HELP = {name: text for name, (_, text) in ARGS.items()}


def flight_seconds(duration: float, trajectory: Trajectory) -> float:
    """[s] how long a flight flies: `duration`, 0 (or None) = the trajectory's own. With
    timebase.n_samples, when every route's flight is over."""
    return float(duration) if duration else float(trajectory.duration)
