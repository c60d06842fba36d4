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
"""The plant: the physics a flight flies, without ROS (sim_node's plant_node wraps it).

A body backend is a class with the Body interface, registered in BODIES by the name
Flight.plant takes (core.vehicles.PLANTS names the same ones with their default vehicle):
- paper (paper.py): the paper's model, richer than the controller's (docs/paper/READING.md);
- rotorpy (rotorpy_plant.py): RotorPy's Multirotor, bit for bit RotorPy's own.
The Simulator (simulator.py) puts a body, a scenario's disturbances and its sensors
together, one control period a call; paper_batch.py flies N paper bodies at once (the
batched core). A new backend is one module with a Body class, a line here and its
default vehicle in core.vehicles.PLANTS (Flight validates --plant below this layer).
"""
from __future__ import annotations

from typing import Protocol

import numpy as np

from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import PLANTS, Vehicle
from rmfc_ros.plant.paper import Quadrotor
from rmfc_ros.plant.rotorpy_plant import RotorpyQuadrotor


class Body(Protocol):
    """A simulated quadrotor. vehicle: its Vehicle; mass: the flying mass [kg]; accel, air:
    callables t [s] -> (3,) world acceleration [m/s^2] and air velocity [m/s], or None.
    state: (16,) position [m], world velocity [m/s], ZYX Euler angles [rad], body rates
    [rad/s], rotor speeds [rad/s]. cmd: (u1 [N], u2, u3, u4 [N m]), held over [t, t + dt]."""

    state: np.ndarray

    def __init__(self, vehicle: Vehicle, mass: float | None = None, accel=None, air=None): ...

    def reset(self, position=(0.0, 0.0, 0.0), eta=(0.0, 0.0, 0.0)) -> None: ...

    def step(self, cmd, t: float, dt: float) -> None: ...

    def generalized_acceleration(self, cmd, t: float) -> np.ndarray:
        """(6,) [m/s^2, rad/s^2] of q = (x, y, z, phi, theta, psi) under cmd at t."""

    def energy(self) -> float:
        """[J] kinetic and potential, for the tests' conservation checks."""


BODIES: dict[str, type[Body]] = {"paper": Quadrotor, "rotorpy": RotorpyQuadrotor}
if set(BODIES) != set(PLANTS):     # core's table (Flight.plant, each plant's default vehicle) names the same
    raise ConfigError(f"rmfc_ros/plant/__init__.py: BODIES {sorted(BODIES)} and core.vehicles.PLANTS "
                      f"{sorted(PLANTS)} must name the same plants")
