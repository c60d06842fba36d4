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
"""The simulator the plant node wraps: plant + scenario disturbances + sensors, one period a call.

    sim = Simulator(scenario, vehicle, Ts, plant="paper")
    odom, truth = sim.measure()        # at sim.t: measured and true odometry
    sim.step(cmd)                       # hold cmd over [t, t + Ts], t += Ts

Time is integer nanoseconds of steps (timebase), so stamps match across nodes exactly.
The body is one of rmfc_ros.plant.BODIES (the names of core.vehicles.PLANTS): the paper's
model (rmfc_ros.plant.paper) or RotorPy's Multirotor (rmfc_ros.plant.rotorpy_plant).
"""
from __future__ import annotations

import numpy as np

from rmfc_ros.core.model import NominalModel, generalized_input
from rmfc_ros.core.odometry import Odom, odom_from_state
from rmfc_ros.core.rotations import body_rates_to_euler_rates, thrust_direction
from rmfc_ros.core.scenario import Scenario
from rmfc_ros.core.timebase import step_time
from rmfc_ros.core.validation import ConfigError, require_positive
from rmfc_ros.core.vehicles import Vehicle, load_vehicle
from rmfc_ros.plant import BODIES


def _sum(fns):
    """One callable t -> (3,) summing several, None for none (the plant skips it)."""
    if not fns:
        return None
    if len(fns) == 1:
        return fns[0]

    def total(t):
        x = y = z = 0.0
        for f in fns:
            a, b, c = f(t)
            x, y, z = x + a, y + b, z + c
        return x, y, z
    return total


class Simulator:
    def __init__(self, scenario: Scenario, vehicle: Vehicle | None = None, Ts: float = 0.01,
                 plant: str = "paper"):
        vehicle = vehicle or load_vehicle()
        if plant not in BODIES:
            raise ConfigError(f"plant {plant!r} must be one of {', '.join(BODIES)}")
        self.scenario = scenario
        self.vehicle = vehicle
        self.Ts = require_positive("Ts", Ts)
        effects = scenario.build()
        self.sensors = [e for e in effects if e.KIND == "sensor"]
        self.plant = BODIES[plant](vehicle, mass=vehicle.m * scenario.payload_mass_factor,
                                   accel=_sum([e.accel for e in effects if e.KIND == "acceleration"]),
                                   air=_sum([e.air for e in effects if e.KIND == "air"]))
        self.nominal = NominalModel(scenario.controller_model(vehicle.model_params()))
        self.k = 0
        self.last_cmd = np.array([self.nominal.params.m * vehicle.g, 0.0, 0.0, 0.0])

    @property
    def t(self) -> float:
        return step_time(self.k, self.Ts)

    def measure(self) -> tuple[Odom, Odom]:
        """(measured, true) odometry at time t, the measurement through the scenario's
        sensor effects in YAML order (noise, delay)."""
        x = self.plant.state
        truth = odom_from_state(self.t, x[0:3], x[6:9], x[3:6], x[9:12])
        if not self.sensors:
            return truth, truth
        m = (x[0:3], x[6:9], x[3:6], x[9:12])
        for s in self.sensors:
            m = s.measure(*m)
        return odom_from_state(self.t, *m), truth

    def true_disturbance(self, cmd) -> np.ndarray:
        """What the controller's nominal model misses now, shape (6,) [m/s^2, rad/s^2]:
        true q'' - F(q, q') - Bc u(cmd), for cmd held from t. The quantity dF^ estimates."""
        x = self.plant.state
        q_ddot = self.plant.generalized_acceleration(cmd, self.t)
        eta = x[6:9]
        eta_dot = body_rates_to_euler_rates(eta, x[9:12])
        q_dot = np.concatenate((x[3:6], eta_dot))
        nom = self.nominal
        return q_ddot - nom.drift(q_dot) - nom.input_gain * generalized_input(cmd, thrust_direction(eta))

    def step(self, cmd) -> None:
        """Hold cmd = (u1 [N], u2, u3, u4 [N m]) over one period; a non-finite command is
        refused (ValueError) and the caller holds the last good one."""
        cmd = np.asarray(cmd, dtype=float)
        if cmd.shape != (4,) or not np.isfinite(cmd).all():
            raise ValueError(f"command must be 4 finite numbers, got {cmd!r}")
        self.plant.step(cmd, self.t, self.Ts)
        self.last_cmd = cmd
        self.k += 1
